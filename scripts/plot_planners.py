#!/usr/bin/python3
"""The planner comparison's figures (issue 13).

Usage:
    /usr/bin/python3 scripts/plot_planners.py OUT/planners.json OUT/planners.png [OUT/planner_tradeoff.png]

Reads what `curious compare-planners` writes: planners.json's "runs" list, one object per
planner (mdp at each off-plan cost) and scenario, pooled over the models, each with planner,
off_plan_cost (mdp), scenario, trials, reach_rate, first_attempt_rate, off_plan_step_share,
mean_steps, robot_seconds_quartiles and per_model (first_attempt_rate per model).

planners.png, one panel per measure, a group of bars per scenario, a bar per planner (mdp at
cost 0): first-attempt success and reach rate (%, with each model's value as a dot), the
share of steps off the plan (%), contacts per trial, and robot time to arrival (median,
quartiles as a bar).

planner_tradeoff.png, one panel per scenario: first-attempt success against mean steps to
arrival, mdp at each off-plan cost joined in order of cost (the risk-averse knob), graph as
a single point; bars span the models' values. prm's paths are half again as long and would
squeeze the axis; it is in planners.png.

Bad input prints one line `plot_planners: <file>: <what is wrong>` on stderr and exits 2.
Run with Debian's /usr/bin/python3 (matplotlib); planners.json is read by
curious.stats.read_planners_json (the built package: scripts/curious_import.py).
"""

import sys

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from curious_import import fail as script_fail, import_curious  # noqa: E402

PROG = "plot_planners"
stats = import_curious(PROG).stats

# Okabe-Ito colours, one per planner; markers tell them apart in grey too.
STYLE = {"direct": ("#D55E00", "D"), "mdp": ("#0072B2", "o"), "graph": ("#E69F00", "s"),
         "prm": ("#009E73", "^"), "rrt-connect": ("#CC79A7", "v")}


def fail(path, what):
    script_fail(PROG, f"{path}: {what}")


def number_or_none(value):
    return None if value is None else float(value)


def load(path):
    try:
        # Only the pooled records are drawn, so their trials' keys are not checked here.
        data = stats.read_planners_json(path)
    except ValueError as e:
        script_fail(PROG, str(e))
    runs = data.get("runs") if isinstance(data, dict) else None
    if not isinstance(runs, list) or not runs:
        fail(path, 'no "runs" list')
    rows = []
    for run in runs:
        try:
            quartiles = run.get("robot_seconds_quartiles")
            rows.append({
                "planner": str(run["planner"]),
                "cost": float(run.get("off_plan_cost", 0.0)),
                "scenario": str(run["scenario"]),
                "trials": int(run["trials"]),
                "reach": 100.0 * float(run["reach_rate"]),
                "first": 100.0 * float(run["first_attempt_rate"]),
                "off_plan": None if run["off_plan_step_share"] is None
                else 100.0 * float(run["off_plan_step_share"]),
                "steps": number_or_none(run["mean_steps"]),
                "contacts": float(run["contacts"]) / max(int(run["trials"]), 1),
                "robot": None if quartiles is None else [float(q) for q in quartiles],
                "first_per_model": [100.0 * float(v)
                                    for v in run["per_model"]["first_attempt_rate"]],
                "reach_per_model": [100.0 * float(v) for v in run["per_model"]["reach_rate"]],
            })
        except (KeyError, TypeError, ValueError) as e:
            fail(path, f"a run lacks a usable field ({e})")
    return data, rows


def scenarios_of(rows):
    seen = []
    for row in rows:
        if row["scenario"] not in seen:
            seen.append(row["scenario"])
    return seen


def measures_figure(data, rows, out):
    scenarios = scenarios_of(rows)
    base = [r for r in rows if r["cost"] == 0.0]
    planners = [p for p in STYLE if any(r["planner"] == p for r in base)]
    fig, axes = plt.subplots(2, 3, figsize=(14, 7.2))
    panels = [("first", "first-attempt success (%)", "first_per_model"),
              ("reach", "goals reached (%)", "reach_per_model"),
              ("off_plan", "steps off the plan (%)", None),
              ("contacts", "contacts per trial (steps near an obstacle)", None),
              ("robot", "robot time to arrival (s)", None)]
    axes[1][2].axis("off")
    width = 0.8 / max(len(planners), 1)
    for ax, (key, label, per_model) in zip(axes.flat, panels):
        for j, planner in enumerate(planners):
            colour, marker = STYLE[planner]
            for i, scenario in enumerate(scenarios):
                row = next((r for r in base if r["planner"] == planner
                            and r["scenario"] == scenario), None)
                if row is None or row[key] is None:
                    continue
                x = i + (j - (len(planners) - 1) / 2) * width
                if key == "robot":
                    q1, median, q3 = row["robot"]
                    ax.bar(x, q3 - q1, width, bottom=q1, color=colour, alpha=0.35,
                           edgecolor="black", linewidth=0.5)
                    ax.plot([x - width / 2, x + width / 2], [median, median], color="black")
                else:
                    ax.bar(x, row[key], width, color=colour, edgecolor="black", linewidth=0.5,
                           label=planner if i == 0 else None)
                    if per_model:
                        ax.plot([x] * len(row[per_model]), row[per_model], marker, ms=3,
                                color="black", linestyle="none")
        ax.set_xticks(range(len(scenarios)))
        ax.set_xticklabels(scenarios, fontsize=8)
        ax.set_ylabel(label)
        ax.spines["top"].set_visible(False)
        ax.spines["right"].set_visible(False)
    axes[0][0].legend(fontsize=8, frameon=False)
    axes[0][0].set_ylim(0, 105)
    axes[0][1].set_ylim(0, 105)
    axes[1][1].set_title("median, quartiles shaded", fontsize=8)
    axes[0][2].set_title("pooled over every trial's steps", fontsize=8)
    axes[1][0].set_title("the world's events: the hand within 2 cm of the table or box",
                         fontsize=8)
    models = len(data.get("models", [])) or 1
    trials = max(r["trials"] for r in rows)
    fig.suptitle(f"planners on {data.get('agent', 'the arm')}'s learned models: {models} "
                 f"model(s), {trials} trials per planner and scenario; dots: each model",
                 fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    save(fig, out)


def tradeoff_figure(rows, out):
    scenarios = scenarios_of(rows)
    fig, axes = plt.subplots(1, len(scenarios), figsize=(4.4 * len(scenarios), 4.2),
                             squeeze=False)
    for ax, scenario in zip(axes[0], scenarios):
        here = [r for r in rows if r["scenario"] == scenario and r["steps"] is not None]
        mdp = sorted((r for r in here if r["planner"] == "mdp"), key=lambda r: r["cost"])
        colour, marker = STYLE["mdp"]
        ax.plot([r["steps"] for r in mdp], [r["first"] for r in mdp], "-", color=colour,
                marker=marker, label="mdp, off-plan cost c")
        for i, r in enumerate(mdp):
            low, high = min(r["first_per_model"]), max(r["first_per_model"])
            ax.plot([r["steps"]] * 2, [low, high], color=colour, linewidth=0.8)
            # Alternate sides: neighbouring costs often land on nearly the same point.
            ax.annotate(f"c={r['cost']:g}", (r["steps"], r["first"]), textcoords="offset points",
                        xytext=(5, -10) if i % 2 else (5, 4), fontsize=7, color=colour)
        # PRM's paths are another scale of length; it is in planners.png, not on this axis.
        for planner in ("graph",):
            for r in (r for r in here if r["planner"] == planner):
                colour, marker = STYLE[planner]
                ax.plot(r["steps"], r["first"], marker, color=colour, ms=8, label=planner)
                low, high = min(r["first_per_model"]), max(r["first_per_model"])
                ax.plot([r["steps"]] * 2, [low, high], color=colour, linewidth=0.8)
        lowest = min([min(r["first_per_model"]) for r in here if r["planner"] != "prm"] or [0.0])
        ax.set_ylim(max(0.0, lowest - 5.0), 101.0)
        ax.set_title(scenario, fontsize=9)
        ax.set_xlabel("mean steps to arrival")
        ax.set_ylabel("first-attempt success (%)")
        ax.spines["top"].set_visible(False)
        ax.spines["right"].set_visible(False)
        ax.legend(fontsize=7, frameon=False)
    fig.suptitle("mdp's risk-averse knob: path length against first-attempt success\n"
                 "(bars: the models' range; prm is in planners.png)", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    save(fig, out)


def save(fig, out):
    try:
        fig.savefig(out, dpi=150)
    except OSError as e:
        fail(out, f"cannot write ({e.strerror})")
    plt.close(fig)
    print(out)


def main(argv):
    if len(argv) not in (3, 4):
        print("usage: plot_planners.py PLANNERS_JSON OUT_PNG [TRADEOFF_PNG]", file=sys.stderr)
        sys.exit(2)
    data, rows = load(argv[1])
    measures_figure(data, rows, argv[2])
    if len(argv) == 4:
        tradeoff_figure(rows, argv[3])


if __name__ == "__main__":
    main(sys.argv)
