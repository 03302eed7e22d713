#!/usr/bin/python3
"""How high each hand is above the table in the poses of a Figure 8 composite: what the
picture asks the eye to see, as numbers.

    /usr/bin/python3 scripts/hand_heights.py RUN_DIR [--from S] [--to S]
        [--every S | --poses N] [--near M] [--json FILE]
    /usr/bin/python3 scripts/hand_heights.py --sidecar FIGURE_DIR/composite.json [--near M]

The heights are `curious render RUN_DIR --heights` (MuJoCo's forward kinematics on the
trajectory's recorded configurations, the same poses the composite draws: the window
--from/--to, one every --every seconds or --poses spread over it; see
src/render/hand_heights.h): the lowest point of each hand above the table top, metres,
negative when pressed into it. Or, with --sidecar, the heights a composite's sidecar holds
(what `curious render` wrote next to the picture).

Prints JSON: the window and spacing, the table, per pose each hand's height, and per hand
and for all hands together: n, the median, quartiles and IQR, and the share of poses
within --near metres (default 0.05) of the table top (height <= near; a pressing hand
counts). Statistics: curious.stats (src/python/curious/stats.py).

The program is $CURIOUS_BIN, else build/curious. Bad input prints one line
`hand_heights: <what is wrong>` on stderr and exits 2.
"""

import json
import math
import os
import sys

from curious_import import fail as script_fail, import_curious, one_line_parser, run_curious

PROG = "hand_heights"
stats = import_curious(PROG).stats


def fail(what):
    script_fail(PROG, what)


def measured(run, window_args):
    """`curious render RUN --heights` with the window's flags, read as JSON."""
    return json.loads(run_curious(PROG, ["render", run, "--heights", *window_args]))


def from_sidecar(path):
    try:
        with open(path) as f:
            sidecar = json.load(f)
    except OSError as e:
        fail(f"{path}: cannot read ({e.strerror})")
    except json.JSONDecodeError as e:
        fail(f"{path}: not valid JSON ({e.msg}, line {e.lineno})")
    heights = sidecar.get("composite", {}).get("hand_heights") if isinstance(sidecar, dict) else None
    if not isinstance(heights, dict):
        fail(f"{path}: no composite.hand_heights (a world without a table, or not a sidecar)")
    return heights


def summary(values, near_m):
    s = stats.spread(values)
    return {"n": s.n, "median_m": s.median, "q25_m": s.q25, "q75_m": s.q75,
            "iqr_m": s.q75 - s.q25, "near_share": sum(v <= near_m for v in values) / s.n}


def summarise(heights, near_m):
    """The heights (as `curious render --heights` prints them) with a summary per hand and
    for all hands together."""
    if not (isinstance(near_m, (int, float)) and math.isfinite(near_m) and near_m >= 0):
        raise ValueError(f"near: {near_m!r} is not a distance >= 0")
    try:
        parts = heights["parts"]
        poses = heights["poses"]
        by_part = {p: [pose["height_m"][p] for pose in poses] for p in parts}
    except (KeyError, TypeError) as e:
        raise ValueError(f"not hand heights (no {e})") from None
    if not poses:
        raise ValueError("no poses")
    out = dict(heights)
    out["near_m"] = near_m
    out["summary"] = {p: summary(v, near_m) for p, v in by_part.items()}
    out["summary"]["all"] = summary([h for v in by_part.values() for h in v], near_m)
    return out



def main(argv=None):
    parser = one_line_parser(PROG, description=__doc__.splitlines()[0])
    parser.add_argument("run", nargs="?", help="run directory")
    parser.add_argument("--sidecar", help="a composite's composite.json instead of a run")
    parser.add_argument("--from", dest="from_s", type=float)
    parser.add_argument("--to", dest="to_s", type=float)
    spacing = parser.add_mutually_exclusive_group()
    spacing.add_argument("--every", type=float)
    spacing.add_argument("--poses", type=int)
    parser.add_argument("--near", type=float, default=0.05, help="metres (default 0.05)")
    parser.add_argument("--json", help="also write the JSON to this file")
    args = parser.parse_args(argv)
    if (args.run is None) == (args.sidecar is None):
        fail("give a run directory or --sidecar FILE, one of them")
    if args.sidecar is not None:
        if any(v is not None for v in (args.from_s, args.to_s, args.every, args.poses)):
            fail("--sidecar takes the composite's own window: no --from, --to, --every, --poses")
        heights = from_sidecar(args.sidecar)
    else:
        if not os.path.isdir(args.run):
            fail(f"{args.run}: no such run directory")
        window = []
        for flag, value in (("--from", args.from_s), ("--to", args.to_s),
                            ("--every", args.every), ("--poses", args.poses)):
            if value is not None:
                window += [flag, str(value)]
        heights = measured(args.run, window)
    try:
        out = summarise(heights, args.near)
    except ValueError as e:
        fail(str(e))
    text = json.dumps(out, indent=2)
    if args.json:
        try:
            with open(args.json, "w") as f:
                f.write(text + "\n")
        except OSError as e:
            fail(f"{args.json}: cannot write ({e.strerror})")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
