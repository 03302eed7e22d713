"""scripts/trial_strip.py on trials that compare-planners recorded from a tiny run: one row a
trial, labelled by its planner, its frames spread over the trial's robot time, every frame
through one camera; and its one-line refusals."""

import json
import subprocess

import pytest

from conftest import one_line_error

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def trials(tiny_run, curious_bin, tmp_path_factory):
    out = tmp_path_factory.mktemp("recorded")
    subprocess.run([curious_bin, "compare-planners", "--model", str(tiny_run), "--planners",
                    "direct,graph", "--trials", "2", "--record-trials", "0", "--out", str(out)],
                   check=True, capture_output=True, timeout=240)
    return [out / "trials" / f"model0-{p}-static-trial0" for p in ("direct", "graph")]


def test_a_strip_has_a_row_per_trial_and_frames_over_its_time(trials, script, tmp_path):
    strip = tmp_path / "strip.png"
    done = script("trial_strip.py", *trials, "--out", strip, "--frames", "3", "--width", "64",
                  "--height", "48")
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == str(strip)
    assert strip.read_bytes()[:8] == PNG
    record = json.loads((tmp_path / "strip.json").read_text())
    assert [row["planner"] for row in record["rows"]] == ["direct", "graph"]
    assert record["view"] == "side" and record["camera"]["azimuth_deg"] == -90.0
    for row, trial in zip(record["rows"], trials):
        times = [float(line.split(",")[0]) for line in
                 (trial / "poses.csv").read_text().splitlines()[1:]]
        assert row["frames_s"][0] == 0.0
        assert row["frames_s"][-1] == pytest.approx(times[-1] - times[0])
        assert row["duration_s"] == pytest.approx(times[-1] - times[0])
        assert len(row["frames_s"]) == 3 and row["frames_s"] == sorted(row["frames_s"])


def test_a_strip_refuses_what_is_not_a_recorded_trial(trials, script, tmp_path):
    line = one_line_error(script("trial_strip.py", tmp_path / "nowhere", "--out",
                                 tmp_path / "s.png"), "trial_strip")
    assert "nowhere: no such directory" in line
    line = one_line_error(script("trial_strip.py", tmp_path, "--out", tmp_path / "s.png"),
                          "trial_strip")
    assert "not a recorded trial" in line
    line = one_line_error(script("trial_strip.py", trials[0], "--out", tmp_path / "s.png",
                                 "--frames", "1"), "trial_strip")
    assert "--frames must be 2..20, not 1" in line
    line = one_line_error(script("trial_strip.py", trials[0], "--out", tmp_path / "s.jpg"),
                          "trial_strip")
    assert "must end in .png" in line
    line = one_line_error(script("trial_strip.py", trials[0], "--out", tmp_path / "s.png",
                                 "--view", "sideways"), "trial_strip")
    assert "sideways" in line
    line = one_line_error(script("trial_strip.py", trials[0], "--out", tmp_path / "s.png",
                                 "--colour", "red"), "trial_strip")
    assert "unrecognized arguments: --colour red" in line
    assert not (tmp_path / "s.png").exists()
