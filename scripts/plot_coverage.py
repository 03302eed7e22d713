"""Coverage over time of one run of any size: the share of state-actions tried and of
states visited against transitions and robot hours, from summary.json and the run
database (through curious.load_run). For runs whose space `curious report` cannot draw
(more than 4 learned joints), for one-agent runs. Prints when 50, 90, 99 and 100 % of the
state-actions had been tried.
    PYTHONPATH=build/python /usr/bin/python3 scripts/plot_coverage.py RUN_DIR OUT.png
Bad input: one line `plot_coverage: ...` on stderr, exit 2."""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from curious_import import import_curious  # noqa: E402

curious = import_curious("plot_coverage")


def main():
    if len(sys.argv) != 3:
        raise ValueError("usage: plot_coverage.py RUN_DIR OUT.png")
    run_dir, out = sys.argv[1], sys.argv[2]
    run = curious.load_run(run_dir)
    summary = run.summary
    if "agents" in summary:
        raise ValueError(f"{run_dir}: a run of several agents; plot_coverage draws one-agent "
                         "runs (curious report draws the others)")
    coverage = np.array(summary["coverage"])  # transitions, states visited, state-actions tried
    t = run.transitions
    hours = (t["start_robot_s"] + t["duration_s"]) / 3600.0
    fig, ax = plt.subplots(figsize=(5.5, 3.4))
    ax.plot(coverage[:, 0], coverage[:, 2] / summary["state_actions_total"],
            label="state-actions tried")
    ax.plot(coverage[:, 0], coverage[:, 1] / summary["states_total"], label="states visited")
    ax.set_xlabel("transitions")
    ax.set_ylabel("share")
    ax.set_ylim(0, 1.02)
    ax.set_xlim(0, coverage[-1, 0])
    top = ax.secondary_xaxis(
        "top", functions=(lambda x: np.interp(x, np.arange(1, len(hours) + 1), hours),
                          lambda h: np.interp(h, hours, np.arange(1, len(hours) + 1))))
    top.set_xlabel("robot time (h)")
    ax.legend(loc="lower right")
    ax.set_title(f"{summary['experiment']}: {summary['states_total']} states, "
                 f"{summary['state_actions_total']} state-actions, k {summary['k']}", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    tried = coverage[:, 2] / summary["state_actions_total"]
    for share in (0.5, 0.9, 0.99, 1.0):
        if not (tried >= share).any():
            print(f"{share:.0%} of state-actions tried: not within {int(coverage[-1, 0])} "
                  "transitions")
            continue
        n = int(coverage[np.argmax(tried >= share), 0])
        print(f"{share:.0%} of state-actions tried after {n} transitions, "
              f"{hours[n - 1]:.1f} h of robot time")


if __name__ == "__main__":
    try:
        main()
    except (ValueError, OSError, KeyError, curious.Error) as e:
        print(f"plot_coverage: {str(e).splitlines()[0] if str(e) else type(e).__name__}",
              file=sys.stderr)
        sys.exit(2)
