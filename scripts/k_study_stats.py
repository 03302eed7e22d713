"""Statistics of scripts/k_study.sh's runs: per k, first full coverage, robot time until
full coverage, and the learned model as a planner (first-attempt rate, reach rate, steps
against the graph's fewest) on the same start/goal pairs; medians with quartiles over
seeds, every seed listed. Markdown on stdout.
    /usr/bin/python3 scripts/k_study_stats.py OUT_DIR"""

import glob
import json
import os
import re
import statistics
import sys


def quartiles(values):
    values = sorted(values)
    if len(values) < 2:
        return values[0], values[0], values[0]
    q = statistics.quantiles(values, n=4, method="inclusive")
    return q[0], statistics.median(values), q[2]


def main():
    out = sys.argv[1]
    rows = {}
    for run in sorted(glob.glob(os.path.join(out, "k*-seed*"))):
        match = re.match(r"k(.+)-seed(\d+)$", os.path.basename(run))
        with open(os.path.join(run, "summary.json")) as f:
            summary = json.load(f)
        with open(os.path.join(run, "plan.json")) as f:
            plan = json.load(f)
        extra = [r["steps"] - r["graph_steps"] for r in plan["runs"] if r["reached"]]
        rows.setdefault(summary["k"], []).append({
            "seed": int(match.group(2)),
            "coverage": summary["first_full_coverage"],
            "robot_s": summary["finished_robot_s"] if summary["first_full_coverage"] else None,
            "first_attempt": plan["first_attempt_rate"],
            "reach": plan["reach_rate"],
            "steps": plan["mean_steps"],
            "extra_steps": statistics.mean(extra) if extra else None,
            "deflected": summary["deflected"] / summary["transitions"],
        })
    print("| k | actions | first full coverage: median (25-75 %) | every seed | robot time to "
          "coverage, h: median (25-75 %) | first-attempt rate: median (range) | reach rate | "
          "mean steps | steps beyond the fewest | transitions deflected |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for k in sorted(rows):
        r = sorted(rows[k], key=lambda x: x["seed"])
        cov = [x["coverage"] for x in r if x["coverage"]]
        hours = [x["robot_s"] / 3600 for x in r if x["robot_s"]]
        fa = [x["first_attempt"] for x in r]
        c1, c2, c3 = quartiles(cov)
        h1, h2, h3 = quartiles(hours)
        print(f"| {k} | {81 * k} | {c2:.0f} ({c1:.0f}-{c3:.0f}) | "
              f"{', '.join(str(x['coverage']) for x in r)} | {h2:.2f} ({h1:.2f}-{h3:.2f}) | "
              f"{statistics.median(fa):.2f} ({min(fa):.2f}-{max(fa):.2f}) | "
              f"{statistics.median(x['reach'] for x in r):.2f} | "
              f"{statistics.median(x['steps'] for x in r):.2f} | "
              f"{statistics.median(x['extra_steps'] for x in r):.2f} | "
              f"{statistics.median(x['deflected'] for x in r):.3f} |")


if __name__ == "__main__":
    main()
