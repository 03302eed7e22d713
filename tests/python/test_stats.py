"""curious.stats: per-seed tables, spreads, bootstraps, paired tests and figures, on
fabricated run directories (a summary.json each) and one real run."""

import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

import curious
from curious import stats


def fake_run(root, name, **summary):
    """A run directory holding only the summary given."""
    path = root / name
    path.mkdir(parents=True)
    (path / "summary.json").write_text(json.dumps(summary))
    return path


def study(tmp_path, values, key="first_full_coverage", **common):
    """Runs of {condition: {seed: value}} under summary key `key`, explorer = condition."""
    dirs = []
    for condition, seeds in values.items():
        for seed, value in seeds.items():
            dirs.append(fake_run(tmp_path, f"{condition}-{seed}", explorer=condition, seed=seed,
                                 **{key: value}, **common))
    return dirs


def one_line(excinfo):
    text = str(excinfo.value)
    assert text and "\n" not in text, text
    return text


# ------------------------------------------------------------------ spreads

def test_median_and_quartiles_of_known_numbers():
    s = stats.spread([8, 1, 7, 2, 6, 3, 5, 4])
    assert (s.n, s.median, s.q25, s.q75, s.min, s.max) == (8, 4.5, 2.75, 6.25, 1, 8)
    assert s.mean == 4.5 and s.sd == pytest.approx(math.sqrt(6.0))
    odd = stats.spread([3, 1, 2])
    assert (odd.median, odd.q25, odd.q75) == (2, 1.5, 2.5)
    assert isinstance(odd.median, int)  # a median that is one of the values stays as given


def test_censored_values_rank_last():
    s = stats.spread([300, math.inf, 100, 200])
    assert s.median == 250 and s.q25 == 175 and s.q75 == math.inf and s.max == math.inf
    assert stats.spread([1, math.inf, math.inf]).median == math.inf


def test_spread_refuses_no_values_and_nan():
    with pytest.raises(ValueError) as e:
        stats.spread([])
    assert "none" in one_line(e)
    with pytest.raises(ValueError) as e:
        stats.spread([1.0, float("nan")])
    assert "NaN" in one_line(e)
    with pytest.raises(TypeError):
        stats.spread([1, "2"])


# ------------------------------------------------------------------ bootstrap

def test_bootstrap_interval_holds_the_true_median_and_repeats():
    sample = np.random.default_rng(1).normal(10.0, 2.0, size=40)
    a = stats.bootstrap_median(sample)
    assert a.low < 10.0 < a.high and a.high - a.low < 3.0
    assert (a.level, a.resamples, a.rng_seed) == (0.95, stats.RESAMPLES, stats.RNG_SEED)
    assert stats.bootstrap_median(sample) == a
    assert stats.bootstrap_median(sample, seed=2) != a
    narrow = stats.bootstrap_median(sample, level=0.5)
    assert a.low < narrow.low < narrow.high < a.high


def test_bootstrap_intervals_cover_the_true_median_about_as_often_as_they_say():
    hits = 0
    for i in range(100):
        sample = np.random.default_rng(100 + i).normal(10.0, 2.0, size=30)
        interval = stats.bootstrap_median(sample, resamples=1000)
        hits += interval.low < 10.0 < interval.high
    # 95 % nominal; a percentile bootstrap of a median over 30 values is near it.
    assert 85 <= hits <= 100


def test_bootstrap_of_a_ratio_and_a_difference_of_medians():
    rng = np.random.default_rng(3)
    b = rng.uniform(100, 200, size=12)
    a = 2 * rng.uniform(100, 200, size=12)
    ratio = stats.bootstrap_ratio(a, b)
    assert ratio.low < 2.0 < ratio.high
    assert stats.bootstrap_ratio(a, b) == ratio
    diff = stats.bootstrap_difference([5, 6, 7, 8, 9], [1, 2, 3, 4, 5])
    # Every resampled difference lies between the extreme ones.
    assert 5 - 5 <= diff.low < 4 < diff.high <= 9 - 1
    # Both medians censored in some resample: no interval.
    assert stats.bootstrap_ratio([1, math.inf], [math.inf, 2]) is None


# ------------------------------------------------------------------ paired tests

def test_wilcoxon_exact_all_positive():
    w = stats.wilcoxon([2, 3, 4, 5, 6], [1, 1, 1, 1, 1])
    # Ranks 1..5 all positive: one sign assignment in 32 is as extreme, on each side.
    assert (w.n, w.zeros, w.w_plus, w.w_minus, w.method) == (5, 0, 15, 0, "exact")
    assert w.p_value == pytest.approx(2 / 32)


def test_wilcoxon_exact_with_ties_and_zeros():
    # Differences 0, 1, -1, 2, 2, 3: the zero is dropped, |1| ties at rank 1.5, |2| at 3.5.
    w = stats.wilcoxon([5, 6, 4, 7, 7, 8], [5, 5, 5, 5, 5, 5])
    assert (w.n, w.zeros, w.w_plus, w.w_minus) == (5, 1, 13.5, 1.5)
    # Of the 32 sign assignments of ranks 1.5, 1.5, 3.5, 3.5, 5, three give W+ >= 13.5.
    assert w.method == "exact" and w.p_value == pytest.approx(2 * 3 / 32)


def test_wilcoxon_normal_approximation_beyond_the_exact_range():
    n = stats.EXACT_MAX + 5
    w = stats.wilcoxon(list(range(1, n + 1)), [0] * n)
    mean, var = n * (n + 1) / 4, n * (n + 1) * (2 * n + 1) / 24
    z = (n * (n + 1) / 2 - mean - 0.5) / math.sqrt(var)
    assert w.method == "normal" and w.w_plus == n * (n + 1) / 2
    assert w.p_value == pytest.approx(math.erfc(z / math.sqrt(2)))


def test_sign_test():
    s = stats.sign_test([2, 2, 2, 2, 2, 0, 1], [1, 1, 1, 1, 1, 1, 1])
    assert (s.n, s.zeros, s.positive, s.negative) == (6, 1, 5, 1)
    assert s.p_value == pytest.approx(2 * (1 + 6) / 64)
    assert stats.sign_test([1] * 5, [1] * 5).p_value == 1.0


def test_paired_statistics_refuse_fewer_than_five_seeds(tmp_path):
    for test in (stats.wilcoxon, stats.sign_test):
        with pytest.raises(ValueError) as e:
            test([1, 2, 3, 4], [0, 0, 0, 0])
        assert "at least 5 seeds, got 4" in one_line(e)
    table = stats.per_seed(study(tmp_path, {"a": {1: 10, 2: 20, 3: 30},
                                            "b": {1: 11, 2: 21, 3: 31}}),
                           "first_full_coverage")
    with pytest.raises(ValueError) as e:
        stats.paired(table, "a", "b")
    assert "at least 5 seeds, got 3" in one_line(e)


def test_paired_seeds_of_a_table(tmp_path):
    seeds = range(1, 7)
    table = stats.per_seed(study(tmp_path, {"a": {s: 100 + s for s in seeds},
                                            "b": {s: 100 - s for s in seeds}}),
                           "first_full_coverage")
    p = stats.paired(table, "a", "b")
    assert p.seeds == (1, 2, 3, 4, 5, 6) and p.a[0] == 101 and p.b[5] == 94
    w = stats.wilcoxon(p)
    assert w.w_plus == 21 and w.p_value == pytest.approx(2 / 64)


def test_mismatched_seeds_are_named(tmp_path):
    table = stats.per_seed(study(tmp_path, {"a": {s: s for s in (1, 2, 3, 4, 5)},
                                            "b": {s: s for s in (1, 2, 3, 4, 6)}}),
                           "first_full_coverage")
    with pytest.raises(ValueError) as e:
        stats.paired(table, "a", "b")
    text = one_line(e)
    assert "not paired" in text and "seeds 5 only in a" in text and "seeds 6 only in b" in text
    with pytest.raises(ValueError) as e:
        stats.wilcoxon([1, 2, 3, 4, 5], [1, 2, 3, 4])
    one_line(e)


# ------------------------------------------------------------------ per-seed tables

def test_per_seed_groups_runs_by_condition(tmp_path):
    dirs = study(tmp_path, {"x": {1: 300, 2: 100, 3: None}, "y": {1: 50, 2: 70, 3: 60}},
                 tie_rule="random", imperfection=1.0)
    table = stats.per_seed(dirs, "first_full_coverage", by=("explorer", "tie_rule"),
                           null=math.inf)
    assert [c.label for c in table.conditions()] == ["explorer=x, tie_rule=random",
                                                     "explorer=y, tie_rule=random"]
    x = table.condition(explorer="x")
    assert x["tie_rule"] == "random" and table.condition({"explorer": "x"}) == x
    assert table.seeds(x) == [1, 2, 3] and table.of(x) == [300, 100, math.inf]
    assert table.spread({"explorer": "y"}).median == 60
    assert table.runs[x][2] == str(tmp_path / "x-2")
    # 1 and 1.0 are one condition.
    more = fake_run(tmp_path, "y-4", explorer="y", seed=4, first_full_coverage=1,
                    tie_rule="random", imperfection=1)
    by_imp = stats.per_seed(dirs + [more], "first_full_coverage",
                            by=("explorer", "imperfection"), null=math.inf)
    assert len(by_imp.conditions()) == 2
    assert by_imp.of({"explorer": "y", "imperfection": 1}) == [50, 70, 60, 1]


def test_per_seed_measures_by_key_path_and_callable(tmp_path):
    dirs = [fake_run(tmp_path, f"r{s}", explorer="e", seed=s,
                     agents={"one": {"near": s, "transitions": 10}}) for s in range(1, 4)]
    table = stats.per_seed(dirs, "agents.one.near")
    assert table.of("e") == [1, 2, 3] and table.measure == "agents.one.near"

    def share(summary):
        return summary["agents"]["one"]["near"] / summary["agents"]["one"]["transitions"]
    assert stats.per_seed(dirs, share, reads="summary").of("e") == [0.1, 0.2, 0.3]


def test_per_seed_measure_on_a_loaded_run(cli_run):
    table = stats.per_seed([cli_run], lambda run: len(run.transitions))
    assert table.of(table.conditions()[0]) == [20]
    assert table.seeds(table.conditions()[0]) == [3]


def test_per_seed_errors_are_one_line(tmp_path):
    good = fake_run(tmp_path, "good", explorer="e", seed=1, first_full_coverage=5)
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(stats.RunFileError) as e:
        stats.per_seed([good, empty], "first_full_coverage")
    assert one_line(e).endswith("empty/summary.json: missing")
    assert e.value.run_dir == str(empty) and e.value.problem == "missing"

    broken = tmp_path / "broken"
    broken.mkdir()
    (broken / "summary.json").write_text('{"seed": ')
    with pytest.raises(stats.RunFileError) as e:
        stats.per_seed([broken], "first_full_coverage")
    assert "summary.json: not valid JSON" in one_line(e)

    with pytest.raises(FileNotFoundError) as e:
        stats.per_seed([tmp_path / "nowhere"], "first_full_coverage")
    assert "nowhere: no such run directory" in one_line(e)

    with pytest.raises(ValueError) as e:
        stats.per_seed([good], "agents.one.near")
    assert "no 'agents': unknown measure 'agents.one.near'" in one_line(e)

    nulled = fake_run(tmp_path, "nulled", explorer="e", seed=2, first_full_coverage=None)
    with pytest.raises(TypeError) as e:
        stats.per_seed([nulled], "first_full_coverage")
    assert "is None, not a number" in one_line(e)

    twin = fake_run(tmp_path, "twin", explorer="e", seed=1, first_full_coverage=6)
    with pytest.raises(ValueError) as e:
        stats.per_seed([good, twin], "first_full_coverage")
    assert "are both seed 1 of e" in one_line(e)

    stopped = fake_run(tmp_path, "stopped", explorer="e", seed=3, first_full_coverage=7,
                       interrupted=True)
    with pytest.raises(ValueError) as e:
        stats.per_seed([good, stopped], "first_full_coverage")
    assert "the run was interrupted" in one_line(e)
    kept = stats.per_seed([good, stopped], "first_full_coverage", skip_interrupted=True)
    assert kept.of("e") == [5]

    table = stats.per_seed([good], "first_full_coverage")
    with pytest.raises(ValueError) as e:
        table.of("other")
    assert "explorer=other: no condition" in one_line(e)
    with pytest.raises(TypeError):
        stats.per_seed([good], 3)


def test_read_model_checks_the_version_as_curious_does(cli_run, tmp_path):
    model = stats.read_model(cli_run, "model.json")
    assert model.space.num_states == curious.load_run(cli_run).model.space.num_states
    copy = tmp_path / "newer"
    copy.mkdir()
    data = json.loads((cli_run / "model.json").read_text())
    data["version"] = 99
    (copy / "model.json").write_text(json.dumps(data))
    with pytest.raises(stats.RunFileError) as e:
        stats.read_model(copy, "model.json")
    text = one_line(e)
    assert text.startswith(str(copy / "model.json") + ": ") and "unsupported version 99" in text
    with pytest.raises(stats.RunFileError) as e:
        stats.read_model(copy, "model_other.json")
    assert one_line(e).endswith("model_other.json: missing")


# ------------------------------------------------------------------ figures

def assert_png(path, width, height):
    import matplotlib.image
    image = matplotlib.image.imread(str(path))
    assert image.shape[:2] == (height, width)
    rgb = image[:, :, :3]
    # Not blank: far from all white, and more than two colours.
    assert (rgb < 0.9).any(axis=2).mean() > 0.01
    assert len(np.unique(rgb.reshape(-1, 3), axis=0)) > 10


def test_strip_figure_is_written(tmp_path):
    dirs = study(tmp_path / "runs", {"x": {s: 100 * s for s in range(1, 6)},
                                     "y": {1: 50, 2: None, 3: 70}})
    table = stats.per_seed(dirs, "first_full_coverage", null=math.inf)
    out = stats.strip_figure(table, tmp_path / "strip.png", size=(6.0, 4.0), dpi=100)
    assert_png(out, 600, 400)


def test_curve_figure_of_coverage(tmp_path):
    dirs = []
    for explorer, rate in (("x", 1), ("y", 2)):
        for seed in range(1, 4):
            rows = [[t, t, min(16, t * rate + seed)] for t in range(1, 12)]
            dirs.append(fake_run(tmp_path / "runs", f"{explorer}{seed}", explorer=explorer,
                                 seed=seed, coverage=rows, states_total=4,
                                 state_actions_total=16))
    curves = stats.coverage_curves(dirs)
    x = curves[stats.Condition((("explorer", "x"),))]
    assert sorted(x) == [1, 2, 3] and x[1][1][-1] == 12 / 16
    out = stats.curve_figure(curves, tmp_path / "coverage.png", size=(7.0, 4.2), dpi=100)
    assert_png(out, 700, 420)
    with pytest.raises(ValueError) as e:
        stats.coverage_curves(dirs, agent="other")
    assert "no 'agents'" in one_line(e)


def test_the_module_names_no_robot(tmp_path):
    source = os.environ["CURIOUS_SOURCE_DIR"]
    for robot in sorted(os.listdir(os.path.join(source, "robots"))):
        folder = os.path.join(source, "robots", robot)
        if not os.path.isfile(os.path.join(folder, "robot.yaml")):
            continue
        done = subprocess.run([sys.executable,
                               os.path.join(source, "tests/layering/no_robot_names.py"),
                               folder, os.path.dirname(stats.__file__)],
                              capture_output=True, text=True)
        assert done.returncode == 0, done.stdout
        # The scan reads the .py files: a planted name is found.
        planted = tmp_path / robot
        planted.mkdir()
        shutil.copy(stats.__file__, planted / "stats.py")
        with open(planted / "stats.py", "a") as f:
            f.write('\nPLANTED = "%s"\n' % robot_group(folder))
        done = subprocess.run([sys.executable,
                               os.path.join(source, "tests/layering/no_robot_names.py"),
                               folder, str(planted)], capture_output=True, text=True)
        assert done.returncode == 1, done.stdout


def robot_group(folder):
    """A joint group's name from the robot's description."""
    with open(os.path.join(folder, "robot.yaml")) as f:
        lines = f.read().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("joint_groups:"))
    return lines[start + 1].strip().split(":")[0]


# ------------------------------------------------------------------ a script on it

def test_k_study_stats_on_fabricated_runs(tmp_path):
    # A study directory's layout (DIR/runs/NAME); the names say nothing, k and seed are
    # read from the summaries.
    runs = []
    for k in (8, 16):
        for seed in range(1, 4):
            run = fake_run(tmp_path / "runs", f"run{len(runs)}", k=k, seed=seed,
                           first_full_coverage=1000 * seed + k, finished_robot_s=3600.0 * seed,
                           deflected=seed, transitions=100, state_actions_total=10 * k)
            (run / "plan.json").write_text(json.dumps({
                "first_attempt_rate": 0.1 * seed, "reach_rate": 0.5, "mean_steps": 3.0,
                "runs": [{"reached": True, "steps": 4, "graph_steps": 2}]}))
            runs.append(str(run))
    script = os.path.join(os.environ["CURIOUS_SOURCE_DIR"], "scripts", "k_study_stats.py")
    done = subprocess.run([sys.executable, script, str(tmp_path)], capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stderr
    rows = [line for line in done.stdout.splitlines() if line.startswith("| 8 ")]
    assert rows == ["| 8 | 80 | 2008 (1508-2508) | 1008, 2008, 3008 | 2.00 (1.50-2.50) | "
                    "0.20 (0.10-0.30) | 0.50 | 3.00 | 2.00 | 0.020 |"]
    # The runs one argument each (a study's {run_dirs}), in any order: the same table.
    again = subprocess.run([sys.executable, script, *reversed(runs)], capture_output=True,
                           text=True)
    assert again.returncode == 0 and again.stdout == done.stdout, again.stderr
    done = subprocess.run([sys.executable, script, str(tmp_path / "none")],
                          capture_output=True, text=True)
    assert done.returncode == 2 and done.stderr.startswith("k_study_stats: ")
    assert len(done.stderr.splitlines()) == 1
    # A seed twice for one k is named.
    fake_run(tmp_path / "runs", "twice", k=8, seed=1, first_full_coverage=1,
             finished_robot_s=1.0, deflected=0, transitions=1, state_actions_total=80)
    (tmp_path / "runs" / "twice" / "plan.json").write_text(json.dumps({
        "first_attempt_rate": 0.1, "reach_rate": 0.5, "mean_steps": 3.0, "runs": []}))
    done = subprocess.run([sys.executable, script, str(tmp_path)], capture_output=True,
                          text=True)
    assert done.returncode == 2 and done.stderr == "k_study_stats: k 8: seed 1 twice\n"


# ------------------------------------------------------------------ planner comparisons

def trial(pair, start, goal, distance, reached, within=None):
    return {"pair": pair, "start": start, "goal": goal, "distance": distance,
            "reached": reached,
            "reached_within_tolerance": reached if within is None else within}


def record(planner, trials, scenario="static", cost=None):
    r = {"planner": planner, "scenario": scenario, "scene": "shelf", "runs": trials}
    if cost is not None:
        r["off_plan_cost"] = cost
    return r


def comparison_of(*models):
    return stats.planners_of(
        {"models": [{"run_dir": f"m{i}", "runs": list(runs)} for i, runs in enumerate(models)]},
        "comparison.json")


def test_mcnemar_exact_against_hand_computed_values():
    # 1 against 6 discordant: 2 * (C(7,0) + C(7,1)) / 2^7 = 2 * 8 / 128.
    m = stats.mcnemar_exact(1, 6, both=3, neither=2)
    assert (m.pairs, m.both, m.only_first, m.only_second, m.neither) == (12, 3, 1, 6, 2)
    assert m.p_value == pytest.approx(0.125)
    assert stats.mcnemar_exact(0, 5).p_value == pytest.approx(2 / 32)
    assert stats.mcnemar_exact(5, 0).p_value == pytest.approx(2 / 32)
    # 3 against 3: 2 * 42/64 > 1, capped.
    assert stats.mcnemar_exact(3, 3).p_value == 1.0
    assert stats.mcnemar_exact(0, 0, both=4).p_value == 1.0
    with pytest.raises(ValueError, match="whole numbers >= 0"):
        stats.mcnemar_exact(-1, 2)


def test_wilson_interval_against_hand_computed_values():
    w = stats.wilson_interval(3, 10)
    assert (w.successes, w.n, w.share) == (3, 10, 0.3)
    assert w.low == pytest.approx(0.10779, abs=1e-4)
    assert w.high == pytest.approx(0.60322, abs=1e-4)
    zero = stats.wilson_interval(0, 5)
    assert zero.low == 0.0
    assert zero.high == pytest.approx(0.43448, abs=1e-4)
    full = stats.wilson_interval(5, 5)
    assert full.high == 1.0
    assert full.low == pytest.approx(1 - 0.43448, abs=1e-4)
    with pytest.raises(ValueError, match="0 <= successes <= n"):
        stats.wilson_interval(4, 3)
    with pytest.raises(TypeError):
        stats.wilson_interval(1.5, 3)


def test_planner_pairs_count_each_pair_once_per_model_and_pool_without_doubling():
    # Model 0: trial 3 repeats trial 0's pair (left out), trial 4's starts differ (unpaired).
    direct0 = [trial(0, 1, 2, 3, False), trial(1, 4, 5, 3, False), trial(2, 6, 7, 4, True),
               trial(3, 1, 2, 3, True), trial(4, 8, 9, 5, False)]
    graph0 = [trial(0, 1, 2, 3, True), trial(1, 4, 5, 3, True), trial(2, 6, 7, 4, True),
              trial(3, 1, 2, 3, False), trial(4, 10, 9, 5, True)]
    # Model 1: its own pairs; the same state numbers are other states of another model.
    direct1 = [trial(0, 1, 2, 3, True), trial(1, 3, 5, 4, False), trial(2, 5, 6, 4, False)]
    graph1 = [trial(0, 1, 2, 3, False), trial(1, 3, 5, 4, True), trial(2, 5, 6, 4, False)]
    comparison = comparison_of([record("direct", direct0), record("graph", graph0)],
                               [record("direct", direct1), record("graph", graph1)])
    result = stats.planner_pairs(comparison, "graph", "direct", "static")
    m0, m1 = result.per_model
    assert (m0.pairs, m0.both, m0.only_first, m0.only_second, m0.neither) == (3, 1, 2, 0, 0)
    assert (m1.pairs, m1.both, m1.only_first, m1.only_second, m1.neither) == (3, 0, 1, 1, 1)
    assert (result.unpaired, result.repeats) == (1, 1)
    # Pooled: 3 against 1 discordant, 2 * (1 + 4) / 16.
    assert (result.pooled.pairs, result.pooled.only_first, result.pooled.only_second) == (6, 3, 1)
    assert result.pooled.p_value == pytest.approx(0.625)
    assert m0.p_value == pytest.approx(0.5)
    [versus] = stats.versus_direct(comparison)
    assert (versus.first, versus.second, versus.pooled) == ("graph", "direct", result.pooled)
    with pytest.raises(ValueError, match="0 records of 'prm'"):
        stats.planner_pairs(comparison, "prm", "direct", "static")
    with pytest.raises(ValueError, match="measure"):
        stats.planner_pairs(comparison, "graph", "direct", "static", measure="speed")


def test_read_planners_refuses_a_bad_file_in_one_line_naming_it(tmp_path):
    good = {"models": [{"run_dir": "m0", "runs": [
        record("direct", [trial(0, 1, 2, 3, False)]),
        record("mdp", [trial(0, 1, 2, None, True, within=False)], cost=0.5)]}]}
    path = tmp_path / "planners.json"
    path.write_text(json.dumps(good))
    read = stats.read_planners(path)
    assert read.source == str(path)
    [model] = read.models
    assert [(r.scene, r.scenario, r.label) for r in model.records] == [
        ("shelf", "static", "direct"), ("shelf", "static", "mdp (cost 0.5)")]
    assert model.record("static", "mdp (cost 0.5)").trials == (
        stats.PlannerTrial(0, 1, 2, None, True, False),)
    # The file's whole value comes along, for the keys the typed view leaves out.
    assert read.data == good

    def refused(text, *words):
        bad = tmp_path / "bad.json"
        bad.write_text(text)
        with pytest.raises(ValueError) as e:
            stats.read_planners(bad)
        line = str(e.value)
        assert "\n" not in line and line.startswith(f"{bad}: "), line
        for word in words:
            assert word in line, line

    whole = json.dumps(good)
    refused(whole[:len(whole) // 2], "not valid JSON")
    no_trials = json.loads(whole)
    del no_trials["models"][0]["runs"][1]["runs"]
    refused(json.dumps(no_trials), 'models[0].runs[1]: no "runs"')
    wrong = json.loads(whole)
    wrong["models"][0]["runs"][0]["runs"][0]["reached"] = "yes"
    refused(json.dumps(wrong), "models[0].runs[0].runs[0].reached: expected true or false")
    wrong = json.loads(whole)
    wrong["models"][0]["runs"][0]["runs"][0]["start"] = True
    refused(json.dumps(wrong), "runs[0].start: expected a whole number")
    wrong = json.loads(whole)
    wrong["models"][0]["runs"][0]["runs"][0]["distance"] = -1
    refused(json.dumps(wrong), "runs[0].distance")
    wrong = json.loads(whole)
    wrong["models"][0]["runs"] = {"planner": "direct"}
    refused(json.dumps(wrong), "models[0].runs: expected a list of records")
    wrong = json.loads(whole)
    del wrong["models"][0]["runs"][0]["scenario"]
    refused(json.dumps(wrong), 'models[0].runs[0]: no "scenario"')
    refused("[]", "expected a JSON object")
    refused(json.dumps({"runs": []}), 'no "models" list')
    with pytest.raises(ValueError, match="none.json: cannot read"):
        stats.read_planners(tmp_path / "none.json")


def test_read_planners_json_reads_what_read_planners_would_refuse_for_its_keys(tmp_path):
    # A file from before trials had a "distance": its value reads, its typed view does not.
    old = {"models": [{"run_dir": "m0", "runs": [record("direct", [trial(0, 1, 2, 3, False)])]}],
           "runs": [{"planner": "direct", "scenario": "static"}]}
    del old["models"][0]["runs"][0]["runs"][0]["distance"]
    path = tmp_path / "planners.json"
    path.write_text(json.dumps(old))
    assert stats.read_planners_json(path) == old
    with pytest.raises(ValueError, match=r'runs\[0\]: no "distance"'):
        stats.read_planners(path)
    # What it does refuse, it refuses as read_planners does: one line naming the file.
    path.write_text(json.dumps(old)[:20])
    with pytest.raises(ValueError) as e:
        stats.read_planners_json(path)
    line = str(e.value)
    assert line.startswith(f"{path}: not valid JSON") and "\n" not in line, line
    with pytest.raises(ValueError, match="none.json: cannot read"):
        stats.read_planners_json(tmp_path / "none.json")


def test_success_by_distance_per_model_and_pooled():
    runs0 = [trial(0, 1, 2, 3, True), trial(1, 1, 3, 3, False), trial(2, 1, 4, 5, True),
             trial(3, 1, 5, None, False)]
    runs1 = [trial(0, 2, 2, 3, True, within=False), trial(1, 2, 3, 4, False)]
    comparison = comparison_of([record("mdp", runs0, cost=0.0), record("mdp", runs0, cost=0.5)],
                               [record("mdp", runs1, cost=0.0), record("mdp", runs1, cost=0.5)])
    assert stats.comparison_keys(comparison) == [("shelf", "static", "mdp"),
                                                 ("shelf", "static", "mdp (cost 0.5)")]
    curve = stats.success_by_distance(comparison, "static", "mdp")
    assert curve["models"] == [{3: (1, 2), 5: (1, 1)}, {3: (1, 1), 4: (0, 1)}]
    pooled = curve["pooled"]
    assert list(pooled) == [3, 4, 5]
    assert (pooled[3].successes, pooled[3].n) == (2, 3)
    assert (pooled[4].successes, pooled[4].n) == (0, 1)
    assert pooled[3] == stats.wilson_interval(2, 3)
    within = stats.success_by_distance(comparison, "static", "mdp", "reached_within_tolerance")
    assert within["models"][1] == {3: (0, 1), 4: (0, 1)}
# ------------------------------------------------------------------ unpaired tests, time courses

def test_the_permutation_test_counts_every_split_or_draws_them_seeded():
    exact = stats.permutation_test([1, 2, 3, 4, 5], [6, 7, 8, 9, 10])
    # Of the 252 splits of 1..10 into five and five, only this one and its mirror are as far.
    assert (exact.difference, exact.method, exact.permutations) == (-5.0, "exact", 252)
    assert exact.p_value == pytest.approx(2 / 252)
    assert stats.permutation_test([1, 2, 3], [1, 2, 3]).p_value == 1.0
    # 10 and 5 seeds (the ablation's): 3003 splits, every one counted.
    assert stats.permutation_test(list(range(10)), [20, 21, 22, 23, 24]).p_value == \
        pytest.approx(1 / 3003)
    # Too many splits: random ones, from a seeded generator, so the number repeats.
    a, b = list(range(10)), list(range(5, 15))
    drawn = stats.permutation_test(a, b)
    assert drawn.method == "monte-carlo" and drawn.permutations == stats.RESAMPLES
    assert drawn == stats.permutation_test(a, b)
    assert 0.001 < drawn.p_value < 0.02
    with pytest.raises(ValueError, match="inf"):
        stats.permutation_test([1, math.inf], [2, 3])


def test_window_shares_and_their_band_over_seeds():
    assert stats.window_shares([1, 0] * 500 + [1] * 500 + [0] * 20, 500) == [0.5, 0.5, 1.0]
    with pytest.raises(ValueError, match="window"):
        stats.window_shares([1, 0], 0)
    with pytest.raises(ValueError, match="flags"):
        stats.window_shares([1, 2], 1)
    b = stats.band([[0.1, 0.5], [0.3, 0.7], [0.2, 0.6]])
    assert b.median == pytest.approx((0.2, 0.6)) and b.seeds == 3
    assert b.q25 == pytest.approx((0.15, 0.55)) and b.q75 == pytest.approx((0.25, 0.65))
    with pytest.raises(ValueError, match="lengths 1, 2"):
        stats.band([[1], [1, 2]])


def sine(periods, n=36, level=0.2, amplitude=0.05):
    return [level + amplitude * math.sin(2 * math.pi * periods * t / n) for t in range(n)]


def test_a_sine_reads_cyclic_a_step_does_not():
    cyclic = stats.interest_course(sine(4))
    assert cyclic.verdict == "cyclic"
    assert cyclic.crossings == 7  # twice a period, the first excursion setting the side
    assert cyclic.lag1 == pytest.approx(math.cos(2 * math.pi * 4 / 36), abs=0.01)
    step = stats.interest_course([0.1] * 12 + [0.3] * 24)
    assert (step.verdict, step.crossings) == ("rise-and-stay", 1)
    assert step.lag1 > 0.8
    # Noise on the plateau does not make the step cyclic: the band is the hysteresis.
    rng = np.random.default_rng(7)
    noisy = np.array([0.1] * 12 + [0.3] * 24) + 0.02 * rng.standard_normal(36)
    assert stats.interest_course(noisy.tolist()).verdict == "rise-and-stay"
    # One period of interest that came and went.
    bump = stats.interest_course([0.1] * 12 + [0.3] * 12 + [0.1] * 12)
    assert (bump.verdict, bump.crossings) == ("rise and fall", 2)
    # Window-to-window noise, as a random explorer's share: no lasting course.
    flat = (0.14 + 0.01 * rng.standard_normal(36)).tolist()
    course = stats.interest_course(flat)
    assert course.verdict == "no lasting course" and course.lag1 < stats.PERSISTENCE
    assert stats.interest_course([0.2] * 10).verdict == "no lasting course"  # constant
    assert math.isnan(stats.autocorrelation([0.2] * 10))
    assert stats.quartile_crossings([0.2] * 10) == 0
    with pytest.raises(ValueError, match="lag"):
        stats.autocorrelation([1, 2, 3], 3)


def test_pearson_and_spearman_agree_with_their_definitions():
    # y = 2x + 1 is perfectly correlated; a monotone but bent y is so only by rank.
    assert stats.pearson([1, 2, 3, 4], [3, 5, 7, 9]) == pytest.approx(1.0)
    assert stats.pearson([1, 2, 3, 4], [9, 7, 5, 3]) == pytest.approx(-1.0)
    bent = [1, 2, 3, 100]
    assert stats.pearson([1, 2, 3, 4], bent) < 0.9
    assert stats.spearman([1, 2, 3, 4], bent) == pytest.approx(1.0)
    # By hand: x = 1,2,3, y = 1,3,2: sxy = 1, sxx = syy = 2, r = 0.5.
    assert stats.pearson([1, 2, 3], [1, 3, 2]) == pytest.approx(0.5)
    # Ties take the mean rank: ranks of y = (1.5, 1.5, 3), of x = (1, 2, 3).
    assert stats.spearman([1, 2, 3], [5, 5, 7]) == pytest.approx(
        stats.pearson([1, 2, 3], [1.5, 1.5, 3]))
    assert stats.pearson([1, 2, 3], [4, 4, 4]) is None  # a constant has no correlation
    assert stats.pearson([1], [2]) is None
    with pytest.raises(ValueError, match="lengths 2 and 3"):
        stats.pearson([1, 2], [1, 2, 3])
