"""scripts/study_stats.py, the statistics of studies/single-arm.yaml, table.yaml and
humanoid.yaml: on fabricated summaries with known numbers (medians, quartiles, censored
runs, the bootstrap of the ratio and the difference, the slowest run), its one-line errors,
and on real tiny runs, whose summaries must feed it. (Moved from the removed study scripts'
test, tests/experiments/study_test.sh.)"""

import json
import subprocess

import pytest

from conftest import one_line_error


def summary(root, name, **fields):
    path = root / name
    path.mkdir(parents=True)
    (path / "summary.json").write_text(json.dumps(fields))
    return path


def single_arm(root, name, explorer, seed, transitions, coverage, wall=4):
    return summary(root, name, experiment="single-arm", explorer=explorer, seed=seed,
                   transitions=transitions, wall_seconds=wall, interrupted=False,
                   first_full_coverage=coverage, tie_rule="random", imperfection=1)


@pytest.fixture
def fabricated(tmp_path):
    """Curious covers after 100/200/300, least-tried after 400/500/600, random never."""
    runs = {"c": [], "l": [], "r": []}
    for i in (1, 2, 3):
        runs["c"].append(single_arm(tmp_path, f"c{i}", "curious", i, 4000, 100 * i))
        runs["l"].append(single_arm(tmp_path, f"l{i}", "least-tried", i, 300 + 100 * i,
                                    300 + 100 * i, wall=2))
        runs["r"].append(single_arm(tmp_path, f"r{i}", "random", i, 20000, None, wall=20))
    return runs


def stats_json(script, tmp_path, name, *args):
    out = tmp_path / f"{name}.json"
    done = script("study_stats.py", *args[:1], "--json", out, *args[1:])
    assert done.returncode == 0, done.stderr
    return json.loads(out.read_text()), done.stdout


def test_single_arm_medians_quartiles_censored_runs_and_ratio(script, tmp_path, fabricated):
    data, markdown = stats_json(script, tmp_path, "s1", "single-arm", "--cap", "20000",
                                *fabricated["c"], *fabricated["l"], *fabricated["r"])
    g = data["groups"][0]
    c, lt, r = (g["explorers"][e] for e in ("curious", "least-tried", "random"))
    assert (c["median"], c["q25"], c["q75"], c["first_full_coverage"]) == (200, 150, 250,
                                                                           [100, 200, 300])
    assert lt["median"] == 500 and lt["wall_seconds_per_1000"] == 4.0
    assert r["median"] == ">20000" and r["first_full_coverage"] == [">20000"] * 3
    ratio = g["ratio_curious_least_tried"]
    assert abs(ratio["median_ratio"] - 0.4) < 1e-12
    # Every resampled ratio lies between the smallest and largest possible ones.
    lo, hi = ratio["interval95"]
    assert 100 / 600 <= lo < 0.4 < hi <= 300 / 400
    assert "percentile bootstrap, 10 000 resamples" in markdown
    assert "| curious | random | 1 | 3 | 200 | 150 to 250 | 1: 100, 2: 200, 3: 300 |" in markdown

    # The same numbers whatever the order of the run directories (the bootstrap resamples
    # seeds in seed order, not argument order).
    again, _ = stats_json(script, tmp_path, "s2", "single-arm", "--cap", "20000",
                          *fabricated["r"], *fabricated["l"], *fabricated["c"])

    def strip(x):
        if isinstance(x, dict):
            return {k: strip(v) for k, v in x.items() if k not in ("runs", "dir")}
        if isinstance(x, list):
            return [strip(v) for v in x]
        return x

    assert strip(data) == strip(again)


def test_censored_runs_rank_last(script, tmp_path, fabricated):
    # A median beyond the cap has no ratio; a quartile beyond it shows as >cap.
    l4 = single_arm(tmp_path, "l4", "least-tried", 4, 20000, None, wall=2)
    l5 = single_arm(tmp_path, "l5", "least-tried", 5, 20000, None, wall=2)
    a, _ = stats_json(script, tmp_path, "s3", "single-arm", *fabricated["c"],
                      *fabricated["l"][:2], l4)
    b, _ = stats_json(script, tmp_path, "s4", "single-arm", *fabricated["c"],
                      fabricated["l"][0], l4, l5)
    a, b = a["groups"][0], b["groups"][0]
    assert a["explorers"]["least-tried"]["median"] == 500
    assert a["explorers"]["least-tried"]["q75"] == ">20000"
    assert b["explorers"]["least-tried"]["median"] == ">20000"
    assert b["ratio_curious_least_tried"]["median_ratio"] is None


def test_table_shares_difference_and_slowest_run(script, tmp_path):
    # Left-arm shares 10/20/30 % against 5/10/15 %, one run slower than 15 minutes.
    runs = []
    for i in (1, 2, 3):
        for explorer in ("curious", "random"):
            near = 10 * i if explorer == "curious" else 5 * i
            wall = 100 if explorer == "curious" else (901 if i == 3 else 50)
            runs.append(summary(
                tmp_path, f"t{explorer}{i}", experiment="table", explorer=explorer, seed=i,
                transitions=600, wall_seconds=wall, interrupted=False, schedule="async",
                agents={"torso": {"transitions": 200},
                        "left_arm": {"transitions": 100, "near_table": near},
                        "right_arm": {"transitions": 300, "near_table": near}}))
    data, markdown = stats_json(script, tmp_path, "t", "table", *runs)
    g = data["groups"][0]
    assert abs(g["explorers"]["curious"]["left_arm"]["median"] - 0.2) < 1e-12
    assert abs(g["explorers"]["random"]["left_arm"]["median"] - 0.1) < 1e-12
    d = g["difference_curious_random"]["left_arm"]
    lo, hi = d["interval95"]
    assert abs(d["median_difference"] - 0.1) < 1e-12 and -0.05 <= lo < 0.1 < hi <= 0.25
    assert data["slowest_run"]["wall_seconds"] == 901
    assert not data["slowest_run"]["under_15_minutes"]
    assert g["explorers"]["random"]["wall_seconds"] == {"median": 50, "max": 901}
    assert "every run under 15 minutes: NO" in markdown


def test_a_mixed_table_run_is_a_condition_of_its_own(script, tmp_path):
    runs = []
    for i in (1, 2):
        for name, own in (("curious", ("curious",) * 3),
                          ("mixed", ("curious", "random", "random"))):
            agents = {"torso": {"transitions": 200, "explorer": own[0]}}
            for arm, explorer in zip(("left_arm", "right_arm"), own[1:]):
                agents[arm] = {"transitions": 100, "near_table": 10 * i, "explorer": explorer}
            runs.append(summary(tmp_path, f"{name}{i}", experiment="table", explorer="curious",
                                seed=i, transitions=600, wall_seconds=10, interrupted=False,
                                schedule="lockstep", agents=agents))
    data, _ = stats_json(script, tmp_path, "m", "table", *runs)
    explorers = data["groups"][0]["explorers"]
    assert sorted(explorers) == ["curious", "mixed (torso curious, left_arm random, right_arm random)"]
    assert explorers["curious"]["seeds"] == [1, 2]
    assert explorers["curious"]["left_arm"]["near_table_share"] == [0.1, 0.2]


def test_bad_input_is_one_line(script, tmp_path, fabricated):
    (tmp_path / "empty").mkdir()
    (tmp_path / "broken").mkdir()
    (tmp_path / "broken" / "summary.json").write_text('{"experiment": "single-arm", ')
    typo = summary(tmp_path, "typo", experiment="single-arm", explorer="random", seed=1,
                   transitions=5, wall_seconds=1, first_full_coverage="soon")
    table = summary(tmp_path, "table", experiment="table", explorer="curious", seed=1,
                    transitions=6, wall_seconds=1, interrupted=False, agents={})
    c1 = fabricated["c"][0]
    cases = [
        ("empty: summary.json: missing", ["single-arm", c1, tmp_path / "empty"]),
        ("broken: summary.json: not valid JSON", ["single-arm", tmp_path / "broken"]),
        ("'first_full_coverage' must be", ["single-arm", typo]),
        ("a table run, not single-arm", ["single-arm", table]),
        ("the same run as", ["single-arm", c1, f"{c1}/"]),
        ("RUN_DIR", ["single-arm"]),
    ]
    for pattern, args in cases:
        line = one_line_error(script("study_stats.py", *args), "study_stats")
        assert pattern in line, (pattern, line)


def test_real_runs_feed_the_statistics(script, curious_bin, tmp_path):
    def explore(name, experiment, *settings):
        out = tmp_path / name
        subprocess.run([curious_bin, "explore", "--experiment", experiment, "--out", str(out),
                        "--no-progress", *[a for s in settings for a in ("--set", s)]],
                       check=True, capture_output=True)
        return out

    base = ["transitions=5", "imperfection=0", "seed=1"]
    curious = explore("curious", "single-arm", *base, "explorer.kind=curious")
    least = explore("least-tried", "single-arm", *base, "explorer.kind=least-tried",
                    "until_covered=true")
    done = script("study_stats.py", "single-arm", "--cap", "5", curious, least)
    assert done.returncode == 0, done.stderr
    assert "| least-tried | random | 0 | 1 | >5 |" in done.stdout

    table = ["transitions=5", "schedule=async", "seed=1", "agents.*.ties=index"]
    runs = [explore(f"table-{e}", "table", *table, f"explorer.kind={e}")
            for e in ("curious", "random")]
    done = script("study_stats.py", "table", *runs)
    assert done.returncode == 0, done.stderr
    assert "| random | async | index | " in done.stdout
