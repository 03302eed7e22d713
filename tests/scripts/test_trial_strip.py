"""scripts/trial_strip.py on trials that compare-planners recorded from a tiny run: one row a
trial, labelled by the planner its trial.json names (not its directory's name), its frames
spread over the trial's robot time, every frame through one camera; and its one-line
refusals."""

import json
import shutil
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


def test_a_row_is_labelled_by_trial_json_not_by_the_directory_name(trials, script, tmp_path):
    recorded = json.loads((trials[1] / "trial.json").read_text())
    assert recorded == {"model": 0, "planner": "graph", "off_plan_cost": 0.0,
                        "scenario": "static", "pair": 0}
    renamed = tmp_path / "model0-direct-static-trial0-copy"
    shutil.copytree(trials[1], renamed)
    costly = tmp_path / "anything"
    shutil.copytree(trials[0], costly)
    (costly / "trial.json").write_text(json.dumps(dict(recorded, planner="mdp",
                                                       off_plan_cost=0.25)))
    strip = tmp_path / "strip.png"
    done = script("trial_strip.py", renamed, costly, "--out", strip, "--frames", "2", "--width",
                  "32", "--height", "24")
    assert done.returncode == 0, done.stderr
    record = json.loads((tmp_path / "strip.json").read_text())
    assert [row["planner"] for row in record["rows"]] == ["graph", "mdp (off-plan cost 0.25)"]


def test_a_strip_refuses_a_bad_trial_json(trials, script, tmp_path):
    bad = tmp_path / "bad"
    shutil.copytree(trials[0], bad)
    for text, words in (('{"planner": ', "trial.json: not valid JSON"),
                        ('{"scenario": "static"}', 'trial.json: no "planner"'),
                        ('{"planner": "mdp", "off_plan_cost": "high"}',
                         '"off_plan_cost" must be a number')):
        (bad / "trial.json").write_text(text)
        line = one_line_error(script("trial_strip.py", bad, "--out", tmp_path / "s.png"),
                              "trial_strip")
        assert words in line, line
    (bad / "trial.json").unlink()
    line = one_line_error(script("trial_strip.py", bad, "--out", tmp_path / "s.png"),
                          "trial_strip")
    assert "not a recorded trial" in line and "trial.json" in line
    assert not (tmp_path / "s.png").exists()
