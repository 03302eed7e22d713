#!/usr/bin/python3
"""The paper's Figure 8 as a comparison: two composites (say curious and random, the same
window and viewpoint) side by side, each with its hands' heights above the table under it.

    /usr/bin/python3 scripts/figure8_side_by_side.py LEFT_FIGURES RIGHT_FIGURES --out FILE.png
        [--labels LEFT,RIGHT] [--view perspective|front|side|top] [--near M]

LEFT_FIGURES and RIGHT_FIGURES are what `curious render RUN --out DIR --from 0 --to 3600
--every 30` writes: composite.png (composite_VIEW.png for another view) and its sidecar
composite.json, which says the window and spacing shown and holds each hand's height in
every pose drawn. The two must have been asked for the same window and spacing (each
is cut at its own run's end). Under each picture: its
label, the window and spacing, and per hand the median height above the table top (IQR)
and the share of poses within --near metres (default 0.05) of it, as scripts/hand_heights.py
computes them. Also writes FILE.json with both summaries.

Bad input prints one line `figure8_side_by_side: <what is wrong>` on stderr and exits 2;
nothing is written then.
"""

import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

import hand_heights  # noqa: E402
from curious_import import fail as script_fail, one_line_parser  # noqa: E402

PROG = "figure8_side_by_side"
VIEWS = ("perspective", "front", "side", "top")


def fail(what):
    script_fail(PROG, what)


def read_side(folder, view, near):
    """(picture, sidecar's composite, summarised heights) of one figure folder."""
    if not os.path.isdir(folder):
        fail(f"{folder}: no such figure directory")
    name = "composite.png" if view == "perspective" else f"composite_{view}.png"
    picture = os.path.join(folder, name)
    sidecar = os.path.join(folder, "composite.json")
    for path in (picture, sidecar):
        if not os.path.isfile(path):
            fail(f"{path}: no such file (render the run with `curious render RUN --out {folder}`)")
    try:
        with open(sidecar) as f:
            about = json.load(f)["composite"]
        window = about["window"]
        about["every_s"], about["poses"], window["from_s"], window["to_s"]
    except OSError as e:
        fail(f"{sidecar}: cannot read ({e.strerror})")
    except json.JSONDecodeError as e:
        fail(f"{sidecar}: not valid JSON ({e.msg}, line {e.lineno})")
    except (KeyError, TypeError) as e:
        fail(f"{sidecar}: not a composite's sidecar (no {e})")
    if "hand_heights" not in about:
        fail(f"{sidecar}: no hand heights (the run's world has no table)")
    try:
        heights = hand_heights.summarise(about["hand_heights"], near)
    except ValueError as e:
        fail(f"{sidecar}: {e}")
    try:
        image = matplotlib.image.imread(picture)
    except (OSError, ValueError, SyntaxError) as e:
        fail(f"{picture}: not a PNG picture ({e})")
    return image, about, heights


def asked(about):
    """The window and spacing asked for: two runs of different lengths, both cut at their
    ends, still show the same request."""
    window = about["window"]
    return (window.get("asked_from_s", window["from_s"]), window.get("asked_to_s", window["to_s"]),
            about["every_s"])


def shown(about):
    """The window and spacing, as the caption says them."""
    window = about["window"]
    text = f"{window['from_s']:.0f}-{window['to_s']:.0f} s of robot time"
    if window.get("cut_at_end"):
        text += " (the run's end)"
    if about["every_s"] is not None:
        text += f", a pose every {about['every_s']:g} s"
    return text + f": {about['poses']} poses"


def caption(label, about, heights):
    lines = [label, shown(about)]
    near_cm = 100 * heights["near_m"]
    for part, s in heights["summary"].items():
        if part == "all":
            continue
        lines.append(f"{part}: median {100 * s['median_m']:.1f} cm above the table "
                     f"(IQR {100 * s['q25_m']:.1f}-{100 * s['q75_m']:.1f}), "
                     f"within {near_cm:g} cm in {100 * s['near_share']:.0f} %")
    return "\n".join(lines)



def main(argv=None):
    parser = one_line_parser(PROG, description=__doc__.splitlines()[0])
    parser.add_argument("left")
    parser.add_argument("right")
    parser.add_argument("--out", required=True, help="the picture to write (.png)")
    parser.add_argument("--labels", default="curious,random")
    parser.add_argument("--view", default="perspective")
    parser.add_argument("--near", type=float, default=0.05)
    args = parser.parse_args(argv)
    if not args.out.endswith(".png"):
        fail(f"--out {args.out}: must end in .png")
    if args.view not in VIEWS:
        fail(f"--view {args.view}: not one of {', '.join(VIEWS)}")
    labels = args.labels.split(",")
    if len(labels) != 2 or not all(labels):
        fail(f"--labels {args.labels!r}: two names, comma-separated")
    if not (math.isfinite(args.near) and args.near >= 0):
        fail(f"--near {args.near}: must be a distance >= 0, metres")
    sides = [read_side(folder, args.view, args.near) for folder in (args.left, args.right)]
    (_, left, _), (_, right, _) = sides
    if asked(left) != asked(right):
        fail(f"the two composites show different windows or spacings: {shown(left)}; "
             f"{shown(right)}")
    out_dir = os.path.dirname(os.path.abspath(args.out))
    if not os.path.isdir(out_dir):
        fail(f"--out {args.out}: no such directory {out_dir}")

    figure, axes = plt.subplots(1, 2, figsize=(12, 5.6))
    for axis, label, (image, about, heights) in zip(axes, labels, sides):
        axis.imshow(image)
        axis.set_axis_off()
        axis.set_title(caption(label, about, heights), fontsize=8, y=-0.02, va="top", loc="left")
    figure.subplots_adjust(left=0.01, right=0.99, top=0.99, bottom=0.16, wspace=0.03)
    figure.savefig(args.out, dpi=150)
    plt.close(figure)
    summaries = {label: {"figures": folder, "window": about["window"], "every_s": about["every_s"],
                         "poses": about["poses"], "near_m": heights["near_m"],
                         "summary": heights["summary"]}
                 for label, folder, (_, about, heights) in zip(labels, (args.left, args.right),
                                                               sides)}
    with open(os.path.splitext(args.out)[0] + ".json", "w") as f:
        json.dump(summaries, f, indent=2)
        f.write("\n")
    print(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
