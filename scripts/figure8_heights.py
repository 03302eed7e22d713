#!/usr/bin/python3
"""Figure 8's measure over seeds: how high the hands are above the table in the poses a
first-hour composite draws, per run, per group of runs (say all-curious and all-random
seeds), and the first group against the second.

    /usr/bin/python3 scripts/figure8_heights.py --group NAME RUN... --group NAME RUN...
        [--from S] [--to S] [--every S] [--near M] [--json FILE]

Each run's heights are scripts/hand_heights.py's (`curious render RUN --heights` over the
window --from/--to, default 0-3600 s, one pose every --every s, default 30): per arm and
for both, the median height and the share of poses within --near metres (default 0.05) of
the table top. A seed is one number per measure, so the groups compare seeds, not poses:
for the first two groups, the difference of the median per-seed values with its bootstrap
interval, and a permutation test of the means (curious.stats). Prints a Markdown table;
--json writes everything. Bad input prints one line `figure8_heights: <what is wrong>` on stderr and
exits 2.
"""

import json
import os
import sys

import hand_heights
from curious_import import fail as script_fail, import_curious, one_line_parser

PROG = "figure8_heights"
stats = import_curious(PROG).stats
MEASURES = (("near_share", "within near of the table (share of poses)"),
            ("median_m", "median height (m)"))


def fail(what):
    script_fail(PROG, what)



def run_heights(run, window, near):
    if not os.path.isdir(run):
        fail(f"{run}: no such run directory")
    try:
        return hand_heights.summarise(hand_heights.measured(run, window), near)["summary"]
    except ValueError as e:
        fail(f"{run}: {e}")


def compare(first, second):
    """The first group's seeds against the second's, per part and measure."""
    out = {}
    for part in first[0]:
        out[part] = {}
        for key, _ in MEASURES:
            a = [run[part][key] for run in first]
            b = [run[part][key] for run in second]
            interval = stats.bootstrap_difference(a, b)
            test = stats.permutation_test(a, b)
            out[part][key] = {"difference": stats.percentile(a, 0.5) - stats.percentile(b, 0.5),
                              "low": interval.low, "high": interval.high,
                              "p_value": test.p_value}
    return out


def main(argv=None):
    parser = one_line_parser(PROG, description=__doc__.splitlines()[0])
    parser.add_argument("--group", nargs="+", action="append", metavar=("NAME", "RUN"),
                        required=True)
    parser.add_argument("--from", dest="from_s", type=float, default=0.0)
    parser.add_argument("--to", dest="to_s", type=float, default=3600.0)
    parser.add_argument("--every", type=float, default=30.0)
    parser.add_argument("--near", type=float, default=0.05)
    parser.add_argument("--json")
    args = parser.parse_args(argv)
    groups = {}
    for entry in args.group:
        if len(entry) < 3:
            fail(f"--group {entry[0]}: give a name and at least two runs (seeds)")
        if entry[0] in groups:
            fail(f"--group {entry[0]}: given twice")
        groups[entry[0]] = entry[1:]
    if len(groups) < 2:
        fail("give two groups to compare (--group NAME RUN... twice)")
    seen = set()
    for runs in groups.values():
        for run in runs:
            if os.path.realpath(run) in seen:
                fail(f"{run}: given twice (each run is one seed of one group)")
            seen.add(os.path.realpath(run))
    window = ["--from", str(args.from_s), "--to", str(args.to_s), "--every", str(args.every)]
    measured = {name: [run_heights(run, window, args.near) for run in runs]
                for name, runs in groups.items()}
    names = list(groups)
    result = {"window": {"from_s": args.from_s, "to_s": args.to_s, "every_s": args.every},
              "near_m": args.near,
              "groups": {n: [{"run": r, "summary": s} for r, s in zip(groups[n], measured[n])]
                         for n in names},
              "first_against_second": compare(measured[names[0]], measured[names[1]])}
    print(f"{names[0]} ({len(groups[names[0]])} runs) against {names[1]} "
          f"({len(groups[names[1]])} runs), {args.from_s:g}-{args.to_s:g} s, a pose every "
          f"{args.every:g} s, near = {args.near:g} m\n")
    print("| part | measure | " + " | ".join(f"{n}: per seed" for n in names)
          + " | difference of medians (95 % bootstrap) | permutation p |")
    print("|---|---|" + "---|" * len(names) + "---|---|")
    for part, by_key in result["first_against_second"].items():
        for key, label in MEASURES:
            cells = [", ".join("%.3f" % s[part][key] for s in measured[n]) for n in names]
            c = by_key[key]
            print(f"| {part} | {label} | " + " | ".join(cells)
                  + " | %+.3f (%+.3f to %+.3f) | %.3g |"
                  % (c["difference"], c["low"], c["high"], c["p_value"]))
    if args.json:
        try:
            with open(args.json, "w") as f:
                json.dump(result, f, indent=1)
        except OSError as e:
            fail(f"{args.json}: cannot write ({e.strerror})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
