"""The benchmark scripts and the main job at tiny counts: scripts/agent_bench_curve.sh,
python_bench.sh, trajectory_overhead.sh, kill_bench.sh and main-job.sh (`make run`). Their
numbers are timings, so the tests assert what they write and its shape, not its values;
bad arguments get one line and exit 2."""

import json
import os
import re

from conftest import one_line_error

PNG = b"\x89PNG\r\n\x1a\n"


def test_agent_bench_curve(script, build_dir, tmp_path):
    out = tmp_path / "bench"
    done = script("agent_bench_curve.sh", build_dir, out, "272 288", "272")
    assert done.returncode == 0, done.stderr
    rows = [json.loads(line) for line in (out / "agent_bench.jsonl").read_text().splitlines()]
    assert [(r["solver"], r["state_actions"]) for r in rows] == [
        ("incremental", 272), ("incremental", 288), ("full", 272)]
    assert (out / "agent_bench.png").read_bytes()[:8] == PNG
    assert len(done.stdout.splitlines()) == 3
    # PLOT_ONLY draws the measurements already there, measuring nothing.
    before = (out / "agent_bench.jsonl").read_text()
    os.remove(out / "agent_bench.png")
    done = script("agent_bench_curve.sh", build_dir, out, "272", "272",
                  env={**os.environ, "PLOT_ONLY": "1"})
    assert done.returncode == 0, done.stderr
    assert (out / "agent_bench.jsonl").read_text() == before
    assert (out / "agent_bench.png").is_file()


def test_agent_bench_curve_bad_arguments(script, build_dir, tmp_path):
    one_line_error(script("agent_bench_curve.sh", build_dir, tmp_path / "b", "272 many"),
                   "agent_bench_curve")
    one_line_error(script("agent_bench_curve.sh", tmp_path, tmp_path / "b"), "agent_bench_curve")
    assert not (tmp_path / "b").exists()


def test_python_bench(script, build_dir, tmp_path):
    done = script("python_bench.sh", build_dir, 3, 1)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert [line.split(":")[0] for line in lines] == ["C++ loop", "Python Env", "overhead"]
    assert re.fullmatch(r"overhead: [+-]\d+\.\d %", lines[2])
    one_line_error(script("python_bench.sh", build_dir, 0, 1), "python_bench")
    one_line_error(script("python_bench.sh", tmp_path), "python_bench")


def test_trajectory_overhead(script, curious_bin, tmp_path):
    out = tmp_path / "overhead"
    done = script("trajectory_overhead.sh", curious_bin, out, 1, 5)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert [line.split(":")[0] for line in lines] == ["pair 1 trajectory_hz=10",
                                                     "pair 1 trajectory_hz=0.01"]
    samples = [int(re.search(r"(\d+) samples", line).group(1)) for line in lines]
    # Five transitions take seconds of robot time: tens of samples at 10 Hz, none or one
    # at 0.01 Hz.
    assert samples[0] > 10 * samples[1]
    for hz in ("10", "0.01"):
        summary = json.loads((out / f"hz{hz}-1" / "summary.json").read_text())
        assert summary["transitions"] == 5
    one_line_error(script("trajectory_overhead.sh", curious_bin, out, 0), "trajectory_overhead")
    one_line_error(script("trajectory_overhead.sh", tmp_path / "nowhere"), "trajectory_overhead")


def test_kill_bench(script, curious_bin):
    done = script("kill_bench.sh", curious_bin, 1, 40)
    assert done.returncode == 0, done.stdout + done.stderr
    results = [line.split(" uninterrupted_s=")[0] for line in done.stdout.splitlines()
               if line.startswith("RESULT")]
    assert results == ["RESULT single-arm-40: kills=1 lost=0 identical=yes",
                       "RESULT table-10: kills=1 lost=0 identical=yes"], done.stdout
    assert done.stdout.splitlines()[-1].endswith("s in all; ok")
    one_line_error(script("kill_bench.sh", curious_bin, 1, 2), "kill_bench")
    one_line_error(script("kill_bench.sh", curious_bin, "x"), "kill_bench")


def test_main_job(script, curious_bin, tmp_path):
    done = script("main-job.sh", os.path.dirname(curious_bin), 30, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    run = tmp_path / "runs" / "single-arm-curious-seed1"
    assert json.loads((run / "summary.json").read_text())["transitions"] == 30
    for figure in ("coverage.png", "distributions.png", "reward_decay.png", "mdp.png"):
        assert (run / "figures" / figure).read_bytes()[:8] == PNG, figure
    assert done.stdout.splitlines()[-1].startswith(f"figures: {os.path.join('runs', run.name)}")
