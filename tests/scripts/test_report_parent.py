"""scripts/report.py on a real short run with a parent agent (issue 31): parent.png is
written, its numbers are the parent's transitions along the children's interesting
state-actions, and a run whose parent's transitions are missing is refused in one line."""

import csv
import json
import os
import shutil
import subprocess
import sys

import pytest

from conftest import one_line_error


@pytest.fixture(scope="module")
def parent_run(tmp_path_factory, curious_bin):
    out = tmp_path_factory.mktemp("parent") / "run"
    subprocess.run([curious_bin, "explore", "--experiment", "table-hierarchy", "--set",
                    "hierarchy.start_after=20", "--transitions", "60", "--seed", "2", "--out",
                    str(out), "--no-progress"], check=True, capture_output=True)
    return out


def test_parent_png_counts_the_parents_tries_of_interesting_state_actions(parent_run, tmp_path,
                                                                          script, source_dir):
    done = script("report.py", parent_run, "--out", tmp_path / "figures")
    assert done.returncode == 0, done.stderr
    assert str(tmp_path / "figures" / "parent.png") in done.stdout.splitlines()
    summary = json.loads((parent_run / "summary.json").read_text())
    parent = summary["parent"]
    assert parent["began"] and parent["transitions"] == 40  # after 20 of 60, one per round
    ks = [summary["agents"][c]["k"] for c in parent["children"]]
    sizes = [summary["agents"][c]["states_total"] for c in parent["children"]]
    # Counted here from the rows: moves of a child along one of its interesting ones.
    expected = {c: 0 for c in parent["children"]}
    with open(parent_run / "transitions_parent.csv", newline="") as f:
        for row in csv.DictReader(f):
            x, a = int(row["state"]), int(row["action"])
            child = 0 if a < ks[0] else 1
            s = x // sizes[1] if child == 0 else x % sizes[1]
            sa = s * ks[child] + (a if child == 0 else a - ks[0])
            name = parent["children"][child]
            expected[name] += sa in parent["interesting"][name]
    sys.path.insert(0, os.path.join(source_dir, "scripts"))
    import report
    outcomes = report.parent_outcomes(report.Run(str(parent_run)))
    for name, count in expected.items():
        assert sum(t for _, t in outcomes[name].values()) == count
        assert all(0 <= r <= t for r, t in outcomes[name].values())
    assert sum(expected.values()) > 0


def test_a_parent_without_its_transitions_is_one_line(parent_run, tmp_path, script):
    broken = tmp_path / "broken"
    shutil.copytree(parent_run, broken)
    (broken / "transitions_parent.csv").unlink()
    line = one_line_error(script("report.py", broken, "--out", tmp_path / "f"), "report")
    assert "transitions_parent.csv" in line, line
