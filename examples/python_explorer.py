"""An exploration rule the C++ does not have, written in Python: a count-based bonus.

The explorer plans, like the paper's curious agent, by value iteration over the learned
model, but its reward is an exploration bonus beta / sqrt(1 + n(s, a)) on the tries n of
each state-action (the bonus of MBIE-EB, Strehl & Littman 2008) instead of the model's
information gain. It runs on the simulated iCub's arm for 2000 transitions, the paper's
curious agent runs beside it with the same seed, and the coverage of both is plotted.

    PYTHONPATH=build/python /usr/bin/python3 examples/python_explorer.py [--out DIR]
        [--transitions N] [--seed S]

writes DIR/count-bonus/ and DIR/curious/ (run directories: `curious report` reads them) and
DIR/coverage.png.
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import curious  # noqa: E402


class CountBonus:
    """Greedy on value iteration with reward beta / sqrt(1 + tries)."""

    name = "count-bonus"

    def __init__(self, beta=1.0, gamma=0.9):
        self.beta = beta
        self.gamma = gamma

    def choose(self, state, model):
        bonus = self.beta / np.sqrt(1.0 + model.tries_array)
        values = curious.value_iteration(model, rewards=bonus, gamma=self.gamma)
        q = values["state_action_values"][state, :model.space.num_actions(state)]
        # Ties to the lowest index: the rule is deterministic, so no state to checkpoint.
        return int(np.argmax(q))


def coverage(run_dir):
    rows = np.array(curious.load_run(run_dir).summary["coverage"])
    return rows[:, 0], rows[:, 2]  # transitions, state-actions tried


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="runs/python-explorer")
    parser.add_argument("--transitions", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    os.makedirs(args.out, exist_ok=True)
    runs = {}
    for name, explorer in (("count-bonus", CountBonus()), ("curious", "curious")):
        out = os.path.join(args.out, name)
        summary = curious.explore("single-arm", explorer=explorer, transitions=args.transitions,
                                  seed=args.seed, out=out, overwrite=True)
        runs[name] = out
        print(f"{name}: {summary['state_actions_tried']} of {summary['state_actions_total']} "
              f"state-actions tried, first full coverage at "
              f"{summary['first_full_coverage']} transitions")

    fig, ax = plt.subplots(figsize=(5, 3.2))
    for name, out in runs.items():
        x, tried = coverage(out)
        ax.plot(x, tried, label=name)
    total = curious.load_run(runs["curious"]).summary["state_actions_total"]
    ax.axhline(total, color="grey", lw=0.8, ls="--")
    ax.set_xlabel("transitions")
    ax.set_ylabel("state-actions tried")
    ax.set_title(f"single arm, seed {args.seed}")
    ax.legend()
    fig.tight_layout()
    path = os.path.join(args.out, "coverage.png")
    fig.savefig(path, dpi=150)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
