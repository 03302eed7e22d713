#!/usr/bin/python3
"""Seed statistics of a study (studies/single-arm.yaml, table.yaml, humanoid.yaml, ...: their
`study` stats entry).

Usage:
    /usr/bin/python3 scripts/study_stats.py single-arm [--cap N] [--experiment NAME] [--json FILE] RUN_DIR...
    /usr/bin/python3 scripts/study_stats.py table [--json FILE] RUN_DIR...

Reads each RUN_DIR/summary.json (docs/run-format.md) and prints markdown tables; --json
writes the same numbers.  Runs are grouped by what makes them incomparable (tie rule and
imperfection, and for the table the schedule); within a group, per explorer.
Every summary must name the experiment given (default: single-arm or table); --experiment
names another one-agent spec's runs for single-arm statistics (MuJoCo's humanoid arm:
--experiment humanoid-arm).


single-arm: first full coverage (median, 25th-75th percentile, every seed; a run that
    never covered shows as ">N", N its transitions, and counts as larger than any
    covered run; min-max over seeds), robot time to first full coverage (from
    summary.json's robot_seconds when the run stopped there, else from its
    transitions.csv; median, min-max), the curious/least-tried ratio of medians, wall
    seconds per 1000 transitions, and the state graph's shape.
table: each arm's near-table share (near_table / that arm's transitions; median,
    quartiles, every seed), the curious-random difference of median shares, and wall
    seconds per run.

Intervals are percentile bootstraps: the seeds of each explorer are resampled with
replacement, separately, 10 000 times, from a fixed RNG seed so the numbers repeat.
Percentiles interpolate linearly between order statistics (numpy's default). The
statistics are curious.stats' (docs/python.md): the built package, PYTHONPATH's or the
source tree's build/python.
Bad input: one line on stderr, exit 2.
"""

import argparse
import json
import math
import os
import sys

from curious_import import import_curious

stats = import_curious("study_stats").stats

RESAMPLES = stats.RESAMPLES
RNG_SEED = stats.RNG_SEED
INF = math.inf
EXPLORER_ORDER = ("curious", "least-tried", "random")
ARMS = ("left_arm", "right_arm")
TABLE_AGENTS = ("torso", "left_arm", "right_arm")
UNDER_MINUTES = 15


class BadInput(Exception):
    pass


def fail(message):
    print(f"study_stats: {message}", file=sys.stderr)
    sys.exit(2)


# ------------------------------------------------------------------ reading

def field(obj, key, kinds, where):
    if key not in obj:
        raise BadInput(f"{where}: missing field '{key}'")
    value = obj[key]
    # bool is an int to Python, never a count here.
    if isinstance(value, bool) or not isinstance(value, kinds):
        raise BadInput(f"{where}: '{key}' must be {kinds_name(kinds)}")
    return value


def kinds_name(kinds):
    names = {int: "an integer", float: "a number", type(None): "null", dict: "an object",
             str: "a string"}
    return " or ".join(names[k] for k in (kinds if isinstance(kinds, tuple) else (kinds,)))


def load(run_dir, mode, experiment=None):
    experiment = experiment or mode
    where = f"{run_dir}: summary.json"
    if not os.path.isdir(run_dir):
        raise BadInput(f"{run_dir}: no such directory")
    try:
        s = stats.read_summary(run_dir)
    except stats.RunFileError as e:
        raise BadInput(f"{where}: {e.problem}")
    got = s.get("experiment", experiment)
    if got != experiment:
        raise BadInput(f"{where}: a {got} run, not {experiment}")
    if s.get("interrupted") is True:
        raise BadInput(f"{where}: the run was interrupted")
    run = {
        "dir": run_dir,
        "explorer": field(s, "explorer", str, where),
        "seed": field(s, "seed", int, where),
        "transitions": field(s, "transitions", int, where),
        "wall_seconds": field(s, "wall_seconds", (int, float), where),
        # Fields newer than some runs: such runs form a group of their own.
        "tie_rule": s.get("tie_rule", "?"),
        "imperfection": show_number(s.get("imperfection", "?")),
        "schedule": s.get("schedule", "?"),
    }
    if mode == "single-arm":
        run["first"] = field(s, "first_full_coverage", (int, type(None)), where)
        run["graphs"] = {"arm": s.get("graph")}
        run["until_covered"] = s.get("until_covered")
        run["robot_to_coverage"] = robot_time_to(run_dir, s, run["first"])
    else:
        agents = field(s, "agents", dict, where)
        # A mixed run (agents with explorers of their own, issue 30) is a condition of its
        # own, named for them: never grouped under the run's default explorer.
        own = {n: a.get("explorer") for n, a in agents.items() if isinstance(a, dict)}
        if own and all(isinstance(e, str) for e in own.values()):
            kinds = set(own.values())
            run["explorer"] = (kinds.pop() if len(kinds) == 1 else
                               "mixed (" + ", ".join(f"{n} {e}" for n, e in own.items()) + ")")
        run["shares"] = {}
        run["graphs"] = {}
        for name in TABLE_AGENTS:
            if name not in agents or not isinstance(agents[name], dict):
                if name == "torso":
                    continue
                raise BadInput(f"{where}: agents: missing agent '{name}'")
            run["graphs"][name] = agents[name].get("graph")
            if name in ARMS:
                aw = f"{where}: agents.{name}"
                near = field(agents[name], "near_table", int, aw)
                n = field(agents[name], "transitions", int, aw)
                if n <= 0:
                    raise BadInput(f"{aw}: no transitions")
                run["shares"][name] = near / n
    return run


def robot_time_to(run_dir, s, first):
    """Robot seconds at the end of transition `first`, or None when unknown: the run's own
    robot_seconds when it stopped there, else the end of that row of transitions.csv."""
    if first is None:
        return None
    robot = s.get("robot_seconds")
    if s.get("until_covered") is True and s.get("transitions") == first and \
            isinstance(robot, (int, float)) and not isinstance(robot, bool):
        return float(robot)
    try:
        with open(os.path.join(run_dir, "transitions.csv")) as f:
            header = f.readline().strip().split(",")
            i, start, duration = (header.index(k) for k in ("transition", "start_robot_s",
                                                            "duration_s"))
            for line in f:
                cells = line.strip().split(",")
                if int(cells[i]) == first:
                    return float(cells[start]) + float(cells[duration])
    except (OSError, ValueError, IndexError):
        pass
    return None


# ------------------------------------------------------------------ statistics

def summary_stats(values):
    st = stats.spread(values)
    return {"median": st.median, "q25": st.q25, "q75": st.q75}


def bootstrap(a, b, combine):
    """Percentile-bootstrap 95 % interval of median a / median b (combine "ratio") or
    median a - median b ("difference"), or None when some resample has no defined value
    (both medians beyond their caps)."""
    of = stats.bootstrap_ratio if combine == "ratio" else stats.bootstrap_difference
    interval = of(a, b, resamples=RESAMPLES, seed=RNG_SEED, level=0.95)
    return None if interval is None else [interval.low, interval.high]


# ------------------------------------------------------------------ formatting

def explorer_key(name):
    return (EXPLORER_ORDER.index(name) if name in EXPLORER_ORDER else len(EXPLORER_ORDER), name)


def group_runs(runs, keys):
    groups = {}
    for r in runs:
        groups.setdefault(tuple(str(r[k]) for k in keys), []).append(r)
    return dict(sorted(groups.items()))


def by_explorer(runs):
    out = {}
    for r in sorted(runs, key=lambda r: (explorer_key(r["explorer"]), r["seed"])):
        out.setdefault(r["explorer"], []).append(r)
    return out


def coverage_value(run):
    return INF if run["first"] is None else run["first"]


def show_count(x, bound):
    """A coverage count; beyond-the-cap shows as >bound."""
    if x == INF:
        return f">{bound}"
    return f"{x:g}" if x != int(x) else str(int(x))


def json_count(x, bound):
    return f">{bound}" if x == INF else x


def show_number(x):
    """1.0 as 1, so that groups read like the run directory names."""
    return f"{x:g}" if isinstance(x, (int, float)) and not isinstance(x, bool) else x


def join_names(names):
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]


def robot_cell(median, known, n):
    """Robot time to coverage in hours; '-' unless every seed covered and is known."""
    if median is None or not known:
        return "-"
    return f"{median / 3600:.2f} h ({min(known) / 3600:.2f}-{max(known) / 3600:.2f})" + (
        "" if len(known) == n else f", {n - len(known)} unknown")


def show_ratio(x):
    return "∞" if x == INF else f"{x:.3f}"


def pct(x):
    return f"{100 * x:.1f} %"


def value_range(values):
    values = [v for v in values if v is not None]
    if not values:
        return "-"
    lo, hi = min(values), max(values)
    return f"{lo:g}" if lo == hi else f"{lo:g}-{hi:g}"


def graph_rows(runs, agents):
    """Per explorer and agent, each graph field as the range over seeds."""
    rows = []
    for explorer, rs in by_explorer(runs).items():
        for agent in agents:
            graphs = [r["graphs"].get(agent) for r in rs]
            graphs = [g for g in graphs if isinstance(g, dict)]
            if not graphs:
                continue
            cells = {k: value_range([g.get(k) for g in graphs])
                     for k in ("in_degree_min", "in_degree_median", "in_degree_max",
                               "without_reverse")}
            rows.append({"explorer": explorer, "agent": agent, "runs": len(graphs), **cells})
    return rows


def print_table(header, rows):
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for row in rows:
        print("| " + " | ".join(str(c) for c in row) + " |")
    print()


BOOT_NOTE = ("95 % intervals: percentile bootstrap, " + f"{RESAMPLES:,d}".replace(",", " ") +
             " resamples of the seeds with replacement within each explorer, "
             f"RNG seed {RNG_SEED}.")


# ------------------------------------------------------------------ single arm

def single_arm(runs, cap, name="single-arm"):
    result = {"experiment": name, "cap": cap, "groups": []}
    print("## First full coverage, single arm\n" if name == "single-arm"
          else f"## First full coverage, {name}\n")
    cap_text = f"at most {cap}" if cap is not None else "up to their length"
    # Which explorers ran until covered, from the summaries (older ones do not say: the
    # study's defaults).
    until = {r["explorer"]: (r["until_covered"] if isinstance(r["until_covered"], bool)
                             else r["explorer"] != "curious") for r in runs}
    covered = [e for e in sorted(until, key=explorer_key) if until[e]]
    fixed = [e for e in sorted(until, key=explorer_key) if not until[e]]
    parts = []
    if covered:
        parts.append(f"{join_names(covered)} run{'s' if len(covered) == 1 else ''} until "
                     f"covered ({cap_text} transitions)")
    if fixed:
        parts.append(f"{join_names(fixed)} run{'s' if len(fixed) == 1 else ''} a fixed length")
    text = "; ".join(parts)
    print(text[0].upper() + text[1:] + ". \">N\": not covered within the run's N "
          "transitions, ranked above every covered run.\n")
    groups = group_runs(runs, ("tie_rule", "imperfection"))
    rows, ratio_rows, graph_table = [], [], []
    for (ties, imp), group_runs_ in groups.items():
        g = {"tie_rule": ties, "imperfection": imp, "explorers": {}}
        medians = {}
        for explorer, rs in by_explorer(group_runs_).items():
            values = [coverage_value(r) for r in rs]
            bound = min((r["transitions"] for r in rs if r["first"] is None), default=None)
            st = summary_stats(values)
            medians[explorer] = (values, st["median"], bound)
            speed = [1000 * r["wall_seconds"] / r["transitions"] for r in rs if r["transitions"]]
            speed_median = stats.percentile(speed, 0.5) if speed else None
            robot = [r["robot_to_coverage"] for r in rs]
            robot_known = [t for t in robot if t is not None]
            robot_median = (stats.percentile(robot_known, 0.5)
                            if robot_known and len(robot_known) == len(rs) else None)
            g["explorers"][explorer] = {
                "seeds": [r["seed"] for r in rs],
                "first_full_coverage": [json_count(v, r["transitions"]) for v, r in zip(values, rs)],
                **{k: json_count(v, bound) for k, v in st.items()},
                "min": json_count(min(values), bound),
                "max": json_count(max(values), bound),
                "wall_seconds_per_1000": speed_median,
                "robot_seconds_to_coverage": robot,
                "robot_seconds_to_coverage_median": robot_median,
                "runs": [r["dir"] for r in rs],
            }
            rows.append([explorer, ties, imp, len(rs), show_count(st["median"], bound),
                         f"{show_count(st['q25'], bound)} to {show_count(st['q75'], bound)}",
                         ", ".join(f"{r['seed']}: {show_count(v, r['transitions'])}"
                                   for v, r in zip(values, rs)),
                         "-" if speed_median is None else f"{speed_median:.1f}",
                         f"{show_count(min(values), bound)} to {show_count(max(values), bound)}",
                         robot_cell(robot_median, robot_known, len(rs))])
        if "curious" in medians and "least-tried" in medians:
            (cv, cm, cb), (lv, lm, lb) = medians["curious"], medians["least-tried"]
            ratio = None if INF in (cm, lm) else cm / lm
            interval = bootstrap(cv, lv, "ratio") if ratio is not None else None
            g["ratio_curious_least_tried"] = {"median_ratio": ratio, "interval95": interval}
            ratio_rows.append([ties, imp, show_count(cm, cb), show_count(lm, lb),
                               "n/a (a median is beyond the cap)" if ratio is None
                               else show_ratio(ratio),
                               "n/a" if interval is None
                               else f"{show_ratio(interval[0])} to {show_ratio(interval[1])}"])
        g["graph"] = graph_rows(group_runs_, ("arm",))
        for row in g["graph"]:
            graph_table.append([row["explorer"], ties, imp, row["runs"], row["in_degree_min"],
                                row["in_degree_median"], row["in_degree_max"],
                                row["without_reverse"]])
        result["groups"].append(g)

    print_table(["explorer", "ties", "imperfection", "seeds", "median", "25-75 %",
                 "every seed (seed: first full coverage)", "wall s per 1000 transitions",
                 "min to max", "robot time to coverage: median (min-max)"], rows)
    if ratio_rows:
        print("## Curious / least-tried, ratio of median first full coverage\n")
        print(BOOT_NOTE + "\n")
        print_table(["ties", "imperfection", "curious median", "least-tried median",
                     "ratio", "95 % interval"], ratio_rows)
    if graph_table:
        print("## State graph (range over seeds)\n")
        print_table(["explorer", "ties", "imperfection", "runs", "in-degree min",
                     "in-degree median", "in-degree max", "without reverse"], graph_table)
    return result


# ------------------------------------------------------------------ table

def table(runs):
    result = {"experiment": "table", "groups": []}
    groups = group_runs(runs, ("schedule", "tie_rule", "imperfection"))
    share_rows, diff_rows, wall_rows, graph_table = [], [], [], []
    for (schedule, ties, imp), group_runs_ in groups.items():
        g = {"schedule": schedule, "tie_rule": ties, "imperfection": imp, "explorers": {}}
        shares = {}
        for explorer, rs in by_explorer(group_runs_).items():
            e = {"seeds": [r["seed"] for r in rs], "runs": [r["dir"] for r in rs]}
            for arm in ARMS:
                values = [r["shares"][arm] for r in rs]
                st = summary_stats(values)
                shares[(explorer, arm)] = (values, st["median"])
                e[arm] = {"near_table_share": values, **st}
                share_rows.append([explorer, schedule, ties, imp, arm.replace("_", " "),
                                   len(rs), pct(st["median"]),
                                   f"{pct(st['q25'])} to {pct(st['q75'])}",
                                   ", ".join(f"{r['seed']}: {pct(v)}"
                                             for v, r in zip(values, rs))])
            walls = [r["wall_seconds"] for r in rs]
            e["wall_seconds"] = {"median": stats.percentile(walls, 0.5), "max": max(walls)}
            wall_rows.append([explorer, schedule, ties, imp, len(rs),
                              f"{stats.percentile(walls, 0.5):.0f}", f"{max(walls):.0f}"])
            g["explorers"][explorer] = e
        g["difference_curious_random"] = {}
        for arm in ARMS:
            if ("curious", arm) in shares and ("random", arm) in shares:
                (cv, cm), (rv, rm) = shares[("curious", arm)], shares[("random", arm)]
                interval = bootstrap(cv, rv, "difference")
                g["difference_curious_random"][arm] = {"median_difference": cm - rm,
                                                       "interval95": interval}
                diff_rows.append([schedule, ties, imp, arm.replace("_", " "), pct(cm), pct(rm),
                                  f"{100 * (cm - rm):+.1f}",
                                  f"{100 * interval[0]:+.1f} to {100 * interval[1]:+.1f}"])
        g["graph"] = graph_rows(group_runs_, TABLE_AGENTS)
        for row in g["graph"]:
            graph_table.append([row["explorer"], schedule, ties, imp, row["agent"],
                                row["runs"], row["in_degree_min"], row["in_degree_median"],
                                row["in_degree_max"], row["without_reverse"]])
        result["groups"].append(g)

    print("## Near-table share per arm, table experiment\n")
    print("Share of an arm's transitions in which its hand came within 2 cm of the table.\n")
    print_table(["explorer", "schedule", "ties", "imperfection", "arm", "seeds", "median",
                 "25-75 %", "every seed"], share_rows)
    if diff_rows:
        print("## Curious - random, difference of median near-table shares\n")
        print(BOOT_NOTE + "\n")
        print_table(["schedule", "ties", "imperfection", "arm", "curious", "random",
                     "difference (points)", "95 % interval (points)"], diff_rows)
    print("## Wall time per run\n")
    print_table(["explorer", "schedule", "ties", "imperfection", "runs", "median s",
                 "max s"], wall_rows)
    slowest = max(runs, key=lambda r: r["wall_seconds"])
    under = slowest["wall_seconds"] < 60 * UNDER_MINUTES
    result["slowest_run"] = {"dir": slowest["dir"], "wall_seconds": slowest["wall_seconds"],
                             f"under_{UNDER_MINUTES}_minutes": under}
    print(f"Slowest run: {slowest['wall_seconds']:.0f} s ({os.path.basename(slowest['dir'])}); "
          f"every run under {UNDER_MINUTES} minutes: {'yes' if under else 'NO'}.\n")
    if graph_table:
        print("## State graphs (range over seeds)\n")
        print_table(["explorer", "schedule", "ties", "imperfection", "agent", "runs",
                     "in-degree min", "in-degree median", "in-degree max", "without reverse"],
                    graph_table)
    return result


# ------------------------------------------------------------------ main

class Parser(argparse.ArgumentParser):
    def error(self, message):
        fail(message)


def main():
    p = Parser(description="Seed statistics of a study.")
    p.add_argument("experiment", choices=("single-arm", "table"))
    p.add_argument("runs", nargs="+", metavar="RUN_DIR")
    p.add_argument("--cap", type=int, help="the until-covered cap, for the table's note")
    p.add_argument("--json", help="also write the numbers to this file")
    p.add_argument("--experiment", dest="name", metavar="NAME",
                   help="the experiment name the summaries carry (default: the mode's)")
    args = p.parse_args()
    if args.cap is not None and args.experiment != "single-arm":
        fail("--cap is for single-arm studies")
    if args.cap is not None and args.cap <= 0:
        fail("--cap must be positive")
    if args.json and not os.path.isdir(os.path.dirname(os.path.abspath(args.json))):
        fail(f"{args.json}: parent directory does not exist")
    try:
        name = args.name or args.experiment
        runs = [load(d.rstrip("/") or "/", args.experiment, name) for d in args.runs]
    except BadInput as e:
        fail(str(e))
    seen = {}
    for r in runs:
        key = (r["explorer"], r["seed"], r["tie_rule"], r["imperfection"], r["schedule"])
        if key in seen:
            fail(f"{r['dir']}: the same run as {seen[key]}")
        seen[key] = r["dir"]

    result = single_arm(runs, args.cap, name) if args.experiment == "single-arm" else table(runs)
    result["bootstrap"] = {"method": "percentile", "resamples": RESAMPLES,
                           "rng_seed": RNG_SEED, "level": 0.95}
    if args.json:
        with open(args.json, "w") as f:
            # JSON has no infinity; an interval end beyond every cap is written "inf".
            json.dump(replace_inf(result), f, indent=1, allow_nan=False)
            f.write("\n")


def replace_inf(x):
    if isinstance(x, float) and math.isinf(x):
        return "inf"
    if isinstance(x, dict):
        return {k: replace_inf(v) for k, v in x.items()}
    if isinstance(x, list):
        return [replace_inf(v) for v in x]
    return x


if __name__ == "__main__":
    main()
