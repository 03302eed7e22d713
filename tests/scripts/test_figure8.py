"""scripts/hand_heights.py (the summary of the hands' heights over a composite's poses)
and scripts/figure8_side_by_side.py (two composites side by side with those summaries):
what they compute and write, on sidecars whose heights are known, and one line with exit
2 for every bad argument."""

import json
import os
import sys

import pytest

from conftest import one_line_error

PNG = b"\x89PNG\r\n\x1a\n"


def heights(values_by_part, every_s=30.0, to_s=3600.0):
    parts = list(values_by_part)
    n = len(next(iter(values_by_part.values())))
    return {"window": {"from_s": 0.02, "to_s": to_s, "cut_at_end": False}, "every_s": every_s,
            "table_geom": "table_top", "table_top_z_m": -0.16, "parts": parts,
            "hand_bodies": [f"{p}_hand" for p in parts],
            "poses": [{"row": i, "robot_s": 30.0 * i,
                       "height_m": {p: values_by_part[p][i] for p in parts}} for i in range(n)]}


def figure_dir(folder, values_by_part, **window):
    """A figure folder as `curious render` writes it: a composite and its sidecar."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(folder, exist_ok=True)
    plt.imsave(os.path.join(folder, "composite.png"), [[[0.5, 0.5, 0.5]] * 8] * 6)
    h = heights(values_by_part, **window)
    sidecar = {"composite": {"window": h["window"], "every_s": h["every_s"],
                             "poses": len(h["poses"]), "hand_heights": h}}
    with open(os.path.join(folder, "composite.json"), "w") as f:
        json.dump(sidecar, f)
    return folder


@pytest.fixture
def summarise(source_dir):
    sys.path.insert(0, os.path.join(source_dir, "scripts"))
    import hand_heights
    return hand_heights.summarise


def test_summary_of_known_heights(summarise):
    # Left: 0.00, 0.02, 0.04, 0.10, 0.20 m; right: pressed 1 cm in, then 0.3 m four times.
    out = summarise(heights({"left_arm": [0.0, 0.02, 0.04, 0.10, 0.20],
                             "right_arm": [-0.01, 0.3, 0.3, 0.3, 0.3]}), 0.05)
    left, right, both = (out["summary"][k] for k in ("left_arm", "right_arm", "all"))
    assert left["n"] == 5 and left["median_m"] == pytest.approx(0.04)
    assert left["q25_m"] == pytest.approx(0.02) and left["q75_m"] == pytest.approx(0.10)
    assert left["iqr_m"] == pytest.approx(0.08)
    assert left["near_share"] == pytest.approx(0.6)  # 0, 2 and 4 cm
    assert right["near_share"] == pytest.approx(0.2)  # the pressing hand counts
    assert both["n"] == 10 and both["near_share"] == pytest.approx(0.4)
    assert out["near_m"] == 0.05 and len(out["poses"]) == 5
    with pytest.raises(ValueError):
        summarise({"parts": ["a"]}, 0.05)
    with pytest.raises(ValueError):
        summarise(heights({"a": [0.1]}), -1)


def test_hand_heights_reads_a_sidecar(script, tmp_path):
    folder = figure_dir(tmp_path / "fig", {"left_arm": [0.0, 0.1], "right_arm": [0.2, 0.4]})
    done = script("hand_heights.py", "--sidecar", folder / "composite.json", "--near", "0.1")
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert out["summary"]["left_arm"]["near_share"] == 1.0
    assert out["summary"]["right_arm"]["median_m"] == pytest.approx(0.3)


def test_hand_heights_bad_arguments(script, tmp_path):
    folder = figure_dir(tmp_path / "fig", {"left_arm": [0.0]})
    one_line_error(script("hand_heights.py"), "hand_heights")
    one_line_error(script("hand_heights.py", tmp_path / "run", "--sidecar",
                          folder / "composite.json"), "hand_heights")
    assert "no such run" in one_line_error(script("hand_heights.py", tmp_path / "nowhere"),
                                           "hand_heights")
    one_line_error(script("hand_heights.py", "--sidecar", folder / "composite.json", "--every",
                          "30"), "hand_heights")
    one_line_error(script("hand_heights.py", tmp_path, "--every", "30", "--poses", "3"),
                   "hand_heights")
    one_line_error(script("hand_heights.py", "--sidecar", tmp_path / "none.json"), "hand_heights")
    one_line_error(script("hand_heights.py", "--sidecar", folder / "composite.json", "--near",
                          "-1"), "hand_heights")


def test_side_by_side_draws_both_with_their_summaries(script, tmp_path):
    left = figure_dir(tmp_path / "curious", {"left_arm": [0.0, 0.01], "right_arm": [0.02, 0.3]})
    right = figure_dir(tmp_path / "random", {"left_arm": [0.2, 0.3], "right_arm": [0.2, 0.4]})
    out = tmp_path / "figure8.png"
    done = script("figure8_side_by_side.py", left, right, "--out", out)
    assert done.returncode == 0, done.stderr
    assert out.read_bytes()[:8] == PNG
    summary = json.loads((tmp_path / "figure8.json").read_text())
    assert summary["curious"]["summary"]["left_arm"]["near_share"] == 1.0
    assert summary["random"]["summary"]["all"]["near_share"] == 0.0
    assert summary["curious"]["every_s"] == 30.0


def test_side_by_side_bad_arguments(script, tmp_path):
    left = figure_dir(tmp_path / "a", {"left_arm": [0.0]})
    right = figure_dir(tmp_path / "b", {"left_arm": [0.1]})
    other = figure_dir(tmp_path / "c", {"left_arm": [0.1]}, every_s=60.0)
    bare = tmp_path / "bare"
    bare.mkdir()
    out = tmp_path / "out.png"
    prog = "figure8_side_by_side"
    cases = [
        ((left, right), "required: --out"),
        ((left, right, "--out", tmp_path / "out.jpg"), "must end in .png"),
        ((left, right, "--out", out, "--view", "under"), "not one of"),
        ((left, right, "--out", out, "--labels", "one"), "two names"),
        ((left, right, "--out", out, "--near", "nan"), "distance"),
        ((left, tmp_path / "nowhere", "--out", out), "no such figure directory"),
        ((left, bare, "--out", out), "no such file"),
        ((left, right, "--out", out, "--view", "front"), "composite_front.png"),
        ((left, other, "--out", out), "different windows"),
        ((left, right, "--out", tmp_path / "no" / "out.png"), "no such directory"),
    ]
    for args, what in cases:
        line = one_line_error(script("figure8_side_by_side.py", *args), prog)
        assert what in line, (args, line)
        assert not out.exists()
    (bare / "composite.png").write_bytes(PNG)
    (bare / "composite.json").write_text("{not json")
    assert "not valid JSON" in one_line_error(
        script("figure8_side_by_side.py", left, bare, "--out", out), prog)
    (bare / "composite.json").write_text(json.dumps({"composite": {"window": {}}}))
    assert "not a composite's sidecar" in one_line_error(
        script("figure8_side_by_side.py", left, bare, "--out", out), prog)


@pytest.fixture(scope="module")
def table_run(tmp_path_factory, curious_bin):
    """Three transitions of each agent at the table: some seconds of robot time."""
    import subprocess
    out = tmp_path_factory.mktemp("table") / "run"
    subprocess.run([curious_bin, "explore", "--experiment", "table", "--transitions", "3",
                    "--seed", "1", "--out", str(out), "--no-progress"],
                   check=True, capture_output=True)
    return out


def test_hand_heights_of_a_run(script, table_run, tiny_run):
    done = script("hand_heights.py", table_run, "--from", "0", "--to", "3600", "--every", "2")
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert out["window"]["cut_at_end"] and out["every_s"] == 2
    assert sorted(out["parts"]) == ["left_arm", "right_arm"]
    summary = out["summary"]["all"]
    assert summary["n"] == 2 * len(out["poses"])
    # The arms start raised forward, clear of the table: none within 5 cm of it.
    assert summary["near_share"] == 0 and 0 < summary["median_m"] < 1
    # The program's one-line errors come through: a world without a table, a bad window.
    assert "no table" in one_line_error(script("hand_heights.py", tiny_run), "hand_heights")
    assert "--every must be a positive" in one_line_error(
        script("hand_heights.py", table_run, "--every", "0"), "hand_heights")


@pytest.fixture(scope="module")
def table_seeds(tmp_path_factory, curious_bin):
    """Two seeds of each explorer at the table, three transitions each."""
    import subprocess
    runs = {}
    for explorer in ("curious", "random"):
        for seed in (1, 2):
            out = tmp_path_factory.mktemp("seeds") / f"{explorer}{seed}"
            subprocess.run([curious_bin, "explore", "--experiment", "table", "--transitions",
                            "3", "--seed", str(seed), "--explorer", explorer, "--out", str(out),
                            "--no-progress"], check=True, capture_output=True)
            runs.setdefault(explorer, []).append(out)
    return runs


def test_figure8_heights_compares_seeds_not_poses(script, table_seeds, tmp_path):
    path = tmp_path / "h.json"
    done = script("figure8_heights.py", "--group", "curious", *table_seeds["curious"],
                  "--group", "random", *table_seeds["random"], "--every", "2", "--json", path)
    assert done.returncode == 0, done.stderr
    out = json.loads(path.read_text())
    assert list(out["groups"]) == ["curious", "random"]
    # Each seed's numbers are hand_heights.py's for that run and window.
    for name, runs in table_seeds.items():
        for entry, run in zip(out["groups"][name], runs):
            alone = json.loads(script("hand_heights.py", run, "--from", "0", "--to", "3600",
                                      "--every", "2").stdout)
            assert entry["summary"] == alone["summary"]
    medians = {n: sorted(e["summary"]["all"]["median_m"] for e in out["groups"][n])
               for n in out["groups"]}
    versus = out["first_against_second"]["all"]["median_m"]
    assert versus["difference"] == pytest.approx(
        sum(medians["curious"]) / 2 - sum(medians["random"]) / 2)
    assert versus["low"] <= versus["high"] and 0 < versus["p_value"] <= 1
    assert "| all | median height (m) |" in done.stdout


def test_figure8_heights_bad_arguments(script, table_seeds, tmp_path):
    curious, random = table_seeds["curious"], table_seeds["random"]
    assert "give two groups" in one_line_error(
        script("figure8_heights.py", "--group", "curious", *curious), "figure8_heights")
    assert "at least two runs" in one_line_error(
        script("figure8_heights.py", "--group", "curious", curious[0], "--group", "random",
               *random), "figure8_heights")
    assert "given twice (each run is one seed" in one_line_error(
        script("figure8_heights.py", "--group", "curious", *curious, "--group", "random",
               random[0], curious[0]), "figure8_heights")
    assert "no such run directory" in one_line_error(
        script("figure8_heights.py", "--group", "a", *curious, "--group", "b", random[0],
               tmp_path / "nowhere"), "figure8_heights")
