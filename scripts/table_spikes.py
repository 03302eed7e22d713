#!/usr/bin/python3
"""The paper's Figure 10 again (issue 30): which state-actions do the table's learners try
most, and are they the ones that put the hand on the table?

Usage:
    /usr/bin/python3 scripts/table_spikes.py [--json FILE] [--markdown FILE]
        [--figure FILE] [--figure-run RUN_DIR] [--top N] [--touching SHARE] RUN_DIR...

Each RUN_DIR is a finished run of the table experiment (a torso and two arms that count
`near_table`), read by curious.load_run. A run's condition is what its agents explored
with (table_ablation.condition_of). Only real tries count: the optimistic start's
pseudo-observations are not tries.

Per state-action of each agent of each run: its tries; the share of them in which the
hand came within 2 cm of the table (arms: the `near_table` event); the share that ended
blocked; whether its goal is a constrained state (its sample breaks one of the reactive
layer's rules, the arms' cable rules: curious.broken_rules); its kind from its tries'
outcomes: varying (two or more outcomes), deflected (one, not the goal), plain.

A state-action *touches the table* when at least SHARE (0.5) of its tries came near it.
Per run and arm, the decisive figures are:
  - the share of the N (10) most tried state-actions that touch the table, beside the
    share of all tried ones that do (if the spikes are the table-touching actions, the
    first is far above the second);
  - the median percentile of tries of the table-touching state-actions (the share of all
    the agent's state-actions tried strictly less often; 50 is the middle);
  - Spearman's correlation of tries with near-table share over the tried state-actions;
  - the same two shares for constrained goals and for blocked tries;
  - the Pearson correlation of the two arms' tries per state-action (both arms share one
    graph, so part of any likeness is the graph's).
Per condition: the medians and ranges of those over seeds; per run the 3 tallest spikes
of every agent, described. --figure draws one run's tries per state-action (the paper's
Figure 10; --figure-run, default the first run given), the arms' bars coloured by what
they do, beside every run's near-table share by tries decile.
Bad input: one line on stderr, exit 2.
"""

import argparse
import bisect
import math
import os
import sys

from curious_import import import_curious, write_outputs
from interest import state_names
from table_ablation import ARMS, BadInput, by_condition, condition_colour, condition_of

curious = import_curious("table_spikes")
stats = curious.stats

SPIKES = 3  # the tallest state-actions described per run and agent


# ------------------------------------------------------------------ reading a run

def load(run_dir):
    if not os.path.isdir(run_dir):
        raise BadInput(f"{run_dir}: not a directory")
    try:
        run = curious.load_run(run_dir)
    except (OSError, ValueError, RuntimeError, curious.Error) as e:
        raise BadInput(f"{run_dir}: {str(e).splitlines()[0]}") from None
    where = os.path.join(run_dir, "summary.json")
    if run.summary is None or run.summary.get("interrupted") is not False:
        raise BadInput(f"{where}: the run did not finish (interrupted or unknown)")
    if any(arm not in run.models for arm in ARMS):
        raise BadInput(f"{run_dir}: not a table run (agents: {', '.join(run.models)})")
    seed = run.summary.get("seed")
    if not isinstance(seed, int) or isinstance(seed, bool):
        raise BadInput(f"{where}: no whole-number seed")
    return run, seed, condition_of(run.summary, where)


def state_actions(run, agent):
    """Per (state, action) of the agent's space, in dense order: its real tries, near-table
    and blocked counts, goal and outcomes."""
    model = run.models[agent]
    space = model.space
    index, rows = {}, []
    for s in range(len(space.samples)):
        for a, g in enumerate(space.goals(s)):
            index[(s, a)] = len(rows)
            rows.append({"state": s, "action": a, "goal": int(g), "tries": 0, "near": 0,
                         "blocked": 0, "outcomes": {}})
    mine = run.transitions["agent"] == agent
    events = [e for e, m in zip(run.events, mine) if m]
    counts_near = any("near_table" in e for e in events)  # the arms count it, the torso not
    for t, e in zip(run.transitions[mine], events):
        key = (int(t["state"]), int(t["action"]))
        if key not in index:
            raise BadInput(f"{run.path}: {agent} transition {int(t['transition'])} tries "
                           f"action {key[1]} of state {key[0]}, which its space does not have")
        r = rows[index[key]]
        r["tries"] += 1
        r["near"] += int(bool(e.get("near_table", False)))
        r["blocked"] += int(t["ending"] == "blocked")
        nxt = int(t["next_state"])
        r["outcomes"][nxt] = r["outcomes"].get(nxt, 0) + 1
    try:
        broken = curious.broken_rules(run.path, agent)
    except (OSError, ValueError, RuntimeError, curious.Error) as e:
        raise BadInput(f"{run.path}: the constrained states of {agent}: "
                       f"{str(e).splitlines()[0]}") from None
    for r in rows:
        r["constrained"] = bool(broken[r["goal"]])
        if not counts_near:
            r["near"] = None
        outcomes = r["outcomes"]
        r["kind"] = ("untried" if not outcomes else "varying" if len(outcomes) > 1
                     else "plain" if r["goal"] in outcomes else "deflected")
    return rows


# ------------------------------------------------------------------ the figures of a run

def percentiles(tries):
    """Per value, the share of all values strictly below it (ties: the same share)."""
    ordered = sorted(tries)
    return [bisect.bisect_left(ordered, t) / len(tries) for t in tries]


def share(flags):
    flags = list(flags)
    return None if not flags else sum(flags) / len(flags)


def arm_figures(rows, top, touching):
    tried = [r for r in rows if r["tries"]]
    pct = percentiles([r["tries"] for r in rows])
    near = [r["near"] / r["tries"] for r in tried]
    touches = [r["tries"] and r["near"] / r["tries"] >= touching for r in rows]
    # The most tried first; of equals, the lower dense index (interest.py's order).
    tallest = sorted(range(len(rows)), key=lambda i: (-rows[i]["tries"], i))[:top]
    touching_pct = [100 * p for p, t in zip(pct, touches) if t]
    return {
        "tried": len(tried), "state_actions": len(rows),
        "touching": sum(touches),
        "top_touching_share": share(touches[i] for i in tallest),
        "all_touching_share": share(t for t, r in zip(touches, rows) if r["tries"]),
        "touching_percentile_median": (stats.percentile(touching_pct, 0.5)
                                       if touching_pct else None),
        "spearman_tries_near": stats.spearman([r["tries"] for r in tried], near),
        "top_constrained_share": share(rows[i]["constrained"] for i in tallest),
        "all_constrained_share": share(r["constrained"] for r in tried),
        "top_blocked_share": (sum(rows[i]["blocked"] for i in tallest)
                              / max(1, sum(rows[i]["tries"] for i in tallest))),
        "all_blocked_share": sum(r["blocked"] for r in tried) / max(1, sum(r["tries"]
                                                                           for r in tried)),
    }


def near_share(r):
    return r["near"] / r["tries"] if r["tries"] and r["near"] is not None else None


def describe(rows, i, names):
    r = rows[i]
    return {"state": r["state"], "action": r["action"], "goal": r["goal"],
            "from": names[r["state"]], "to": names[r["goal"]],
            "tries": r["tries"], "near_share": near_share(r),
            "blocked_share": r["blocked"] / r["tries"] if r["tries"] else None,
            "constrained": r["constrained"], "kind": r["kind"]}


def analyse_run(run_dir, top, touching):
    run, seed, condition = load(run_dir)
    agents = {}
    for agent in run.models:
        rows = state_actions(run, agent)
        names = state_names(run.models[agent].space.samples.tolist())
        tallest = sorted(range(len(rows)), key=lambda i: (-rows[i]["tries"], i))[:SPIKES]
        agents[agent] = {"tries": [r["tries"] for r in rows],
                         "order": [(r["state"], r["action"]) for r in rows],
                         "near_share": [near_share(r) for r in rows],
                         "constrained": [r["constrained"] for r in rows],
                         "spikes": [describe(rows, i, names) for i in tallest]}
        if agent in ARMS:
            agents[agent]["figures"] = arm_figures(rows, top, touching)
    left, right = agents[ARMS[0]]["tries"], agents[ARMS[1]]["tries"]
    likeness = stats.pearson(left, right) if len(left) == len(right) else None
    return {"run": run_dir, "seed": seed, "condition": condition, "agents": agents,
            "arms_pearson": likeness}


# ------------------------------------------------------------------ over seeds

FIGURES = ("top_touching_share", "all_touching_share", "touching_percentile_median",
           "spearman_tries_near", "top_constrained_share", "all_constrained_share",
           "top_blocked_share", "all_blocked_share")


def median_range(values):
    values = [v for v in values if v is not None and not (isinstance(v, float)
                                                          and math.isnan(v))]
    if not values:
        return None
    sp = stats.spread(values)
    return {"median": sp.median, "min": sp.min, "max": sp.max, "seeds": len(values)}


def analyse(results, top, touching):
    if not results:
        raise BadInput("no runs")
    groups = by_condition(results)
    conditions = {}
    for condition, seeds in sorted(groups.items()):
        runs = [seeds[s] for s in sorted(seeds)]
        conditions[condition] = {
            "seeds": sorted(seeds),
            "arms": {arm: {f: median_range([r["agents"][arm]["figures"][f] for r in runs])
                           for f in FIGURES} for arm in ARMS},
            "arms_pearson": median_range([r["arms_pearson"] for r in runs]),
            "tallest_touches": {arm: sum(bool(r["agents"][arm]["spikes"][0]["near_share"]
                                              is not None
                                              and r["agents"][arm]["spikes"][0]["near_share"]
                                              >= touching) for r in runs)
                                for arm in ARMS}}
    return {"top": top, "touching": touching, "conditions": conditions, "runs": results}


# ------------------------------------------------------------------ output

def pct(x):
    return "-" if x is None else f"{100 * x:.0f}"


def mr(entry, scale=100, spec=".0f"):
    if entry is None:
        return "-"
    f = lambda v: format(scale * v, spec)
    return f"{f(entry['median'])} ({f(entry['min'])}-{f(entry['max'])})"


def spike_text(s):
    near = "" if s["near_share"] is None else f", near {pct(s['near_share'])} %"
    return (f"{s['from']}->{s['to']} ({s['tries']} tries{near}, blocked "
            f"{pct(s['blocked_share'])} %, {s['kind']}"
            f"{', constrained' if s['constrained'] else ''})")


def markdown(result):
    top, touching = result["top"], result["touching"]
    lines = [f"Are the spikes the table-touching actions? Per arm, medians (ranges) over "
             f"seeds, in %. A state-action touches the table when {pct(touching)} % or more "
             f"of its tries came within 2 cm of it; 'top' is the {top} most tried.", "",
             "| condition | arm | seeds | top touching | all tried touching | percentile of "
             "touching ones | Spearman(tries, near share) | top constrained | all constrained "
             "| top blocked | all blocked | tallest touches |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for condition, c in result["conditions"].items():
        for arm in ARMS:
            a = c["arms"][arm]
            lines.append(
                f"| {condition} | {arm} | {len(c['seeds'])} | {mr(a['top_touching_share'])} | "
                f"{mr(a['all_touching_share'])} | {mr(a['touching_percentile_median'], 1)} | "
                f"{mr(a['spearman_tries_near'], 1, '.2f')} | {mr(a['top_constrained_share'])} |"
                f" {mr(a['all_constrained_share'])} | {mr(a['top_blocked_share'])} | "
                f"{mr(a['all_blocked_share'])} | {c['tallest_touches'][arm]} of "
                f"{len(c['seeds'])} |")
    lines += ["", "The two arms' likeness: Pearson's correlation of their tries per "
              "state-action, median (range) over seeds.", "",
              "| condition | seeds | Pearson |", "|---|---|---|"]
    for condition, c in result["conditions"].items():
        lines.append(f"| {condition} | {len(c['seeds'])} | {mr(c['arms_pearson'], 1, '.2f')} |")
    lines += ["", f"The {SPIKES} tallest state-actions of each agent, per run: state->goal "
              "(tries, near-table share, blocked share, kind).", "",
              "| condition | seed | agent | tallest |", "|---|---|---|---|"]
    for r in sorted(result["runs"], key=lambda r: (r["condition"], r["seed"])):
        for agent, a in r["agents"].items():
            lines.append(f"| {r['condition']} | {r['seed']} | {agent} | "
                         + "; ".join(spike_text(s) for s in a["spikes"]) + " |")
    return "\n".join(lines) + "\n"


def deciles(tries, near):
    """Mean near-table share of the tried state-actions in each tenth by tries rank."""
    tried = sorted((t, n) for t, n in zip(tries, near) if t)
    out = []
    for d in range(10):
        chunk = tried[d * len(tried) // 10:(d + 1) * len(tried) // 10]
        out.append(sum(n for _, n in chunk) / len(chunk) if chunk else float("nan"))
    return out


def chosen_rows(run, agent):
    """The (state, action) of each bar of the agent, in the bars' (dense) order."""
    return run["agents"][agent]["order"]


def figure(result, path, figure_run):
    runs = result["runs"]
    chosen = next((r for r in runs if os.path.samefile(r["run"], figure_run)), None) \
        if figure_run else runs[0]
    if chosen is None:
        raise BadInput(f"--figure-run: {figure_run} is not one of the runs given")
    plt = stats._pyplot()
    agents = list(chosen["agents"])
    # Wide enough that an arm's 1296 bars are each a pixel or more at 100 dpi.
    fig, axes = plt.subplots(len(agents), 2, figsize=(17.0, 2.8 * len(agents)),
                             gridspec_kw={"width_ratios": [4, 1]})
    touching = result["touching"]
    try:
        for row, agent in enumerate(agents):
            ax = axes[row][0]
            a = chosen["agents"][agent]
            colours = []
            for t, n, c in zip(a["tries"], a["near_share"], a["constrained"]):
                if agent in ARMS and n is not None and n >= touching:
                    colours.append("#D55E00")
                elif c:
                    colours.append("#009E73")
                else:
                    colours.append("#0072B2")
            ax.bar(range(len(a["tries"])), a["tries"], width=1.0, color=colours, lw=0)
            # The tallest, marked and named: a bar a pixel wide is easy to miss.
            for rank, spike in enumerate(a["spikes"], start=1):
                i = next(k for k, r in enumerate(chosen_rows(chosen, agent))
                         if r == (spike["state"], spike["action"]))
                ax.plot([i], [spike["tries"]], marker="v", color="black", ms=6,
                        transform=ax.transData, clip_on=False)
                ax.annotate(f"{rank}: {spike['from']}->{spike['to']}", (i, spike["tries"]),
                            textcoords="offset points", xytext=(4, 2), fontsize=7)
            ax.set_ylabel(f"{agent}\ntries")
            ax.set_xlim(-0.5, len(a["tries"]) - 0.5)
            ax.grid(alpha=0.3, axis="y")
            side = axes[row][1]
            if agent not in ARMS:
                side.axis("off")
                continue
            for i, (condition, c) in enumerate(result["conditions"].items()):
                colour = condition_colour(condition, i)
                curves = [deciles(r["agents"][agent]["tries"], r["agents"][agent]["near_share"])
                          for r in runs if r["condition"] == condition]
                for curve in curves:
                    side.plot(range(1, 11), curve, color=colour, lw=0.6, alpha=0.35)
                med = [stats.percentile([cv[d] for cv in curves], 0.5) for d in range(10)]
                side.plot(range(1, 11), med, color=colour, lw=1.8,
                          label=f"{condition} ({len(curves)})")
            side.set_ylabel("near-table share")
            side.grid(alpha=0.3)
        axes[0][0].set_title(f"tries per state-action, {chosen['condition']} seed "
                             f"{chosen['seed']} (orange: touches the table; green: goal "
                             "breaks a cable rule)", fontsize=9)
        axes[-1][0].set_xlabel("state-action (state-major)")
        axes[-1][1].set_xlabel("tries decile (1: least tried)")
        arm_rows = [row for row, agent in enumerate(agents) if agent in ARMS]
        if arm_rows:
            axes[arm_rows[0]][1].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(path, dpi=100, facecolor="white")
    finally:
        plt.close(fig)


class Parser(argparse.ArgumentParser):
    def error(self, message):
        raise BadInput(message)


def main(argv=None):
    p = Parser(prog="table_spikes", description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+")
    p.add_argument("--json")
    p.add_argument("--markdown")
    p.add_argument("--figure")
    p.add_argument("--figure-run")
    p.add_argument("--top", type=int, default=10)
    p.add_argument("--touching", type=float, default=0.5)
    try:
        args = p.parse_args(argv)
        if args.top < 1:
            raise BadInput(f"--top: {args.top} is not a positive number of state-actions")
        if not 0 < args.touching <= 1:
            raise BadInput(f"--touching: {args.touching} is not a share in (0, 1]")
        result = analyse([analyse_run(r, args.top, args.touching) for r in args.runs],
                         args.top, args.touching)
        text = markdown(result)
        if args.figure:
            figure(result, args.figure, args.figure_run)
    except BadInput as e:
        print(f"table_spikes: {e}", file=sys.stderr)
        return 2
    write_outputs(text, args.markdown, args.json, result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
