#!/usr/bin/python3
"""The planner comparison's figure: reach rate and planning time per planner, static vs disturbed.

Usage:
    /usr/bin/python3 scripts/plot_planners.py OUT/planners.json OUT/planners.png

Reads what `curious compare-planners` writes (planners.json: a "runs" list, one object per
planner and condition, each with planner, scene, disturb, trials, reached, reach_rate,
plan_wall_ms and, for prm, build.wall_s) and draws two panels side by side:
  left:  reach rate (%) per planner, a bar for the static scene and one with the torso moving;
  right: planning time of one query (ms, log scale) the same way, with the PRM's one-off
         build time marked for comparison.
Bad input prints one line `plot_planners: <file>: <what is wrong>` on stderr and exits 2.

Run with Debian's /usr/bin/python3 (matplotlib); standard library and matplotlib only.
"""

import json
import sys

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

PLANNERS = ["mdp", "graph", "prm"]
# Okabe-Ito colours; hatching tells the conditions apart in grey too.
# The static condition, and the disturbed one: whichever part the run's world disturbs with
# (the iCub table's torso; the spec's `disturbance`), named from the runs themselves.
STATIC = ("none", "static", "#0072B2", "")
DISTURBED_STYLE = ("#E69F00", "//")


def fail(path, what):
    print(f"plot_planners: {path}: {what}", file=sys.stderr)
    sys.exit(2)


def load(path):
    try:
        with open(path) as f:
            data = json.load(f)
    except OSError as e:
        fail(path, f"cannot read ({e.strerror})")
    except json.JSONDecodeError as e:
        fail(path, f"not valid JSON ({e.msg}, line {e.lineno})")
    runs = data.get("runs") if isinstance(data, dict) else None
    if not isinstance(runs, list) or not runs:
        fail(path, 'no "runs" list')
    table = {}
    for run in runs:
        try:
            key = (str(run["planner"]), str(run["disturb"]))
            table[key] = {
                "scene": str(run["scene"]),
                "reach_rate": float(run["reach_rate"]),
                "reached": int(run["reached"]),
                "trials": int(run["trials"]),
                "plan_wall_ms": float(run["plan_wall_ms"]),
                "build_s": float(run["build"]["wall_s"]) if "build" in run else None,
            }
        except (KeyError, TypeError, ValueError) as e:
            fail(path, f"a run lacks a usable field ({e})")
    return data, table


def main(argv):
    if len(argv) != 3:
        print("usage: plot_planners.py PLANNERS_JSON OUT_PNG", file=sys.stderr)
        sys.exit(2)
    data, table = load(argv[1])
    disturbing = sorted({d for _, d in table if d != "none"})
    conditions = [STATIC] + [(d, d + " moving") + DISTURBED_STYLE for d in disturbing]
    planners = [p for p in PLANNERS if any((p, c[0]) in table for c in conditions)]
    planners += sorted({p for p, _ in table} - set(planners))

    fig, (ax_reach, ax_time) = plt.subplots(1, 2, figsize=(9.5, 4.4))
    width = 0.38
    for i, (disturb, label, colour, hatch) in enumerate(conditions):
        xs, reach, times = [], [], []
        for j, planner in enumerate(planners):
            run = table.get((planner, disturb))
            if run is None:
                continue
            xs.append(j + (i - 0.5) * width)
            reach.append(100.0 * run["reach_rate"])
            times.append(max(run["plan_wall_ms"], 1e-4))
        if not xs:
            continue
        scene = next(r["scene"] for (p, d), r in table.items() if d == disturb)
        name = f"{scene}, {label}"
        bars = ax_reach.bar(xs, reach, width, color=colour, hatch=hatch, edgecolor="black",
                            linewidth=0.6, label=name)
        for bar, value in zip(bars, reach):
            ax_reach.annotate(f"{value:.0f}", (bar.get_x() + bar.get_width() / 2, value),
                              ha="center", va="bottom", fontsize=8)
        ax_time.bar(xs, times, width, color=colour, hatch=hatch, edgecolor="black",
                    linewidth=0.6, label=name)

    builds = [(d, r["build_s"]) for (p, d), r in table.items() if p == "prm" and r["build_s"]]
    top = max([r["plan_wall_ms"] for r in table.values()] + [1000.0 * b for _, b in builds])
    for disturb, build_s in builds:
        style = "--" if disturb == "none" else ":"
        ax_time.axhline(1000.0 * build_s, color="#D55E00", linestyle=style, linewidth=1.2,
                        label=f"PRM build, {'static' if disturb == 'none' else 'torso moving'}"
                              f" ({build_s:.1f} s, once)")

    for ax in (ax_reach, ax_time):
        ax.set_xticks(range(len(planners)))
        ax.set_xticklabels(planners)
        ax.spines["top"].set_visible(False)
        ax.spines["right"].set_visible(False)
    ax_reach.set_ylim(0, 112)
    ax_reach.set_ylabel("goals reached (%)")
    trials = max(r["trials"] for r in table.values())
    ax_reach.set_title(f"reach rate, {trials} start/goal pairs")
    ax_time.set_yscale("log")
    ax_time.set_ylim(top=top * 20.0)
    ax_time.set_ylabel("wall time (ms)")
    ax_time.set_title("planning time per query")
    handles, labels = ax_time.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=8, frameon=False)
    fig.suptitle(f"planners on {data.get('agent', 'the arm')}'s learned model", fontsize=10)
    fig.tight_layout(rect=(0, 0.12, 1, 1))
    try:
        fig.savefig(argv[2], dpi=150)
    except OSError as e:
        fail(argv[2], f"cannot write ({e.strerror})")
    print(argv[2])


if __name__ == "__main__":
    main(sys.argv)
