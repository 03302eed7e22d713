#!/usr/bin/python3
"""A strip of frames of recorded plan trials, one row a trial, from one viewpoint: to see
the direct move rest against an obstacle where a plan goes round it.

    /usr/bin/python3 scripts/trial_strip.py TRIAL_DIR... --out STRIP.png [--frames N]
        [--view NAME] [--width PX] [--height PX]

A TRIAL_DIR is what `curious compare-planners --record-trials` writes
(OUT/trials/model<i>-<planner>-<scenario>-trial<t>/: spec.yaml, poses.csv and trial.json);
its row is labelled by the planner trial.json names (mdp at an off-plan cost with its cost),
whatever the directory is called. Each row shows --frames frames (default 6), evenly
spaced in robot time from the trial's first sample to its last, each the pose of the sample
nearest that time (`curious render DIR --from --to --every` around it: snapshot_VIEW.png).
Every frame is seen through one camera: the one `curious render` fits to the widest of the
trials' whole motions (largest camera distance), passed to the others with --camera-from,
so the rows compare. --view is one of render's views (default side).

Writes STRIP.png and STRIP.json (each row's directory, planner, frames' robot times from the
trial's start, the camera). The program is $CURIOUS_BIN, else build/curious. Bad input
prints one line `trial_strip: <what is wrong>` on stderr and exits 2.
"""

import json
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from curious_import import fail as script_fail, one_line_parser, run_curious  # noqa: E402

PROG = "trial_strip"


def fail(what):
    script_fail(PROG, what)


def render(args):
    run_curious(PROG, ["render", *args])


def planner_of(trial_dir):
    """A recorded trial's planner as its row is labelled, from its trial.json
    (src/cli/trial_recordings.h): "mdp (off-plan cost c)" for mdp at a cost c > 0."""
    path = os.path.join(trial_dir, "trial.json")
    try:
        with open(path) as f:
            trial = json.load(f)
    except OSError as e:
        fail(f"{path}: cannot read ({e.strerror})")
    except ValueError as e:
        fail(f"{path}: not valid JSON ({e})")
    planner = trial.get("planner") if isinstance(trial, dict) else None
    cost = trial.get("off_plan_cost", 0.0) if isinstance(trial, dict) else None
    if not isinstance(planner, str) or not planner:
        fail(f'{path}: no "planner" (a name)')
    if isinstance(cost, bool) or not isinstance(cost, (int, float)):
        fail(f'{path}: "off_plan_cost" must be a number')
    # The directory's name gives mdp's cost as %g; so does the label.
    return f"{planner} (off-plan cost {cost:g})" if planner == "mdp" and cost > 0 else planner


def sample_times(trial_dir):
    """The robot times of a trial's samples (poses.csv's first column), checked."""
    path = os.path.join(trial_dir, "poses.csv")
    if not os.path.isdir(trial_dir):
        fail(f"{trial_dir}: no such directory")
    if not all(os.path.isfile(os.path.join(trial_dir, name))
               for name in ("poses.csv", "spec.yaml", "trial.json")):
        fail(f"{trial_dir}: not a recorded trial (no poses.csv, spec.yaml and trial.json; "
             "compare-planners --record-trials writes them)")
    times = []
    with open(path) as f:
        header = f.readline()
        if not header.startswith("robot_s,"):
            fail(f"{path}: its header does not start with robot_s")
        for number, line in enumerate(f, start=2):
            if not line.strip():
                continue
            try:
                times.append(float(line.split(",", 1)[0]))
            except ValueError:
                fail(f"{path}:{number}: robot_s is not a number")
    if len(times) < 2:
        fail(f"{path}: fewer than two samples")
    return times


def frame_times(times, frames):
    """`frames` times evenly from the first sample to the last, each moved to the nearest
    sample, and half the smallest gap between samples (the window around each)."""
    first, last = times[0], times[-1]
    wanted = [first + (last - first) * i / (frames - 1) for i in range(frames)]
    chosen = [min(times, key=lambda t: abs(t - w)) for w in wanted]
    gaps = [b - a for a, b in zip(times, times[1:]) if b > a]
    return chosen, (min(gaps) / 2 if gaps else 0.05)


def main(argv):
    parser = one_line_parser(PROG, description=__doc__.split("\n\n")[0])
    parser.add_argument("trials", nargs="+", help="recorded trial directories, one row each")
    parser.add_argument("--out", required=True, help="the strip, a .png")
    parser.add_argument("--frames", type=int, default=6)
    parser.add_argument("--view", default="side")
    parser.add_argument("--width", type=int, default=400)
    parser.add_argument("--height", type=int, default=300)
    args = parser.parse_args(argv[1:])
    if not 2 <= args.frames <= 20:
        fail(f"--frames must be 2..20, not {args.frames}")
    if not args.out.endswith(".png"):
        fail(f"--out {args.out}: must end in .png")
    rows = [(d, sample_times(d), planner_of(d)) for d in args.trials]
    with tempfile.TemporaryDirectory() as tmp:
        # One camera for every frame: each trial's whole motion is fitted, the widest kept.
        cameras = []
        for i, (trial, _, _) in enumerate(rows):
            out = os.path.join(tmp, f"fit{i}")
            render([trial, "--every", "0.5", "--views", args.view, "--width", str(args.width),
                    "--height", str(args.height), "--out", out])
            with open(os.path.join(out, "composite.json")) as f:
                camera = json.load(f)["composite"]["cameras"][args.view]
            cameras.append((camera["distance_m"], os.path.join(out, "composite.json"), camera))
        _, camera_file, camera = max(cameras, key=lambda c: c[0])
        grid, record = [], []
        for i, (trial, times, planner) in enumerate(rows):
            chosen, half = frame_times(times, args.frames)
            images = []
            for j, t in enumerate(chosen):
                out = os.path.join(tmp, f"row{i}-frame{j}")
                render([trial, "--from", "%.6f" % max(0.0, t - half), "--to", "%.6f" % (t + half),
                        "--every", "%.6f" % (2 * half), "--views", args.view, "--width",
                        str(args.width), "--height", str(args.height), "--camera-from",
                        camera_file, "--out", out])
                images.append(mpimg.imread(os.path.join(out, f"snapshot_{args.view}.png")))
            grid.append(images)
            record.append({"trial": trial, "planner": planner,
                           "frames_s": [round(t - times[0], 6) for t in chosen],
                           "duration_s": round(times[-1] - times[0], 6)})
    fig, axes = plt.subplots(len(grid), args.frames, squeeze=False,
                             figsize=(2.2 * args.frames, 1.75 * len(grid) + 0.2))
    for i, images in enumerate(grid):
        for j, image in enumerate(images):
            ax = axes[i][j]
            ax.imshow(image)
            ax.set_xticks([])
            ax.set_yticks([])
            ax.set_title("%.1f s" % record[i]["frames_s"][j], fontsize=8)
        axes[i][0].set_ylabel(record[i]["planner"], fontsize=9)
    fig.tight_layout(pad=0.3)
    fig.savefig(args.out, dpi=150, facecolor="white")
    plt.close(fig)
    with open(args.out[:-4] + ".json", "w") as f:
        json.dump({"view": args.view, "camera": camera, "rows": record}, f, indent=1)
    print(args.out)


if __name__ == "__main__":
    main(sys.argv)
