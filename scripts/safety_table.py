#!/usr/bin/python3
"""The reactive layer's soak table (studies/safety-soak.yaml): check-safety's results summed
over the seeds of each group of runs.

    safety_table.py --json OUT.json --markdown OUT.md RUN_DIR...

Each RUN_DIR holds check-safety.json (what `curious check-safety` prints); a run's group is
its directory's name without the trailing "-seedS" (a study's run "table-seed11" is of the
group "table"), so the seeds of one world sum into one row, in the order the runs are given.
A row: attractors, settled, blocked, timeouts, joint-limit and constraint violations, summed;
the deepest penetration of any of its checks with the pair of bodies; the checks' summed wall
time. The Markdown table also goes to stdout.

Exit: 0; 1 when a check found a joint-limit or constraint violation (the table is written);
2 on bad input (one line on stderr).
"""

import argparse
import json
import os
import re
import sys

from curious_import import import_curious

PROG = "safety_table"
RESULT = "check-safety.json"
SUMMED = ("attractors", "settled", "blocked", "timeouts", "joint_limit_violations",
          "constraint_violations", "wall_seconds")
SEED_SUFFIX = re.compile(r"-seed[0-9]+$")


class InputError(Exception):
    """Bad input: one line for stderr."""


def group_of(run_dir):
    """A run's group: its directory's name without "-seedS"."""
    name = os.path.basename(os.path.normpath(run_dir))
    return SEED_SUFFIX.sub("", name) or name


def read_result(stats, run_dir):
    """RUN_DIR/check-safety.json with the fields the table sums, checked."""
    try:
        result = stats.read_json_object(run_dir, RESULT)
    except stats.RunFileError as e:
        raise InputError(str(e)) from None
    path = os.path.join(run_dir, RESULT)
    for key in SUMMED + ("max_penetration_mm",):
        value = result.get(key)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or value < 0:
            raise InputError(f"{path}: '{key}' is not a number >= 0 (not check-safety's output?)")
    worst = result.get("worst")
    if not isinstance(worst, dict) or not isinstance(worst.get("penetration_pair"), str):
        raise InputError(f"{path}: 'worst.penetration_pair' is not text (not check-safety's "
                         "output?)")
    return result


def rows_of(results):
    """One row per group, in the order the groups first come: [(group, [result, ...])]."""
    rows = []
    for group, runs in results:
        row = {"group": group, "checks": len(runs)}
        for key in SUMMED:
            row[key] = sum(r[key] for r in runs)
        deepest = max(runs, key=lambda r: r["max_penetration_mm"])
        row["max_penetration_mm"] = deepest["max_penetration_mm"]
        row["penetration_pair"] = deepest["worst"]["penetration_pair"]
        rows.append(row)
    return rows


def markdown(rows):
    lines = ["| runs | checks | attractors | settled | blocked | timeouts | joint-limit violations "
             "| constraint violations | deepest penetration | summed wall time of its checks |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        pair = f" ({r['penetration_pair']})" if r["penetration_pair"] else ""
        share = 100 * r["timeouts"] / r["attractors"] if r["attractors"] else 0.0
        lines.append(f"| {r['group']} | {r['checks']} | {r['attractors']} | {r['settled']} | "
                     f"{r['blocked']} | {r['timeouts']} ({share:.2f} %) | "
                     f"{r['joint_limit_violations']} | {r['constraint_violations']} | "
                     f"{r['max_penetration_mm']:.2f} mm{pair} | {r['wall_seconds'] / 60:.1f} min |")
    return "\n".join(lines) + "\n"


def write(path, text):
    try:
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
    except OSError as e:
        raise InputError(f"{path}: cannot write it ({e.strerror or e})") from None


class Parser(argparse.ArgumentParser):
    def error(self, message):
        raise InputError(message)


def main(argv):
    parser = Parser(prog=PROG, description="check-safety's results summed per group of runs")
    parser.add_argument("--json", required=True, help="the table as JSON")
    parser.add_argument("--markdown", required=True, help="the table as Markdown")
    parser.add_argument("run_dirs", nargs="+", help="run directories holding check-safety.json")
    args = parser.parse_args(argv)
    stats = import_curious(PROG).stats
    groups = {}
    for run_dir in args.run_dirs:
        if not os.path.isdir(run_dir):
            raise InputError(f"{run_dir}: no such run directory")
        groups.setdefault(group_of(run_dir), []).append(read_result(stats, run_dir))
    rows = rows_of(groups.items())
    table = markdown(rows)
    write(args.json, json.dumps({"rows": rows}, indent=1) + "\n")
    write(args.markdown, table)
    sys.stdout.write(table)
    violations = sum(r["joint_limit_violations"] + r["constraint_violations"] for r in rows)
    return 1 if violations else 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except InputError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        sys.exit(2)
