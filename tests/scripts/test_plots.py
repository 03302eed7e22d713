"""The figure and target scripts on a tiny real run: scripts/plot_coverage.py,
scripts/plot_trace.py (on a trace of `curious check-safety --trace`) and
scripts/rest_targets.py; scripts/plot_planners.py on a hand-made planners.json; what they
write, and one line with exit 2 on bad input."""

import json
import subprocess

import pytest

from conftest import one_line_error

PNG = b"\x89PNG\r\n\x1a\n"


def test_plot_coverage_draws_a_run(script, tiny_run, tmp_path):
    out = tmp_path / "coverage.png"
    done = script("plot_coverage.py", tiny_run, out)
    assert done.returncode == 0, done.stderr
    assert out.read_bytes()[:8] == PNG
    lines = done.stdout.splitlines()
    # 30 transitions of 1296 state-actions: under half are tried, so every share is named
    # as not reached, with the run's length.
    assert lines == [f"{share} of state-actions tried: not within 30 transitions"
                     for share in ("50%", "90%", "99%", "100%")]


def test_plot_coverage_bad_input(script, tiny_run, tmp_path):
    one_line_error(script("plot_coverage.py", tiny_run), "plot_coverage")
    line = one_line_error(script("plot_coverage.py", tmp_path / "nowhere", tmp_path / "x.png"),
                          "plot_coverage")
    assert "nowhere" in line
    assert not (tmp_path / "x.png").exists()


@pytest.fixture(scope="module")
def trace(tmp_path_factory, curious_bin):
    folder = tmp_path_factory.mktemp("trace")
    subprocess.run([curious_bin, "check-safety", "--attractors", "1", "--seed", "1", "--scene",
                    "alone", "--trace", str(folder / "trace.csv"), "--trace-of", "1"],
                   check=True, capture_output=True)
    return folder / "trace.csv"


def test_plot_trace_draws_traces_side_by_side(script, trace, tmp_path):
    out = tmp_path / "trace.png"
    done = script("plot_trace.py", out, f"{trace}=before", trace)
    assert done.returncode == 0, done.stderr
    assert done.stdout == f"wrote {out}\n"
    assert out.read_bytes()[:8] == PNG


def test_plot_trace_bad_input(script, tiny_run, tmp_path):
    out = tmp_path / "trace.png"
    one_line_error(script("plot_trace.py", out), "plot_trace")
    line = one_line_error(script("plot_trace.py", out, tmp_path / "none.csv"), "plot_trace")
    assert "none.csv: cannot read" in line
    # A CSV that is not a trace: a run's transitions.
    line = one_line_error(script("plot_trace.py", out, tiny_run / "transitions.csv"),
                          "plot_trace")
    assert "is not a check-safety trace" in line
    assert not out.exists()


def test_rest_targets_of_a_run(script, tiny_run):
    summary = json.loads((tiny_run / "summary.json").read_text())
    model = json.loads((tiny_run / "model.json").read_text())
    joints = model["metadata"]["joints"]
    # MIN_SPACING 0: every blocked transition's rest is a candidate (a tiny run has few).
    done = script("rest_targets.py", tiny_run, summary["agent"], 2, 1, 0)
    assert done.returncode == 0, done.stderr
    targets = [[float(v) for v in line.split()] for line in done.stdout.splitlines()]
    assert len(targets) == 2 and all(len(t) == len(joints) for t in targets)
    for target in targets:
        for q, joint in zip(target, joints):
            assert joint["lower_deg"] - 1e-3 <= q <= joint["upper_deg"] + 1e-3
    # The same seed draws the same targets; they are distinct rests.
    assert script("rest_targets.py", tiny_run, summary["agent"], 2, 1, 0).stdout == done.stdout
    assert targets[0] != targets[1]


def test_rest_targets_bad_input(script, tiny_run, tmp_path):
    agent = json.loads((tiny_run / "summary.json").read_text())["agent"]
    one_line_error(script("rest_targets.py", tiny_run, agent), "rest_targets")
    line = one_line_error(script("rest_targets.py", tiny_run, agent, "two", 1), "rest_targets")
    assert "must be whole numbers" in line
    line = one_line_error(script("rest_targets.py", tiny_run, agent, 1000, 1, 0),
                          "rest_targets")
    assert "blocked rests far from every sample, 1000 asked" in line
    line = one_line_error(script("rest_targets.py", tiny_run, "no_such_agent", 1, 1),
                          "rest_targets")
    assert "no transitions of agent no_such_agent" in line
    line = one_line_error(script("rest_targets.py", tmp_path, agent, 1, 1), "rest_targets")
    assert "no run.sqlite" in line


def pooled_record(planner, cost=0.0):
    """A planners.json pooled record with every key plot_planners.py draws."""
    return {"planner": planner, "off_plan_cost": cost, "scenario": "static", "trials": 4,
            "reach_rate": 0.75, "first_attempt_rate": 0.5, "off_plan_step_share": 0.25,
            "mean_steps": 2.0, "contacts": 1, "robot_seconds_quartiles": [1.0, 2.0, 3.0],
            "per_model": {"first_attempt_rate": [0.5], "reach_rate": [0.75]}}


def test_plot_planners_draws_the_pooled_records_of_a_file_older_than_trial_distances(
        script, tmp_path):
    # Its trials lack "distance" (a file from before it was written): the plot reads only
    # the pooled records, so it still draws.
    trial = {"pair": 0, "start": 1, "goal": 2, "reached": True, "reached_within_tolerance": True}
    comparison = {"models": [{"run_dir": "m0", "runs": [
        {"planner": "mdp", "scenario": "static", "runs": [trial]}]}],
        "runs": [pooled_record("direct"), pooled_record("mdp"), pooled_record("mdp", 0.5),
                 pooled_record("graph")]}
    path = tmp_path / "planners.json"
    path.write_text(json.dumps(comparison))
    done = script("plot_planners.py", path, tmp_path / "p.png", tmp_path / "t.png")
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == [str(tmp_path / "p.png"), str(tmp_path / "t.png")]
    assert (tmp_path / "p.png").read_bytes()[:8] == PNG
    assert (tmp_path / "t.png").read_bytes()[:8] == PNG


def test_plot_planners_bad_input(script, tmp_path):
    path = tmp_path / "planners.json"
    path.write_text('{"runs": [')
    line = one_line_error(script("plot_planners.py", path, tmp_path / "p.png"), "plot_planners")
    assert line.startswith(f"plot_planners: {path}: not valid JSON"), line
    line = one_line_error(script("plot_planners.py", tmp_path / "none.json", tmp_path / "p.png"),
                          "plot_planners")
    assert line.startswith(f"plot_planners: {tmp_path / 'none.json'}: cannot read"), line
    path.write_text(json.dumps({"runs": [{"planner": "direct"}]}))
    line = one_line_error(script("plot_planners.py", path, tmp_path / "p.png"), "plot_planners")
    assert "a run lacks a usable field" in line
    assert not (tmp_path / "p.png").exists()
