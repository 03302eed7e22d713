#!/usr/bin/python3
"""How well the model is learned, over the seeds of a study (issue 29; `curious accuracy`,
a study's `after: accuracy`, studies/model-accuracy.yaml).

Usage:
    /usr/bin/python3 scripts/accuracy_stats.py --out DIR [--levels 0.5,0.1,0.01] RUN_DIR...

Reads each RUN_DIR's missing-information.csv (the study's missing-information step,
`curious missing-information`: transition,total,untried,deterministic,varying in nats),
transitions.csv (robot time) and summary.json (explorer, seed, imperfection, tie rule,
schedule). Runs are grouped per explorer, in one panel per value of whatever else tells
them apart (imperfection, tie rule, schedule: the keys whose values differ among the runs).

Per panel and explorer, over seeds:
  - the missing information against transitions, and against robot time: median and
    interquartile band at every point (robot time: each seed held at its last value);
  - the transitions and the robot seconds to reach each level (a share of the run's own
    initial missing information): median, IQR and a percentile-bootstrap interval of the
    median (curious.stats.bootstrap_median, 10 000 resamples, RNG seed 1); a seed that
    never reaches it counts as infinite, above every seed that does, and is counted;
  - the varying state-actions' own missing information at the end, median and IQR.

Writes DIR/accuracy.json (every number), DIR/accuracy.md (the tables, also printed),
DIR/missing_information.png (against transitions, one panel per imperfection or other
difference, per explorer the median bold and the seeds faint) and
DIR/missing_information_robot_time.png (the same against robot hours).
The statistics are curious.stats' (docs/python.md). Bad input: one line on stderr, exit 2.
"""

import argparse
import json
import math
import os
import sys

import numpy as np

from curious_import import import_curious

stats = import_curious("accuracy_stats").stats

# Summary keys that make runs incomparable: each that differs among the runs makes panels.
PANEL_KEYS = ("imperfection", "tie_rule", "schedule")
EXPLORER_ORDER = ("curious", "count-bonus", "least-tried", "pig", "pig-greedy", "random")


class BadInput(Exception):
    pass


class Parser(argparse.ArgumentParser):
    def error(self, message):
        raise BadInput("usage: " + message.replace("\n", " "))


def parse_levels(text):
    levels = []
    for word in text.split(","):
        try:
            level = float(word)
        except ValueError:
            raise BadInput(f"--levels: '{word}' is not a number") from None
        if not 0 < level < 1:
            raise BadInput(f"--levels: {word} is not a share in (0, 1)")
        levels.append(level)
    return levels


def read_run(run_dir):
    summary = stats.read_summary(run_dir)
    where = os.path.join(run_dir, "summary.json")
    for key in ("explorer", "seed"):
        if key not in summary:
            raise BadInput(f"{where}: no '{key}'")
    mi = stats.read_missing_information(run_dir)
    robot_s = stats.robot_seconds_at(run_dir, mi["transition"])
    return {"dir": run_dir, "explorer": summary["explorer"], "seed": summary["seed"],
            "variant": {k: summary.get(k) for k in PANEL_KEYS}, "mi": mi, "robot_s": robot_s}


def show(value):
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return str(value)


def panel_of(run, keys):
    if not keys:
        return "all runs"
    return ", ".join(f"{k} {show(run['variant'][k])}" for k in keys)


def explorer_key(name):
    return (EXPLORER_ORDER.index(name) if name in EXPLORER_ORDER else len(EXPLORER_ORDER), name)


def finite_or_none(x):
    return None if x is None or not math.isfinite(x) else x


def summary_of(values):
    """Median, IQR, bootstrap interval and the count of never-reached of censored values."""
    s = stats.spread(values)
    interval = stats.bootstrap_median(values)
    return {"median": finite_or_none(s.median), "q25": finite_or_none(s.q25),
            "q75": finite_or_none(s.q75),
            "interval": None if interval is None else [finite_or_none(interval.low),
                                                       finite_or_none(interval.high)],
            "never": sum(1 for v in values if not math.isfinite(v)), "n": s.n,
            "seeds": [finite_or_none(v) for v in values]}


def band_json(curves):
    x, q25, median, q75 = stats.curve_band(curves)
    return {"x": x.tolist(), "q25": q25.tolist(), "median": median.tolist(), "q75": q75.tolist()}


def group_summary(runs, levels):
    runs = sorted(runs, key=lambda r: r["seed"])
    seeds = [r["seed"] for r in runs]
    if len(set(seeds)) != len(seeds):
        raise BadInput(f"{runs[0]['explorer']}: seed given twice among "
                       + ", ".join(r["dir"] for r in runs))
    out = {"seeds": seeds,
           "initial": stats.spread([float(r["mi"]["total"][0]) for r in runs]).median,
           "final_total": dataclass_json(stats.spread([float(r["mi"]["total"][-1])
                                                       for r in runs])),
           "final_varying": dataclass_json(stats.spread([float(r["mi"]["varying"][-1])
                                                         for r in runs])),
           "levels": [], "by_transitions": band_json(
               {r["seed"]: (r["mi"]["transition"], r["mi"]["total"]) for r in runs}),
           "varying_by_transitions": band_json(
               {r["seed"]: (r["mi"]["transition"], r["mi"]["varying"]) for r in runs}),
           "by_robot_seconds": band_json(
               {r["seed"]: (r["robot_s"], r["mi"]["total"]) for r in runs})}
    for level in levels:
        out["levels"].append({
            "share": level,
            "transitions": summary_of([stats.level_reached(r["mi"]["transition"],
                                                           r["mi"]["total"], level)
                                       for r in runs]),
            "robot_seconds": summary_of([stats.level_reached(r["robot_s"], r["mi"]["total"],
                                                             level) for r in runs])})
    return out


def dataclass_json(spread):
    return {"median": spread.median, "q25": spread.q25, "q75": spread.q75, "n": spread.n}


def cell(summary, scale=1.0, digits=0):
    if summary["never"] == summary["n"]:
        return f"never ({summary['n']} of {summary['n']})"

    def num(v):
        return "never" if v is None else f"{v / scale:,.{digits}f}"
    text = f"{num(summary['median'])} [{num(summary['q25'])}, {num(summary['q75'])}]"
    if summary["interval"] is not None:
        text += f" ({num(summary['interval'][0])}-{num(summary['interval'][1])})"
    if summary["never"]:
        text += f", {summary['never']} of {summary['n']} never"
    return text


def markdown(result):
    lines = ["# Missing information against the oracle", "",
             "Median [IQR] (95 % bootstrap interval of the median) over seeds; a level is a "
             "share of the run's initial missing information; 'never': seeds that did not "
             "reach it in the run (counted as infinite).", ""]
    for panel, groups in result["panels"].items():
        lines += [f"## {panel}", "",
                  "| explorer | seeds | initial (nats) | final (nats) | final, varying (nats) |"
                  + "".join(f" transitions to {show(lv * 100)} % |" for lv in result["levels"])
                  + "".join(f" robot hours to {show(lv * 100)} % |" for lv in result["levels"]),
                  "|---|---|---|---|---|" + "---|" * (2 * len(result["levels"]))]
        for explorer, g in groups.items():
            row = (f"| {explorer} | {len(g['seeds'])} | {g['initial']:.1f} | "
                   f"{g['final_total']['median']:.2f} [{g['final_total']['q25']:.2f}, "
                   f"{g['final_total']['q75']:.2f}] | {g['final_varying']['median']:.2f} "
                   f"[{g['final_varying']['q25']:.2f}, {g['final_varying']['q75']:.2f}] |")
            row += "".join(f" {cell(lv['transitions'])} |" for lv in g["levels"])
            row += "".join(f" {cell(lv['robot_seconds'], 3600.0, 2)} |" for lv in g["levels"])
            lines.append(row)
        lines.append("")
    return "\n".join(lines)


def figures(by_panel, out):
    written = []
    for name, x_of, xlabel, scale in (
            ("missing_information.png", "transition", "transitions", 1.0),
            ("missing_information_robot_time.png", "robot_s", "robot time (hours)", 3600.0)):
        panels = {}
        for panel, groups in by_panel.items():
            panels[panel] = {
                explorer: {r["seed"]: (np.asarray(r[x_of] if x_of == "robot_s"
                                                  else r["mi"][x_of], dtype=float) / scale,
                                       r["mi"]["total"]) for r in runs}
                for explorer, runs in groups.items()}
        path = os.path.join(out, name)
        stats.curve_panels_figure(panels, path, xlabel=xlabel, logy=True,
                                  title="Missing information against the oracle: seeds faint, "
                                        "median bold")
        written.append(path)
    return written


def main(argv):
    p = Parser(prog="accuracy_stats", description=__doc__.split("\n\n")[0])
    p.add_argument("runs", nargs="+", metavar="RUN_DIR")
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--levels", default="0.5,0.1,0.01")
    args = p.parse_args(argv)
    levels = parse_levels(args.levels)
    if not os.path.isdir(args.out):
        raise BadInput(f"{args.out}: no such directory")
    runs = [read_run(d) for d in args.runs]
    keys = [k for k in PANEL_KEYS if len({json.dumps(r["variant"][k]) for r in runs}) > 1]
    by_panel = {}
    for r in runs:
        by_panel.setdefault(panel_of(r, keys), {}).setdefault(r["explorer"], []).append(r)
    by_panel = {panel: dict(sorted(groups.items(), key=lambda g: explorer_key(g[0])))
                for panel, groups in sorted(by_panel.items())}
    result = {"levels": levels, "panel_keys": keys, "panels": {
        panel: {explorer: group_summary(rs, levels) for explorer, rs in groups.items()}
        for panel, groups in by_panel.items()}}
    result["figures"] = figures(by_panel, args.out)
    with open(os.path.join(args.out, "accuracy.json"), "w", encoding="utf-8") as f:
        json.dump(result, f, indent=1)
        f.write("\n")
    text = markdown(result)
    with open(os.path.join(args.out, "accuracy.md"), "w", encoding="utf-8") as f:
        f.write(text + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except (BadInput, ValueError, TypeError, OSError) as e:
        print(f"accuracy_stats: {str(e).splitlines()[0] if str(e) else type(e).__name__}",
              file=sys.stderr)
        sys.exit(2)
