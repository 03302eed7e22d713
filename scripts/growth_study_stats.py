#!/usr/bin/python3
"""Statistics and figures of the state-space growth study (studies/growth.yaml, issue 16).

Usage:
    /usr/bin/python3 scripts/growth_study_stats.py FIG_DIR RUN_DIR... | STUDY_DIR

Each run holds summary.json, spec.yaml, its model files and plan.json (the study's `plan`
step to random valid targets). Everything that tells runs apart comes from the runs: the
agent is the one plan.json planned for; the state space ("fixed 3^4", "fixed 4^4", "grown
from 3^4") is that agent's lattice and growth in spec.yaml; the world is summary.json's
experiment; the seed is its seed. A run without plan.json is left out (named on stderr).

Prints a Markdown table per experiment (mean and sample standard deviation over seeds, and
the seeds' values), and writes into FIG_DIR:
  growth_samples_<experiment>.png  the states each seed's grown run added, drawn in the joint
                                   space of the paper's Figure 7 (the lattice's dots, added
                                   states as stars coloured by seed)
  growth_states.png                the agent's states over robot time, every run
  growth_planning.png              the planning measures per state space and experiment,
                                   seeds as dots
then the figures' paths, one a line. Bad input: one line `growth_study_stats: ...` on
stderr, exit 2. Debian's /usr/bin/python3 (numpy, matplotlib, yaml).
"""

import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report  # noqa: E402
from curious_import import import_curious  # noqa: E402
from study_runs import read_spec, run_dirs  # noqa: E402

stats = import_curious("growth_study_stats").stats

# Okabe-Ito colours, one per state space in the order they are shown.
COLOURS = ["#0072B2", "#E69F00", "#D55E00", "#009E73", "#CC79A7", "#56B4E9"]


def agent_section(summary, agent, run):
    """The planned agent's part of the summary: the summary itself (one agent) or
    agents.AGENT."""
    if "agents" in summary:
        if agent not in summary["agents"]:
            raise ValueError(f"{run}: summary.json has no agent {agent}, which plan.json names")
        return summary["agents"][agent]
    if summary.get("agent") != agent:
        raise ValueError(f"{run}: summary.json is agent {summary.get('agent')}'s, plan.json "
                         f"planned for {agent}")
    return summary


def state_space(spec, agent, run):
    """(sort key, label) of the agent's state space: its lattice's levels per joint, and
    whether it grows."""
    settings = spec.get("agents", {}).get(agent)
    if not isinstance(settings, dict):
        raise ValueError(f"{run}: spec.yaml has no agent {agent}")
    joints, lattice = settings.get("joints"), settings.get("lattice")
    if not isinstance(joints, list) or not joints:
        raise ValueError(f"{run}: spec.yaml: agents.{agent}.joints is not a list of joints")
    if isinstance(lattice, list) and lattice:
        levels = len(lattice)
        space = f"{levels}^{len(joints)}"
    else:
        levels = math.inf
        space = "given samples"
    # A grow section means growth on (the spec reader fills in its defaults).
    grows = bool(settings.get("grow"))
    return (grows, levels), ("grown from " if grows else "fixed ") + space


def read_run(run):
    plan = stats.read_json_object(run, "plan.json")
    summary = stats.read_summary(run)
    agent = plan.get("agent")
    if not isinstance(agent, str):
        raise ValueError(f"{run}/plan.json: no agent")
    key, label = state_space(read_spec(run), agent, run)
    return {"path": run, "agent": agent, "summary": summary, "plan": plan,
            "arm": agent_section(summary, agent, run), "world": summary.get("experiment"),
            "seed": summary.get("seed"), "space": label, "space_key": key}


def read_runs(paths):
    runs, unplanned = [], []
    for run in run_dirs(paths):
        if os.path.isfile(os.path.join(run, "plan.json")):
            runs.append(read_run(run))
        else:
            unplanned.append(run)
    if not runs:
        raise ValueError(f"{' '.join(paths)}: no run with plan.json")
    for run in unplanned:
        print(f"{run}: not planned yet, left out", file=sys.stderr)
    seen = {}
    for r in runs:
        key = (r["world"], r["space"], r["seed"])
        if key in seen:
            raise ValueError(f"{r['path']}: the same experiment, state space and seed as "
                             f"{seen[key]}")
        seen[key] = r["path"]
    check_same_trials(runs)
    return runs


def check_same_trials(runs):
    """Runs of one world and seed are paired trial by trial (print_paired), so their plans
    must have met the same targets from the same starts."""
    first = {}
    for r in runs:
        ref = first.setdefault((r["world"], r["seed"]), r)
        if r is not ref and not same_trials(r, ref):
            raise ValueError(f"{r['path']}: its targets or starts differ from "
                             f"{ref['path']}'s (plan with the same seed and trials)")


def worlds(runs):
    return list(dict.fromkeys(r["world"] for r in runs))


def spaces(runs):
    """The state spaces, fixed ones first by their number of levels, then the grown."""
    keys = {r["space"]: r["space_key"] for r in runs}
    return sorted(keys, key=lambda label: keys[label])


def colour_of(runs):
    return {label: COLOURS[i % len(COLOURS)] for i, label in enumerate(spaces(runs))}


def mean_sd_cell(values):
    """'mean ± sd (v1, v2, ...)'; sd is the sample standard deviation (0 for one seed).
    A seed with nothing to measure (None) is shown as '-' and left out of the mean."""
    shown = ", ".join("-" if v is None else "%.4g" % v for v in values)
    values = [v for v in values if v is not None]
    if not values:
        return "- (%s)" % shown
    s = stats.spread(values)
    return "%.4g ± %.2g (%s)" % (s.mean, s.sd, shown)


def direct_missed(run):
    """The trials whose direct move (no model, the attractor on the target from the same
    start) ended outside the tolerance: the targets the reactive layer alone cannot reach,
    those behind an obstacle."""
    return [x for x in run["plan"]["runs"] if not x["direct_within_tolerance"]]


def within_where_direct_missed(run):
    missed = direct_missed(run)
    if not missed:
        return None
    return 100.0 * sum(x["within_tolerance"] for x in missed) / len(missed)


MEASURES = [
    ("states", lambda r: r["arm"]["states_total"]),
    ("states added", lambda r: r["arm"].get("states_added", 0)),
    ("transitions", lambda r: r["arm"]["transitions"]),
    ("exploration robot time (h)", lambda r: r["summary"]["robot_seconds"] / 3600.0),
    # Every deflected transition is also blocked here, so the two are not added.
    ("blocked (% of transitions)", lambda r: 100.0 * r["arm"]["blocked"] / r["arm"]["transitions"]),
    ("deflected into another state (% of transitions)",
     lambda r: 100.0 * r["arm"]["deflected"] / r["arm"]["transitions"]),
    ("targets within tolerance (%)", lambda r: 100.0 * r["plan"]["within_rate"]),
    ("mean final distance (°)", lambda r: r["plan"]["mean_final_distance_deg"]),
    ("median final distance (°)", lambda r: r["plan"]["median_final_distance_deg"]),
    ("plan robot time per target (s)", lambda r: r["plan"]["mean_robot_seconds"]),
    ("direct move, no model: within tolerance (%)",
     lambda r: 100.0 * r["plan"]["direct_within_rate"]),
    ("direct move, no model: mean final distance (°)",
     lambda r: r["plan"]["direct_mean_final_distance_deg"]),
    ("targets the direct move missed (n)", lambda r: len(direct_missed(r))),
    ("of those, within tolerance (%)", within_where_direct_missed),
    ("target's state reached (%)",
     lambda r: 100.0 * sum(x["reached_goal_state"] for x in r["plan"]["runs"])
     / len(r["plan"]["runs"])),
]


def measure(of, run):
    try:
        return of(run)
    except (KeyError, TypeError, ZeroDivisionError) as e:
        raise ValueError(f"{run['path']}: summary.json or plan.json lacks what a measure "
                         f"needs ({type(e).__name__}: {e})") from None


def print_tables(runs):
    for world in worlds(runs):
        mine = sorted((r for r in runs if r["world"] == world), key=lambda r: r["seed"])
        shown = [s for s in spaces(runs) if any(r["space"] == s for r in mine)]
        seeds = sorted({r["seed"] for r in mine})
        trials = sorted({r["plan"]["trials"] for r in mine})
        tolerance = sorted({r["plan"].get("tolerance_deg") for r in mine}, key=str)
        print("\n## %s, agent %s (seeds %s; %s targets per model, tolerance %s°)\n"
              % (world, "/".join(sorted({r["agent"] for r in mine})),
                 ", ".join(map(str, seeds)), "/".join(map(str, trials)),
                 "/".join(map(str, tolerance))))
        print("| measure | " + " | ".join(shown) + " |")
        print("|---|" + "---|" * len(shown))
        for label, of in MEASURES:
            cells = [mean_sd_cell([measure(of, r) for r in mine if r["space"] == s])
                     for s in shown]
            print("| %s | %s |" % (label, " | ".join(cells)))
        print_paired(mine, shown)


def same_trials(a, b):
    """Whether two runs' plans met the same targets from the same starts."""
    ta, tb = a["plan"]["runs"], b["plan"]["runs"]
    return len(ta) == len(tb) and all(
        x["target_deg"] == y["target_deg"] and x["start_deg"] == y["start_deg"]
        for x, y in zip(ta, tb))


def print_paired(mine, shown):
    """Each state space against the first (the coarsest fixed one) on the same trials: a
    trial is a pair (seed, target), within tolerance or not, pooled over the seeds (McNemar,
    exact), over all targets and over those the direct move missed."""
    if len(shown) < 2:
        return
    reference = shown[0]
    by_seed = {r["seed"]: r for r in mine if r["space"] == reference}
    print("\nAgainst %s on the same targets (pairs pooled over seeds; McNemar exact):\n"
          % reference)
    print("| state space | targets | only it within | only %s within | p | direct missed: "
          "only it / only %s | p |" % (reference, reference))
    print("|---|---|---|---|---|---|---|")
    for space in shown[1:]:
        n = only_it = only_ref = missed_it = missed_ref = 0
        for r in (r for r in mine if r["space"] == space):
            ref = by_seed.get(r["seed"])
            if ref is None:
                continue
            for x, y in zip(r["plan"]["runs"], ref["plan"]["runs"]):
                n += 1
                it = x["within_tolerance"] and not y["within_tolerance"]
                other = y["within_tolerance"] and not x["within_tolerance"]
                only_it, only_ref = only_it + it, only_ref + other
                # The trials pair, so the direct move's outcome is the same in both.
                if not x["direct_within_tolerance"]:
                    missed_it, missed_ref = missed_it + it, missed_ref + other
        a, b, ma, mb = only_it, only_ref, missed_it, missed_ref
        print("| %s | %d | %d | %d | %.3g | %d / %d | %.3g |"
              % (space, n, a, b, stats.mcnemar_exact(a, b).p_value, ma, mb,
                 stats.mcnemar_exact(ma, mb).p_value))


def model_of(run):
    name = "model_%s.json" % run["agent"] if "agents" in run["summary"] else "model.json"
    rd = report.Reader(run["path"])
    model = report.read_model(rd, os.path.join(run["path"], name), name,
                              run["arm"]["states_total"], run["arm"]["k"])
    return rd, model


def fig_samples(runs, out, written):
    for world in worlds(runs):
        grown = sorted((r for r in runs if r["world"] == world and r["space_key"][0]),
                       key=lambda r: (r["space_key"], r["seed"]))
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
            pts = lat.pos[lat.added].reshape(-1, 2)
            colour = report.SA_COLOURS[i % len(report.SA_COLOURS)]
            handles.append(ax.scatter(pts[:, 0], pts[:, 1], marker="*", s=90, color=colour,
                                      edgecolor="black", linewidth=0.4, zorder=7,
                                      label="%s, seed %d: %d added"
                                      % (run["space"], run["seed"], len(pts))))
        legend_ax.legend(handles=handles, loc="upper left", title="added states")
        legend_ax.axis("off")
        fig.suptitle("States added by growth (%s, agent %s), in the joint space of Figure 7\n"
                     "black: the lattice's samples; stars: added samples, placed between the "
                     "lattice's levels" % (world, grown[0]["agent"]))
        path = os.path.join(out, "growth_samples_%s.png" % world)
        fig.savefig(path, dpi=report.DPI, facecolor="white")
        plt.close(fig)
        written.append(path)


def fig_states(runs, out, written):
    shown = worlds(runs)
    colours = colour_of(runs)
    fig, axes = plt.subplots(1, len(shown), figsize=(5.5 * len(shown), 4.2),
                             constrained_layout=True, sharey=True, squeeze=False)
    for ax, world in zip(axes[0], shown):
        labelled = set()
        for run in sorted(runs, key=lambda r: (r["space_key"], r["seed"])):
            if run["world"] != world:
                continue
            arm, space = run["arm"], run["space"]
            label = None if space in labelled else space
            labelled.add(space)
            end_h = run["summary"]["robot_seconds"] / 3600.0
            growth = arm.get("growth")
            if growth:
                initial = arm["states_total"] - arm["states_added"]
                t = [0.0] + [row[1] / 3600.0 for row in growth["states_over_time"]]
                n = [initial] + [row[2] for row in growth["states_over_time"]]
                ax.step(t + [end_h], n + [n[-1]], where="post", color=colours[space], lw=1.4,
                        label=label)
            else:
                ax.plot([0, end_h], [arm["states_total"]] * 2, color=colours[space], lw=1.4,
                        ls="--", label=label)
        ax.set_title(world)
        ax.set_xlabel("robot time of exploration (h)")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="center right")
    axes[0][0].set_ylabel("states of the planned agent")
    fig.suptitle("States over time (each line a seed)")
    path = os.path.join(out, "growth_states.png")
    fig.savefig(path, dpi=report.DPI, facecolor="white")
    plt.close(fig)
    written.append(path)


def fig_planning(runs, out, written):
    measures = [("random targets within tolerance (%)",
                 lambda r: 100.0 * r["plan"]["within_rate"]),
                ("mean final distance (°)", lambda r: r["plan"]["mean_final_distance_deg"]),
                ("plan robot time per target (s)", lambda r: r["plan"]["mean_robot_seconds"])]
    shown, labels = worlds(runs), spaces(runs)
    colours = colour_of(runs)
    fig, axes = plt.subplots(len(shown), len(measures), figsize=(11.0, 3.6 * len(shown)),
                             constrained_layout=True, squeeze=False)
    for row, world in enumerate(shown):
        for col, (label, of) in enumerate(measures):
            ax = axes[row][col]
            for i, space in enumerate(labels):
                values = [measure(of, r) for r in runs
                          if r["world"] == world and r["space"] == space]
                if not values:
                    continue
                ax.bar(i, np.mean(values), color=colours[space], alpha=0.55, width=0.6)
                if len(values) > 1:
                    ax.errorbar(i, np.mean(values), yerr=np.std(values, ddof=1), color="black",
                                capsize=4, lw=1.2)
                ax.scatter([i] * len(values), values, color="black", s=14, zorder=5)
            ax.set_xticks(range(len(labels)))
            ax.set_xticklabels(labels, fontsize=8)
            ax.set_title("%s: %s" % (world, label), fontsize=10)
    fig.suptitle("Planning to random valid targets, per state space "
                 "(bar: mean over seeds, whisker: sd, dots: seeds)")
    path = os.path.join(out, "growth_planning.png")
    fig.savefig(path, dpi=report.DPI, facecolor="white")
    plt.close(fig)
    written.append(path)


def main(argv):
    if len(argv) < 3:
        raise ValueError("usage: growth_study_stats.py FIG_DIR RUN_DIR... | STUDY_DIR")
    out, paths = argv[1], argv[2:]
    runs = read_runs(paths)
    os.makedirs(out, exist_ok=True)
    print_tables(runs)
    written = []
    fig_samples(runs, out, written)
    fig_states(runs, out, written)
    fig_planning(runs, out, written)
    print()
    for path in written:
        print(path)


if __name__ == "__main__":
    try:
        main(sys.argv)
    except (ValueError, OSError) as e:
        print(f"growth_study_stats: {str(e).splitlines()[0]}", file=sys.stderr)
        sys.exit(2)
    except report.BadInput as e:
        print(f"growth_study_stats: {e.where}: {e.what}", file=sys.stderr)
        sys.exit(2)
