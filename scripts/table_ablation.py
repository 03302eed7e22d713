#!/usr/bin/python3
"""The table ablation's statistics (studies/table-ablation.yaml, issue 30): whose curiosity
brings the hands to the table, and does the interest come and go?

Usage:
    /usr/bin/python3 scripts/table_ablation.py [--json FILE] [--markdown FILE]
        [--figure FILE] [--window N] [--baseline LABEL] RUN_DIR...

Each RUN_DIR is a finished run of the table experiment (several agents, two arms that
count `near_table`). A run's condition is what its agents explored with, read from its
summary.json (`agents.NAME.explorer`; runs made before agents had their own: the run's
`explorer`): "all curious", "all random", "torso curious, arms random", ... The baseline
(default "all random") is the condition every other is compared with.

Per condition, for each arm and for both arms together:
  - the near-table share: near_table / transitions (both arms: their sums), every seed's,
    the median and quartiles, the difference of medians from the baseline with its
    bootstrap interval, and a permutation test of the difference of means against the
    baseline and between every two conditions (curious.stats; the conditions have
    different seeds, so the tests are unpaired);
  - the time course, in windows of N (500) transitions: the near-table share and the share
    of transitions whose goal is a constrained state (its sample breaks one of the reactive
    layer's rules, the arms' cable rules: curious.broken_rules), the median and IQR band
    over seeds window by window, and each seed's course: its quartile crossings, lag-1
    autocorrelation and verdict ("cyclic", "rise and fall", "rise-and-stay", "no lasting
    course": curious.stats.interest_course), the baseline's being the null.

The per-transition near-table events are the differences of the summary's
`near_table_curve` ([transition, count] after each transition); the goals are those of
transitions_ARM.csv. Prints markdown tables; --json writes every number, --markdown the
tables, --figure the time courses (PNG).
Bad input: one line on stderr, exit 2.
"""

import argparse
import csv
import math
import os
import sys

from curious_import import import_curious, write_outputs

curious = import_curious("table_ablation")
stats = curious.stats

ARMS = ("left_arm", "right_arm")
EVENT = "near_table"
BOTH = "both"
MEASURES = ("near_table", "constrained")


class BadInput(Exception):
    pass


# ------------------------------------------------------------------ reading a run

def condition_of(summary, where):
    """What the run's agents explored with, as a label."""
    agents = summary.get("agents")
    if not isinstance(agents, dict) or not agents:
        raise BadInput(f"{where}: no 'agents': not a run of several agents")
    default = summary.get("explorer")
    explorers = {}
    for name, section in agents.items():
        explorer = section.get("explorer", default) if isinstance(section, dict) else None
        if not isinstance(explorer, str):
            raise BadInput(f"{where}: agents.{name} names no explorer")
        explorers[name] = explorer
    kinds = set(explorers.values())
    if len(kinds) == 1:
        return f"all {kinds.pop()}"
    arms = {explorers.get(a) for a in ARMS}
    others = [n for n in explorers if n not in ARMS]
    if len(arms) == 1 and None not in arms:
        return ", ".join([f"{n} {explorers[n]}" for n in others] + [f"arms {arms.pop()}"])
    return ", ".join(f"{n} {e}" for n, e in explorers.items())


def event_flags(curve, transitions, where):
    """One truth value per transition: whether the event happened during it."""
    if not isinstance(curve, list) or len(curve) != transitions:
        raise BadInput(f"{where}: expected one [transition, count] row per transition")
    flags, before = [], 0
    for i, row in enumerate(curve, start=1):
        if not (isinstance(row, list) and len(row) == 2 and row[0] == i
                and isinstance(row[1], int) and row[1] - before in (0, 1)):
            raise BadInput(f"{where}: row {i} is not [{i}, count] with a count that grows by "
                           "0 or 1")
        flags.append(row[1] - before)
        before = row[1]
    return flags


def goals_of(run_dir, arm):
    path = os.path.join(run_dir, f"transitions_{arm}.csv")
    try:
        with open(path, newline="", encoding="utf-8") as f:
            return [int(row["goal"]) for row in csv.DictReader(f)]
    except FileNotFoundError:
        raise BadInput(f"{path}: missing") from None
    except (KeyError, ValueError, TypeError):
        raise BadInput(f"{path}: not a transitions file with a goal column") from None


def constrained_states(run_dir, arm):
    """The states of the arm whose samples break a rule, by the reactive layer's margins."""
    return {s for s, rules in enumerate(curious.broken_rules(run_dir, arm)) if rules}


def read_run(run_dir):
    """A run's seed, condition and, per arm, its counts and per-transition flags."""
    try:
        summary = stats.read_summary(run_dir)
    except (OSError, ValueError) as e:
        raise BadInput(str(e)) from None
    where = os.path.join(run_dir, "summary.json")
    if summary.get("interrupted") is not False:
        raise BadInput(f"{where}: the run did not finish (interrupted or unknown)")
    seed = summary.get("seed")
    if not isinstance(seed, int) or isinstance(seed, bool):
        raise BadInput(f"{where}: no whole-number seed")
    record = {"run": run_dir, "seed": seed, "condition": condition_of(summary, where),
              "arms": {}}
    for arm in ARMS:
        section = summary["agents"].get(arm)
        aw = f"{where}: agents.{arm}"
        if not isinstance(section, dict):
            raise BadInput(f"{aw}: missing")
        n, near = section.get("transitions"), section.get(EVENT)
        if not isinstance(n, int) or n < 1 or not isinstance(near, int):
            raise BadInput(f"{aw}: expected whole-number transitions and {EVENT}")
        near_flags = event_flags(section.get(f"{EVENT}_curve"), n, f"{aw}.{EVENT}_curve")
        if sum(near_flags) != near:
            raise BadInput(f"{aw}: {EVENT} is {near}, its curve says {sum(near_flags)}")
        goals = goals_of(run_dir, arm)
        if len(goals) != n:
            raise BadInput(f"{run_dir}/transitions_{arm}.csv: {len(goals)} rows, the summary "
                           f"says {n} transitions")
        try:
            constrained = constrained_states(run_dir, arm)
        except (OSError, ValueError, RuntimeError, curious.Error) as e:
            raise BadInput(f"{run_dir}: the constrained states of {arm}: "
                           f"{str(e).splitlines()[0]}") from None
        record["arms"][arm] = {
            "transitions": n, "near_table": near,
            "flags": {"near_table": near_flags,
                      "constrained": [int(g in constrained) for g in goals]},
            "constrained_states": sorted(constrained)}
    return record


# ------------------------------------------------------------------ the statistics

def by_condition(records):
    out = {}
    for r in records:
        seeds = out.setdefault(r["condition"], {})
        if r["seed"] in seeds:
            raise BadInput(f"{r['run']} and {seeds[r['seed']]['run']} are both seed {r['seed']} "
                           f"of '{r['condition']}'")
        seeds[r["seed"]] = r
    return out


def near_share(record, arm):
    arms = ARMS if arm == BOTH else (arm,)
    return (sum(record["arms"][a]["near_table"] for a in arms)
            / sum(record["arms"][a]["transitions"] for a in arms))


def window_series(record, arm, measure, window):
    """The arm's (both arms': the mean of the two, windows of equal length) windowed share."""
    arms = ARMS if arm == BOTH else (arm,)
    series = [stats.window_shares(record["arms"][a]["flags"][measure], window) for a in arms]
    n = min(len(s) for s in series)
    return [sum(s[i] for s in series) / len(series) for i in range(n)]


def _interval(iv):
    return None if iv is None else [iv.low, iv.high]


def _test(t):
    return {"difference": t.difference, "p_value": t.p_value, "method": t.method,
            "permutations": t.permutations}


def share_rows(groups, baseline):
    rows = []
    for condition, seeds in groups.items():
        for arm in ARMS + (BOTH,):
            values = [near_share(seeds[s], arm) for s in sorted(seeds)]
            sp = stats.spread(values)
            row = {"condition": condition, "arm": arm, "seeds": len(values),
                   "per_seed": {str(s): near_share(seeds[s], arm) for s in sorted(seeds)},
                   "median": sp.median, "q25": sp.q25, "q75": sp.q75}
            if baseline in groups and condition != baseline:
                base = [near_share(groups[baseline][s], arm) for s in sorted(groups[baseline])]
                row["difference_from_baseline"] = sp.median - stats.spread(base).median
                row["interval"] = _interval(stats.bootstrap_difference(values, base))
                row["test_against_baseline"] = _test(stats.permutation_test(values, base))
            rows.append(row)
    return rows


def pairwise_tests(groups):
    """Every two conditions' both-arm shares, a permutation test each."""
    names = sorted(groups)
    out = []
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            va = [near_share(groups[a][s], BOTH) for s in sorted(groups[a])]
            vb = [near_share(groups[b][s], BOTH) for s in sorted(groups[b])]
            out.append({"a": a, "b": b, **_test(stats.permutation_test(va, vb))})
    return out


def time_courses(groups, window):
    out = {}
    for condition, seeds in groups.items():
        for measure in MEASURES:
            for arm in ARMS + (BOTH,):
                series = {s: window_series(seeds[s], arm, measure, window) for s in sorted(seeds)}
                n = min(len(v) for v in series.values())
                if n < 2:
                    raise BadInput(f"'{condition}': runs of fewer than two windows of {window} "
                                   "transitions have no time course")
                trimmed = {s: v[:n] for s, v in series.items()}
                b = stats.band(trimmed.values())
                courses = {str(s): stats.interest_course(v) for s, v in trimmed.items()}
                verdicts = {}
                for c in courses.values():
                    verdicts[c.verdict] = verdicts.get(c.verdict, 0) + 1
                out.setdefault(condition, {}).setdefault(measure, {})[arm] = {
                    "window": window, "windows": n,
                    "median": list(b.median), "q25": list(b.q25), "q75": list(b.q75),
                    "courses": {s: {"crossings": c.crossings,
                                    "lag1": None if math.isnan(c.lag1) else c.lag1,
                                    "verdict": c.verdict} for s, c in courses.items()},
                    "median_crossings": stats.spread([c.crossings for c in courses.values()]).median,
                    "verdicts": verdicts}
    return out


def analyse(records, baseline="all random", window=500):
    if not records:
        raise BadInput("no runs")
    groups = by_condition(records)
    return {"baseline": baseline, "window": window,
            "conditions": {c: sorted(s) for c, s in sorted(groups.items())},
            "shares": share_rows(groups, baseline),
            "pairwise": pairwise_tests(groups),
            "time_course": time_courses(groups, window),
            "constrained_states": {c: {a: sorted({x for r in s.values()
                                                  for x in r["arms"][a]["constrained_states"]})
                                       for a in ARMS}
                                   for c, s in groups.items()}}


# ------------------------------------------------------------------ output

def pct(x):
    return "-" if x is None else f"{100 * x:.1f}"


def markdown(result):
    lines = [f"Near-table share (%), against {result['baseline']}; intervals: 95 % bootstrap of "
             "the difference of medians; p: permutation test of the difference of means.", "",
             "| condition | arm | seeds | median (IQR) | every seed | difference (interval) | p |",
             "|---|---|---|---|---|---|---|"]
    for r in result["shares"]:
        diff = "-"
        if "difference_from_baseline" in r:
            iv = r["interval"]
            diff = (f"{100 * r['difference_from_baseline']:+.1f}"
                    + (f" ({100 * iv[0]:+.1f} to {100 * iv[1]:+.1f})" if iv else ""))
        p = f"{r['test_against_baseline']['p_value']:.3g}" if "test_against_baseline" in r else "-"
        every = ", ".join(pct(v) for v in r["per_seed"].values())
        lines.append(f"| {r['condition']} | {r['arm']} | {r['seeds']} | {pct(r['median'])} "
                     f"({pct(r['q25'])}-{pct(r['q75'])}) | {every} | {diff} | {p} |")
    lines += ["", "Both arms, every two conditions: permutation test of the difference of means.",
              "", "| a | b | difference (points) | p |", "|---|---|---|---|"]
    for t in result["pairwise"]:
        lines.append(f"| {t['a']} | {t['b']} | {100 * t['difference']:+.1f} | {t['p_value']:.3g} |")
    lines += ["", f"Time course in windows of {result['window']} transitions, both arms: each "
              "seed's course (quartile crossings, lag-1 autocorrelation).", "",
              "| condition | measure | windows | median crossings | verdicts |",
              "|---|---|---|---|---|"]
    for condition, measures in result["time_course"].items():
        for measure, arms in measures.items():
            tc = arms[BOTH]
            verdicts = ", ".join(f"{v} {n}" for v, n in sorted(tc["verdicts"].items()))
            lines.append(f"| {condition} | {measure} | {tc['windows']} | "
                         f"{tc['median_crossings']:g} | {verdicts} |")
    return "\n".join(lines) + "\n"


# Colours that keep the conditions apart (Okabe-Ito): the two compared most, curious and
# random, in blue and black; the rest in colours far from both and from each other.
CONDITION_COLOURS = {"all curious": "#0072B2", "all random": "#000000",
                     "torso curious, arms random": "#E69F00",
                     "torso random, arms curious": "#56B4E9",
                     "all count-bonus": "#009E73", "all least-tried": "#CC79A7"}


def condition_colour(condition, i):
    return CONDITION_COLOURS.get(condition, stats.COLOURS[i % len(stats.COLOURS)])


def figure(result, path):
    plt = stats._pyplot()
    fig, axes = plt.subplots(2, 1, figsize=(10.5, 6.4), sharex=True)
    try:
        for row, (measure, title) in enumerate((("near_table", "near-table share"),
                                                ("constrained", "share into constrained goals"))):
            ax = axes[row]
            for i, (condition, measures) in enumerate(sorted(result["time_course"].items())):
                tc = measures[measure][BOTH]
                x = [(w + 0.5) * tc["window"] for w in range(tc["windows"])]
                colour = condition_colour(condition, i)
                ax.fill_between(x, tc["q25"], tc["q75"], color=colour, alpha=0.2, lw=0)
                seeds = len(tc["courses"])
                ax.plot(x, tc["median"], color=colour, lw=1.8, label=f"{condition} ({seeds})")
            ax.set_ylabel(f"{title}, both arms")
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
        axes[1].set_xlabel(f"transitions per agent (windows of {result['window']}; median and "
                           "IQR over seeds)")
        fig.tight_layout()
        fig.savefig(path, dpi=100, facecolor="white")
    finally:
        plt.close(fig)


def main(argv=None):
    p = argparse.ArgumentParser(prog="table_ablation", description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+")
    p.add_argument("--json")
    p.add_argument("--markdown")
    p.add_argument("--figure")
    p.add_argument("--window", type=int, default=500)
    p.add_argument("--baseline", default="all random")
    args = p.parse_args(argv)
    try:
        if args.window < 1:
            raise BadInput(f"--window: {args.window} is not a positive number of transitions")
        result = analyse([read_run(r) for r in args.runs], args.baseline, args.window)
    except BadInput as e:
        print(f"table_ablation: {e}", file=sys.stderr)
        return 2
    text = markdown(result)
    write_outputs(text, args.markdown, args.json, result)
    if args.figure:
        figure(result, args.figure)
    return 0


if __name__ == "__main__":
    sys.exit(main())
