"""scripts/safety_table.py: check-safety's results summed per group of runs, on hand-made
results with check-safety's own field names."""

import json
import os
import subprocess
import sys

SCRIPT = os.path.join(os.environ["CURIOUS_SOURCE_DIR"], "scripts", "safety_table.py")


def result(attractors, settled, blocked, timeouts, *, joints=0, constraints=0, depth=0.0,
           pair="", wall=1.5):
    return {"attractors": attractors, "blocked": blocked, "constraint_violations": constraints,
            "joint_limit_violations": joints, "max_penetration_mm": depth,
            "robot_seconds": 100.0, "settled": settled, "timeouts": timeouts,
            "wall_seconds": wall,
            "worst": {"constraint": "", "constraint_excess_deg": 0.0, "joint": "",
                      "joint_excess_deg": 0.0, "penetration_pair": pair}}


def make_run(root, name, data):
    run = root / "runs" / name
    run.mkdir(parents=True)
    (run / "check-safety.json").write_text(json.dumps(data) if isinstance(data, dict) else data)
    return str(run)


def table(tmp_path, run_dirs):
    out_json, out_md = tmp_path / "safety.json", tmp_path / "safety.md"
    done = subprocess.run([sys.executable, SCRIPT, "--json", str(out_json), "--markdown",
                           str(out_md), *run_dirs], capture_output=True, text=True)
    return done, out_json, out_md


def test_sums_each_group_over_its_seeds_and_keeps_the_deepest_pair(tmp_path):
    runs = [make_run(tmp_path, "single-arm-seed11", result(10, 4, 6, 0, depth=0.5, pair="a/b")),
            make_run(tmp_path, "table-seed11", result(10, 2, 7, 1, depth=2.25, pair="hand/table",
                                                      wall=60.0)),
            make_run(tmp_path, "single-arm-seed12", result(10, 5, 5, 0, depth=1.0, pair="c/d")),
            make_run(tmp_path, "table-seed12", result(10, 3, 5, 2, depth=0.75, pair="x/y",
                                                      wall=30.0))]
    done, out_json, out_md = table(tmp_path, runs)
    assert done.returncode == 0, done.stderr
    rows = json.loads(out_json.read_text())["rows"]
    assert [r["group"] for r in rows] == ["single-arm", "table"]
    arm, desk = rows
    assert (arm["checks"], arm["attractors"], arm["settled"], arm["blocked"], arm["timeouts"]) == \
        (2, 20, 9, 11, 0)
    assert (arm["max_penetration_mm"], arm["penetration_pair"]) == (1.0, "c/d")
    assert (desk["timeouts"], desk["wall_seconds"]) == (3, 90.0)
    assert (desk["max_penetration_mm"], desk["penetration_pair"]) == (2.25, "hand/table")
    md = out_md.read_text()
    assert md == done.stdout
    assert "| table | 2 | 20 | 5 | 12 | 3 (15.00 %) | 0 | 0 | 2.25 mm (hand/table) | 1.5 min |" in md


def test_a_violation_is_exit_1_with_the_table_written(tmp_path):
    runs = [make_run(tmp_path, "table-seed1", result(5, 5, 0, 0, constraints=2))]
    done, out_json, _ = table(tmp_path, runs)
    assert done.returncode == 1
    assert json.loads(out_json.read_text())["rows"][0]["constraint_violations"] == 2


def test_bad_input_is_one_line_and_exit_2(tmp_path):
    cases = {
        "missing": None,
        "broken": "{not json",
        "field": json.dumps({k: v for k, v in result(1, 1, 0, 0).items() if k != "timeouts"}),
        "negative": json.dumps(result(1, 1, 0, -1)),
        "pair": json.dumps({**result(1, 1, 0, 0), "worst": {}}),
    }
    for name, text in cases.items():
        run = tmp_path / name / "runs" / "x-seed1"
        run.mkdir(parents=True)
        if text is not None:
            (run / "check-safety.json").write_text(text)
        done, _, _ = table(tmp_path / name, [str(run)])
        assert done.returncode == 2, (name, done.stderr)
        assert done.stderr.startswith("safety_table: ") and done.stderr.count("\n") == 1, \
            (name, done.stderr)
    done, _, _ = table(tmp_path, [str(tmp_path / "nowhere")])
    assert (done.returncode, done.stderr) == \
        (2, f"safety_table: {tmp_path / 'nowhere'}: no such run directory\n")
    done, _, _ = table(tmp_path, [])
    assert done.returncode == 2 and done.stderr.count("\n") == 1
