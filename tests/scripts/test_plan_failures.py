"""scripts/plan_failures.py on a hand-made exploration and comparison: a failing trial that
repeats a blocked step is counted as such, the pairs' routes of arriving tries are found,
--starts compares where steps began with where exploration began them, and a missing file
is one line, and so is a comparison with a bad trial."""

import json
import os
import sqlite3
import struct
import subprocess
import sys

SCRIPT = os.path.join(os.environ.get("CURIOUS_SOURCE_DIR", "."), "scripts", "plan_failures.py")

# Exploration: 0 -> 1 arrived twice, 1 -> 3 arrived, 0 -> 2 stayed in 0 once.
TRIES = [(0, 0, 1, 1, [0.0] * 4), (0, 0, 1, 1, [1.0] * 4), (1, 0, 3, 3, [5.0] * 4),
         (0, 1, 2, 0, [30.0] * 4)]


def make_run(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    with open(run / "transitions.csv", "w") as f:
        f.write("transition,state,action,goal,next_state,start_robot_s,duration_s,end,reward\n")
        for n, (s, a, g, o, _) in enumerate(TRIES, 1):
            f.write(f"{n},{s},{a},{g},{o},0,1,settled,0\n")
    with sqlite3.connect(run / "run.sqlite") as db:
        db.execute("CREATE TABLE transitions (state INTEGER, goal INTEGER, outcome INTEGER, "
                   "start_deg BLOB)")
        for s, _, g, o, q in TRIES:
            db.execute("INSERT INTO transitions VALUES (?, ?, ?, ?)",
                       (s, g, o, struct.pack("<7d", *q, 0, 0, 0)))
    return run


def step(aimed, state, end="settled", deg=(0.5, 0.5, 0.5, 0.5)):
    return {"aimed": aimed, "state": state, "end": end, "deg": list(deg)}


def make_comparison(tmp_path):
    stuck = {"pair": 0, "start": 0, "goal": 3, "distance": 2, "reached": False,
             "reached_within_tolerance": False, "steps": 3, "final_distance_deg": 40.0,
             "path": [step(2, 0, "blocked", (29.0,) * 4), step(2, 0, "blocked", (29.0,) * 4),
                      step(2, 0, "blocked", (29.0,) * 4)]}
    round_ = {"pair": 1, "start": 0, "goal": 3, "distance": 2, "reached": True,
              "reached_within_tolerance": True, "steps": 2, "final_distance_deg": 1.0,
              "path": [step(1, 1, deg=(4.0,) * 4), step(3, 3)]}
    direct = {"pair": 0, "start": 0, "goal": 3, "distance": 2, "reached": False,
              "reached_within_tolerance": False, "steps": 1, "final_distance_deg": 40.0,
              "path": [step(3, 0, "blocked", (29.5,) * 4)]}
    records = [
        {"planner": "graph", "scenario": "static", "trials": 2, "reached": 1,
         "runs": [stuck, round_]},
        {"planner": "direct", "scenario": "static", "trials": 2, "reached": 1,
         "runs": [direct, dict(round_, steps=1)]},
    ]
    path = tmp_path / "planners.json"
    path.write_text(json.dumps({"models": [{"runs": records}]}))
    return path


def run_script(*args):
    return subprocess.run([sys.executable, SCRIPT, *map(str, args)], capture_output=True,
                          text=True)


def test_a_repeated_blocked_step_is_the_cause_and_a_route_exists(tmp_path):
    run = make_run(tmp_path)
    comparison = make_comparison(tmp_path)
    done = run_script(run, comparison, "--trials", "--starts")
    assert done.returncode == 0, done.stderr
    out = done.stdout
    assert "graph: 1/2 goal states reached, 1 failed" in out
    assert "repeated a failing step: 1" in out
    assert "ended within 2 deg of the direct move: 1" in out
    assert "a step on the way, never reached its goal in exploration: 1" in out
    # Both pairs have the route 0 -> 1 -> 3 of arriving tries, as long as their distance.
    assert "pairs: 2 of 2 goals reached by a try aimed at them" in out
    assert "{0: 2}" in out
    # The second and third blocked steps began where exploration's one try of 0 -> 2 failed.
    assert "only failed in exploration: 2" in out
    # The on-plan step 1 -> 3 began 1 degree per joint (2 in all) from exploration's start.
    assert "on-plan steps: start to the nearest arriving try's start, median 2.0 deg (n=1)" in out


def test_a_missing_file_is_one_line(tmp_path):
    done = run_script(tmp_path / "nowhere", tmp_path / "none.json")
    assert done.returncode != 0
    assert "plan_failures:" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


def test_a_comparison_with_a_bad_trial_is_one_line_naming_its_key(tmp_path):
    # planners.json is read by curious.stats.read_planners, which checks every trial.
    run = make_run(tmp_path)
    comparison = make_comparison(tmp_path)
    data = json.loads(comparison.read_text())
    data["models"][0]["runs"][1]["runs"][0]["reached"] = "no"
    comparison.write_text(json.dumps(data))
    done = run_script(run, comparison)
    assert done.returncode != 0 and done.stdout == ""
    assert done.stderr.strip() == (f"plan_failures: {comparison}: models[0].runs[1].runs[0]."
                                   "reached: expected true or false, not str \"no\"")
