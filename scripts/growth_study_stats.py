#!/usr/bin/python3
"""Statistics and figures of scripts/growth_study.sh (issue 16).

Usage:
    /usr/bin/python3 scripts/growth_study_stats.py STUDY_DIR FIG_DIR

STUDY_DIR holds runs named SCENE-METHOD-seedN (scene alone or table; method fixed3, fixed4
or grown), each with summary.json, model*.json and plan_target.json. Prints a Markdown
table per scene (mean and sample standard deviation over seeds, and the seeds' values) and
writes into FIG_DIR:
  growth_samples_<scene>.png  the grown states of each seed's grown run drawn in the joint
                              space of the paper's Figure 7 (the lattice's dots, added
                              states as stars numbered by seed)
  growth_states.png           states of the right arm over robot time, every run
  growth_planning.png         the planning measures per method and scene, seeds as dots
Bad input raises an exception naming the file. Debian's /usr/bin/python3 (numpy,
matplotlib).
"""

import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report  # noqa: E402
from curious_import import import_curious  # noqa: E402

stats = import_curious("growth_study_stats").stats

METHODS = ["fixed3", "fixed4", "grown"]
LABELS = {"fixed3": "fixed 3^4", "fixed4": "fixed 4^4", "grown": "grown from 3^4"}
COLOURS = {"fixed3": "#0072B2", "fixed4": "#E69F00", "grown": "#D55E00"}
NAME = re.compile(r"^(alone|table)-(fixed3|fixed4|grown)-seed(\d+)$")


def load_json(path):
    try:
        return stats.read_json_object(os.path.dirname(path), os.path.basename(path))
    except stats.RunFileError as e:
        raise RuntimeError(str(e)) from None


def arm_section(summary, path):
    """The right arm's section: the summary itself (one agent) or agents.right_arm."""
    if "agents" in summary:
        if "right_arm" not in summary["agents"]:
            raise RuntimeError("%s: no agent right_arm" % path)
        return summary["agents"]["right_arm"]
    return summary


def read_runs(study):
    runs = []
    for name in sorted(os.listdir(study)):
        m = NAME.match(name)
        if not m:
            continue
        path = os.path.join(study, name)
        if not os.path.isfile(os.path.join(path, "plan_target.json")):
            print("%s: not planned yet, left out" % path, file=sys.stderr)
            continue
        summary = load_json(os.path.join(path, "summary.json"))
        plan = load_json(os.path.join(path, "plan_target.json"))
        arm = arm_section(summary, path)
        runs.append({
            "scene": m.group(1), "method": m.group(2), "seed": int(m.group(3)), "path": path,
            "summary": summary, "arm": arm, "plan": plan, "rest": read_rest(path),
        })
    if not runs:
        raise RuntimeError("%s: no runs named SCENE-METHOD-seedN" % study)
    return runs


def read_rest(path):
    """plan_rest.jsonl (scripts/growth_rest_study.sh): one plan result per line, each one
    trial; None when the run has none."""
    name = os.path.join(path, "plan_rest.jsonl")
    if not os.path.isfile(name):
        return None
    trials = []
    with open(name, encoding="utf-8") as f:
        for number, line in enumerate(f, start=1):
            try:
                trials.append(json.loads(line)["runs"][0])
            except (ValueError, KeyError, IndexError) as e:
                raise RuntimeError("%s:%d: not a plan result (%s)" % (name, number, e)) from e
    if not trials:
        raise RuntimeError("%s: empty" % name)
    return trials


def rest_rate(run, key):
    if run["rest"] is None:
        return float("nan")
    return 100.0 * sum(t[key] for t in run["rest"]) / len(run["rest"])


def rest_mean(run, key):
    if run["rest"] is None:
        return float("nan")
    return sum(t[key] for t in run["rest"]) / len(run["rest"])


def mean_sd_cell(values):
    """'mean ± sd (v1, v2, ...)'; sd is the sample standard deviation; nan when a run
    lacks the measure (no rest targets)."""
    if any(math.isnan(v) for v in values):
        mean, sd = math.nan, math.nan if len(values) > 1 else 0.0
    else:
        s = stats.spread(values)
        mean, sd = s.mean, s.sd
    shown = ", ".join("%.4g" % v for v in values)
    return "%.4g ± %.2g (%s)" % (mean, sd, shown)


MEASURES = [
    ("states", lambda r: r["arm"]["states_total"]),
    ("states added", lambda r: r["arm"].get("states_added", 0)),
    ("transitions", lambda r: r["arm"]["transitions"]),
    ("exploration robot time (h)", lambda r: r["summary"]["robot_seconds"] / 3600.0),
    # Every deflected transition is also blocked here, so the two are not added.
    ("blocked (% of transitions)", lambda r: 100.0 * r["arm"]["blocked"] / r["arm"]["transitions"]),
    ("deflected into another state (% of transitions)",
     lambda r: 100.0 * r["arm"]["deflected"] / r["arm"]["transitions"]),
    ("targets within 5° (%)", lambda r: 100.0 * r["plan"]["within_rate"]),
    ("mean final distance (°)", lambda r: r["plan"]["mean_final_distance_deg"]),
    ("median final distance (°)", lambda r: r["plan"]["median_final_distance_deg"]),
    ("plan robot time per target (s)", lambda r: r["plan"]["mean_robot_seconds"]),
    ("direct move, no model: within 5° (%)", lambda r: 100.0 * r["plan"]["direct_within_rate"]),
    ("direct move, no model: mean final distance (°)",
     lambda r: r["plan"]["direct_mean_final_distance_deg"]),
    ("rest targets: within 5° (%)", lambda r: rest_rate(r, "within_tolerance")),
    ("rest targets: mean final distance (°)", lambda r: rest_mean(r, "final_distance_deg")),
    ("rest targets: plan robot time (s)", lambda r: rest_mean(r, "robot_seconds")),
    ("rest targets, direct move: within 5° (%)",
     lambda r: rest_rate(r, "direct_within_tolerance")),
    ("rest targets, direct move: mean final distance (°)",
     lambda r: rest_mean(r, "direct_final_distance_deg")),
    ("rest targets: target's state reached (%)", lambda r: rest_rate(r, "reached_goal_state")),
    ("target's state reached (%)",
     lambda r: 100.0 * sum(x["reached_goal_state"] for x in r["plan"]["runs"])
     / len(r["plan"]["runs"])),
]


def print_tables(runs):
    for scene in ("alone", "table"):
        mine = [r for r in runs if r["scene"] == scene]
        if not mine:
            continue
        methods = [m for m in METHODS if any(r["method"] == m for r in mine)]
        seeds = sorted({r["seed"] for r in mine})
        trials = {r["plan"]["trials"] for r in mine}
        print("\n%s (seeds %s; %s targets per model):\n" % (scene, ", ".join(map(str, seeds)),
                                                           "/".join(map(str, sorted(trials)))))
        print("| measure | " + " | ".join(LABELS[m] for m in methods) + " |")
        print("|---|" + "---|" * len(methods))
        for label, of in MEASURES:
            cells = []
            for m in methods:
                values = [of(r) for r in sorted(mine, key=lambda r: r["seed"]) if r["method"] == m]
                cells.append(mean_sd_cell(values))
            print("| %s | %s |" % (label, " | ".join(cells)))


def model_of(run):
    name = "model_right_arm.json" if "agents" in run["summary"] else "model.json"
    rd = report.Reader(run["path"])
    model = report.read_model(rd, os.path.join(run["path"], name), name,
                              run["arm"]["states_total"], run["arm"]["k"])
    return rd, model


def fig_samples(runs, out, written):
    for scene in ("alone", "table"):
        grown = sorted((r for r in runs if r["scene"] == scene and r["method"] == "grown"),
                       key=lambda r: r["seed"])
        if not grown:
            continue
        fig, ax, legend_ax = report.lattice_figure(12.0, 9.0)
        lattice = None
        handles = []
        for i, run in enumerate(grown):
            rd, model = model_of(run)
            lat = report.Lattice(rd, model, run["arm"]["joints"], "model")
            if lattice is None:
                lattice = lat
                lat.draw_frame(ax, index_labels=False)
            pts = lat.pos[lat.added]
            colour = report.SA_COLOURS[i % len(report.SA_COLOURS)]
            handles.append(ax.scatter(pts[:, 0], pts[:, 1], marker="*", s=90, color=colour,
                                      edgecolor="black", linewidth=0.4, zorder=7,
                                      label="seed %d: %d added" % (run["seed"], len(pts))))
        legend_ax.legend(handles=handles, loc="upper left", title="added states")
        legend_ax.axis("off")
        fig.suptitle("States added by growth from the 3^4 lattice (%s), in the joint space of "
                     "Figure 7\nblack: the lattice's samples; stars: added samples, placed "
                     "between the lattice's levels" % scene)
        path = os.path.join(out, "growth_samples_%s.png" % scene)
        fig.savefig(path, dpi=report.DPI, facecolor="white")
        plt.close(fig)
        written.append(path)


def fig_states(runs, out, written):
    fig, axes = plt.subplots(1, 2, figsize=(11.0, 4.2), constrained_layout=True, sharey=True)
    for ax, scene in zip(axes, ("alone", "table")):
        for run in sorted(runs, key=lambda r: (r["method"], r["seed"])):
            if run["scene"] != scene:
                continue
            arm, m = run["arm"], run["method"]
            end_h = run["summary"]["robot_seconds"] / 3600.0
            if m == "grown":
                initial = arm["states_total"] - arm["states_added"]
                t = [0.0] + [row[1] / 3600.0 for row in arm["growth"]["states_over_time"]]
                n = [initial] + [row[2] for row in arm["growth"]["states_over_time"]]
                ax.step(t + [end_h], n + [n[-1]], where="post", color=COLOURS[m], lw=1.4,
                        label=LABELS[m] if run["seed"] == 1 else None)
            else:
                ax.plot([0, end_h], [arm["states_total"]] * 2, color=COLOURS[m], lw=1.4,
                        ls="--", label=LABELS[m] if run["seed"] == 1 else None)
        ax.set_title(scene)
        ax.set_xlabel("robot time of exploration (h)")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="center right")
    axes[0].set_ylabel("states of the right arm")
    fig.suptitle("States over time (each line a seed)")
    path = os.path.join(out, "growth_states.png")
    fig.savefig(path, dpi=report.DPI, facecolor="white")
    plt.close(fig)
    written.append(path)


def fig_planning(runs, out, written):
    measures = [("random targets within 5° (%)", lambda r: 100.0 * r["plan"]["within_rate"]),
                ("random: mean final distance (°)",
                 lambda r: r["plan"]["mean_final_distance_deg"]),
                ("rest targets within 5° (%)", lambda r: rest_rate(r, "within_tolerance")),
                ("rest: mean final distance (°)", lambda r: rest_mean(r, "final_distance_deg")),
                ("plan robot time per random target (s)",
                 lambda r: r["plan"]["mean_robot_seconds"]),
                ("plan robot time per rest target (s)", lambda r: rest_mean(r, "robot_seconds"))]
    scenes = [s for s in ("alone", "table") if any(r["scene"] == s for r in runs)]
    fig, axes = plt.subplots(len(scenes), len(measures), figsize=(20.0, 3.6 * len(scenes)),
                             constrained_layout=True, squeeze=False)
    for row, scene in enumerate(scenes):
        for col, (label, of) in enumerate(measures):
            ax = axes[row][col]
            for i, m in enumerate(METHODS):
                values = [of(r) for r in runs if r["scene"] == scene and r["method"] == m]
                if not values:
                    continue
                ax.bar(i, np.mean(values), color=COLOURS[m], alpha=0.55, width=0.6)
                if len(values) > 1:
                    ax.errorbar(i, np.mean(values), yerr=np.std(values, ddof=1), color="black",
                                capsize=4, lw=1.2)
                ax.scatter([i] * len(values), values, color="black", s=14, zorder=5)
            ax.set_xticks(range(len(METHODS)))
            ax.set_xticklabels([LABELS[m] for m in METHODS], fontsize=8)
            ax.set_title("%s: %s" % (scene, label), fontsize=10)
    fig.suptitle("Planning to random valid targets and to blocked rest places, per method "
                 "(bar: mean over seeds, whisker: sd, dots: seeds)")
    path = os.path.join(out, "growth_planning.png")
    fig.savefig(path, dpi=report.DPI, facecolor="white")
    plt.close(fig)
    written.append(path)


def main(argv):
    if len(argv) != 3:
        raise SystemExit("usage: growth_study_stats.py STUDY_DIR FIG_DIR")
    study, out = argv[1], argv[2]
    if not os.path.isdir(study):
        raise RuntimeError("%s: not a directory" % study)
    os.makedirs(out, exist_ok=True)
    runs = read_runs(study)
    print_tables(runs)
    written = []
    fig_samples(runs, out, written)
    fig_states(runs, out, written)
    fig_planning(runs, out, written)
    print()
    for path in written:
        print(path)


if __name__ == "__main__":
    main(sys.argv)
