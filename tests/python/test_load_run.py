"""curious.load_run on runs the CLI wrote: finished, in progress, broken."""

import json
import os
import shutil
import subprocess

import numpy as np
import pytest

import curious


def test_load_run_matches_the_clis_files(cli_run):
    run = curious.load_run(cli_run)
    with open(os.path.join(cli_run, "summary.json")) as f:
        assert run.summary == json.load(f)
    t = run.transitions
    assert len(t) == 20 and t.dtype.names[:3] == ("agent", "transition", "state")
    assert list(t["transition"]) == list(range(1, 21))
    with open(os.path.join(cli_run, "transitions.csv")) as f:
        rows = [line.split(",") for line in f.read().splitlines()[1:]]
    assert [int(r[1]) for r in rows] == list(t["state"])
    assert [int(r[4]) for r in rows] == list(t["next_state"])
    assert [r[7] for r in rows] == list(t["ending"])
    np.testing.assert_allclose([float(r[8]) for r in rows], t["reward"], rtol=1e-9)  # the CSV prints 10 digits
    # Consecutive transitions chain: each starts where the one before ended.
    assert list(t["state"][1:]) == list(t["next_state"][:-1])
    assert run.model.tries_array.sum() == 20
    # The whole part (the arm's seven joints), as the run database records it.
    assert run.configurations["right_arm"]["final_deg"].shape == (20, 7)
    assert run.agents == ["right_arm"]
    np.testing.assert_array_equal(run.model.tries_array.ravel(), run.summary["tries"])


def test_load_run_gives_the_trajectory_at_its_rate(cli_run):
    run = curious.load_run(cli_run)
    t, q = run.trajectory["robot_s"], run.trajectory["q_deg"]
    assert t.ndim == 1 and q.ndim == 2 and q.shape[0] == len(t) > 10
    # 10 Hz of robot time (the default trajectory_hz), from the first tick to the run's end.
    assert 0.0 < t[0] < 0.1
    np.testing.assert_allclose(np.diff(t[1:]), 0.1, atol=1e-6)
    assert abs(t[-1] - run.summary["robot_seconds"]) < 0.1 + 1e-6
    # Every joint of the robot, more than the arm's seven, and moving.
    assert q.shape[1] > 7 and np.ptp(q, axis=0).max() > 5.0


def test_a_run_in_progress_has_its_model_replayed(cli_run, tmp_path):
    copy = tmp_path / "copy"
    shutil.copytree(cli_run, copy)
    os.remove(copy / "summary.json")
    os.remove(copy / "model.json")
    run = curious.load_run(copy)
    assert run.summary is None
    finished = curious.load_run(cli_run)
    np.testing.assert_array_equal(run.model.tries_array, finished.model.tries_array)
    np.testing.assert_allclose(run.model.rewards, finished.model.rewards)


def test_load_run_errors(tmp_path, cli_run):
    with pytest.raises(FileNotFoundError, match="does not exist"):
        curious.load_run(tmp_path / "nothing")
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(FileNotFoundError, match="run database"):
        curious.load_run(empty)
    broken = tmp_path / "broken"
    shutil.copytree(cli_run, broken)
    (broken / "run.sqlite").write_bytes(b"this is not a database" * 100)
    for extra in ("run.sqlite-wal", "run.sqlite-shm"):
        if (broken / extra).exists():
            os.remove(broken / extra)
    with pytest.raises(curious.Error, match="run.sqlite") as info:
        curious.load_run(broken)
    assert "\n" not in str(info.value)


def test_a_parent_agents_rows_are_its_own(tmp_path, curious_bin, cli_run):
    """A run with a parent agent (issue 31): its rows are the agent 'parent''s, apart from
    the children's, whose counts they do not change."""
    out = tmp_path / "parent"
    subprocess.run([curious_bin, "explore", "--experiment", "table-hierarchy", "--set",
                    "hierarchy.start_after=10", "--transitions", "30", "--out", str(out),
                    "--no-progress"], check=True, capture_output=True)
    run = curious.load_run(out)
    assert run.agents == ["torso", "left_arm", "right_arm"]
    parent = run.of("parent")
    assert len(parent) == run.summary["parent"]["transitions"] == 20
    assert list(parent["transition"]) == list(range(1, 21))
    for agent in run.agents:
        assert len(run.of(agent)) == 30
    with pytest.raises(ValueError, match="no agent 'nobody'"):
        run.of("nobody")
    with pytest.raises(ValueError, match="no agent 'parent'"):
        curious.load_run(cli_run).of("parent")  # a run without one
