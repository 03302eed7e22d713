"""scripts/accuracy_stats.py, the summary of studies/model-accuracy.yaml (`curious accuracy`,
`after: accuracy`): on fabricated runs with known curves, the levels each explorer reaches
(median, IQR, bootstrap interval, the seeds that never do), the panels per imperfection,
the figures, and its one-line errors."""

import json

from conftest import one_line_error

HEADER = "transition,total,untried,deterministic,varying,own,own_infinite\n"


def run(root, name, explorer, seed, totals, imperfection=1, every=10, duration=2.0):
    """A run whose missing information after 0, every, 2 every, ... transitions is
    `totals` (varying a tenth of it), each transition `duration` robot seconds."""
    path = root / name
    path.mkdir(parents=True)
    (path / "summary.json").write_text(json.dumps(
        {"explorer": explorer, "seed": seed, "imperfection": imperfection,
         "tie_rule": "random", "interrupted": False}))
    (path / "missing-information.csv").write_text(HEADER + "".join(
        f"{i * every},{t},0,{t * 0.9},{t * 0.1},0,0\n" for i, t in enumerate(totals)))
    n = every * (len(totals) - 1)
    (path / "transitions.csv").write_text(
        "transition,state,action,goal,next_state,start_robot_s,duration_s,end,reward\n"
        + "".join(f"{i},0,0,1,1,{i * duration},{duration},settled,0\n" for i in range(n)))
    return path


def test_levels_per_explorer_and_panels_per_imperfection(script, tmp_path):
    runs = [
        # pig halves by 10 transitions in every seed, reaches 10 % at 20, 30, 40.
        run(tmp_path, "p1", "pig", 1, [100, 50, 10, 5, 5]),
        run(tmp_path, "p2", "pig", 2, [100, 50, 20, 10, 5]),
        run(tmp_path, "p3", "pig", 3, [100, 50, 20, 20, 10]),
        # random never reaches 10 % in two of its three seeds.
        run(tmp_path, "r1", "random", 1, [100, 80, 60, 40, 10]),
        run(tmp_path, "r2", "random", 2, [100, 90, 80, 70, 60]),
        run(tmp_path, "r3", "random", 3, [100, 90, 80, 70, 60]),
        run(tmp_path, "q1", "pig", 1, [200, 100, 20, 20, 20], imperfection=3),
    ]
    out = tmp_path / "out"
    out.mkdir()
    done = script("accuracy_stats.py", "--out", out, "--levels", "0.5,0.1", *runs)
    assert done.returncode == 0, done.stderr
    result = json.loads((out / "accuracy.json").read_text())
    assert result["panel_keys"] == ["imperfection"]
    assert sorted(result["panels"]) == ["imperfection 1", "imperfection 3"]
    pig = result["panels"]["imperfection 1"]["pig"]
    assert pig["seeds"] == [1, 2, 3] and pig["initial"] == 100
    half, tenth = pig["levels"]
    assert half["share"] == 0.5 and half["transitions"]["seeds"] == [10, 10, 10]
    assert tenth["transitions"]["seeds"] == [20, 30, 40]
    assert (tenth["transitions"]["median"], tenth["transitions"]["q25"],
            tenth["transitions"]["q75"]) == (30, 25, 35)
    low, high = tenth["transitions"]["interval"]
    assert 20 <= low <= 30 <= high <= 40
    # 2 s a transition: the robot time is twice the transitions.
    assert tenth["robot_seconds"]["seeds"] == [40, 60, 80]
    assert pig["final_total"]["median"] == 5 and pig["final_varying"]["median"] == 0.5
    random = result["panels"]["imperfection 1"]["random"]["levels"][1]["transitions"]
    assert random["seeds"] == [40, None, None] and random["never"] == 2
    assert random["median"] is None  # the median of 40, inf, inf is never reached
    band = result["panels"]["imperfection 1"]["pig"]["by_transitions"]
    assert band["x"] == [0, 10, 20, 30, 40] and band["median"] == [100, 50, 20, 10, 5]
    assert result["panels"]["imperfection 3"]["pig"]["levels"][1]["transitions"]["seeds"] == [20]
    for name in ("missing_information.png", "missing_information_robot_time.png",
                 "accuracy.md"):
        assert (out / name).stat().st_size > 0
    assert "| pig | 3 | 100.0 |" in done.stdout
    assert "2 of 3 never" in done.stdout


def test_bad_input_is_one_line(script, tmp_path):
    good = run(tmp_path, "p1", "pig", 1, [100, 50])
    out = tmp_path / "out"
    out.mkdir()
    bare = tmp_path / "bare"
    bare.mkdir()
    (bare / "summary.json").write_text(json.dumps({"explorer": "pig", "seed": 2}))
    twice = run(tmp_path, "p1again", "pig", 1, [100, 40])
    for args, words in (
            (["--out", out, "--levels", "0.5,1", good], "--levels: 1 is not a share in (0, 1)"),
            (["--out", tmp_path / "nowhere", good], "no such directory"),
            (["--out", out, bare], "missing-information.csv: missing"),
            (["--out", out, good, twice], "seed given twice")):
        done = script("accuracy_stats.py", *args)
        assert done.returncode == 2
        assert words in one_line_error(done, "accuracy_stats")
