"""scripts/table_ablation.py, the statistics of studies/table-ablation.yaml (issue 30): on
run directories whose summaries and transitions are fabricated with known numbers, laid
over one real tiny table run (its database, spec and models, from which the arms'
constrained states are read through the reactive layer as for a real run)."""

import json
import shutil
import subprocess

import pytest

import curious
from conftest import one_line_error

ARMS = ("left_arm", "right_arm")
N, WINDOW = 1200, 50  # 24 windows


@pytest.fixture(scope="module")
def real_run(tmp_path_factory, curious_bin):
    out = tmp_path_factory.mktemp("real") / "table"
    subprocess.run([curious_bin, "explore", "--experiment", "table", "--transitions", "3",
                    "--seed", "1", "--out", str(out), "--no-progress"], check=True,
                   capture_output=True)
    return out


def constrained(run):
    return {arm: {s for s, r in enumerate(curious.broken_rules(str(run), arm)) if r}
            for arm in ARMS}


def fabricate(real, root, name, seed, explorers, near_windows, constrained_every, goals):
    """A copy of the real run with a summary and transitions files made up: near_windows[w]
    near-table transitions in window w (and `seed` more in the last), and every
    constrained_every(t)-th transition's goal a constrained state."""
    run = root / name
    shutil.copytree(real, run)
    agents = {"torso": {"explorer": explorers[0], "transitions": N}}
    for arm, explorer in zip(ARMS, explorers[1:]):
        flags = []
        for w, k in enumerate(near_windows):
            extra = seed if w == len(near_windows) - 1 else 0
            flags += [1] * (k + extra) + [0] * (WINDOW - k - extra)
        curve, count = [], 0
        for t, f in enumerate(flags, start=1):
            count += f
            curve.append([t, count])
        agents[arm] = {"explorer": explorer, "transitions": N, "near_table": count,
                       "near_table_curve": curve}
        inside, outside = min(goals[arm]), next(s for s in range(81) if s not in goals[arm])
        rows = ["transition,state,action,goal,next_state,start_robot_s,duration_s,end,reward"]
        for t in range(1, N + 1):
            goal = inside if constrained_every(t) else outside
            rows.append(f"{t},0,0,{goal},{goal},0,1,settled,0")
        (run / f"transitions_{arm}.csv").write_text("\n".join(rows) + "\n")
    (run / "summary.json").write_text(json.dumps({
        "experiment": "table", "explorer": explorers[0], "seed": seed, "interrupted": False,
        "transitions": N, "agents": agents}))
    return run


def test_the_ablation_reports_shares_differences_tests_and_courses(real_run, tmp_path, script):
    goals = constrained(real_run)
    for arm in ARMS:
        assert goals[arm] and len(goals[arm]) < 81, goals  # some goals break a rule, not all
    runs = []
    # Curious: interest that comes and goes (four windows at 15 of 50, four at 5, three
    # times over) and a constrained share that rises half-way and stays.
    cyclic = ([15] * 4 + [5] * 4) * 3
    for seed in range(1, 6):
        runs.append(fabricate(real_run, tmp_path, f"curious-{seed}", seed,
                              ("curious",) * 3, cyclic, lambda t: t > N // 2 and t % 2 == 0,
                              goals))
    # Random: 6 and 8 of 50 by turns (no lasting course), a constant constrained share.
    for seed in range(1, 6):
        runs.append(fabricate(real_run, tmp_path, f"random-{seed}", seed, ("random",) * 3,
                              [6, 8] * 12, lambda t: t % 10 == 0, goals))
    for seed in (1, 2):
        runs.append(fabricate(real_run, tmp_path, f"mixed-{seed}", seed,
                              ("curious", "random", "random"), [6, 8] * 12,
                              lambda t: t % 10 == 0, goals))
    out = tmp_path / "ablation.json"
    done = script("table_ablation.py", "--window", WINDOW, "--json", out, "--figure",
                  tmp_path / "course.png", *runs)
    assert done.returncode == 0, done.stderr
    result = json.loads(out.read_text())
    assert result["conditions"] == {"all curious": [1, 2, 3, 4, 5], "all random": [1, 2, 3, 4, 5],
                                    "torso curious, arms random": [1, 2]}
    rows = {(r["condition"], r["arm"]): r for r in result["shares"]}
    curious_both = rows[("all curious", "both")]
    assert curious_both["per_seed"] == pytest.approx(
        {str(s): (240 + s) / N for s in range(1, 6)})
    assert curious_both["median"] == pytest.approx(243 / N)
    assert rows[("all random", "left_arm")]["median"] == pytest.approx(171 / N)
    assert curious_both["difference_from_baseline"] == pytest.approx(72 / N)
    low, high = curious_both["interval"]
    assert 68 / N - 1e-12 <= low <= 72 / N <= high <= 76 / N + 1e-12
    # Every curious seed above every random one: 2 of the 252 splits are as far.
    assert curious_both["test_against_baseline"]["p_value"] == pytest.approx(2 / 252)
    assert curious_both["test_against_baseline"]["method"] == "exact"
    assert "difference_from_baseline" not in rows[("all random", "both")]
    pair = next(t for t in result["pairwise"]
                if {t["a"], t["b"]} == {"all curious", "torso curious, arms random"})
    assert pair["permutations"] == 21  # 7 choose 2
    course = result["time_course"]
    near = course["all curious"]["near_table"]["both"]
    assert near["windows"] == 24 and near["verdicts"] == {"cyclic": 5}
    assert near["median"][:5] == pytest.approx([0.3, 0.3, 0.3, 0.3, 0.1])
    assert course["all random"]["near_table"]["both"]["verdicts"] == {"no lasting course": 5}
    assert course["all curious"]["constrained"]["left_arm"]["verdicts"] == {"rise-and-stay": 5}
    assert course["all curious"]["constrained"]["left_arm"]["median"][-1] == pytest.approx(0.5)
    assert course["all random"]["constrained"]["both"]["median"] == pytest.approx([0.1] * 24)
    assert (tmp_path / "course.png").stat().st_size > 0
    assert "| all curious | both | 5 |" in done.stdout


def test_the_ablations_bad_input_is_one_line(real_run, tmp_path, script):
    one_line_error(script("table_ablation.py", tmp_path / "nowhere"), "table_ablation")
    single = tmp_path / "single"
    single.mkdir()
    (single / "summary.json").write_text(json.dumps({"seed": 1, "interrupted": False}))
    done = script("table_ablation.py", single)
    one_line_error(done, "table_ablation")
    assert "not a run of several agents" in done.stderr
    # The real run's own summary: three transitions are fewer than two windows.
    done = script("table_ablation.py", "--window", 500, real_run)
    one_line_error(done, "table_ablation")
    assert "fewer than two windows" in done.stderr
