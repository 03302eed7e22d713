#!/usr/bin/python3
"""Every planner against the direct move on the same pairs (issue 28, item 6): McNemar's
exact test on reached / not reached, within each model and pooled over the models.

Usage:
    /usr/bin/python3 scripts/planner_tests.py PLANNERS.json [PLANNERS.json ...]
        [--measure reached|reached_within_tolerance] [--json OUT.json]

Reads what `curious compare-planners` writes (planners.json), one file per scene or
several. Per file, scenario and planner (mdp at each off-plan cost its own): the pairs both
ran from the same start, each (start, goal) pair once per model; per model the pairs where
only the planner, only the direct move reached, and the exact p-value; pooled, the exact
test on the models' summed discordant pairs (curious.stats.mcnemar_pooled: every model
draws its own pairs, so no pair counts twice). Prints a Markdown table; --json writes the
numbers.

Bad input prints one line `planner_tests: <what is wrong>` on stderr and exits 2.
"""

import json
import sys

from curious_import import fail as script_fail, import_curious, one_line_parser

PROG = "planner_tests"
stats = import_curious(PROG).stats


def fail(what):
    script_fail(PROG, what)



def tests_of(path, measure):
    try:
        comparison = stats.read_planners(path)
        scenes = {scenario: scene for scene, scenario, _ in stats.comparison_keys(comparison)}
        return [(scenes[t.scenario], t) for t in stats.versus_direct(comparison, measure)]
    except ValueError as e:
        fail(str(e))


def counts(m):
    return {"pairs": m.pairs, "both": m.both, "only_planner": m.only_first,
            "only_direct": m.only_second, "neither": m.neither, "p_value": m.p_value}


def main(argv):
    parser = one_line_parser(PROG, hint="", description=__doc__.splitlines()[0])
    parser.add_argument("planners", nargs="+")
    parser.add_argument("--measure", default="reached", choices=stats.MEASURES)
    parser.add_argument("--json")
    args = parser.parse_args(argv)
    rows = [row for path in args.planners for row in tests_of(path, args.measure)]
    if not rows:
        fail("no planner beside the direct move in the files given")
    print(f"# Each planner against the direct move ({args.measure}, McNemar exact)\n")
    print("| scene | scenario | planner | per model: only planner / only direct (p) | "
          "pooled pairs | pooled only planner / only direct | pooled p |")
    print("|---|---|---|---|---|---|---|")
    for scene, t in rows:
        per_model = "; ".join(f"{m.only_first} / {m.only_second} ({m.p_value:.3f})"
                              for m in t.per_model)
        print(f"| {scene} | {t.scenario} | {t.first} | {per_model} | {t.pooled.pairs} | "
              f"{t.pooled.only_first} / {t.pooled.only_second} | {t.pooled.p_value:.4f} |")
    if any(t.unpaired or t.repeats for _, t in rows):
        print("\nLeft out: trials started from different states (unpaired) and pairs drawn "
              "again in the same model (repeats), as counted per row in the JSON.")
    if args.json:
        out = {"measure": args.measure, "tests": [
            {"scene": scene, "scenario": t.scenario, "planner": t.first, "versus": t.second,
             "unpaired": t.unpaired, "repeats": t.repeats,
             "per_model": [counts(m) for m in t.per_model], "pooled": counts(t.pooled)}
            for scene, t in rows]}
        try:
            with open(args.json, "w") as f:
                json.dump(out, f, indent=1)
                f.write("\n")
        except OSError as e:
            fail(f"{args.json}: cannot write ({e.strerror})")


if __name__ == "__main__":
    main(sys.argv[1:])
