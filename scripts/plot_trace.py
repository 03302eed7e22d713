#!/usr/bin/env python3
"""Plots the per-tick trace of one action, as `curious check-safety --trace` writes it:
the speed of the part's joints, its attractor's and the collision fields' pull along the
motion, and how many fields act. Several traces are drawn side by side, one column each,
on shared axes, so that a before and an after can be compared.

    /usr/bin/python3 scripts/plot_trace.py OUT.png TRACE.csv[=TITLE] [TRACE.csv[=TITLE] ...]

Bad input: one line `plot_trace: ...` on stderr, exit 2.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def fail(message):
    print(f"plot_trace: {message}", file=sys.stderr)
    sys.exit(2)


def read_trace(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        fail(f"{path}: cannot read ({getattr(e, 'strerror', None) or e})")
    if not rows:
        fail(f"{path} has no rows")
    joints = [key[: -len(".q_deg")] for key in rows[0] if key.endswith(".q_deg")]
    if not joints or "t_s" not in rows[0]:
        fail(f"{path} is not a check-safety trace (no t_s and J.q_deg columns)")

    def column(name):
        try:
            return np.array([float(r[name]) for r in rows])
        except (KeyError, TypeError, ValueError):
            fail(f"{path}: column {name} is missing or not all numbers")

    def per_joint(term):
        return np.stack([column(f"{j}.{term}") for j in joints], axis=1)

    return {
        "t": column("t_s"),
        "contacts": column("field_contacts"),
        "v": per_joint("v_deg_s"),
        "attractor": per_joint("attractor"),
        "fields": per_joint("fields"),
        "limits": per_joint("joint_limits") + per_joint("constraints"),
        "joints": joints,
    }


def main(argv):
    if len(argv) < 3:
        fail("usage: plot_trace.py OUT.png TRACE.csv[=TITLE] [TRACE.csv[=TITLE] ...]")
    out, specs = argv[1], argv[2:]
    traces = []
    for spec in specs:
        path, _, title = spec.partition("=")
        traces.append((read_trace(path), title or path))
    fig, axes = plt.subplots(3, len(traces), figsize=(5.2 * len(traces), 7.5), sharex=True,
                             sharey="row", squeeze=False)
    for column, (trace, title) in enumerate(traces):
        t = trace["t"]
        speed = np.linalg.norm(trace["v"], axis=1)
        axes[0][column].plot(t, speed, color="black", lw=0.8)
        axes[0][column].set_title(title, fontsize=10)
        # The forces' sizes across the part's joints (joint-space norms, force units).
        for key, colour, label in (("attractor", "tab:blue", "attractor"),
                                   ("fields", "tab:red", "fields (with their damping)"),
                                   ("limits", "tab:green", "limits and rules")):
            axes[1][column].plot(t, np.linalg.norm(trace[key], axis=1), color=colour, lw=0.8,
                                 label=label)
        axes[2][column].step(t, trace["contacts"], where="post", color="tab:purple", lw=0.8)
        axes[2][column].set_xlabel("robot time since the action started (s)")
    axes[0][0].set_ylabel("|v| of the part's joints (deg/s)")
    axes[1][0].set_ylabel("|force| over the part's joints")
    axes[2][0].set_ylabel("fields acting")
    axes[1][0].legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(sys.argv)
