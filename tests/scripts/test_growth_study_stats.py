"""scripts/growth_study_stats.py and scripts/k_study_stats.py as their studies run them:
studies/growth.yaml and studies/k.yaml name them in `stats:`, and a tiny real growth study
(the runner, real runs, a plan step) gives growth_study_stats its tables and figures, with
the state spaces told apart from the runs' own files (its case names say nothing). Both
take a study directory or its runs through scripts/study_runs.py."""

import json
import os
import shutil
import subprocess

import pytest
import yaml

from conftest import one_line_error

PNG = b"\x89PNG\r\n\x1a\n"

# Case names that carry no meaning, so the script must read the lattice and growth from
# each run's spec.yaml. Seed 7 grows one state within 100 transitions (issue 16).
TINY_GROWTH = """\
name: growth-tiny
seeds: [7]
cases:
  - {name: a, experiment: single-arm}
  - {name: b, experiment: single-arm, set: {agents.right_arm.lattice: [0.2, 0.4, 0.6, 0.8]}}
  - {name: c, experiment: single-arm, set: {agents.right_arm.grow: true, transitions: 100}}
  - {name: d, experiment: table, set: {transitions: 8}}
  - {name: e, experiment: table, set: {transitions: 8, agents.right_arm.grow: true}}
set:
  transitions: 30
steps:
  - plan: {agent: right_arm, target: random, trials: 2, seed: 101}
stats:
  - name: growth
    script: growth_study_stats.py
    args: ["{stats}", "{run_dirs}"]
"""


@pytest.fixture(scope="module")
def growth_study(tmp_path_factory, curious_bin):
    root = tmp_path_factory.mktemp("growth")
    (root / "growth-tiny.yaml").write_text(TINY_GROWTH)
    done = subprocess.run([curious_bin, "study", str(root / "growth-tiny.yaml"), "--out",
                           str(root / "study"), "--jobs", "2"], capture_output=True, text=True,
                          timeout=240)
    assert done.returncode == 0, done.stdout + done.stderr
    return root / "study"


def test_the_studies_name_their_statistics(source_dir, curious_bin, tmp_path):
    for study, script in (("growth", "growth_study_stats.py"), ("growth-scenes",
                          "growth_study_stats.py"), ("k", "k_study_stats.py")):
        path = os.path.join(source_dir, "studies", f"{study}.yaml")
        with open(path) as f:
            entries = yaml.safe_load(f)["stats"]
        assert [e["script"] for e in entries] == [script]
        assert "{run_dirs}" in entries[0]["args"]
        # The runner accepts the file as it is, stats entry included.
        done = subprocess.run([curious_bin, "study", path, "--out", str(tmp_path / study),
                               "--dry-run"], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        assert not (tmp_path / study).exists()


def table_rows(text, world):
    """The measure -> cells of the table under '## WORLD, ...'."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(f"## {world},"))
    header = next(line for line in lines[start:] if line.startswith("| measure |"))
    rows = {}
    for line in lines[lines.index(header, start) + 2:]:
        if not line.startswith("| "):
            break
        cells = [c.strip() for c in line.strip("|").split("|")]
        rows[cells[0]] = cells[1:]
    return [c.strip() for c in header.strip("|").split("|")][1:], rows


def test_growth_tables_come_from_the_runs(growth_study):
    out = (growth_study / "stats" / "growth.out").read_text()
    spaces, rows = table_rows(out, "single-arm")
    assert spaces == ["fixed 3^4", "fixed 4^4", "grown from 3^4"]
    assert rows["states"] == ["81 ± 0 (81)", "256 ± 0 (256)", "82 ± 0 (82)"]
    assert rows["states added"] == ["0 ± 0 (0)", "0 ± 0 (0)", "1 ± 0 (1)"]
    assert rows["transitions"] == ["30 ± 0 (30)", "30 ± 0 (30)", "100 ± 0 (100)"]
    assert len(rows) == 15
    spaces, rows = table_rows(out, "table")
    assert spaces == ["fixed 3^4", "grown from 3^4"]
    assert rows["transitions"] == ["8 ± 0 (8)", "8 ± 0 (8)"]
    assert "## single-arm, agent right_arm (seeds 7; 2 targets per model" in out


def paired_rows(text, world):
    """The state space -> cells of the paired table under '## WORLD, ...'."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(f"## {world},"))
    header = next(i for i in range(start, len(lines)) if lines[i].startswith("| state space |"))
    rows = {}
    for line in lines[header + 2:]:
        if not line.startswith("| "):
            break
        cells = [c.strip() for c in line.strip("|").split("|")]
        rows[cells[0]] = cells[1:]
    return lines[header - 2], rows


def test_growth_pairs_each_space_with_the_coarsest_on_the_same_targets(growth_study):
    out = (growth_study / "stats" / "growth.out").read_text()
    title, rows = paired_rows(out, "single-arm")
    assert title.startswith("Against fixed 3^4 on the same targets")
    assert list(rows) == ["fixed 4^4", "grown from 3^4"]
    for cells in rows.values():
        targets, only_it, only_ref, p = int(cells[0]), int(cells[1]), int(cells[2]), cells[3]
        assert targets == 2 and only_it + only_ref <= targets
        assert 0 < float(p) <= 1
        missed_it, missed_ref = (int(c) for c in cells[4].split(" / "))
        assert missed_it <= only_it and missed_ref <= only_ref
    # The missed targets counted in the table match the plans' own direct moves.
    _, table = table_rows(out, "single-arm")
    plans = [yaml.safe_load((growth_study / "runs" / run / "plan.json").read_text())
             for run in ("a-seed7", "b-seed7", "c-seed7")]
    missed = [sum(not x["direct_within_tolerance"] for x in p["runs"]) for p in plans]
    assert table["targets the direct move missed (n)"] == ["%d ± 0 (%d)" % (m, m) for m in missed]
    assert len(set(missed)) == 1  # the same targets and starts for every state space


def test_growth_refuses_to_pair_runs_with_other_targets(growth_study, script, tmp_path):
    study = tmp_path / "study"
    shutil.copytree(growth_study, study)
    path = study / "runs" / "b-seed7" / "plan.json"
    plan = yaml.safe_load(path.read_text())
    plan["runs"][0]["target_deg"][0] += 1.0
    path.write_text(json.dumps(plan))
    line = one_line_error(script("growth_study_stats.py", tmp_path / "figs", study),
                          "growth_study_stats")
    assert "b-seed7: its targets or starts differ from" in line


def test_growth_figures_are_written_and_listed(growth_study):
    figures = growth_study / "stats"
    names = ["growth_samples_single-arm.png", "growth_samples_table.png", "growth_states.png",
             "growth_planning.png"]
    out = (figures / "growth.out").read_text().splitlines()
    for name in names:
        assert (figures / name).read_bytes()[:8] == PNG, name
        assert str(figures / name) in out


def test_growth_stats_by_hand_on_the_study_directory(growth_study, script, tmp_path):
    # The study directory stands for its runs; a run without its plan is left out, named.
    study = tmp_path / "study"
    shutil.copytree(growth_study, study)
    os.remove(study / "runs" / "e-seed7" / "plan.json")
    done = script("growth_study_stats.py", tmp_path / "figs", study)
    assert done.returncode == 0, done.stderr
    assert "e-seed7: not planned yet, left out" in done.stderr
    assert table_rows(done.stdout, "table")[0] == ["fixed 3^4"]
    assert (tmp_path / "figs" / "growth_states.png").is_file()
    assert not (tmp_path / "figs" / "growth_samples_table.png").exists()


def test_growth_stats_bad_input_is_one_line(script, tmp_path, tiny_run):
    one_line_error(script("growth_study_stats.py", tmp_path / "figs"), "growth_study_stats")
    line = one_line_error(script("growth_study_stats.py", tmp_path / "figs",
                                 tmp_path / "nowhere"), "growth_study_stats")
    assert "nowhere: no such directory" in line
    line = one_line_error(script("growth_study_stats.py", tmp_path / "figs", tmp_path),
                          "growth_study_stats")
    assert "neither a run (no summary.json) nor a study directory (no runs/)" in line
    # A run that was never planned: nothing to compare.
    line = one_line_error(script("growth_study_stats.py", tmp_path / "figs", tiny_run),
                          "growth_study_stats")
    assert "no run with plan.json" in line
    assert not (tmp_path / "figs").exists()


def test_the_statistics_of_growth_and_k_name_no_robot(source_dir, tmp_path):
    # The scan reads a folder's files: these scripts alone, copied into one.
    for name in ("growth_study_stats.py", "k_study_stats.py", "study_runs.py"):
        shutil.copy(os.path.join(source_dir, "scripts", name), tmp_path / name)
    robots = os.path.join(source_dir, "robots")
    scanned = 0
    for robot in sorted(os.listdir(robots)):
        if not os.path.isfile(os.path.join(robots, robot, "robot.yaml")):
            continue
        done = subprocess.run(["/usr/bin/python3",
                               os.path.join(source_dir, "tests/layering/no_robot_names.py"),
                               os.path.join(robots, robot), str(tmp_path)],
                              capture_output=True, text=True)
        assert done.returncode == 0, done.stdout + done.stderr
        scanned += 1
    assert scanned >= 2
    # The scan finds a name planted in one of them.
    with open(tmp_path / "k_study_stats.py", "a") as f:
        f.write('\nAGENT = "right_arm"\n')
    done = subprocess.run(["/usr/bin/python3",
                           os.path.join(source_dir, "tests/layering/no_robot_names.py"),
                           os.path.join(robots, "icub"), str(tmp_path)],
                          capture_output=True, text=True)
    assert done.returncode == 1, done.stdout
