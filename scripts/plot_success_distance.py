#!/usr/bin/python3
"""Success against query distance (issue 28, item 7): per scene and scenario, each planner's
share of goals reached against its start/goal pair's distance.

Usage:
    /usr/bin/python3 scripts/plot_success_distance.py OUT.png PLANNERS.json [PLANNERS.json ...]
        [--measure reached|reached_within_tolerance] [--json OUT.json]

Reads what `curious compare-planners` writes (planners.json: per model, each planner's
trials with their pair's query distance), one file per scene or several. One panel per
(scene, scenario), one colour per planner (mdp at each off-plan cost its own): each model's
share per distance as a faint line, the share over every model's trials at that distance
(pooled) as a bold line with Wilson's 95 % score interval as a band
(curious.stats.success_by_distance). The pooled share, not the median of the models'
shares: a model holds only a few trials at each distance, so its share is coarse, and a
median of a handful of such shares jumps between them. Trials whose pair has no path are
left out. --measure: the goal state (reached, the default) or the goal's configuration
within the comparison's tolerance. --json writes the numbers drawn.

Bad input prints one line `plot_success_distance: <what is wrong>` on stderr and exits 2.
"""

import json
import sys

from curious_import import fail as script_fail, import_curious, one_line_parser

PROG = "plot_success_distance"
stats = import_curious(PROG).stats


def fail(what):
    script_fail(PROG, what)


def panels(paths, measure):
    """[(scene, scenario, [(planner, curve)])] over the files, in their order."""
    out = []
    for path in paths:
        try:
            comparison = stats.read_planners(path)
            scenes = {}
            for scene, scenario, planner in stats.comparison_keys(comparison):
                curve = stats.success_by_distance(comparison, scenario, planner, measure)
                scenes.setdefault((scene, scenario), []).append((planner, curve))
        except ValueError as e:
            fail(str(e))
        for (scene, scenario), curves in scenes.items():
            if any(p[0] == scene and p[1] == scenario for p in out):
                fail(f"{path}: scene {scene!r}, scenario {scenario!r} is in another file too")
            out.append((scene, scenario, curves))
    return out


def as_json(drawn, measure):
    return {"measure": measure, "panels": [
        {"scene": scene, "scenario": scenario, "planners": [
            {"planner": planner,
             "pooled": [{"distance": d, "successes": w.successes, "trials": w.n,
                         "share": w.share, "low": w.low, "high": w.high}
                        for d, w in curve["pooled"].items()],
             "models": [[{"distance": d, "successes": hit, "trials": n}
                         for d, (hit, n) in model.items()] for model in curve["models"]]}
            for planner, curve in curves]}
        for scene, scenario, curves in drawn]}


def draw(drawn, measure, path):
    plt = stats._pyplot()
    from matplotlib.ticker import MaxNLocator
    fig, axes = plt.subplots(1, len(drawn), figsize=(5.0 * len(drawn), 4.0), dpi=100,
                             squeeze=False)
    try:
        for ax, (scene, scenario, curves) in zip(axes[0], drawn):
            for i, (planner, curve) in enumerate(curves):
                colour = stats.COLOURS[i % len(stats.COLOURS)]
                for model in curve["models"]:
                    if model:
                        ax.plot(list(model), [100.0 * hit / n for hit, n in model.values()],
                                color=colour, alpha=stats.SEED_ALPHA, lw=0.8, marker=".")
                pooled = curve["pooled"]
                xs = list(pooled)
                ax.fill_between(xs, [100.0 * w.low for w in pooled.values()],
                                [100.0 * w.high for w in pooled.values()], color=colour,
                                alpha=0.12, lw=0)
                models = len(curve["models"])
                ax.plot(xs, [100.0 * w.share for w in pooled.values()], color=colour, lw=2.4,
                        marker="o",
                        label=f"{planner} ({models} model{'' if models == 1 else 's'})")
            ax.set_title(f"{scene}: {scenario}" if scene else scenario)
            ax.set_xlabel("query distance (actions)")
            ax.set_ylabel("goal state reached (%)" if measure == "reached"
                          else "goal configuration reached within tolerance (%)")
            ax.set_ylim(-3, 103)
            ax.xaxis.set_major_locator(MaxNLocator(integer=True))
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8, loc="lower left")
        fig.suptitle("success against query distance\nmodels faint, pooled bold, band: "
                     "Wilson 95 %", fontsize=9)
        fig.tight_layout()
        fig.savefig(path, facecolor="white")
    finally:
        plt.close(fig)



def main(argv):
    parser = one_line_parser(PROG, hint="", description=__doc__.splitlines()[0])
    parser.add_argument("out")
    parser.add_argument("planners", nargs="+")
    parser.add_argument("--measure", default="reached", choices=stats.MEASURES)
    parser.add_argument("--json")
    args = parser.parse_args(argv)
    drawn = panels(args.planners, args.measure)
    if not drawn:
        fail("no planner records in the files given")
    draw(drawn, args.measure, args.out)
    if args.json:
        try:
            with open(args.json, "w") as f:
                json.dump(as_json(drawn, args.measure), f, indent=1)
                f.write("\n")
        except OSError as e:
            fail(f"{args.json}: cannot write ({e.strerror})")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main(sys.argv[1:])
