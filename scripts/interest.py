#!/usr/bin/env python3
"""How often an agent tried its "interesting" state-actions, against all of them: the check
behind the spikes of the paper's Figures 5 and 10.

    /usr/bin/python3 scripts/interest.py RUN_DIR [RUN_DIR ...]

Per arm agent of each run (single-arm runs: the right arm; table runs: both arms):
- deflected: state-actions with a real try that did not end in the action's goal;
- surprising: state-actions with a real try that ended in a third state, neither the
  start nor the goal (their reward decays as the paper's Table 3, not Table 2);
- varying: state-actions whose real tries ended in two or more different states.
The pseudo-observations of the optimistic start (count 2 on the start state and on the
goal) are not counted. For each group: how many, their median tries, and the median
percentile of their tries among all state-actions (the share tried strictly less often).
"""
import json
import pathlib
import statistics
import sys


def real_outcomes(sa):
    real = {}
    for o in sa["outcomes"]:
        if o["state"] in (sa["state"], sa["goal"]):
            n = o["count"] - 2  # the optimistic start put 2 there
        else:
            n = o["count"] - 1  # a new bin is born with 1, then the observation adds 1
        if n > 0:
            real[o["state"]] = n
    return real


def describe(indices, tries):
    if not indices:
        return "0, -, -, -"
    mean = statistics.mean(tries[i] for i in indices)
    median = statistics.median(tries[i] for i in indices)
    percentile = statistics.median(100.0 * sum(t < tries[i] for t in tries) / len(tries) for i in indices)
    return f"{len(indices)}, {mean:.2f}, {median:g}, {percentile:.0f}"


def agents_of(run, summary):
    if "agents" in summary:
        for arm in ("left_arm", "right_arm"):
            yield arm, summary["agents"][arm]["tries"], run / f"model_{arm}.json"
    else:
        yield summary.get("agent", "right_arm"), summary["tries"], run / "model.json"


def main(dirs):
    print("| run | agent | all: mean, median tries | deflected: n, mean, median, percentile | surprising: n, mean, median, percentile | varying: n, mean, median, percentile |")
    print("|---|---|---|---|---|---|")
    for d in dirs:
        run = pathlib.Path(d)
        summary = json.loads((run / "summary.json").read_text())
        for agent, tries, model_path in agents_of(run, summary):
            model = json.loads(model_path.read_text())
            outcomes = [real_outcomes(sa) for sa in model["state_actions"]]
            deflected = [i for i, (sa, o) in enumerate(zip(model["state_actions"], outcomes))
                         if any(s != sa["goal"] for s in o)]
            surprising = [i for i, (sa, o) in enumerate(zip(model["state_actions"], outcomes))
                          if any(s not in (sa["goal"], sa["state"]) for s in o)]
            varying = [i for i, o in enumerate(outcomes) if len(o) >= 2]
            print(f"| {run.name} | {agent} | {statistics.mean(tries):.2f}, {statistics.median(tries):g} | {describe(deflected, tries)} | "
                  f"{describe(surprising, tries)} | {describe(varying, tries)} |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: interest.py RUN_DIR [RUN_DIR ...]")
    main(sys.argv[1:])
