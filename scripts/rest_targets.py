#!/usr/bin/python3
"""Targets where a lattice is blind (issue 16): the final configurations of a run's blocked
transitions that lie at least MIN_SPACING (normalised) from every sample of its model, N
of them drawn at random (SEED), one per line in degrees of the learned joints.

Usage:
    /usr/bin/python3 scripts/rest_targets.py RUN_DIR AGENT N SEED [MIN_SPACING]

The run's part joints are assumed to begin with the learned ones (as the iCub arms'
do); that is checked: every transition's recorded outcome must be the state of its final
configuration so read. Bad input: one line `rest_targets: ...` on stderr, exit 2.
"""

import json
import os
import sqlite3
import sys

import numpy as np


def main(argv):
    if len(argv) not in (5, 6):
        raise ValueError("usage: rest_targets.py RUN_DIR AGENT N SEED [MIN_SPACING]")
    run, agent = argv[1], argv[2]
    try:
        n, seed = int(argv[3]), int(argv[4])
        spacing = float(argv[5]) if len(argv) == 6 else 0.08
    except ValueError:
        raise ValueError(f"N '{argv[3]}' and SEED '{argv[4]}' must be whole numbers, "
                         "MIN_SPACING a number") from None
    if n < 0:
        raise ValueError(f"N must be >= 0, not {n}")
    if not os.path.isfile(os.path.join(run, "run.sqlite")):
        raise ValueError(f"{run}: no run.sqlite (not a run directory)")
    name = "model_%s.json" % agent
    path = os.path.join(run, name if os.path.exists(os.path.join(run, name)) else "model.json")
    with open(path, encoding="utf-8") as f:
        model = json.load(f)
    joints = model["metadata"]["joints"]
    lo = np.array([j["lower_deg"] for j in joints])
    hi = np.array([j["upper_deg"] for j in joints])
    samples = np.array(model["samples"])
    db = sqlite3.connect("file:%s?mode=ro" % os.path.join(run, "run.sqlite"), uri=True)
    rows = db.execute("SELECT ending, final_deg, outcome FROM transitions WHERE agent = ?",
                      (agent,)).fetchall()
    if not rows:
        raise ValueError("%s: no transitions of agent %s" % (run, agent))
    found = []
    for ending, blob, outcome in rows:
        q = np.frombuffer(blob, dtype="<f8")[:len(joints)]
        x = np.clip((q - lo) / (hi - lo), 0.0, 1.0)
        d = np.linalg.norm(samples - x, axis=1)
        if int(np.argmin(d)) != outcome:
            raise ValueError("%s: the learned joints are not the part's first %d"
                               % (run, len(joints)))
        if ending == "blocked" and d.min() >= spacing:
            found.append(q)
    if len(found) < n:
        raise ValueError("%s: only %d blocked rests far from every sample, %d asked"
                           % (run, len(found), n))
    pick = np.random.default_rng(seed).choice(len(found), size=n, replace=False)
    for i in sorted(pick):
        print(" ".join("%.3f" % v for v in found[i]))


if __name__ == "__main__":
    try:
        main(sys.argv)
    except (ValueError, OSError, KeyError, sqlite3.Error) as e:
        print(f"rest_targets: {str(e).splitlines()[0]}", file=sys.stderr)
        sys.exit(2)
