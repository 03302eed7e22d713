#!/usr/bin/env python3
"""Why plan trials failed: each failing trial of a compare-planners run read against the
exploration that made its model (issue 28, "Why the plans did not go round").

Usage: plan_failures.py RUN_DIR PLANNERS_JSON [--planner graph] [--trials] [--starts]

RUN_DIR is the exploration (its transitions.csv: the real tries, none of the explorer's
start-up observations); PLANNERS_JSON a compare-planners result on that run's model, with
each trial's path. Prints, for the planner's failing trials in the static scenario, the
cause of each (the first that applies, in this order) and their counts:

  goal never reached        no try aimed at the goal state ever ended in it
  no successful route       no path from the start to the goal whose every step was
                            tried and reached its goal at least once
  repeated a failing step   the trial took a state-action again after it had ended
                            elsewhere in this trial, in the same state
  off plan, no repeat       every step differed, and still the trial did not arrive

and beside them how many failing trials ended where the direct move on the same pair ended
(within 2 degrees over the learned joints), and the successful route's length.

With --starts, where the planner's steps began against where exploration began the same
state-action (run.sqlite's start_deg): for each off-plan step, whether exploration saw that
state-action only arrive, only fail, or both, and then whether the trial's start was nearer
a failed or a successful try's start; and the median distance (degrees, the learned
joints) from a step's start to the nearest start of a successful try, for off-plan steps
that exploration saw only arrive and for on-plan steps.
A one-line error names a file that cannot be read (planners.json is read by
curious.stats.read_planners, so the built package is needed: scripts/curious_import.py).
"""

import argparse
import csv
import math
import sqlite3
import statistics
import struct
import sys
from collections import defaultdict, deque

from curious_import import import_curious

PROG = "plan_failures"
stats = import_curious(PROG).stats


def read_tries(run_dir):
    """Per (state, action): its goal, tries and successes, from the real transitions."""
    tries = defaultdict(lambda: [0, 0, -1])  # tries, successes, goal
    with open(f"{run_dir}/transitions.csv", newline="") as f:
        for row in csv.DictReader(f):
            key = (int(row["state"]), int(row["action"]))
            entry = tries[key]
            entry[0] += 1
            entry[1] += int(row["next_state"]) == int(row["goal"])
            entry[2] = int(row["goal"])
    return tries


def route_length(tries, start, goal):
    """Fewest steps from start to goal over state-actions that reached their goal once."""
    edges = defaultdict(list)
    for (s, _), (_, successes, g) in tries.items():
        if successes > 0:
            edges[s].append(g)
    steps = {start: 0}
    queue = deque([start])
    while queue:
        s = queue.popleft()
        if s == goal:
            return steps[s]
        for g in edges[s]:
            if g not in steps:
                steps[g] = steps[s] + 1
                queue.append(g)
    return None


def cause_of(run, tries):
    goal = run["goal"]
    if not any(g == goal and successes > 0 for (_, successes, g) in tries.values()):
        return "goal never reached"
    if route_length(tries, run["start"], goal) is None:
        return "no successful route"
    failed = set()
    state = run["start"]
    for step in run["path"]:
        key = (state, step["aimed"])
        if key in failed:
            return "repeated a failing step"
        if step["state"] != step["aimed"]:
            failed.add(key)
        state = step["state"]
    return "off plan, no repeat"


def repeated_step(run, tries):
    """The state-action a failing trial repeated most after it ended elsewhere, as
    (whether it aimed at the goal, its successes in exploration, its tries there)."""
    failed = defaultdict(int)
    state = run["start"]
    for step in run["path"]:
        if step["state"] != step["aimed"]:
            failed[(state, step["aimed"])] += 1
        state = step["state"]
    if not failed:
        return None
    s, aimed = max(failed, key=failed.get)
    explored = [v for (t, _), v in tries.items() if t == s and v[2] == aimed]
    n, successes = (explored[0][0], explored[0][1]) if explored else (0, 0)
    return aimed == run["goal"], successes, n


def exploration_starts(run_dir, dims):
    """Per (state, intended goal): the learned joints where exploration's tries began, split
    by whether they arrived (True) or not (False)."""
    starts = defaultdict(lambda: {True: [], False: []})
    with sqlite3.connect(f"file:{run_dir}/run.sqlite?mode=ro", uri=True) as db:
        rows = db.execute("SELECT state, goal, outcome, start_deg FROM transitions")
        for state, goal, outcome, blob in rows:
            joints = struct.unpack(f"<{len(blob) // 8}d", blob)[:dims]
            starts[(state, goal)][outcome == goal].append(joints)
    return starts


def where_steps_began(planned, starts):
    """--starts: off-plan steps by what exploration saw of their state-action, and the
    distances from a step's start to the nearest start of an arriving try."""
    kinds = defaultdict(int)
    off_plan, on_plan = [], []
    for run in planned["runs"]:
        state, begun = run["start"], None
        for step in run["path"]:
            seen = starts.get((state, step["aimed"]))
            if begun is not None and seen is not None:
                nearest = {ok: min((math.dist(begun, q) for q in seen[ok]), default=None)
                           for ok in (True, False)}
                if step["state"] == step["aimed"]:
                    if nearest[True] is not None:
                        on_plan.append(nearest[True])
                elif nearest[True] is not None and nearest[False] is not None:
                    kinds["both in exploration, nearer a failed try" if nearest[False] <
                          nearest[True] else "both in exploration, nearer an arriving try"] += 1
                elif nearest[True] is not None:
                    kinds["only arrived in exploration"] += 1
                    off_plan.append(nearest[True])
                else:
                    kinds["only failed in exploration"] += 1
            begun, state = step["deg"], step["state"]
    print("  off-plan steps after the first step, by what exploration saw of them:")
    for kind, count in sorted(kinds.items(), key=lambda item: -item[1]):
        print(f"    {kind}: {count}")
    for name, values in (("off-plan steps that only arrived in exploration", off_plan),
                         ("on-plan steps", on_plan)):
        if values:
            print(f"  {name}: start to the nearest arriving try's start, median "
                  f"{statistics.median(values):.1f} deg (n={len(values)})")


def record(comparison, planner):
    for entry in comparison["models"][0]["runs"]:
        if entry["planner"] == planner and entry["scenario"] == "static":
            if planner != "mdp" or entry.get("off_plan_cost", 0) == 0:
                return entry
    raise SystemExit(f"no static record of planner '{planner}' in the comparison")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run_dir")
    parser.add_argument("planners_json")
    parser.add_argument("--planner", default="graph")
    parser.add_argument("--trials", action="store_true", help="print every failing trial")
    parser.add_argument("--starts", action="store_true",
                        help="where off-plan steps began against exploration's tries")
    args = parser.parse_args()
    try:
        tries = read_tries(args.run_dir)
        # Each trial's path is not in the typed view; the checked file's value has it.
        comparison = stats.read_planners(args.planners_json).data
    except (OSError, KeyError, ValueError) as error:
        sys.exit(f"{PROG}: {error}")
    planned = record(comparison, args.planner)
    direct = {run["pair"]: run for run in record(comparison, "direct")["runs"]}
    counts = defaultdict(int)
    kinds = defaultdict(int)
    same_place = 0
    for run in planned["runs"]:
        if run["reached"]:
            continue
        cause = cause_of(run, tries)
        counts[cause] += 1
        repeated = repeated_step(run, tries)
        if cause == "repeated a failing step" and repeated:
            into_goal, successes, _ = repeated
            kinds[("the step into the goal" if into_goal else "a step on the way") + ", " +
                  ("reached its goal in exploration" if successes else
                   "never reached its goal in exploration")] += 1
        other = direct.get(run["pair"])
        near = False
        if other and other["path"] and run["path"]:
            near = math.dist(other["path"][-1]["deg"], run["path"][-1]["deg"]) <= 2.0
            same_place += near
        if args.trials:
            failing = [
                (st["aimed"], st["state"], st["end"]) for st in run["path"]
                if st["aimed"] != st["state"]
            ]
            print(
                f"pair {run['pair']:2d} {run['start']:3d}->{run['goal']:3d} d={run['distance']} "
                f"route={route_length(tries, run['start'], run['goal'])} steps={run['steps']} "
                f"final={run['path'][-1]['state'] if run['path'] else run['start']} "
                f"{run['final_distance_deg']:.1f}deg direct_reached={other and other['reached']} "
                f"same_place={near} cause={cause}; off plan: {failing[:6]}"
            )
    # The pairs themselves, failing or not: is there a way at all in what exploration saw?
    goals_reached = sum(
        any(g == run["goal"] and ok > 0 for (_, ok, g) in tries.values()) for run in planned["runs"])
    longer = defaultdict(int)
    for run in planned["runs"]:
        route = route_length(tries, run["start"], run["goal"])
        longer["none" if route is None or run["distance"] is None else route - run["distance"]] += 1
    print(f"pairs: {goals_reached} of {len(planned['runs'])} goals reached by a try aimed at "
          f"them; a route of arriving tries longer than the query distance by "
          f"{dict(sorted(longer.items(), key=str))}")
    failures = sum(counts.values())
    print(f"{args.planner}: {planned['reached']}/{planned['trials']} goal states reached, "
          f"{failures} failed")
    for cause, count in sorted(counts.items(), key=lambda item: -item[1]):
        print(f"  {cause}: {count}")
    print(f"  ended within 2 deg of the direct move: {same_place}")
    print("  the step repeated most:")
    for kind, count in sorted(kinds.items(), key=lambda item: -item[1]):
        print(f"    {kind}: {count}")
    if args.starts:
        try:
            starts = exploration_starts(args.run_dir, len(planned["runs"][0]["path"][0]["deg"]))
        except (sqlite3.Error, IndexError) as error:
            sys.exit(f"{PROG}: {args.run_dir}/run.sqlite: {error}")
        where_steps_began(planned, starts)


if __name__ == "__main__":
    main()
