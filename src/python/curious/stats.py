"""Statistics over seeds of a study's runs (docs/python.md, section 6).

Every figure we publish is a study over seeds: the same experiment under a few conditions
(explorers, tie rules, k, ...), each run under several seeds. This module reads such runs
and gives, per condition, every seed's value of a measure, their median and quartiles,
bootstrap intervals, paired tests over seeds, and the comparison figures. It names no
robot, agent or explorer: conditions, agents and measures come from the runs and from the
caller.

Reading. `per_seed(run_dirs, measure, by=...)` reads each run's summary.json and returns
a `SeedTable`: condition -> seed -> value. A condition is the values of the summary keys
`by` names (dotted paths, as `agents.NAME.k`); a measure is a summary key path, or a
callable on the run loaded by `curious.load_run` (or, with reads="summary", on the
summary dict). `read_summary` and `read_model` read one run's files; `read_model` goes
through `curious.TransitionModel.load`, so the model file's format and version are checked
as the program checks them.

Statistics. Percentiles interpolate linearly between order statistics (numpy's default);
a value may be +inf (a censored run, e.g. never covered: it ranks above every finite one),
and a percentile is inf as soon as an inf takes part. Intervals are percentile bootstraps:
RESAMPLES (10 000) resamples with replacement, from a numpy generator seeded with RNG_SEED
(1) unless told otherwise, so the numbers repeat; for two groups each is resampled
separately (they are not paired), the first group first. Paired tests take the seeds both
conditions ran: the Wilcoxon signed-rank test (zero differences dropped, Wilcoxon's way;
tied absolute differences take their average rank; exact null distribution, ties included,
for at most EXACT_MAX non-zero differences, else the normal approximation with the tie
correction of the variance and a continuity correction of 0.5) and the sign test (exact
binomial, zeros dropped). Both p-values are two-sided. Paired statistics refuse fewer than
MIN_PAIRED_SEEDS (5) seeds: an interval or a p-value over 2 or 3 seeds says nothing.
Unpaired groups (conditions run on different seeds) take a permutation test of the
difference of means (exact over every split up to EXACT_PERMUTATIONS, else RESAMPLES
random splits from RNG_SEED).

Time courses. `window_shares` turns per-transition flags into the share of each window of
500 (say) transitions; `band` gives the median and IQR over seeds window by window;
`interest_course` names how a series goes: "cyclic", "rise and fall", "rise-and-stay" or
"no lasting course", from its up-and-down crossings of the median (with the interquartile
band as hysteresis, `quartile_crossings`) and its lag-1 autocorrelation.

Planner comparisons: `read_planners(path)` is the one reader of a planners.json of `curious
compare-planners` (`planners_of` for its value already loaded), giving a `PlannersFile`
(models, each planner's record per scenario, its trials) with every key read here checked;
`success_by_distance` gives each planner's share of goals reached per query distance, per
model and pooled with Wilson's score interval (`wilson_interval`); `planner_pairs` and
`versus_direct` compare two planners on the same pairs with McNemar's exact test, within
each model (each start/goal pair counted once per model) and pooled over models by the
exact test on the summed discordant pairs (`mcnemar_pooled`: Cochran-Mantel-Haenszel with a
stratum per pair; no pair counts twice, since every model draws its own).

Errors are one line: read_planners' ValueError names the file and the key path
(`models[0].runs[2].runs[1]: no "reached"`); RunFileError (a ValueError; FileNotFoundError's message for a missing
file is the same) names the run directory, the file and what is wrong with it; ValueError
an unknown measure or condition, a duplicated seed, mismatched or too few seeds; TypeError
a measure or value of the wrong type.
"""

import dataclasses
import json
import math
import numbers
import os
import statistics

import numpy as np

RESAMPLES = 10_000
RNG_SEED = 1
LEVEL = 0.95
MIN_PAIRED_SEEDS = 5
EXACT_MAX = 25

__all__ = [
    "BinomialInterval", "McNemar", "PlannerModel", "PlannerPairs", "PlannerRecord",
    "PlannerTrial", "PlannersFile", "comparison_keys", "planners_of", "read_planners", "mcnemar_exact",
    "mcnemar_pooled", "planner_label", "planner_pairs", "success_by_distance",
    "versus_direct", "wilson_interval",
    "Condition", "Interval", "PairedSeeds", "RunFileError", "SeedTable", "SignTest",
    "Spread", "Wilcoxon", "bootstrap_difference", "bootstrap_median", "bootstrap_ratio",
    "curve_figure", "coverage_curves", "key_path", "paired", "per_seed", "percentile",
    "ranks", "read_model", "read_summary", "sign_test", "spread", "strip_figure", "wilcoxon",
    # unpaired tests and time courses (issue 30)
    "Band", "Course", "PermutationTest", "autocorrelation", "band", "interest_course",
    "permutation_test", "quartile_crossings", "window_shares",
    # missing information (issue 29)
    "curve_band", "curve_panels_figure", "level_reached", "read_missing_information",
    "robot_seconds_at",
]


# ------------------------------------------------------------------ reading runs

class RunFileError(ValueError):
    """A run's file that is missing or unreadable: str() is 'RUN_DIR/FILE: PROBLEM'."""

    def __init__(self, run_dir, file, problem):
        self.run_dir, self.file, self.problem = os.fspath(run_dir), file, problem
        super().__init__(f"{os.path.join(self.run_dir, file)}: {problem}")


def read_json_object(run_dir, file):
    """RUN_DIR/FILE as a JSON object, or RunFileError naming what is wrong."""
    path = os.path.join(run_dir, file)
    if not os.path.isfile(path):
        raise RunFileError(run_dir, file, "missing")
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except json.JSONDecodeError as e:
        raise RunFileError(run_dir, file, f"not valid JSON (line {e.lineno} column {e.colno}: "
                                          f"{e.msg})") from None
    except (OSError, UnicodeDecodeError) as e:
        raise RunFileError(run_dir, file,
                           f"cannot read ({getattr(e, 'strerror', None) or e})") from None
    if not isinstance(data, dict):
        raise RunFileError(run_dir, file, "expected a JSON object at the top level")
    return data


def read_summary(run_dir):
    """A run's summary.json as a dict (docs/run-format.md)."""
    run_dir = os.fspath(run_dir)
    if not os.path.isdir(run_dir):
        raise FileNotFoundError(f"{run_dir}: no such run directory")
    return read_json_object(run_dir, "summary.json")


def read_model(run_dir, file):
    """RUN_DIR/FILE (model.json or model_AGENT.json) as a curious.TransitionModel, read by
    the program's own reader: a format or version it does not read is refused."""
    from . import TransitionModel, Error  # the package's reader; imported late, no cycle

    run_dir = os.fspath(run_dir)
    if not os.path.isfile(os.path.join(run_dir, file)):
        raise RunFileError(run_dir, file, "missing")
    try:
        return TransitionModel.load(os.path.join(run_dir, file))
    except (ValueError, Error) as e:
        # The reader's message names the file already; keep only what is wrong.
        problem = str(e).splitlines()[0] if str(e) else type(e).__name__
        prefix = os.path.join(run_dir, file) + ": "
        raise RunFileError(run_dir, file, problem[len(prefix):] if problem.startswith(prefix)
                           else problem) from None


_MISSING = object()


def key_path(obj, path, default=_MISSING):
    """obj's value at a dotted key path ("agents.NAME.near_table"); KeyError naming the
    first key that is not there, unless a default is given."""
    value = obj
    for i, key in enumerate(path.split(".")):
        if not isinstance(value, dict) or key not in value:
            if default is not _MISSING:
                return default
            raise KeyError(".".join(path.split(".")[:i + 1]))
        value = value[key]
    return value


# ------------------------------------------------------------------ per-seed values

@dataclasses.dataclass(frozen=True)
class Condition:
    """What a group of runs shares: (key, value) pairs in the order `by` named them."""
    pairs: tuple

    def __getitem__(self, key):
        for k, v in self.pairs:
            if k == key:
                return v
        raise KeyError(key)

    def as_dict(self):
        return dict(self.pairs)

    @property
    def label(self):
        """'value' for one key, 'key=value, key=value' for several."""
        if len(self.pairs) == 1:
            return _show(self.pairs[0][1])
        return ", ".join(f"{k}={_show(v)}" for k, v in self.pairs)


def _show(value):
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return "?" if value is None else str(value)


def _condition_value(value):
    # 1 and 1.0 are one condition (summaries write imperfection either way).
    if isinstance(value, float) and value.is_integer():
        return int(value)
    if isinstance(value, (dict, list)):
        return json.dumps(value, sort_keys=True)
    return value


def _is_number(value):
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


@dataclasses.dataclass(frozen=True)
class SeedTable:
    """Per condition, per seed, one value of `measure` (and the run it came from)."""
    measure: str
    by: tuple
    values: dict  # Condition -> {seed: float}
    runs: dict    # Condition -> {seed: run directory}

    def conditions(self):
        """Conditions in a stable order: by their values' text."""
        return sorted(self.values, key=lambda c: [(_show(v)) for _, v in c.pairs])

    def condition(self, values=None, **keys):
        """The one condition with these values (a dict, or keyword arguments for keys that
        are names), ValueError if none or several have them."""
        return self._find({**(values or {}), **keys})

    def _find(self, condition):
        if isinstance(condition, Condition):
            if condition in self.values:
                return condition
            wanted = condition.as_dict()
        elif isinstance(condition, dict):
            wanted = {k: _condition_value(v) for k, v in condition.items()}
        elif len(self.by) == 1:
            wanted = {self.by[0]: _condition_value(condition)}
        else:
            raise TypeError(f"a condition of {', '.join(self.by)}: give a dict of them")
        unknown = [k for k in wanted if k not in self.by]
        if unknown:
            raise ValueError(f"{unknown[0]}: not a condition of this table "
                             f"(conditions: {', '.join(self.by)})")
        found = [c for c in self.values if all(c[k] == v for k, v in wanted.items())]
        if len(found) != 1:
            what = ", ".join(f"{k}={_show(v)}" for k, v in wanted.items())
            have = "; ".join(c.label for c in self.conditions())
            raise ValueError(f"{what}: {'no' if not found else 'more than one'} condition of "
                             f"'{self.measure}' (there are: {have})")
        return found[0]

    def seeds(self, condition):
        return sorted(self.values[self._find(condition)])

    def of(self, condition):
        """The condition's values in seed order."""
        c = self._find(condition)
        return [self.values[c][s] for s in sorted(self.values[c])]

    def spread(self, condition):
        return spread(self.of(condition))


def _measure_of(measure, reads):
    """(name, function of a run directory and its summary)."""
    if isinstance(measure, str):
        def of(run_dir, summary):
            try:
                return key_path(summary, measure)
            except KeyError as e:
                raise ValueError(f"{os.path.join(run_dir, 'summary.json')}: no "
                                 f"'{e.args[0]}': unknown measure '{measure}'") from None
        return measure, of
    if not callable(measure):
        raise TypeError(f"measure: expected a summary key path (str) or a callable, not "
                        f"{type(measure).__name__}")
    if reads not in ("run", "summary"):
        raise ValueError(f"reads: expected 'run' or 'summary', not {reads!r}")
    name = getattr(measure, "__name__", type(measure).__name__)
    if reads == "summary":
        return name, lambda run_dir, summary: measure(summary)

    def of_run(run_dir, summary):
        from . import load_run  # the package's reader; imported late, no cycle
        return measure(load_run(run_dir))
    return name, of_run


def per_seed(run_dirs, measure, *, by=("explorer",), seed="seed", reads="run", null=None,
             skip_interrupted=False):
    """Every run's value of `measure`, grouped by the conditions `by` names.

    run_dirs: run directories, each with its summary.json. measure: a summary key path
    ("first_full_coverage", "agents.NAME.near_table"), or a callable on the run
    (curious.load_run's Run; reads="summary": on the summary dict) returning a number.
    by: summary key paths whose values make a condition; a run without one of them has
    None there (runs made before the field existed form a group of their own). seed: the
    key path of the seed. null: the value a null measure stands for (math.inf for "never
    happened", ranked last), else a null is an error. An interrupted run (summary's
    "interrupted": true) is an error, or left out with skip_interrupted=True.
    """
    if isinstance(by, str):
        by = (by,)
    by = tuple(by)
    name, of = _measure_of(measure, reads)
    values, runs = {}, {}
    for run_dir in run_dirs:
        run_dir = os.fspath(run_dir)
        summary = read_summary(run_dir)
        where = os.path.join(run_dir, "summary.json")
        if summary.get("interrupted") is True:
            if skip_interrupted:
                continue
            raise ValueError(f"{where}: the run was interrupted")
        condition = Condition(tuple((k, _condition_value(key_path(summary, k, None)))
                                    for k in by))
        try:
            s = key_path(summary, seed)
        except KeyError:
            raise ValueError(f"{where}: no '{seed}' (the seed)") from None
        if not isinstance(s, numbers.Integral) or isinstance(s, bool):
            raise ValueError(f"{where}: '{seed}' must be an integer")
        value = of(run_dir, summary)
        if value is None and null is not None:
            value = null
        if not _is_number(value) or math.isnan(value):
            raise TypeError(f"{where}: measure '{name}' is {value!r}, not a number")
        seen = runs.setdefault(condition, {})
        if s in seen:
            raise ValueError(f"{run_dir} and {seen[s]} are both seed {s} of "
                             f"{condition.label or 'the study'}")
        seen[s] = run_dir
        values.setdefault(condition, {})[s] = float(value)
    if not values:
        raise ValueError(f"measure '{name}': no runs")
    return SeedTable(name, by, values, runs)


# ------------------------------------------------------------------ one group

def _finite_or_inf(values, what="values"):
    """values as a list, checked: numbers, finite or +inf. Ints stay ints, so that a median
    that is one of them is written as it was given."""
    a = list(values)
    if not a:
        raise ValueError(f"{what}: none")
    for v in a:
        if not _is_number(v):
            raise TypeError(f"{what}: {v!r} is not a number")
        if math.isnan(v) or v == -math.inf:
            raise ValueError(f"{what}: NaN or -inf among them")
    return a


def percentile(values, q):
    """The q-quantile (0 <= q <= 1), linear between order statistics; values may hold +inf
    (censored), and the result is inf as soon as an inf takes part."""
    v = sorted(_finite_or_inf(values))
    if not 0 <= q <= 1:
        raise ValueError(f"q: {q} is not in [0, 1]")
    h = (len(v) - 1) * q
    lo, hi = math.floor(h), math.ceil(h)
    frac = h - lo
    if frac == 0:
        return v[lo]
    if v[hi] == math.inf:
        return math.inf
    return v[lo] + (v[hi] - v[lo]) * frac


@dataclasses.dataclass(frozen=True)
class Spread:
    """A group's median, quartiles (25th and 75th percentiles) and range; n values; their
    mean and sample standard deviation (0 for one value, NaN when an inf takes part)."""
    n: int
    median: float
    q25: float
    q75: float
    min: float
    max: float
    mean: float
    sd: float


def spread(values):
    v = _finite_or_inf(values)
    finite = all(math.isfinite(x) for x in v)
    return Spread(n=len(v), median=percentile(v, 0.5), q25=percentile(v, 0.25),
                  q75=percentile(v, 0.75), min=min(v), max=max(v),
                  mean=statistics.mean(v) if finite else math.inf,
                  sd=(statistics.stdev(v) if len(v) > 1 else 0.0) if finite else math.nan)


@dataclasses.dataclass(frozen=True)
class Interval:
    """A percentile-bootstrap interval and how it was made."""
    low: float
    high: float
    level: float
    resamples: int
    rng_seed: int


def _check_boot(resamples, level):
    if isinstance(resamples, bool) or not isinstance(resamples, numbers.Integral) \
            or resamples < 1:
        raise ValueError(f"resamples: {resamples!r} is not a positive integer")
    if not 0 < level < 1:
        raise ValueError(f"level: {level!r} is not in (0, 1)")


def _boot_medians(values, rng, resamples):
    a = np.asarray(values, dtype=float)
    picks = rng.integers(0, len(a), size=(resamples, len(a)))
    # The mean of two middle values is inf when either is: the right answer for a censored
    # value, and no inf - inf arises.
    return np.median(a[picks], axis=1)


def _interval(reps, level, resamples, seed):
    if np.isnan(reps).any():
        return None
    reps = reps.tolist()
    tail = (1 - level) / 2
    return Interval(percentile(reps, tail), percentile(reps, 1 - tail), level, resamples,
                    seed)


def bootstrap_median(values, *, resamples=RESAMPLES, seed=RNG_SEED, level=LEVEL):
    """Percentile-bootstrap interval of the median of values."""
    _check_boot(resamples, level)
    v = _finite_or_inf(values)
    rng = np.random.default_rng(seed)
    return _interval(_boot_medians(v, rng, resamples), level, resamples, seed)


def _two_groups(a, b, combine, resamples, seed, level):
    _check_boot(resamples, level)
    a, b = _finite_or_inf(a, "first group"), _finite_or_inf(b, "second group")
    rng = np.random.default_rng(seed)
    ma = _boot_medians(a, rng, resamples)
    mb = _boot_medians(b, rng, resamples)
    with np.errstate(divide="ignore", invalid="ignore"):
        return _interval(combine(ma, mb), level, resamples, seed)


def bootstrap_ratio(a, b, *, resamples=RESAMPLES, seed=RNG_SEED, level=LEVEL):
    """Interval of median(a) / median(b), the groups resampled separately; None when some
    resample has no defined ratio (both medians inf, or 0 / 0)."""
    return _two_groups(a, b, lambda x, y: x / y, resamples, seed, level)


def bootstrap_difference(a, b, *, resamples=RESAMPLES, seed=RNG_SEED, level=LEVEL):
    """Interval of median(a) - median(b), the groups resampled separately; None when some
    resample has both medians inf."""
    return _two_groups(a, b, lambda x, y: x - y, resamples, seed, level)


# ------------------------------------------------------------------ paired over seeds

@dataclasses.dataclass(frozen=True)
class PairedSeeds:
    """Two conditions' values on the seeds both ran, in seed order."""
    seeds: tuple
    a: tuple
    b: tuple


def _require_paired(n, what):
    if n < MIN_PAIRED_SEEDS:
        raise ValueError(f"{what}: paired statistics need at least {MIN_PAIRED_SEEDS} seeds, "
                         f"got {n}")


def paired(table, a, b):
    """The values of conditions a and b of a SeedTable, seed by seed. Refuses conditions
    whose seeds differ (naming the seeds one lacks) and fewer than MIN_PAIRED_SEEDS."""
    ca, cb = table._find(a), table._find(b)
    sa, sb = set(table.values[ca]), set(table.values[cb])
    if sa != sb:
        only_a, only_b = sorted(sa - sb), sorted(sb - sa)
        parts = []
        if only_a:
            parts.append(f"seeds {', '.join(map(str, only_a))} only in {ca.label}")
        if only_b:
            parts.append(f"seeds {', '.join(map(str, only_b))} only in {cb.label}")
        raise ValueError(f"'{table.measure}': {ca.label} and {cb.label} are not paired: "
                         + "; ".join(parts))
    seeds = tuple(sorted(sa))
    _require_paired(len(seeds), f"'{table.measure}', {ca.label} against {cb.label}")
    return PairedSeeds(seeds, tuple(table.values[ca][s] for s in seeds),
                       tuple(table.values[cb][s] for s in seeds))


def _differences(a, b):
    if isinstance(a, PairedSeeds):
        a, b = a.a, a.b
    a, b = list(a), list(b)
    if len(a) != len(b):
        raise ValueError(f"paired values: {len(a)} against {len(b)}, not one per seed each")
    _require_paired(len(a), "paired values")
    d = []
    for x, y in zip(a, b):
        if not (_is_number(x) and _is_number(y)) or math.isnan(x) or math.isnan(y) \
                or -math.inf in (x, y):
            raise ValueError(f"paired values: {x!r}, {y!r}: expected numbers or +inf")
        if x == y:
            d.append(0.0)  # both censored alike (inf, inf): no difference
        elif math.inf in (x, y):
            d.append(math.inf if x == math.inf else -math.inf)  # censored ranks largest
        else:
            d.append(float(x) - float(y))
    return d


def ranks(values):
    """Ranks from 1 of values, ties averaged (Wilcoxon's, Spearman's)."""
    order = sorted(range(len(values)), key=lambda i: values[i])
    out = [0.0] * len(values)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        for k in range(i, j + 1):
            out[order[k]] = (i + j) / 2 + 1
        i = j + 1
    return out


def pearson(x, y):
    """Pearson's correlation of two equally long sequences; None when fewer than two values
    or either is constant (it has no correlation)."""
    x, y = list(x), list(y)
    if len(x) != len(y):
        raise ValueError(f"pearson: sequences of lengths {len(x)} and {len(y)}")
    n = len(x)
    if n < 2:
        return None
    mx, my = sum(x) / n, sum(y) / n
    sxy = sum((a - mx) * (b - my) for a, b in zip(x, y))
    sxx = sum((a - mx) ** 2 for a in x)
    syy = sum((b - my) ** 2 for b in y)
    if sxx <= 0 or syy <= 0:
        return None
    return sxy / math.sqrt(sxx * syy)


def spearman(x, y):
    """Spearman's rank correlation: Pearson's of the ranks, ties averaged."""
    return pearson(ranks(list(x)), ranks(list(y)))


@dataclasses.dataclass(frozen=True)
class Wilcoxon:
    """Wilcoxon signed-rank test of a - b over seeds.

    n: non-zero differences (zeros: dropped); w_plus, w_minus: the rank sums of positive
    and negative differences; p_value: two-sided; method: "exact" or "normal"."""
    n: int
    zeros: int
    w_plus: float
    w_minus: float
    p_value: float
    method: str


def _normal_sf(z):
    return 0.5 * math.erfc(z / math.sqrt(2))


def wilcoxon(a, b=None):
    """Wilcoxon signed-rank test of paired values (a PairedSeeds, or two sequences in seed
    order); at least MIN_PAIRED_SEEDS pairs (zeros included)."""
    d = _differences(a, b)
    nonzero = [x for x in d if x != 0]
    n, zeros = len(nonzero), len(d) - len(nonzero)
    if n == 0:
        return Wilcoxon(0, zeros, 0.0, 0.0, 1.0, "exact")
    r = ranks([abs(x) for x in nonzero])
    w_plus = sum(rank for rank, x in zip(r, nonzero) if x > 0)
    w_minus = sum(rank for rank, x in zip(r, nonzero) if x < 0)
    if n <= EXACT_MAX:
        # Doubled ranks are integers even when ties average them: count, over the 2^n sign
        # assignments, the sums of the positive ones.
        twice = [int(round(2 * x)) for x in r]
        counts = np.zeros(sum(twice) + 1, dtype=float)
        counts[0] = 1
        for t in twice:
            with_t = counts.copy()
            with_t[t:] += counts[:-t]
            counts = with_t
        total = counts.sum()
        w = int(round(2 * w_plus))
        below, above = counts[:w + 1].sum() / total, counts[w:].sum() / total
        return Wilcoxon(n, zeros, w_plus, w_minus, min(1.0, 2 * min(below, above)), "exact")
    mean = n * (n + 1) / 4
    ties = {}
    for x in r:
        ties[x] = ties.get(x, 0) + 1
    variance = n * (n + 1) * (2 * n + 1) / 24 - sum(t ** 3 - t for t in ties.values()) / 48
    z = max(0.0, abs(w_plus - mean) - 0.5) / math.sqrt(variance)
    return Wilcoxon(n, zeros, w_plus, w_minus, min(1.0, 2 * _normal_sf(z)), "normal")


@dataclasses.dataclass(frozen=True)
class SignTest:
    """Sign test of a - b over seeds: n non-zero differences, `positive` of them > 0;
    p_value two-sided, exact binomial with p = 1/2."""
    n: int
    zeros: int
    positive: int
    negative: int
    p_value: float


def sign_test(a, b=None):
    """Sign test of paired values (a PairedSeeds, or two sequences in seed order); at least
    MIN_PAIRED_SEEDS pairs (zeros included)."""
    d = _differences(a, b)
    positive, negative = sum(x > 0 for x in d), sum(x < 0 for x in d)
    n = positive + negative
    if n == 0:
        return SignTest(0, len(d), 0, 0, 1.0)
    k = min(positive, negative)
    tail = sum(math.comb(n, i) for i in range(k + 1)) / 2 ** n
    return SignTest(n, len(d) - n, positive, negative, min(1.0, 2 * tail))


# ------------------------------------------------------------------ planner comparisons
#
# What `curious compare-planners` writes (planners.json): per model, one record per planner
# (mdp at each off-plan cost) and scenario, each with its trials ("runs": pair, start, goal,
# distance, reached, reached_within_tolerance, ...). The models are replicates (exploration
# seeds), each with its own start/goal pairs.

@dataclasses.dataclass(frozen=True)
class BinomialInterval:
    """Wilson's score interval of a share: successes of n, at `level`."""
    successes: int
    n: int
    share: float
    low: float
    high: float
    level: float


def wilson_interval(successes, n, level=LEVEL):
    """Wilson's score interval of successes / n (n >= 1, 0 <= successes <= n): unlike the
    normal approximation it stays inside [0, 1] and is not empty at 0 or n."""
    if not isinstance(successes, numbers.Integral) or not isinstance(n, numbers.Integral):
        raise TypeError("wilson_interval: successes and n must be whole numbers")
    if n < 1 or not 0 <= successes <= n:
        raise ValueError(f"wilson_interval: need 0 <= successes <= n and n >= 1, not "
                         f"{successes} of {n}")
    if not 0.0 < level < 1.0:
        raise ValueError(f"level must be in (0, 1), not {level}")
    z = statistics.NormalDist().inv_cdf(0.5 + level / 2)
    share = successes / n
    centre = (share + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(share * (1 - share) / n + z * z / (4 * n * n))
    return BinomialInterval(int(successes), int(n), share, max(0.0, centre - half),
                            min(1.0, centre + half), level)


@dataclasses.dataclass(frozen=True)
class McNemar:
    """Two planners on the same pairs: pairs counted, how many both, only the first, only the
    second and neither reached; p_value two-sided, McNemar's exact (binomial) test of
    only_first against only_second."""
    pairs: int
    both: int
    only_first: int
    only_second: int
    neither: int
    p_value: float


def mcnemar_exact(only_first, only_second, both=0, neither=0):
    """McNemar's exact test: under no difference each discordant pair is the first's or the
    second's with chance 1/2, so p = 2 P(X <= min) for X ~ Binomial(discordant, 1/2), at
    most 1; 1 when no pair is discordant."""
    counts = (only_first, only_second, both, neither)
    if any(not isinstance(c, numbers.Integral) or c < 0 for c in counts):
        raise ValueError(f"mcnemar_exact: counts must be whole numbers >= 0, not {counts}")
    n = only_first + only_second
    k = min(only_first, only_second)
    p = 1.0 if n == 0 else min(1.0, 2 * sum(math.comb(n, i) for i in range(k + 1)) / 2 ** n)
    return McNemar(sum(counts), both, only_first, only_second, neither, p)


def mcnemar_pooled(per_model):
    """The pooled view over models of per-model McNemar results: the exact test on their
    summed discordant pairs. Every pair belongs to one model (each draws its own), so no pair
    counts twice. This is the Cochran-Mantel-Haenszel test with each matched pair its own
    stratum, which for 1:1 matched pairs is McNemar's on the discordant pairs of all strata;
    taken here in its exact form, so that a few discordant pairs give an honest p-value."""
    per_model = list(per_model)
    if not per_model:
        raise ValueError("mcnemar_pooled: no model")
    return mcnemar_exact(sum(m.only_first for m in per_model),
                         sum(m.only_second for m in per_model),
                         sum(m.both for m in per_model), sum(m.neither for m in per_model))


MEASURES = ("reached", "reached_within_tolerance")


def planner_label(record):
    """A planners.json record's planner as tables name it: "mdp (cost 0.3)" for mdp at an
    extra off-plan cost, else its name. `record` is a record's JSON object."""
    cost = float(record.get("off_plan_cost", 0.0) or 0.0)
    name = str(record["planner"])
    return f"{name} (cost {cost:g})" if cost > 0.0 else name


@dataclasses.dataclass(frozen=True)
class PlannerTrial:
    """One trial of a planner: its pair's index in the model, start and goal states, the
    pair's query distance (None: no path through tried actions), and whether the arm ended
    in the goal state (reached) or within the tolerance of the goal's configuration."""
    pair: int
    start: int
    goal: int
    distance: object
    reached: bool
    reached_within_tolerance: bool


@dataclasses.dataclass(frozen=True)
class PlannerRecord:
    """One planner in one scenario of one model: label as planner_label names it."""
    scene: str
    scenario: str
    label: str
    trials: tuple


@dataclasses.dataclass(frozen=True)
class PlannerModel:
    """One explored model of a comparison and its planners' records, in the file's order;
    source: the file it was read from, for errors."""
    run_dir: str
    records: tuple
    source: str = "planners.json"

    def record(self, scenario, label):
        """The one record of planner `label` in `scenario`, or ValueError."""
        found = [r for r in self.records if r.scenario == scenario and r.label == label]
        if len(found) != 1:
            raise ValueError(f"{self.source}: model {self.run_dir!r} has {len(found)} records "
                             f"of {label!r} in scenario {scenario!r}")
        return found[0]


@dataclasses.dataclass(frozen=True)
class PlannersFile:
    """A planners.json as the statistics read it: where it came from, and its models. data:
    the file's whole value as json.load gives it, for the keys the typed view leaves out
    (each trial's path, the pooled records), so that a script reads the file once, here."""
    source: str
    models: tuple
    data: object = dataclasses.field(default=None, compare=False, repr=False)


def _planners_field(obj, key, kinds, where, source, what):
    if not isinstance(obj, dict) or key not in obj:
        raise ValueError(f'{source}: {where}: no "{key}"')
    value = obj[key]
    # bool is an int to Python; a count or a state given as true is still the wrong type.
    if not isinstance(value, kinds) or (bool not in kinds and isinstance(value, bool)):
        raise ValueError(f'{source}: {where}.{key}: expected {what}, not '
                         f'{type(value).__name__} {json.dumps(value)[:40]}')
    return value


def _planner_trial(obj, where, source):
    def whole(key):
        value = _planners_field(obj, key, (int,), where, source, "a whole number >= 0")
        if value < 0:
            raise ValueError(f"{source}: {where}.{key}: expected a whole number >= 0, not "
                             f"{value}")
        return value

    # In the file's order of keys, so the first wrong one is the one named.
    pair, start, goal = whole("pair"), whole("start"), whole("goal")
    distance = _planners_field(obj, "distance", (int, type(None)), where, source,
                               "a whole number >= 0 or null")
    if distance is not None and distance < 0:
        raise ValueError(f"{source}: {where}.distance: expected a whole number >= 0 or null, "
                         f"not {distance}")
    return PlannerTrial(
        pair, start, goal, distance,
        _planners_field(obj, "reached", (bool,), where, source, "true or false"),
        _planners_field(obj, "reached_within_tolerance", (bool,), where, source,
                        "true or false"))


def _planner_record(obj, where, source):
    planner = _planners_field(obj, "planner", (str,), where, source, "a string")
    scenario = _planners_field(obj, "scenario", (str,), where, source, "a string")
    scene = _planners_field(obj, "scene", (str,), where, source, "a string") \
        if isinstance(obj, dict) and "scene" in obj else ""
    if "off_plan_cost" in obj:
        _planners_field(obj, "off_plan_cost", (int, float), where, source, "a number")
    # The record's trials are its "runs" (docs/run-format.md).
    trials = _planners_field(obj, "runs", (list,), where, source, "a list of trials")
    return PlannerRecord(scene, scenario, planner_label({**obj, "planner": planner}), tuple(
        _planner_trial(t, f"{where}.runs[{i}]", source) for i, t in enumerate(trials)))


def planners_of(data, source="planners.json"):
    """A planners.json's value (as json.load gives it) as a PlannersFile, every key the
    statistics read checked: ValueError 'SOURCE: KEY PATH: what is wrong', one line."""
    if not isinstance(data, dict):
        raise ValueError(f"{source}: expected a JSON object at the top level")
    models = data.get("models")
    if not isinstance(models, list) or not models:
        raise ValueError(f'{source}: no "models" list')
    out = []
    for m, model in enumerate(models):
        where = f"models[{m}]"
        records = _planners_field(model, "runs", (list,), where, source, "a list of records")
        run_dir = model.get("run_dir", f"model {m}")
        out.append(PlannerModel(str(run_dir), tuple(
            _planner_record(r, f"{where}.runs[{i}]", source) for i, r in enumerate(records)),
            str(source)))
    return PlannersFile(str(source), tuple(out), data)


def read_planners_json(path):
    """The value of the planners.json at `path` as json.load gives it, or ValueError naming
    the file: unreadable, or not JSON (a truncated file). None of its keys is checked, so a
    file older than a key the statistics read (a trial's "distance") still reads: a reader
    of its pooled records (plot_planners.py) needs no more."""
    path = os.fspath(path)
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        raise ValueError(f"{path}: not valid JSON (line {e.lineno} column {e.colno}: "
                         f"{e.msg})") from None
    except (OSError, UnicodeDecodeError) as e:
        raise ValueError(f"{path}: cannot read ({getattr(e, 'strerror', None) or e})") from None


def read_planners(path):
    """The planners.json at `path` (what `curious compare-planners` writes) as a
    PlannersFile, or ValueError naming the file and what is wrong: unreadable, not JSON
    (a truncated file), a key missing or of the wrong type."""
    return planners_of(read_planners_json(path), os.fspath(path))


def _check_measure(measure):
    if measure not in MEASURES:
        raise ValueError(f"measure: expected one of {', '.join(MEASURES)}, not {measure!r}")


def comparison_keys(comparison):
    """The (scene, scenario, planner label) of every record of the first model of a
    PlannersFile, in order."""
    keys = []
    for record in comparison.models[0].records:
        key = (record.scene, record.scenario, record.label)
        if key not in keys:
            keys.append(key)
    return keys


@dataclasses.dataclass(frozen=True)
class PlannerPairs:
    """Two planners of one scenario on the same pairs, per model and pooled over models.
    unpaired: trials left out because the two ran them from different starts (a start one
    could not reach was redrawn); repeats: trials left out because their (start, goal) pair
    was already counted in the model."""
    scenario: str
    first: str
    second: str
    measure: str
    per_model: tuple
    pooled: McNemar
    unpaired: int
    repeats: int


def planner_pairs(comparison, first, second, scenario, measure="reached"):
    """McNemar's exact test of planner `first` against `second` (labels, as planner_label)
    on `measure` ("reached": the goal state; "reached_within_tolerance"), per model and
    pooled (mcnemar_pooled). Within a model, trial t of the two planners is a pair when both
    started from the same state; each (start, goal) pair counts once per model, by its first
    trial, since a pair drawn twice is not a new query."""
    _check_measure(measure)
    per_model, unpaired, repeats = [], 0, 0
    for model in comparison.models:
        a = {run.pair: run for run in model.record(scenario, first).trials}
        b = {run.pair: run for run in model.record(scenario, second).trials}
        seen = set()
        counts = {(True, True): 0, (True, False): 0, (False, True): 0, (False, False): 0}
        for t in sorted(set(a) | set(b)):
            if t not in a or t not in b or a[t].start != b[t].start:
                unpaired += 1
                continue
            query = (a[t].start, a[t].goal)
            if query in seen:
                repeats += 1
                continue
            seen.add(query)
            counts[(getattr(a[t], measure), getattr(b[t], measure))] += 1
        per_model.append(mcnemar_exact(counts[(True, False)], counts[(False, True)],
                                       counts[(True, True)], counts[(False, False)]))
    return PlannerPairs(scenario, first, second, measure, tuple(per_model),
                        mcnemar_pooled(per_model), unpaired, repeats)


def versus_direct(comparison, measure="reached"):
    """planner_pairs of every planner against the direct move, per scenario, in the order of
    comparison_keys; empty when the comparison has no direct move."""
    keys = comparison_keys(comparison)
    out = []
    for _, scenario, label in keys:
        if label != "direct" and any(s == scenario and p == "direct" for _, s, p in keys):
            out.append(planner_pairs(comparison, label, "direct", scenario, measure))
    return out


def success_by_distance(comparison, scenario, planner, measure="reached"):
    """Per query distance, the share of trials of `planner` (a label) in `scenario` that
    reached: {"models": [{distance: (successes, trials)} per model], "pooled": {distance:
    BinomialInterval over every model's trials}}. Trials whose pair has no path (distance
    null) are left out."""
    _check_measure(measure)
    per_model, pooled = [], {}
    for model in comparison.models:
        bins = {}
        for run in model.record(scenario, planner).trials:
            if run.distance is None:
                continue
            hit, n = bins.get(run.distance, (0, 0))
            bins[run.distance] = (hit + getattr(run, measure), n + 1)
        per_model.append(dict(sorted(bins.items())))
        for d, (hit, n) in bins.items():
            total = pooled.get(d, (0, 0))
            pooled[d] = (total[0] + hit, total[1] + n)
    return {"models": per_model,
            "pooled": {d: wilson_interval(*pooled[d]) for d in sorted(pooled)}}


# ------------------------------------------------------------------ figures

def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


COLOURS = ("#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#56B4E9", "#F0E442",
           "#000000")
SEED_ALPHA = 0.25


def coverage_curves(run_dirs, *, by=("explorer",), agent=None, of="state_actions"):
    """Per condition, per seed, the coverage curve of a run's summary: (transitions, share)
    with share the fraction of state-actions tried (of="state_actions") or of states
    visited (of="states"). agent: the agent's name in a run of several (summary's
    agents.NAME), None for a run of one."""
    if of not in ("state_actions", "states"):
        raise ValueError(f"of: expected 'state_actions' or 'states', not {of!r}")
    column, total = ((2, "state_actions_total") if of == "state_actions"
                     else (1, "states_total"))
    section = "" if agent is None else f"agents.{agent}."

    def curve(summary):
        rows = key_path(summary, section + "coverage")
        n = key_path(summary, section + total)
        if not isinstance(rows, list) or not rows or not _is_number(n) or n <= 0:
            raise TypeError("coverage rows or their total")
        a = np.asarray(rows, dtype=float)
        return a[:, 0], a[:, column] / float(n)

    if isinstance(by, str):
        by = (by,)
    out = {}
    for run_dir in run_dirs:
        summary = read_summary(run_dir)
        where = os.path.join(os.fspath(run_dir), "summary.json")
        try:
            x, y = curve(summary)
        except KeyError as e:
            raise ValueError(f"{where}: no '{e.args[0]}'"
                             + ("" if agent else " (a run of several agents: name one)")) from None
        except (TypeError, ValueError, IndexError):
            raise ValueError(f"{where}: '{section}coverage' is not [transition, states, "
                             "state-actions] rows with a positive total") from None
        condition = Condition(tuple((k, _condition_value(key_path(summary, k, None)))
                                    for k in by))
        out.setdefault(condition, {})[key_path(summary, "seed", None)] = (x, y)
    return out


def _held_curves(curves):
    """Every x any seed has, and each seed's y there, held at its last value after its end
    (a run that stopped early stays where it stopped); NaN before a seed's first x."""
    xs = np.unique(np.concatenate([x for x, _ in curves]))
    ys = []
    for x, y in curves:
        idx = np.searchsorted(x, xs, side="right") - 1
        held = np.where(idx >= 0, y[np.clip(idx, 0, None)], np.nan)
        ys.append(held)
    return xs, np.vstack(ys)


def _median_curve(curves):
    """The median over seeds at every x any seed has, each seed's curve held at its last
    value after its end (a run that stopped early stays where it stopped)."""
    xs, ys = _held_curves(curves)
    return xs, np.nanmedian(ys, axis=0)


def _plot_curves(ax, curves, what):
    """curve_figure's lines on one axis: per condition each seed faint, the median bold."""
    for i, (condition, seeds) in enumerate(sorted(curves.items(), key=lambda c: str(c[0]))):
        colour = COLOURS[i % len(COLOURS)]
        label = condition.label if isinstance(condition, Condition) else str(condition)
        pairs = [(np.asarray(x, float), np.asarray(y, float)) for x, y in seeds.values()]
        if not pairs or any(len(x) == 0 or len(x) != len(y) for x, y in pairs):
            raise ValueError(f"{what}: {label}: empty or ragged curves")
        for x, y in pairs:
            ax.plot(x, y, color=colour, alpha=SEED_ALPHA, lw=0.8)
        mx, my = _median_curve(pairs)
        ax.plot(mx, my, color=colour, lw=2.4, label=f"{label} (median of {len(pairs)})")


def curve_figure(curves, path, *, xlabel="transitions", ylabel="share of state-actions tried",
                 title=None, size=(7.0, 4.2), dpi=100):
    """One line per seed, faint, and the median over seeds, bold, per condition: curves is
    {Condition or label: {seed: (x, y)}} (coverage_curves' shape). Writes a PNG of
    size * dpi pixels to path and returns path."""
    if not curves:
        raise ValueError("curve_figure: no curves")
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=size, dpi=dpi)
    try:
        _plot_curves(ax, curves, "curve_figure")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        if title:
            ax.set_title(title)
        ax.legend(loc="lower right", fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(path, dpi=dpi, facecolor="white")
    finally:
        plt.close(fig)
    return path


def strip_figure(table, path, *, ylabel=None, title=None, size=(6.0, 4.0), dpi=100):
    """A SeedTable as a strip plot: per condition each seed's value a faint dot (an inf
    value, censored, a faint triangle at the top) and the median a bold bar. Writes a PNG
    of size * dpi pixels to path and returns path."""
    plt = _pyplot()
    conditions = table.conditions()
    finite = [v for c in conditions for v in table.of(c) if math.isfinite(v)]
    top = (max(finite) if finite else 1.0)
    top = top + 0.08 * (abs(top) or 1.0)
    fig, ax = plt.subplots(figsize=size, dpi=dpi)
    try:
        for i, condition in enumerate(conditions):
            colour = COLOURS[i % len(COLOURS)]
            values = table.of(condition)
            # A fixed spread of the dots (not random), so the figure repeats.
            offsets = np.linspace(-0.15, 0.15, len(values)) if len(values) > 1 else [0.0]
            for dx, v in zip(offsets, values):
                if math.isfinite(v):
                    ax.scatter(i + dx, v, color=colour, alpha=0.45, s=22, zorder=3)
                else:
                    ax.scatter(i + dx, top, color=colour, alpha=0.45, s=30, marker="^",
                               zorder=3)
            m = spread(values).median
            ax.plot([i - 0.3, i + 0.3], [m if math.isfinite(m) else top] * 2, color=colour,
                    lw=3.0, zorder=4)
        ax.set_xticks(range(len(conditions)))
        ax.set_xticklabels([c.label for c in conditions], fontsize=8)
        ax.set_ylabel(ylabel or table.measure)
        ax.set_title(title or f"{table.measure}: seeds (dots) and median (bar)")
        ax.grid(axis="y", alpha=0.3)
        fig.tight_layout()
        fig.savefig(path, dpi=dpi, facecolor="white")
    finally:
        plt.close(fig)
    return path



# ------------------------------------------------------------------ unpaired tests, time courses
#
# Issue 30's ablation compares conditions run on different numbers of seeds (10 for the two
# it compares most, 5 for the others), so its test between two conditions is unpaired; and
# it asks whether interest comes and goes over a run, which these windowed shares and their
# statistics decide.

EXACT_PERMUTATIONS = 20_000  # at most this many splits: every one; more: RESAMPLES drawn
CYCLIC_CROSSINGS = 4  # two whole up-and-down courses or more
PERSISTENCE = 0.5  # lag-1 autocorrelation at least this: excursions outlast one window


def _finite(values, what):
    a = _finite_or_inf(values, what)
    if any(math.isinf(x) for x in a):
        raise ValueError(f"{what}: inf among them; a mean of censored values is undefined")
    return [float(x) for x in a]


@dataclasses.dataclass(frozen=True)
class PermutationTest:
    """Two-sided permutation test of mean(a) - mean(b), the groups unpaired.

    difference: the observed mean(a) - mean(b); p_value: the share of splits of the pooled
    values into groups of a's and b's sizes whose difference is at least as far from 0;
    method: "exact" (every split) or "monte-carlo" (`permutations` random splits from a
    generator seeded with rng_seed, p = (hits + 1) / (permutations + 1))."""
    difference: float
    p_value: float
    method: str
    permutations: int
    rng_seed: object  # None for "exact"


def permutation_test(a, b, *, resamples=RESAMPLES, seed=RNG_SEED):
    """Permutation test of two unpaired groups of finite values (see PermutationTest)."""
    _check_boot(resamples, LEVEL)
    a, b = _finite(a, "first group"), _finite(b, "second group")
    pooled = np.asarray(a + b)
    n, total = len(a), len(a) + len(b)
    observed = statistics.mean(a) - statistics.mean(b)
    # A split whose difference equals the observed one up to rounding counts as as far.
    tolerance = 1e-9 * max(1.0, float(np.abs(pooled).max()))
    splits = math.comb(total, n)
    if splits <= EXACT_PERMUTATIONS:
        import itertools
        picks = np.array(list(itertools.combinations(range(total), n)), dtype=int)
        chosen = np.zeros((splits, total), dtype=bool)
        np.put_along_axis(chosen, picks, True, axis=1)
    else:
        rng = np.random.default_rng(seed)
        order = np.argsort(rng.random((resamples, total)), axis=1)
        chosen = np.zeros((resamples, total), dtype=bool)
        np.put_along_axis(chosen, order[:, :n], True, axis=1)
    sums = chosen @ pooled
    differences = sums / n - (pooled.sum() - sums) / (total - n)
    hits = int((np.abs(differences) >= abs(observed) - tolerance).sum())
    if splits <= EXACT_PERMUTATIONS:
        return PermutationTest(observed, hits / splits, "exact", splits, None)
    return PermutationTest(observed, (hits + 1) / (resamples + 1), "monte-carlo", resamples, seed)


def window_shares(flags, window=500):
    """The share of flagged transitions in each whole window of `window` consecutive ones,
    in order (a last, partial window is left out). flags: one truth value per transition."""
    if isinstance(window, bool) or not isinstance(window, numbers.Integral) or window < 1:
        raise ValueError(f"window: {window!r} is not a positive integer")
    a = np.asarray(list(flags))
    if a.ndim != 1 or (a.size and not np.isin(a, (0, 1)).all()):
        raise ValueError("flags: expected one truth value (0 or 1) per transition")
    whole = len(a) // window
    return a[:whole * window].astype(float).reshape(whole, window).mean(axis=1).tolist()


@dataclasses.dataclass(frozen=True)
class Band:
    """Per window, over seeds: the median and the 25th and 75th percentiles; `seeds` the
    number of series."""
    median: tuple
    q25: tuple
    q75: tuple
    seeds: int


def band(series):
    """The median and IQR band of several seeds' series of one length, window by window."""
    series = [list(s) for s in series]
    if not series:
        raise ValueError("band: no series")
    lengths = sorted({len(s) for s in series})
    if len(lengths) != 1 or lengths[0] == 0:
        raise ValueError(f"band: series of lengths {', '.join(map(str, lengths))}: expected one "
                         "non-zero length")
    columns = list(zip(*series))
    return Band(tuple(percentile(c, 0.5) for c in columns),
                tuple(percentile(c, 0.25) for c in columns),
                tuple(percentile(c, 0.75) for c in columns), len(series))


def autocorrelation(series, lag=1):
    """The sample autocorrelation of series at `lag`: sum over t of (x_t - m)(x_t+lag - m),
    over sum of (x_t - m)^2, m the mean; NaN for a constant series (it has no course)."""
    x = np.asarray(_finite(series, "series"))
    if isinstance(lag, bool) or not isinstance(lag, numbers.Integral) or not 0 < lag < len(x):
        raise ValueError(f"lag: {lag!r} is not in [1, {len(x) - 1}]")
    d = x - x.mean()
    denominator = float((d * d).sum())
    if denominator == 0.0:
        return math.nan
    return float((d[:-lag] * d[lag:]).sum()) / denominator


def quartile_crossings(series):
    """Up-and-down crossings of the series' median, with its interquartile band as
    hysteresis: the times it passes from at or below its own 25th percentile to at or above
    its 75th, or back. A step crosses once, a sine twice a period; 0 when the quartiles
    coincide (a series flat but for a quarter of it)."""
    x = _finite(series, "series")
    low, high = percentile(x, 0.25), percentile(x, 0.75)
    if high <= low:
        return 0
    side, crossings = None, 0
    for v in x:
        now = "low" if v <= low else "high" if v >= high else None
        if now is None:
            continue
        if side is not None and now != side:
            crossings += 1
        side = now
    return crossings


@dataclasses.dataclass(frozen=True)
class Course:
    """How a windowed share goes over a run.

    crossings: quartile_crossings; lag1: autocorrelation at lag 1; verdict: "cyclic" (at
    least CYCLIC_CROSSINGS crossings, each excursion lasting: lag1 >= PERSISTENCE), "rise and
    fall" (2 or 3), "rise-and-stay" (at most 1), or "no lasting course" (lag1 below
    PERSISTENCE, or a constant series: window-to-window noise, as a random explorer's share
    should read)."""
    crossings: int
    lag1: float
    verdict: str


def interest_course(series):
    """The statistic that decides "cyclic or rise-and-stay" (see Course), for one series."""
    crossings, lag1 = quartile_crossings(series), autocorrelation(series, 1)
    if not lag1 >= PERSISTENCE:  # NaN too
        verdict = "no lasting course"
    elif crossings >= CYCLIC_CROSSINGS:
        verdict = "cyclic"
    elif crossings >= 2:
        verdict = "rise and fall"
    else:
        verdict = "rise-and-stay"
    return Course(crossings, lag1, verdict)
# ------------------------------------------------------------------ missing information
# Issue 29: how well a run's model is learned, from `curious missing-information`'s CSV
# (docs/run-format.md) of each run of a study. Kept apart from the blocks above.

MISSING_INFORMATION_COLUMNS = ("transition", "total", "untried", "deterministic", "varying")


def read_missing_information(run_dir, file="missing-information.csv"):
    """RUN_DIR/FILE, a `curious missing-information` CSV, as {column: numpy array} for
    MISSING_INFORMATION_COLUMNS (nats; transition an int array, rising from 0). Every value
    must be finite: RunFileError naming the file and what is wrong."""
    run_dir = os.fspath(run_dir)
    path = os.path.join(run_dir, file)
    if not os.path.isfile(path):
        raise RunFileError(run_dir, file, "missing (the study's missing-information step)")
    try:
        with open(path, encoding="utf-8") as f:
            header = f.readline().strip().split(",")
            rows = [line.strip().split(",") for line in f if line.strip()]
    except (OSError, UnicodeDecodeError) as e:
        raise RunFileError(run_dir, file,
                           f"cannot read ({getattr(e, 'strerror', None) or e})") from None
    index = {}
    for column in MISSING_INFORMATION_COLUMNS:
        if column not in header:
            raise RunFileError(run_dir, file, f"no column '{column}' (header: {','.join(header)})")
        index[column] = header.index(column)
    if not rows:
        raise RunFileError(run_dir, file, "no rows")
    out = {}
    for column, i in index.items():
        try:
            values = [float(r[i]) for r in rows]
        except (ValueError, IndexError):
            raise RunFileError(run_dir, file, f"a row whose '{column}' is not a number") from None
        a = np.asarray(values, dtype=float)
        if not np.all(np.isfinite(a)):
            raise RunFileError(run_dir, file, f"a '{column}' that is not finite")
        out[column] = a
    t = out["transition"]
    if t[0] != 0 or np.any(np.diff(t) <= 0) or np.any(t != np.round(t)):
        raise RunFileError(run_dir, file, "transitions must be whole numbers rising from 0")
    out["transition"] = t.astype(int)
    return out


def robot_seconds_at(run_dir, transitions, file="transitions.csv"):
    """Robot time (s, from the run's start) at the end of each of `transitions` (counts of
    transitions done; 0 is the start, 0 s), from RUN_DIR/FILE's start_robot_s and
    duration_s. A count beyond the file's rows is RunFileError."""
    run_dir = os.fspath(run_dir)
    path = os.path.join(run_dir, file)
    if not os.path.isfile(path):
        raise RunFileError(run_dir, file, "missing")
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
        try:
            start, duration = header.index("start_robot_s"), header.index("duration_s")
        except ValueError:
            raise RunFileError(run_dir, file, "no start_robot_s or duration_s column") from None
        try:
            ends = [float(r[start]) + float(r[duration])
                    for r in (line.strip().split(",") for line in f if line.strip())]
        except (ValueError, IndexError):
            raise RunFileError(run_dir, file, "a row that is not numbers") from None
    ends = np.concatenate([[0.0], np.asarray(ends, dtype=float)])
    counts = np.asarray(transitions, dtype=int)
    if len(counts) and (counts.min() < 0 or counts.max() >= len(ends)):
        raise RunFileError(run_dir, file, f"{len(ends) - 1} transitions, fewer than "
                                          f"{int(counts.max())}")
    return ends[counts]


def level_reached(x, y, share):
    """The first x at which y has fallen to `share` (0 < share < 1) of y[0] or below;
    math.inf when it never does (a censored value, ranked above every finite one)."""
    if not 0 < share < 1:
        raise ValueError(f"share: {share!r} is not in (0, 1)")
    y = np.asarray(y, dtype=float)
    if len(y) == 0 or len(y) != len(x):
        raise ValueError("level_reached: empty or ragged curve")
    below = np.nonzero(y <= share * y[0])[0]
    return float(x[below[0]]) if len(below) else math.inf


def curve_band(curves):
    """Per x of any seed, the median and quartiles over seeds of {seed: (x, y)} curves,
    each held at its last value after its end: (x, q25, median, q75) arrays."""
    pairs = [(np.asarray(x, float), np.asarray(y, float)) for x, y in curves.values()]
    if not pairs or any(len(x) == 0 or len(x) != len(y) for x, y in pairs):
        raise ValueError("curve_band: empty or ragged curves")
    xs, ys = _held_curves(pairs)
    q25, median, q75 = np.nanpercentile(ys, [25, 50, 75], axis=0)
    return xs, q25, median, q75


def curve_panels_figure(panels, path, *, xlabel="transitions", ylabel="missing information (nats)",
                        title=None, logy=False, size_per_panel=(5.5, 4.2), dpi=100):
    """curve_figure's lines (seeds faint, the median bold, per condition) in one panel per
    key of `panels` ({panel label: {condition: {seed: (x, y)}}}), side by side, sharing
    the y axis. Writes a PNG to path and returns path."""
    if not panels:
        raise ValueError("curve_panels_figure: no panels")
    plt = _pyplot()
    labels = sorted(panels, key=str)
    fig, axes = plt.subplots(1, len(labels), squeeze=False, sharey=True, dpi=dpi,
                             figsize=(size_per_panel[0] * len(labels), size_per_panel[1]))
    try:
        for ax, label in zip(axes[0], labels):
            _plot_curves(ax, panels[label], "curve_panels_figure")
            ax.set_xlabel(xlabel)
            ax.set_title(str(label))
            if logy:
                ax.set_yscale("log")
            ax.legend(loc="upper right", fontsize=8)
            ax.grid(alpha=0.3, which="both")
        axes[0][0].set_ylabel(ylabel)
        if title:
            fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(path, dpi=dpi, facecolor="white")
    finally:
        plt.close(fig)
    return path
