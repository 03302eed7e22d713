#!/usr/bin/python3
"""How often an agent tried its "interesting" state-actions, against all of them: the check
behind the spikes of the paper's Figures 5 and 10.

    /usr/bin/python3 scripts/interest.py RUN_DIR [RUN_DIR ...] [--json FILE]
    /usr/bin/python3 scripts/interest.py --aggregate RUN_DIR [RUN_DIR ...] [--json FILE]

Per arm agent of each run (single-arm runs: the right arm; table runs: both arms):
- deflected: state-actions with a real try that did not end in the action's goal;
- surprising: state-actions with a real try that ended in a third state, neither the
  start nor the goal (their reward decays as the paper's Table 3, not Table 2);
- varying: state-actions whose real tries ended in two or more different states.
The pseudo-observations of the optimistic start (count 2 on the start state and on the
goal) are not counted. For each group: how many, their mean and median tries, and the
median percentile of their tries among all state-actions (the percentile of a state-action
is the share of all state-actions tried strictly less often). That is the table printed
first. Below it, per run and agent:
- spikes: the 5 most-tried state-actions (ties: lower index first) as "s->g (tries, kind)",
  states written as one lattice level digit per joint in the model's joint order (level 0
  = the lowest sample value of that joint, e.g. 0.25/0.5/0.75 -> 0/1/2), or as indices if
  the samples are not a lattice. kind is the most specific group the state-action is in:
  varying, else surprising, else deflected, else plain (varying and surprising ones are all
  deflected too);
- in-degree: the in-degree of a state g is the number of state-actions whose goal is g;
  its range, the in-degrees of the spikes' goals, and the correlation (Pearson and
  Spearman) between the tries of a state-action and 1 / in-degree of its goal. A state
  with few incoming actions is reached only through them, so a large positive correlation
  means the spikes are the entries of starved states;
- percentiles: median and range (min-max) of the percentiles of the deflected, surprising
  and varying state-actions.
Last, for table runs, the Pearson correlation of the two arms' tries per state-action
(the paper's Figure 10: "the distribution of selected state-actions for the right arm
and the left arm are very similar indeed"; both arms share one graph, which accounts
for part of it).

--aggregate prints, instead, one row per group of runs (explorer, tie_rule, imperfection
and schedule from summary.json; runs before those fields count as tie_rule "index",
imperfection 1; experiment and agent also kept apart) with the median over the group's
runs of: how many deflected / varying state-actions, their median percentile (over the
runs that have any), the correlation of tries with 1 / in-degree, and the most tries of
any state-action. --json FILE writes every number (per run and agent, and the groups with
--aggregate) to FILE.

Files are read by curious.stats (docs/python.md), model files by the program's own reader
(curious.TransitionModel.load: a format or version it does not read is refused); the built
package is PYTHONPATH's or the source tree's build/python.

Bad input (a missing directory, a missing or malformed summary.json or model file, a
missing field) prints one line `interest: <file>: <what>` on stderr and exits 2.
"""
import argparse
import bisect
import json
import math
import os
import pathlib
import statistics
import sys

from curious_import import import_curious

stats = import_curious("interest").stats

SPIKES = 5


class BadInput(Exception):
    pass


def real_outcomes(sa):
    real = {}
    for o in sa["outcomes"]:
        if o["state"] in (sa["state"], sa["goal"]):
            n = o["count"] - 2  # the optimistic start put 2 there
        else:
            n = o["count"] - 1  # a new bin is born with 1, then the observation adds 1
        if n > 0:
            real[o["state"]] = n
    return real


def percentiles_of(indices, tries):
    n = len(tries)
    ordered = sorted(tries)
    return [100.0 * bisect.bisect_left(ordered, tries[i]) / n for i in indices]


def describe(indices, tries):
    if not indices:
        return "0, -, -, -"
    mean = statistics.mean(tries[i] for i in indices)
    median = statistics.median(tries[i] for i in indices)
    percentile = statistics.median(percentiles_of(indices, tries))
    return f"{len(indices)}, {mean:.2f}, {median:g}, {percentile:.0f}"


# ----------------------------------------------------------------------------- reading

def is_int(v):
    return isinstance(v, int) and not isinstance(v, bool)


def is_num(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def read_json(path):
    try:
        return stats.read_json_object(path.parent, path.name)
    except stats.RunFileError as e:
        raise BadInput(str(e))


def field(obj, key, check, what, where):
    if not isinstance(obj, dict) or key not in obj:
        raise BadInput(f"{where}: missing field '{key}'")
    if not check(obj[key]):
        raise BadInput(f"{where}: field '{key}' must be {what}")
    return obj[key]


def int_list(v):
    return isinstance(v, list) and all(is_int(x) for x in v)


def agents_of(run, summary):
    where = run / "summary.json"
    if "agents" in summary:
        agents = field(summary, "agents", lambda v: isinstance(v, dict), "an object", where)
        for arm in ("left_arm", "right_arm"):
            ctx = f"{where}: agents.{arm}"
            tries = field(agents.get(arm), "tries", int_list, "an array of integers", ctx)
            yield arm, tries, run / f"model_{arm}.json"
    else:
        tries = field(summary, "tries", int_list, "an array of integers", where)
        yield summary.get("agent", "right_arm"), tries, run / "model.json"


def read_model(path, tries):
    """The model's samples and, in index order, its state-actions (state, action, goal,
    tries, outcomes as {state, count} with the optimistic start's counts), checked against
    the summary's tries."""
    try:
        model = stats.read_model(path.parent, path.name)
    except stats.RunFileError as e:
        raise BadInput(str(e))
    space = model.space
    entries = [{"state": st, "action": a, "goal": space.goal(st, a), "tries": model.tries(st, a),
                "outcomes": [{"state": o, "count": c} for o, c in model.outcomes(st, a)]}
               for st in range(space.num_states) for a in range(space.num_actions(st))]
    if len(entries) != len(tries):
        raise BadInput(f"{path}: {len(entries)} state_actions but summary.json has "
                       f"{len(tries)} tries")
    for i, e in enumerate(entries):
        if e["tries"] != tries[i]:
            raise BadInput(f"{path}: state_actions[{i}]: {e['tries']} tries but summary.json "
                           f"says {tries[i]}")
    return {"samples": space.samples.tolist(), "state_actions": entries}


# ----------------------------------------------------------------------------- numbers

def state_names(samples):
    """One level digit per joint if the samples are a lattice (<= 10 levels a joint), else
    the state indices."""
    dims = len(samples[0])
    levels = [sorted({x[d] for x in samples}) for d in range(dims)]
    names = ["".join(str(levels[d].index(x[d])) for d in range(dims)) for x in samples]
    if (max(len(v) for v in levels) <= 10 and len(set(names)) == len(samples)
            and math.prod(len(v) for v in levels) == len(samples)):
        return names
    return [str(s) for s in range(len(samples))]


def whole(value):
    """1.0 -> 1: the same imperfection written either way is one group."""
    if isinstance(value, float) and value.is_integer():
        return int(value)
    return value


def median_range(values):
    if not values:
        return {"median": None, "min": None, "max": None}
    s = stats.spread(values)
    return {"median": s.median, "min": s.min, "max": s.max}


def agent_explorer(summary, agent):
    """The agent's own explorer (a mixed run's, issue 30), else the run's."""
    section = summary.get("agents", {}).get(agent) if isinstance(summary.get("agents"), dict) \
        else None
    if isinstance(section, dict) and isinstance(section.get("explorer"), str):
        return section["explorer"]
    return summary.get("explorer")


def analyse(run, summary, agent, tries, model):
    entries = model["state_actions"]
    outcomes = [real_outcomes(sa) for sa in entries]
    deflected = [i for i, (sa, o) in enumerate(zip(entries, outcomes))
                 if any(s != sa["goal"] for s in o)]
    surprising = [i for i, (sa, o) in enumerate(zip(entries, outcomes))
                  if any(s not in (sa["goal"], sa["state"]) for s in o)]
    varying = [i for i, o in enumerate(outcomes) if len(o) >= 2]
    groups = {"deflected": deflected, "surprising": surprising, "varying": varying}

    def kind(i):
        for name in ("varying", "surprising", "deflected"):
            if i in groups[name]:
                return name
        return "plain"

    names = state_names(model["samples"])
    in_degree = [0] * len(names)
    for sa in entries:
        in_degree[sa["goal"]] += 1
    inverse = [1.0 / in_degree[sa["goal"]] for sa in entries]
    spikes = sorted(range(len(tries)), key=lambda i: (-tries[i], i))[:SPIKES]
    used = [d for d in in_degree if d > 0]
    result = {
        "run": str(run), "name": run.name,
        "experiment": summary.get("experiment"), "explorer": agent_explorer(summary, agent),
        "seed": summary.get("seed"), "transitions": summary.get("transitions"),
        "tie_rule": summary.get("tie_rule", "index"),
        "imperfection": whole(summary.get("imperfection", 1)),
        "schedule": summary.get("schedule"),
        "agent": agent, "state_actions": len(tries),
        "tries": {"mean": statistics.mean(tries), "median": statistics.median(tries),
                  "max": max(tries)},
        "groups": {},
        "spikes": [{"state": entries[i]["state"], "action": entries[i]["action"],
                    "goal": entries[i]["goal"], "from": names[entries[i]["state"]],
                    "to": names[entries[i]["goal"]], "tries": tries[i], "kind": kind(i),
                    "goal_in_degree": in_degree[entries[i]["goal"]],
                    "percentile": percentiles_of([i], tries)[0]} for i in spikes],
        "in_degree": {"min": min(used), "max": max(used),
                      "states_never_a_goal": sum(d == 0 for d in in_degree)},
        "correlation_tries_inverse_in_degree": {
            "pearson": stats.pearson([float(t) for t in tries], inverse),
            "spearman": stats.spearman(tries, inverse)},
    }
    for name, idx in groups.items():
        pct = percentiles_of(idx, tries)
        result["groups"][name] = {
            "n": len(idx),
            "mean_tries": statistics.mean(tries[i] for i in idx) if idx else None,
            "median_tries": statistics.median(tries[i] for i in idx) if idx else None,
            "percentile": median_range(pct),
            "percentiles": pct,
            "table_cell": describe(idx, tries),
        }
    return result


def fmt(v, spec=".2f"):
    return "n/a" if v is None else format(v, spec)


def pct_text(g):
    p = g["percentile"]
    if not g["n"]:
        return "none"
    return f"median {p['median']:.0f}, range {p['min']:.0f}-{p['max']:.0f} (n={g['n']})"


def print_details(r):
    c = r["correlation_tries_inverse_in_degree"]
    print(f"{r['name']} {r['agent']} ({r['explorer']}, ties {r['tie_rule']}, "
          f"imperfection {r['imperfection']}):")
    print("  spikes: " + ", ".join(f"{s['from']}->{s['to']} ({s['tries']}, {s['kind']})"
                                   for s in r["spikes"]))
    d = r["in_degree"]
    never = f", {d['states_never_a_goal']} states never a goal" if d["states_never_a_goal"] else ""
    print(f"  in-degree: {d['min']}..{d['max']}{never}; spikes' goals "
          + ", ".join(str(s["goal_in_degree"]) for s in r["spikes"])
          + f"; correlation of tries with 1/in-degree of the goal: Pearson {fmt(c['pearson'])}, "
          f"Spearman {fmt(c['spearman'])}")
    print("  percentiles: " + "; ".join(f"{name} {pct_text(r['groups'][name])}"
                                        for name in ("deflected", "surprising", "varying")))


def median_or_none(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None


def group_key(r):
    return (str(r["experiment"]), str(r["explorer"]), str(r["tie_rule"]),
            json.dumps(r["imperfection"]), json.dumps(r["schedule"]), r["agent"])


def aggregate(results):
    groups = {}
    for r in results:
        groups.setdefault(group_key(r), []).append(r)
    out = []
    for key in sorted(groups):
        rs = groups[key]
        first = rs[0]
        row = {"experiment": first["experiment"], "explorer": first["explorer"],
               "tie_rule": first["tie_rule"], "imperfection": first["imperfection"],
               "schedule": first["schedule"], "agent": first["agent"], "runs": len(rs),
               "seeds": sorted((r["seed"] for r in rs), key=lambda s: (str(type(s)), s)),
               "transitions": sorted({r["transitions"] for r in rs if is_num(r["transitions"])})}
        for name in ("deflected", "surprising", "varying"):
            row[name + "_n_median"] = statistics.median(r["groups"][name]["n"] for r in rs)
            row[name + "_median_percentile_median"] = median_or_none(
                [r["groups"][name]["percentile"]["median"] for r in rs])
        for how in ("pearson", "spearman"):
            row["correlation_" + how + "_median"] = median_or_none(
                [r["correlation_tries_inverse_in_degree"][how] for r in rs])
        row["max_tries_median"] = statistics.median(r["tries"]["max"] for r in rs)
        out.append(row)
    return out


def print_aggregate(rows):
    schedules = any(r["schedule"] is not None for r in rows)
    print("| explorer | ties | imperfection |" + (" schedule |" if schedules else "")
          + " agent | runs | transitions | deflected: n, percentile | varying: n, percentile "
          "| r(tries, 1/in-degree): Pearson, Spearman | max tries |")
    print("|---|---|---|" + ("---|" if schedules else "") + "---|---|---|---|---|---|---|")
    for r in rows:
        cells = [str(r["explorer"]), str(r["tie_rule"]), str(r["imperfection"])]
        if schedules:
            cells.append(str(r["schedule"]))
        t = r["transitions"]
        cells += [r["agent"], str(r["runs"]),
                  "-" if not t else f"{t[0]:g}" if len(t) == 1 else f"{t[0]:g}-{t[-1]:g}"]
        for name in ("deflected", "varying"):
            p = r[name + "_median_percentile_median"]
            cells.append(f"{r[name + '_n_median']:g}, " + ("-" if p is None else f"{p:.0f}"))
        cells.append(f"{fmt(r['correlation_pearson_median'])}, "
                     f"{fmt(r['correlation_spearman_median'])}")
        cells.append(f"{r['max_tries_median']:g}")
        print("| " + " | ".join(cells) + " |")
    print()
    print("Medians over each group's runs; percentile = median percentile of the group's "
          "state-actions (share of all tried strictly less often), over runs that have any.")


class Parser(argparse.ArgumentParser):
    def error(self, message):
        raise BadInput("usage: " + message.replace("\n", " "))


def main(argv):
    p = Parser(prog="interest.py", description="Tries of interesting state-actions; see "
               "the module docstring.")
    p.add_argument("runs", nargs="+", metavar="RUN_DIR")
    p.add_argument("--json", metavar="FILE", help="write every number to FILE")
    p.add_argument("--aggregate", action="store_true",
                   help="one row per explorer / tie_rule / imperfection group")
    args = p.parse_args(argv)

    results, rows, arm_tries = [], [], {}
    for d in args.runs:
        run = pathlib.Path(d)
        if not run.is_dir():
            raise BadInput(f"{run}: no such directory")
        summary = read_json(run / "summary.json")
        for agent, tries, model_path in agents_of(run, summary):
            model = read_model(model_path, tries)
            r = analyse(run, summary, agent, tries, model)
            results.append(r)
            arm_tries[(run.name, agent)] = tries
            rows.append(f"| {run.name} | {agent} | {statistics.mean(tries):.2f}, "
                        f"{statistics.median(tries):g} | {r['groups']['deflected']['table_cell']} | "
                        f"{r['groups']['surprising']['table_cell']} | "
                        f"{r['groups']['varying']['table_cell']} |")
    groups = aggregate(results) if args.aggregate else None
    if args.json:
        doc = {"runs": results}
        if groups is not None:
            doc["aggregate"] = groups
        try:
            pathlib.Path(args.json).write_text(json.dumps(doc, indent=1) + "\n")
        except OSError as e:
            raise BadInput(f"{args.json}: cannot write ({e.strerror})")
    if groups is not None:
        print_aggregate(groups)
        return 0
    print("| run | agent | all: mean, median tries | deflected: n, mean, median, percentile | surprising: n, mean, median, percentile | varying: n, mean, median, percentile |")
    print("|---|---|---|---|---|---|")
    for row in rows:
        print(row)
    for r in results:
        print()
        print_details(r)
    print_arm_similarity(arm_tries)
    return 0


def print_arm_similarity(arm_tries):
    """Table runs: how alike the two arms' tries are (the paper's Figure 10 remark that
    the left and right distributions are "very similar indeed"). Both arms share one
    state graph, so part of the likeness is the graph's."""
    by_run = {}
    for (run, agent), tries in arm_tries.items():
        by_run.setdefault(run, {})[agent] = tries
    pairs = [(run, arms) for run, arms in by_run.items()
             if {"left_arm", "right_arm"} <= arms.keys()
             and len(arms["left_arm"]) == len(arms["right_arm"])]
    if not pairs:
        return
    print()
    print("| run | Pearson(left arm's tries, right arm's tries), per state-action |")
    print("|---|---|")
    for run, arms in pairs:
        print(f"| {run} | {fmt(stats.pearson(arms['left_arm'], arms['right_arm']))} |")


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except BadInput as e:
        print(f"interest: {e}", file=sys.stderr)
        sys.exit(2)
    except Exception as e:  # a bug, or input the checks above let through
        if os.environ.get("INTEREST_DEBUG"):
            raise
        first = str(e).splitlines()[0] if str(e) else ""
        print(f"interest: internal error: {type(e).__name__}: {first} "
              "(INTEREST_DEBUG=1 shows the traceback)", file=sys.stderr)
        sys.exit(1)
