"""Statistics of the connectivity study (studies/k.yaml): per k, first full coverage, robot
time until full coverage, and the learned model as a planner (first-attempt rate, reach
rate, steps against the graph's fewest) on the same start/goal pairs; medians with
quartiles over seeds (curious.stats), every seed listed. Markdown on stdout.
    /usr/bin/python3 scripts/k_study_stats.py RUN_DIR... | STUDY_DIR
Each run is a one-agent run with RUN/plan.json (the study's plan step); its k and seed are
its summary's. Bad input: one line `k_study_stats: ...` on stderr, exit 2."""

import statistics
import sys

from curious_import import import_curious
from study_runs import run_dirs

stats = import_curious("k_study_stats").stats


def quartiles(values):
    s = stats.spread(values)
    return s.q25, s.median, s.q75


def median(values):
    return stats.spread(list(values)).median


def quartile_cell(values, digits):
    """'median (q25-q75)', or 'none' when no seed has the measure (a k that never covered
    within the cap)."""
    if not values:
        return "none"
    q1, q2, q3 = quartiles(values)
    return f"{q2:.{digits}f} ({q1:.{digits}f}-{q3:.{digits}f})"


def read_runs(paths):
    rows = {}
    for run in run_dirs(paths):
        summary = stats.read_summary(run)
        plan = stats.read_json_object(run, "plan.json")
        try:
            extra = [r["steps"] - r["graph_steps"] for r in plan["runs"] if r["reached"]]
            rows.setdefault(summary["k"], []).append({
                "seed": summary["seed"],
                # The actions per state times the states: the run's own count of them.
                "actions": summary["state_actions_total"],
                "coverage": summary["first_full_coverage"],
                "robot_s": summary["finished_robot_s"] if summary["first_full_coverage"] else None,
                "first_attempt": plan["first_attempt_rate"],
                "reach": plan["reach_rate"],
                "steps": plan["mean_steps"],
                "extra_steps": statistics.mean(extra) if extra else None,
                "deflected": summary["deflected"] / summary["transitions"],
            })
        except KeyError as e:
            raise ValueError(f"{run}: summary.json or plan.json has no '{e.args[0]}' (a "
                             "one-agent run and its plan step)") from None
    for k, runs in rows.items():
        seeds = [r["seed"] for r in runs]
        if len(set(seeds)) != len(seeds):
            raise ValueError(f"k {k}: seed {max(seeds, key=seeds.count)} twice")
    return rows


def main():
    if len(sys.argv) < 2:
        raise ValueError("usage: k_study_stats.py RUN_DIR... | STUDY_DIR")
    rows = read_runs(sys.argv[1:])
    print("| k | actions | first full coverage: median (25-75 %) | every seed | robot time to "
          "coverage, h: median (25-75 %) | first-attempt rate: median (range) | reach rate | "
          "mean steps | steps beyond the fewest | transitions deflected |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for k in sorted(rows):
        r = sorted(rows[k], key=lambda x: x["seed"])
        cov = [x["coverage"] for x in r if x["coverage"]]
        hours = [x["robot_s"] / 3600 for x in r if x["robot_s"]]
        fa = [x["first_attempt"] for x in r]
        extra = [x["extra_steps"] for x in r if x["extra_steps"] is not None]
        actions = "/".join(str(a) for a in sorted({x["actions"] for x in r}))
        print(f"| {k} | {actions} | {quartile_cell(cov, 0)} | "
              f"{', '.join(str(x['coverage']) for x in r)} | {quartile_cell(hours, 2)} | "
              f"{median(fa):.2f} ({min(fa):.2f}-{max(fa):.2f}) | "
              f"{median(x['reach'] for x in r):.2f} | "
              f"{median(x['steps'] for x in r):.2f} | "
              f"{f'{median(extra):.2f}' if extra else 'none'} | "
              f"{median(x['deflected'] for x in r):.3f} |")


if __name__ == "__main__":
    try:
        main()
    except (ValueError, OSError) as e:
        print(f"k_study_stats: {str(e).splitlines()[0]}", file=sys.stderr)
        sys.exit(2)
