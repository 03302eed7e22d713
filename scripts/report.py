#!/usr/bin/python3
"""Figures for curious runs (the paper's Figures 4-7, 9 and 10, and comparisons).

Usage:
    /usr/bin/python3 scripts/report.py RUN_DIR [RUN_DIR ...] [--out FIG_DIR]

One run: writes that run's figures into RUN_DIR/figures/ (or FIG_DIR).
  single-arm run:  coverage.png (Fig. 4), distributions.png (Fig. 5),
                   reward_decay.png (Fig. 6), mdp.png (Fig. 7); so is any run with one
                   agent's fields at the top of summary.json (e.g. humanoid-arm)
  table run:       tries_per_agent.png (Fig. 10), interesting_outcomes.png (Fig. 9);
                   with a parent agent (summary.json's `parent`, issue 31) also parent.png:
                   per child, how often each of its interesting state-actions the parent
                   tried reached its goal, in every state of the other children
Several runs: writes comparison figures into FIG_DIR (required; created if its parent
exists), runs overlaid and coloured by explorer, each seed faint and the median over seeds
bold:
  single-arm runs: coverage_compare.png, first_coverage.png, distributions_compare.png
  table runs:      near_table_compare.png
Runs that differ in summary.json's tie_rule, imperfection or schedule (missing: tie_rule
"index", imperfection 1, no schedule) are not pooled: each combination is a group of its
own, labelled e.g. "curious (AC) (ties index)".

The paths of the PNGs written are printed on stdout, one per line.  Bad input (a run
directory that does not exist, a missing or malformed summary.json / model / rewards file,
a missing or ill-typed field) prints one line `report: <dir>: <what is wrong>` on stderr
and exits with status 2, before any figure is written.

Run with Debian's /usr/bin/python3 (matplotlib + numpy).  Standard library, matplotlib and
numpy only.
"""

import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Circle, FancyArrowPatch, Rectangle  # noqa: E402

DPI = 150
PSEUDO = 2  # pseudo-observations per bin of the optimistic initialisation (s and goal)

# Okabe-Ito colours, one per explorer, and a line style each as a second cue.
EXPLORERS = {
    "curious": ("#0072B2", "-", "o", "curious (AC)"),
    "random": ("#E69F00", "--", "s", "random (RAND)"),
    "least-tried": ("#009E73", "-.", "^", "least-tried (LT)"),
}
OTHER_EXPLORER_COLOURS = ["#CC79A7", "#56B4E9", "#D55E00", "#000000"]
EXPLORER_ORDER = ["curious", "random", "least-tried"]
# Distinct hues for the interesting state-actions of the MDP drawings (Okabe-Ito and Paul
# Tol's muted scheme, without grey, which means "boring", and the pale yellows).
SA_COLOURS = ["#D55E00", "#0072B2", "#009E73", "#CC79A7", "#E69F00", "#56B4E9",
              "#332288", "#882255", "#117733", "#999933", "#AA4499", "#44AA99"]
SA_STYLES = ["-", "--", ":"]
BORING = "#9a9a9a"
AGENT_ORDER = ["torso", "left_arm", "right_arm"]
# summary.json fields that split comparison groups: (key, label word, value if absent).
VARIANT_FIELDS = [("tie_rule", "ties", "index"), ("imperfection", "imperfection", 1),
                  ("schedule", "schedule", None)]
VARIANT_STYLES = ["--", ":", "-.", "-"]

plt.rcParams.update({
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "xtick.labelsize": 9,
    "ytick.labelsize": 9,
    "legend.fontsize": 8.5,
    "figure.titlesize": 12,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "savefig.dpi": DPI,
    "figure.dpi": DPI,
})


class BadInput(Exception):
    """Bad input: reported as `report: <where>: <what>` with exit status 2."""

    def __init__(self, where, what):
        super().__init__(what)
        self.where, self.what = where, what


# ----------------------------------------------------------------------------- reading

def _kind_ok(value, kind):
    if kind == "int":
        return isinstance(value, int) and not isinstance(value, bool)
    if kind == "int?":
        return value is None or _kind_ok(value, "int")
    if kind == "num":
        return (isinstance(value, (int, float)) and not isinstance(value, bool)
                and math.isfinite(value))
    if kind == "str":
        return isinstance(value, str)
    if kind == "bool":
        return isinstance(value, bool)
    if kind == "list":
        return isinstance(value, list)
    if kind == "dict":
        return isinstance(value, dict)
    if kind == "intlist":
        return isinstance(value, list) and all(_kind_ok(v, "int") for v in value)
    if kind == "strlist":
        return isinstance(value, list) and all(isinstance(v, str) for v in value)
    raise AssertionError(kind)


KIND_NAMES = {"int": "an integer", "int?": "an integer or null", "num": "a finite number",
              "str": "a string", "bool": "true or false", "list": "an array", "dict": "an object",
              "intlist": "an array of integers", "strlist": "an array of strings"}


class Reader:
    """Field access that turns every problem into a BadInput naming the run and file."""

    def __init__(self, label):
        self.label = label

    def fail(self, what):
        raise BadInput(self.label, what)

    def field(self, obj, key, kind, ctx):
        if not isinstance(obj, dict):
            self.fail("%s: expected an object" % ctx)
        if key not in obj:
            self.fail("%s: missing field '%s'" % (ctx, key))
        value = obj[key]
        if not _kind_ok(value, kind):
            self.fail("%s: field '%s' must be %s" % (ctx, key, KIND_NAMES[kind]))
        return value

    def json_file(self, path, name):
        if not os.path.isfile(path):
            self.fail("%s: missing" % name)
        try:
            with open(path, encoding="utf-8") as f:
                data = json.load(f)
        except json.JSONDecodeError as e:
            self.fail("%s: not valid JSON (line %d column %d: %s)" % (name, e.lineno, e.colno, e.msg))
        except (OSError, UnicodeDecodeError) as e:
            self.fail("%s: cannot read (%s)" % (name, getattr(e, "strerror", None) or e))
        if not isinstance(data, dict):
            self.fail("%s: expected a JSON object at the top level" % name)
        return data


def read_agent(rd, obj, ctx, need_coverage):
    """The single-arm fields of one learner (a single-arm summary or a table agent)."""
    a = {}
    a["joints"] = rd.field(obj, "joints", "strlist", ctx)
    a["k"] = rd.field(obj, "k", "int", ctx)
    a["states_total"] = rd.field(obj, "states_total", "int", ctx)
    a["state_actions_total"] = rd.field(obj, "state_actions_total", "int", ctx)
    a["tries"] = np.array(rd.field(obj, "tries", "intlist", ctx), dtype=int)
    a["visits"] = np.array(rd.field(obj, "visits", "intlist", ctx), dtype=int)
    if a["k"] < 1 or a["states_total"] < 2:
        rd.fail("%s: k must be >= 1 and states_total >= 2" % ctx)
    # A grown space (issue 16): states gained actions, so there are more than states * k.
    a["states_added"] = obj.get("states_added", 0) if isinstance(obj, dict) else 0
    if not _kind_ok(a["states_added"], "int") or a["states_added"] < 0:
        rd.fail("%s: 'states_added' must be a whole number >= 0" % ctx)
    if (a["state_actions_total"] != a["states_total"] * a["k"] if a["states_added"] == 0
            else a["state_actions_total"] < a["states_total"] * a["k"]):
        rd.fail("%s: state_actions_total %d does not fit states_total %d and k %d"
                % (ctx, a["state_actions_total"], a["states_total"], a["k"]))
    if len(a["tries"]) != a["state_actions_total"]:
        rd.fail("%s: 'tries' has %d entries, expected state_actions_total = %d"
                % (ctx, len(a["tries"]), a["state_actions_total"]))
    if len(a["visits"]) != a["states_total"]:
        rd.fail("%s: 'visits' has %d entries, expected states_total = %d"
                % (ctx, len(a["visits"]), a["states_total"]))
    if need_coverage:
        a["first_full_coverage"] = rd.field(obj, "first_full_coverage", "int?", ctx)
        rows = rd.field(obj, "coverage", "list", ctx)
        if not rows:
            rd.fail("%s: 'coverage' is empty" % ctx)
        for i, row in enumerate(rows):
            if not (_kind_ok(row, "intlist") and len(row) == 3):
                rd.fail("%s: coverage row %d must be [transition, states_visited, "
                        "state_actions_tried]" % (ctx, i))
        a["coverage"] = np.array(rows, dtype=int)
    return a


def read_near_table(rd, obj, ctx):
    count = rd.field(obj, "near_table", "int", ctx)
    rows = rd.field(obj, "near_table_curve", "list", ctx)
    for i, row in enumerate(rows):
        if not (_kind_ok(row, "intlist") and len(row) == 2):
            rd.fail("%s: near_table_curve row %d must be [transition, near_table_so_far]"
                    % (ctx, i))
    return count, np.array(rows, dtype=int).reshape(-1, 2)


def read_model(rd, path, name, states_total, k):
    """model.json (docs/model-format.md): samples, metadata and per state-action bins."""
    data = rd.json_file(path, name)
    fmt = rd.field(data, "format", "str", name)
    if fmt != "curious-model":
        rd.fail("%s: format is '%s', expected 'curious-model'" % (name, fmt))
    version = rd.field(data, "version", "int", name)
    # 2 adds per-state "goals" and "tie_rule"; 3 (a grown space) "initial_states", and goal
    # lists that may be longer than k, so a state's entries start at an offset.
    if version not in (1, 2, 3):
        rd.fail("%s: unsupported version %d" % (name, version))
    dims = rd.field(data, "dims", "int", name)
    mk = rd.field(data, "k", "int", name)
    samples = rd.field(data, "samples", "list", name)
    entries = rd.field(data, "state_actions", "list", name)
    if mk != k:
        rd.fail("%s: k is %d but the summary says %d" % (name, mk, k))
    if len(samples) != states_total:
        rd.fail("%s: %d samples but the summary says %d states" % (name, len(samples), states_total))
    for j, x in enumerate(samples):
        if not (isinstance(x, list) and len(x) == dims and all(_kind_ok(v, "num") for v in x)):
            rd.fail("%s: sample %d must be an array of %d numbers" % (name, j, dims))
    initial = states_total
    actions = [k] * states_total
    if version == 3:
        initial = rd.field(data, "initial_states", "int", name)
        goals = rd.field(data, "goals", "list", name)
        if not 1 <= initial <= states_total or len(goals) != states_total:
            rd.fail("%s: initial_states or goals do not fit %d states" % (name, states_total))
        actions = [len(g) if isinstance(g, list) else 0 for g in goals]
        if min(actions) < k:
            rd.fail("%s: a state has fewer than k = %d goals" % (name, k))
    offsets = np.concatenate([[0], np.cumsum(actions)]).astype(int)
    if len(entries) != offsets[-1]:
        rd.fail("%s: %d state_actions, expected %d" % (name, len(entries), offsets[-1]))
    sas = []
    for i, e in enumerate(entries):
        ctx = "%s: state_actions[%d]" % (name, i)
        s = rd.field(e, "state", "int", ctx)
        a = rd.field(e, "action", "int", ctx)
        goal = rd.field(e, "goal", "int", ctx)
        tries = rd.field(e, "tries", "int", ctx)
        rd.field(e, "reward", "num", ctx)
        outs = rd.field(e, "outcomes", "list", ctx)
        if not (0 <= s < states_total and 0 <= a < actions[s] and offsets[s] + a == i):
            rd.fail("%s: state %d, action %d is not at its position" % (ctx, s, a))
        if not 0 <= goal < states_total:
            rd.fail("%s: goal %d out of range" % (ctx, goal))
        bins = []
        for o in outs:
            st = rd.field(o, "state", "int", ctx + ": outcome")
            c = rd.field(o, "count", "int", ctx + ": outcome")
            if not 0 <= st < states_total or c < 1:
                rd.fail("%s: outcome state %d / count %d invalid" % (ctx, st, c))
            bins.append((st, c))
        if not bins:
            rd.fail("%s: no outcomes" % ctx)
        sas.append(StateAction(i, s, a, goal, tries, bins))
    meta = data.get("metadata")
    return {"dims": dims, "samples": np.array(samples, dtype=float), "sas": sas,
            "metadata": meta, "agent": data.get("agent"), "initial_states": initial}


class StateAction:
    """One state-action's learned distribution.  T(s,a,s') is count / total as the model
    defines it (pseudo-observations included).  Real tries are told apart from the optimistic
    initialisation's pseudo-observations, which are PSEUDO counts on s and on the goal."""

    def __init__(self, index, s, a, goal, tries, bins):
        self.index = index  # the dense state-action index (s * k + a unless the space grew)
        self.s, self.a, self.goal, self.tries = s, a, goal, tries
        total = float(sum(c for _, c in bins))
        self.T = {st: c / total for st, c in bins}
        counts = dict(bins)
        # Outcome states some real try ended in: s or the goal above their pseudo count, or
        # any other state listed at all.  (A bin's first count is not a try, so the number
        # of tries per outcome is not recoverable exactly; T is what the figures show.)
        self.observed = [st for st, c in bins
                         if c > (PSEUDO if st in (s, goal) else 0)]
        # Real tries that did not end at the goal.
        self.off_goal = max(0, tries - max(0, counts.get(goal, 0) - PSEUDO))

    @property
    def interesting(self):
        """Some real try did not end at the goal: deflected to a novel state or stayed in s."""
        return any(st != self.goal for st in self.observed)

    @property
    def distinct_outcomes(self):
        return len(self.observed)


def read_rewards(rd, path, name, n, grown=False):
    """rewards.csv -> (snapshot transitions, array [snapshot, state-action]). A grown
    space's snapshots before its last growth hold fewer state-actions, indexed as the space
    was then: a prefix, the rest NaN."""
    if not os.path.isfile(path):
        rd.fail("%s: missing" % name)
    snaps = {}
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = csv.reader(f)
            header = next(rows, None)
            if header != ["transition", "sa", "reward"]:
                rd.fail("%s: header must be 'transition,sa,reward'" % name)
            for line, row in enumerate(rows, start=2):
                if not row:
                    continue
                try:
                    t, sa, r = int(row[0]), int(row[1]), float(row[2])
                    if len(row) != 3 or not math.isfinite(r):
                        raise ValueError
                except (ValueError, IndexError):
                    rd.fail("%s: line %d: expected integer,integer,number" % (name, line))
                if not 0 <= sa < n:
                    rd.fail("%s: line %d: state-action %d out of range" % (name, line, sa))
                snaps.setdefault(t, np.full(n, np.nan))[sa] = r
    except (OSError, UnicodeDecodeError) as e:
        rd.fail("%s: cannot read (%s)" % (name, getattr(e, "strerror", None) or e))
    if not snaps:
        rd.fail("%s: no snapshots" % name)
    for t, r in snaps.items():
        missing = np.isnan(r)
        if grown and missing.any() and not missing[int(np.argmax(missing)):].all():
            rd.fail("%s: snapshot at transition %d has gaps" % (name, t))
        if missing.any() and not grown:
            rd.fail("%s: snapshot at transition %d lacks %d state-actions"
                    % (name, t, int(np.isnan(r).sum())))
    times = sorted(snaps)
    return times, np.array([snaps[t] for t in times])


class Run:
    """One run directory; reads summary.json (always) and the other files on demand."""

    def __init__(self, path):
        self.path = path
        self.rd = Reader(path)
        if not os.path.isdir(path):
            self.rd.fail("no such directory")
        s = self.rd.json_file(os.path.join(path, "summary.json"), "summary.json")
        ctx = "summary.json"
        self.experiment = self.rd.field(s, "experiment", "str", ctx)
        self.explorer = self.rd.field(s, "explorer", "str", ctx)
        # A run whose agents explored with their own explorers (issue 30) is named for them,
        # not for the run's default.
        agents = s.get("agents") if isinstance(s.get("agents"), dict) else {}
        own = {n: a.get("explorer") for n, a in agents.items() if isinstance(a, dict)}
        if own and all(isinstance(e, str) for e in own.values()):
            if len(set(own.values())) > 1:
                self.explorer = "mixed (" + ", ".join(f"{n} {e}" for n, e in own.items()) + ")"
            else:
                self.explorer = next(iter(own.values()))
        self.seed = self.rd.field(s, "seed", "int", ctx)
        self.transitions = self.rd.field(s, "transitions", "int", ctx)
        self.wall_seconds = self.rd.field(s, "wall_seconds", "num", ctx)
        self.robot_seconds = self.rd.field(s, "robot_seconds", "num", ctx)
        # Settings that make runs incomparable; runs before they existed get the defaults.
        self.variant = {key: _whole(s.get(key, default)) for key, _, default in VARIANT_FIELDS}
        # The layout, not the name, decides: one agent at the top level (single-arm, or
        # another one-agent spec such as MuJoCo's humanoid arm, "humanoid-arm"), or several
        # under "agents" (table).
        if self.experiment == "single-arm" or (self.experiment != "table" and "agent" in s
                                               and "agents" not in s):
            self.kind = "single-arm"
        elif self.experiment == "table" or "agents" in s:
            self.kind = "table"
        else:
            self.kind = None
        if self.kind == "single-arm":
            self.agent_name = self.rd.field(s, "agent", "str", ctx)
            self.arm = read_agent(self.rd, s, ctx, need_coverage=True)
        elif self.kind == "table":
            agents = self.rd.field(s, "agents", "dict", ctx)
            if not agents:
                self.rd.fail("summary.json: 'agents' is empty")
            order = [a for a in AGENT_ORDER if a in agents] + sorted(a for a in agents if a not in AGENT_ORDER)
            self.agents = {}
            self.parent = read_parent(self.rd, s, agents) if "parent" in s else None
            for name in order:
                actx = "summary.json: agents.%s" % name
                self.agents[name] = read_agent(self.rd, agents[name], actx, need_coverage=False)
                if "near_table" in agents[name]:
                    self.agents[name]["near_table"], self.agents[name]["near_curve"] = \
                        read_near_table(self.rd, agents[name], actx)
        else:
            self.rd.fail("summary.json: unknown experiment '%s' (expected 'single-arm', "
                         "'table', or one agent's fields at the top level)" % self.experiment)

    def load_model(self, filename, agent):
        return read_model(self.rd, os.path.join(self.path, filename), filename,
                          agent["states_total"], agent["k"])

    def load_rewards(self, filename, agent):
        return read_rewards(self.rd, os.path.join(self.path, filename), filename,
                            agent["state_actions_total"], agent["states_added"] > 0)

    @property
    def title(self):
        return "%s, seed %d" % (explorer_label(self.explorer), self.seed)


# ----------------------------------------------------------------------------- styling

_other_explorers = {}


def explorer_style(name):
    if name in EXPLORERS:
        return EXPLORERS[name]
    if name not in _other_explorers:
        i = len(_other_explorers)
        _other_explorers[name] = (OTHER_EXPLORER_COLOURS[i % len(OTHER_EXPLORER_COLOURS)],
                                  ":", "D", name)
    return _other_explorers[name]


def explorer_colour(name):
    return explorer_style(name)[0]


def explorer_label(name):
    return explorer_style(name)[3]


def explorer_sort_key(name):
    return (EXPLORER_ORDER.index(name) if name in EXPLORER_ORDER else len(EXPLORER_ORDER), name)


def duration_text(seconds):
    if seconds >= 3600:
        return "%.1f h" % (seconds / 3600.0)
    if seconds >= 60:
        return "%.0f min" % (seconds / 60.0)
    return "%.0f s" % seconds


def run_subtitle(run):
    return "%d transitions, %s robot time, %s wall clock" % (
        run.transitions, duration_text(run.robot_seconds), duration_text(run.wall_seconds))


def integer_axis(*axes, axis="y"):
    """Counts get integer ticks."""
    for ax in axes:
        getattr(ax, axis + "axis").set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))


def save(fig, out_dir, name, written):
    path = os.path.join(out_dir, name)
    fig.savefig(path, dpi=DPI, facecolor="white")
    plt.close(fig)
    written.append(path)


def sa_axis_label(k, grown=False):
    return "state-action index (%s)" % ("offset(s) + a" if grown else "s·%d + a" % k)


# ----------------------------------------------------------------------------- lattice drawing

class Lattice:
    """The n-D lattice (n <= 4) drawn as the paper does: a grid (first two joints) of grids
    (last two joints), one dot per state."""

    GAP = 1.4  # empty space between blocks, in units of the inner spacing

    def __init__(self, rd, model, joints, name):
        # A grown space's lattice is its initial states; the added ones are placed between
        # them (positions below).
        every = model["samples"]
        samples = every[:model.get("initial_states", len(every))]
        dims = samples.shape[1]
        if not 2 <= dims <= 4:
            rd.fail("%s: cannot draw a %d-D state space as a lattice" % (name, dims))
        if len(joints) != dims:
            rd.fail("%s: %d dimensions but the summary names %d joints" % (name, dims, len(joints)))
        self.levels = [np.unique(samples[:, d]) for d in range(dims)]
        idx = np.array([[int(np.searchsorted(self.levels[d], x[d])) for d in range(dims)]
                        for x in samples])
        if (int(np.prod([len(v) for v in self.levels])) != len(samples)
                or len({tuple(i) for i in idx}) != len(samples)):
            rd.fail("%s: samples are not a lattice; cannot draw the MDP" % name)
        self.dims, self.joints = dims, joints
        pad = [None] * (4 - dims)  # missing outer dimensions collapse to one block
        self.roles = pad + list(range(dims))  # roles: outer x, outer y, inner x, inner y
        self.n = [len(self.levels[d]) if d is not None else 1 for d in self.roles]
        self.pitch_x = self.n[2] - 1 + self.GAP
        self.pitch_y = self.n[3] - 1 + self.GAP
        self.pos = np.zeros((len(every), 2))
        for s, i in enumerate(idx):
            c = [i[d] if d is not None else 0 for d in self.roles]
            self.pos[s] = (c[0] * self.pitch_x + c[2], c[1] * self.pitch_y + c[3])
        self.added = list(range(len(samples), len(every)))
        for s in self.added:
            self.pos[s] = self.place(every[s])
        self.degrees = self._degrees(model.get("metadata"))

    def fractional_index(self, d, x):
        """Where x lies among dimension d's levels, as a fractional level index (linear
        between levels and beyond the outer ones)."""
        lv = self.levels[d]
        if len(lv) == 1:
            return 0.0
        j = int(np.clip(np.searchsorted(lv, x) - 1, 0, len(lv) - 2))
        return j + (x - lv[j]) / (lv[j + 1] - lv[j])

    def place(self, x):
        """A configuration's point in the drawing: the lattice's layout, continued between
        its dots (an outer coordinate moves a point from block to block)."""
        c = [self.fractional_index(d, x[d]) if d is not None else 0.0 for d in self.roles]
        return (c[0] * self.pitch_x + c[2], c[1] * self.pitch_y + c[3])

    def _degrees(self, meta):
        """Per dimension, the joint range in degrees from model metadata, if present."""
        try:
            joints = meta["joints"]
            out = [(float(j["lower_deg"]), float(j["upper_deg"])) for j in joints]
            return out if len(out) == self.dims else None
        except (TypeError, KeyError, ValueError):
            return None

    def tick_text(self, d, value):
        if self.degrees is None:
            return "%.0f%%" % (100 * value)
        lo, hi = self.degrees[d]
        return "%.0f°" % (lo + value * (hi - lo))

    def unit(self):
        return "deg" if self.degrees is not None else "% of range"

    def draw_frame(self, ax, index_labels=True):
        for bx in range(self.n[0]):
            for by in range(self.n[1]):
                x0, y0 = bx * self.pitch_x, by * self.pitch_y
                ax.add_patch(Rectangle((x0 - 0.45, y0 - 0.45), self.n[2] - 1 + 0.9,
                                       self.n[3] - 1 + 0.9, facecolor="#f4f4f4",
                                       edgecolor="#cfcfcf", lw=0.8, zorder=0))
        initial = len(self.pos) - len(self.added)
        ax.scatter(self.pos[:initial, 0], self.pos[:initial, 1], s=14, color="black", zorder=5)
        if self.added:
            ax.scatter(self.pos[initial:, 0], self.pos[initial:, 1], s=34, marker="*",
                       color="#d62728", zorder=6, label="added states (%d)" % len(self.added))
        if index_labels:
            for s, (x, y) in enumerate(self.pos):
                ax.text(x + 0.07, y - 0.09, str(s), fontsize=5.5, color="#555555",
                        ha="left", va="top", zorder=6)
        w = (self.n[0] - 1) * self.pitch_x + self.n[2] - 1
        h = (self.n[1] - 1) * self.pitch_y + self.n[3] - 1
        ax.set_xlim(-0.7, w + 0.7)
        ax.set_ylim(-0.7, h + 0.7)
        ax.set_aspect("equal")
        for side in ("top", "right", "bottom", "left"):
            ax.spines[side].set_visible(False)
        self._axes_labels(ax)

    def _axes_labels(self, ax):
        roles = self.roles
        u = self.unit()
        # Outer columns / rows: bottom and left; inner columns / rows: top and right.
        if roles[0] is not None:
            ax.set_xticks([b * self.pitch_x + (self.n[2] - 1) / 2 for b in range(self.n[0])])
            ax.set_xticklabels([self.tick_text(roles[0], v) for v in self.levels[roles[0]]])
            ax.set_xlabel("%s (%s): block columns" % (self.joints[roles[0]], u))
        else:
            ax.set_xticks([])
        if roles[1] is not None:
            ax.set_yticks([b * self.pitch_y + (self.n[3] - 1) / 2 for b in range(self.n[1])])
            ax.set_yticklabels([self.tick_text(roles[1], v) for v in self.levels[roles[1]]],
                               rotation=90, va="center")
            ax.set_ylabel("%s (%s): block rows" % (self.joints[roles[1]], u))
        else:
            ax.set_yticks([])
        top = ax.secondary_xaxis("top")
        top.set_xticks([b * self.pitch_x + i for b in range(self.n[0]) for i in range(self.n[2])])
        top.set_xticklabels([self.tick_text(roles[2], v) for _ in range(self.n[0])
                             for v in self.levels[roles[2]]], fontsize=7.5)
        top.set_xlabel("%s (%s): columns within a block" % (self.joints[roles[2]], u))
        right = ax.secondary_yaxis("right")
        right.set_yticks([b * self.pitch_y + i for b in range(self.n[1]) for i in range(self.n[3])])
        right.set_yticklabels([self.tick_text(roles[3], v) for _ in range(self.n[1])
                               for v in self.levels[roles[3]]], fontsize=7.5)
        right.set_ylabel("%s (%s): rows within a block" % (self.joints[roles[3]], u))
        for a in (top, right):
            a.tick_params(length=2)
            for spine in a.spines.values():
                spine.set_visible(False)

    def arrow(self, ax, s, t, colour, lw, rad=0.15, ls="-", alpha=1.0, zorder=3, head=7):
        """Curved so that s->t and t->s do not overlap; the bulge is about rad * 0.5 lattice
        units whatever the arrow's length (arc3's rad is relative to the length)."""
        p, q = self.pos[s], self.pos[t]
        rad = rad / max(1.0, float(np.hypot(*(q - p))))
        ax.add_patch(FancyArrowPatch(p, q, arrowstyle="-|>", mutation_scale=head,
                                     connectionstyle="arc3,rad=%.3f" % rad, shrinkA=3,
                                     shrinkB=3.5, color=colour, lw=lw, ls=ls, alpha=alpha,
                                     zorder=zorder))

    def self_loop(self, ax, s, colour, lw, ls="-", zorder=4):
        x, y = self.pos[s]
        ax.add_patch(Circle((x - 0.17, y + 0.17), 0.15, fill=False, edgecolor=colour, lw=lw,
                            ls=ls, zorder=zorder))


def t_width(t):
    """Arrow line width proportional to T(s,a,s') (points)."""
    return max(0.35, 4.5 * t)


def width_key_handles():
    return [Line2D([], [], color="black", lw=t_width(t), label="T(s,a,s') = %g" % t)
            for t in (0.25, 0.5, 1.0)]


def draw_outcomes(ax, lat, sa, colour, ls="-", rad=0.15, zorder=4, label_probs=False):
    """Arrows from s to each outcome with real observations, width proportional to T."""
    for st in sa.observed:
        t = sa.T[st]
        if st == sa.s:
            lat.self_loop(ax, st, colour, t_width(t), ls=ls, zorder=zorder)
            where = lat.pos[st] + (-0.17, 0.38)
        else:
            lat.arrow(ax, sa.s, st, colour, t_width(t), rad=rad, ls=ls, zorder=zorder, head=9)
            p, q = lat.pos[sa.s], lat.pos[st]
            mid, d = (p + q) / 2, q - p
            eff = rad / max(1.0, float(np.hypot(*d)))  # as Lattice.arrow bends it
            where = mid + eff * np.array([d[1], -d[0]]) / 2
        if label_probs:
            ax.text(where[0], where[1], "%.2f" % t, fontsize=8, ha="center", va="center",
                    color=colour, zorder=zorder + 2,
                    bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.85))


# ----------------------------------------------------------------------------- single-arm figures

def fig_coverage(run, out, written):
    arm = run.arm
    cov = arm["coverage"]
    colour = explorer_colour(run.explorer)
    fig, axes = plt.subplots(2, 1, figsize=(7.0, 5.6), sharex=True, constrained_layout=True)
    panels = [(axes[0], 1, arm["states_total"], "states visited"),
              (axes[1], 2, arm["state_actions_total"], "state-actions tried")]
    for ax, col, total, what in panels:
        ax.plot(cov[:, 0], cov[:, col], color=colour, lw=1.8, label=explorer_label(run.explorer))
        ax.axhline(total, color="black", ls=":", lw=1.0, label="all %d" % total)
        ax.set_ylabel("%s\n(of %d)" % (what, total))
        ax.set_ylim(0, total * 1.08)
        ax.grid(alpha=0.25)
        full = np.flatnonzero(cov[:, col] >= total)
        if col == 1 and len(full):
            t = cov[full[0], 0]
            ax.axvline(t, color="#555555", ls="--", lw=1.0)
            ax.annotate("all states visited\nat transition %d" % t, (t, total * 0.5),
                        xytext=(6, 0), textcoords="offset points", fontsize=8.5, va="center")
    ff = arm["first_full_coverage"]
    ax = axes[1]
    if ff is not None:
        ax.axvline(ff, color="black", ls="--", lw=1.2)
        ax.plot([ff], [arm["state_actions_total"]], marker="*", ms=13, color="black",
                zorder=5, ls="none", label="first full coverage (%d)" % ff)
    else:
        ax.plot([], [], ls="none", label="never all tried in %d transitions" % run.transitions)
    ax.set_xlabel("time (state transitions)")
    ax.set_xlim(0, max(cov[-1, 0], 1))
    axes[0].legend(loc="lower right")
    axes[1].legend(loc="lower right")
    fig.suptitle("State-action space coverage: %s, %s\n%s"
                 % (run.agent_name, run.title, run_subtitle(run)), fontsize=11)
    save(fig, out, "coverage.png", written)


def fig_distributions(run, model, out, written):
    arm = run.arm
    tries, visits, k = arm["tries"], arm["visits"], arm["k"]
    colour = explorer_colour(run.explorer)
    interesting = [sa.index for sa in model["sas"] if sa.interesting]
    fig, axes = plt.subplots(2, 1, figsize=(8.0, 6.0), constrained_layout=True)
    ax = axes[0]
    x = np.arange(len(tries))
    ax.vlines(x, 0, tries, color=colour, lw=0.7, label="tries")
    med = float(np.median(tries))
    ax.axhline(med, color="black", ls="--", lw=1.4, zorder=5, label="median (%g)" % med)
    top = max(1, tries.max())
    if interesting:
        ax.plot(interesting, tries[interesting] + 0.04 * top, ls="none", marker="v", ms=4.5,
                color="black", label="interesting: a try did not reach the goal (%d)"
                % len(interesting))
    ax.set_xlim(-5, len(tries) + 4)
    ax.set_ylim(0, top * 1.3)  # headroom for the legend
    ax.set_xlabel(sa_axis_label(k, arm["states_added"] > 0))
    ax.set_ylabel("tries")
    ax.set_title("Tries per state-action (%d state-actions)" % len(tries))
    integer_axis(ax)
    ax.legend(loc="upper right", ncol=3)

    ax = axes[1]
    xs = np.arange(len(visits))
    bars = ax.bar(xs, visits, width=0.8, color=colour, label="visits")
    med = float(np.median(visits))
    line = ax.axhline(med, color="black", ls="--", lw=1.4, zorder=5, label="median (%g)" % med)
    ax.set_xlim(-1, len(visits))
    ax.set_ylim(0, max(1, visits.max()) * 1.15)
    ax.set_xlabel("state index s")
    ax.set_ylabel("visits")
    ax.set_title("Visits per state (%d states)" % len(visits))
    integer_axis(ax)
    ax.legend(handles=[bars, line], loc="upper right", ncol=2)
    fig.suptitle("Distributions of tries and visits: %s, %s after %d transitions"
                 % (run.agent_name, run.title, run.transitions))
    save(fig, out, "distributions.png", written)


def pick_snapshots(times, limit=10):
    """At most `limit` snapshots, always the first and the last, spread in between."""
    if len(times) <= limit:
        return list(range(len(times)))
    picks = np.unique(np.round(np.linspace(0, len(times) - 1, limit)).astype(int))
    return [int(i) for i in picks]


def fig_reward_decay(run, rewards, out, written):
    times, r = rewards
    k = run.arm["k"]
    rows = pick_snapshots(times)
    colour = explorer_colour(run.explorer)
    height = 1.2 + 0.62 * len(rows)
    fig, axes = plt.subplots(len(rows), 1, figsize=(8.0, height), sharex=True, sharey=True,
                             constrained_layout=True, squeeze=False)
    axes = axes[:, 0]
    ymax = max(float(np.nanmax(r[rows])), 1e-12) * 1.1
    x = np.arange(r.shape[1])
    for ax, i in zip(axes, rows):
        ax.vlines(x, 0, r[i], color=colour, lw=0.6)
        ax.set_ylim(0, ymax)
        ax.set_xlim(-5, r.shape[1] + 4)
        ax.text(1.01, 0.5, "t = %d" % times[i], transform=ax.transAxes, ha="left",
                va="center", fontsize=9)
        ax.tick_params(axis="y", labelsize=7.5)
        ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(2))
    axes[-1].set_xlabel(sa_axis_label(k, run.arm["states_added"] > 0))
    fig.supylabel("intrinsic reward R(s,a) (nats)", fontsize=10)
    shown = "" if len(rows) == len(times) else " (%d of %d snapshots)" % (len(rows), len(times))
    fig.suptitle("Decay of intrinsic reward over time, top to bottom%s\n%s, %s; t in state "
                 "transitions" % (shown, run.agent_name, run.title), fontsize=11)
    save(fig, out, "reward_decay.png", written)


def sa_label(sa):
    def one(st):
        tag = " goal" if st == sa.goal else (" stay" if st == sa.s else "")
        return "%d%s %.2f" % (st, tag, sa.T[st])
    return "s%d a%d (goal %d), %d tries: %s" % (sa.s, sa.a, sa.goal, sa.tries,
                                                 ", ".join(one(st) for st in sa.observed))


def lattice_figure(width=13.0, height=9.0):
    """A figure with the (square) lattice axes and, to its right, an axes for the legend.
    Placed by hand: constrained layout mis-sizes equal-aspect axes with secondary axes."""
    fig = plt.figure(figsize=(width, height))
    side = height - 2.05  # inches: 0.75 below, 1.3 above for the top labels and title
    left, bottom = 0.75 / width, 0.75 / height
    ax = fig.add_axes([left, bottom, side / width, side / height])
    legend_left = left + (side + 1.05) / width
    legend_ax = fig.add_axes([legend_left, bottom, 0.99 - legend_left, side / height])
    legend_ax.axis("off")
    return fig, ax, legend_ax


def fig_mdp(run, model, out, written, joints, agent_name, filename="mdp.png"):
    lat = Lattice(run.rd, model, joints, "model.json")
    fig, ax, legend_ax = lattice_figure()
    lat.draw_frame(ax)
    sas = model["sas"]
    boring = [sa for sa in sas if not sa.interesting]
    interesting = sorted((sa for sa in sas if sa.interesting),
                         key=lambda sa: (-sa.off_goal, sa.s, sa.a))
    for sa in boring:
        lat.arrow(ax, sa.s, sa.goal, BORING, 0.45, alpha=0.55, zorder=2, head=5)
    handles = [Line2D([], [], color=BORING, lw=1.0,
                      label="boring: every try reached the goal (%d)" % len(boring))]
    for j, sa in enumerate(interesting):
        colour = SA_COLOURS[j % len(SA_COLOURS)]
        ls = SA_STYLES[(j // len(SA_COLOURS)) % len(SA_STYLES)]
        draw_outcomes(ax, lat, sa, colour, ls=ls, rad=0.15 + 0.07 * (j % 3), zorder=4 + j % 3)
        handles.append(Line2D([], [], color=colour, ls=ls, lw=2.0, label=sa_label(sa)))
    limit = 28
    if len(handles) > limit + 1:
        extra = len(handles) - limit - 1
        handles = handles[:limit + 1] + [Line2D([], [], ls="none", label="... and %d more" % extra)]
    handles += [Line2D([], [], ls="none", label="arrow width:")] + width_key_handles()
    if not interesting:
        handles.insert(1, Line2D([], [], ls="none",
                                 label="no interesting state-action: nothing was deflected"))
    legend_ax.legend(handles=handles, loc="upper left", fontsize=8, frameon=False,
                     title="interesting state-actions (%d):\noutcome states with T(s,a,s')"
                     % len(interesting), title_fontsize=9, handlelength=2.6,
                     alignment="left")
    fig.suptitle("Learned MDP: %s, %s after %d transitions\nstates as dots (index in grey); "
                 "circle = stayed in s; arrow width proportional to T(s,a,s')"
                 % (agent_name, run.title, run.transitions), y=0.985, fontsize=12)
    save(fig, out, filename, written)


def single_arm_figures(run, out):
    model = run.load_model("model.json", run.arm)
    rewards = run.load_rewards("rewards.csv", run.arm)
    Lattice(run.rd, model, run.arm["joints"], "model.json")  # validate before writing
    out = prepare_out(out)
    written = []
    fig_coverage(run, out, written)
    fig_distributions(run, model, out, written)
    if run.arm["states_added"] > 0:
        # A snapshot is written in the dense index of its time, and a state that gained an
        # action shifts every later state's actions, so snapshots before a growth event do
        # not line up with the final index; drawing them would mislabel them.
        print("report: %s: reward decay not drawn for a grown space (snapshots use the index "
              "of their time)" % run.agent_name, file=sys.stderr)
    else:
        fig_reward_decay(run, rewards, out, written)
    fig_mdp(run, model, out, written, run.arm["joints"], run.agent_name)
    return written


# ----------------------------------------------------------------------------- table figures

def fig_tries_per_agent(run, out, written):
    names = list(run.agents)
    colour = explorer_colour(run.explorer)
    fig, axes = plt.subplots(len(names), 1, figsize=(8.0, 1.3 + 2.0 * len(names)),
                             constrained_layout=True, squeeze=False)
    # Learners with state-action spaces of the same size (the two arms) share a y scale.
    top = {}
    for ag in run.agents.values():
        n = ag["state_actions_total"]
        top[n] = max(top.get(n, 1), int(ag["tries"].max()))
    for ax, name in zip(axes[:, 0], names):
        ag = run.agents[name]
        tries = ag["tries"]
        ax.vlines(np.arange(len(tries)), 0, tries, color=colour, lw=0.8 if len(tries) < 400 else 0.6)
        med = float(np.median(tries))
        ax.axhline(med, color="black", ls="--", lw=1.4, zorder=5, label="median (%g)" % med)
        ax.set_xlim(-2, len(tries) + 1)
        ax.set_ylim(0, top[len(tries)] * 1.12)
        ax.set_ylabel("tries")
        integer_axis(ax)
        ax.set_xlabel(sa_axis_label(ag["k"], ag["states_added"] > 0))
        extra = ", %d near-table events" % ag["near_table"] if "near_table" in ag else ""
        ax.set_title("%s: %d state-actions%s" % (name, len(tries), extra), fontsize=10)
        ax.legend(loc="upper right")
    fig.suptitle("Tries per state-action for each learner: %s after %d transitions"
                 % (run.title, run.transitions))
    save(fig, out, "tries_per_agent.png", written)


def read_parent(rd, summary, agents):
    """summary.json's `parent` section, checked against the agents it names."""
    ctx = "summary.json: parent"
    p = rd.field(summary, "parent", "dict", "summary.json")
    children = rd.field(p, "children", "list", ctx)
    if not children or not all(isinstance(c, str) and c in agents for c in children):
        rd.fail("%s: 'children' must name agents of 'agents'" % ctx)
    out = {"children": children, "began": rd.field(p, "began", "bool", ctx),
           "transitions": rd.field(p, "transitions", "int", ctx),
           "explorer": rd.field(p, "explorer", "str", ctx), "interesting": {}}
    if out["began"]:
        interesting = rd.field(p, "interesting", "dict", ctx)
        for c in children:
            sas = interesting.get(c)
            if not isinstance(sas, list) or not all(isinstance(x, int) for x in sas):
                rd.fail("%s: interesting.%s must be a list of state-action indices" % (ctx, c))
            out["interesting"][c] = set(sas)
    return out


def read_parent_transitions(rd, path):
    rows = []
    if not os.path.isfile(path):
        rd.fail("transitions_parent.csv: missing (summary.json has a parent)")
    with open(path, newline="", encoding="utf-8") as f:
        for i, row in enumerate(csv.DictReader(f), start=2):
            try:
                rows.append((int(row["state"]), int(row["action"]), int(row["goal"]),
                             int(row["next_state"])))
            except (KeyError, TypeError, ValueError):
                rd.fail("transitions_parent.csv: line %d is not a transition row" % i)
    return rows


def parent_outcomes(run):
    """Per child of the parent: {(the child's interesting state-action, the product index of
    the other children's states): (tries that reached the action's goal, tries)}, from the
    parent's transitions that moved that child along one of its interesting state-actions."""
    parent = run.parent
    children = parent["children"]
    sizes = [run.agents[c]["states_total"] for c in children]
    ks = [run.agents[c]["k"] for c in children]
    strides = [int(np.prod(sizes[i + 1:])) for i in range(len(children))]
    total = int(np.prod(sizes))
    rows = read_parent_transitions(run.rd, os.path.join(run.path, "transitions_parent.csv"))
    out = {name: {} for name in children}
    for x, a, goal, nxt in rows:
        if not (0 <= x < total and 0 <= a < sum(ks) and 0 <= goal < total and 0 <= nxt < total):
            run.rd.fail("transitions_parent.csv: a state or action out of the parent's range")
        c = next(i for i in range(len(ks)) if a < sum(ks[:i + 1]))
        s = (x // strides[c]) % sizes[c]
        sa = s * ks[c] + a - sum(ks[:c])
        if sa not in parent["interesting"].get(children[c], ()):
            continue
        key = (sa, x - s * strides[c])
        reached, tries = out[children[c]].get(key, (0, 0))
        out[children[c]][key] = (reached + int(nxt == goal), tries + 1)
    return out


def fig_parent(run, out, written):
    """Per child, the parent's tries of the child's interesting state-actions: the share
    that reached the action's goal (colour) in each state of the other children (columns)."""
    parent = run.parent
    outcomes = parent_outcomes(run)
    children = parent["children"]
    fig, axes = plt.subplots(len(children), 1, figsize=(10.0, 1.6 + 2.6 * len(children)),
                             constrained_layout=True, squeeze=False)
    for ax, name in zip(axes[:, 0], children):
        cells = outcomes[name]
        interesting = len(parent["interesting"].get(name, ()))
        sas = sorted({k[0] for k in cells})
        columns = sorted({k[1] for k in cells})
        if not sas:
            ax.text(0.5, 0.5, "the parent tried none of %s's %d interesting state-actions"
                    % (name, interesting), ha="center", va="center", transform=ax.transAxes)
            ax.set_axis_off()
            continue
        grid = np.full((len(sas), len(columns)), np.nan)
        for (sa, col), (reached, tries) in cells.items():
            grid[sas.index(sa), columns.index(col)] = reached / tries
        image = ax.imshow(grid, aspect="auto", cmap="viridis", vmin=0, vmax=1,
                          interpolation="nearest")
        ax.set_ylabel("%s's interesting\nstate-actions tried (%d of %d)"
                      % (name, len(sas), interesting))
        ax.set_xlabel("state of the other children (%d seen)" % len(columns))
        ax.set_yticks([])
        ax.set_xticks([])
        fig.colorbar(image, ax=ax, label="reached the goal (share)")
    fig.suptitle("What the parent learned: %d transitions (%s), %s"
                 % (parent["transitions"], parent["explorer"], run.title))
    save(fig, out, "parent.png", written)


def most_varied(models):
    """The arm state-action with the most distinct real outcomes (ties: most off-goal tries,
    then most tries, then agent order and index)."""
    best = None
    for order, (name, model) in enumerate(models.items()):
        for sa in model["sas"]:
            key = (sa.distinct_outcomes, sa.off_goal, sa.tries, -order, -(sa.s * 1000 + sa.a))
            if best is None or key > best[0]:
                best = (key, name, sa)
    return best[1], best[2]


def fig_interesting_outcomes(run, models, out, written):
    name, sa = most_varied(models)
    ag = run.agents[name]
    lat = Lattice(run.rd, models[name], ag["joints"], "model_%s.json" % name)
    fig, ax, legend_ax = lattice_figure(12.0)
    lat.draw_frame(ax)
    colour = "#D55E00"
    draw_outcomes(ax, lat, sa, colour, rad=0.12, label_probs=True)
    ax.add_patch(Circle(lat.pos[sa.s], 0.2, fill=False, edgecolor="black", lw=1.6, zorder=7))
    ax.scatter([lat.pos[sa.goal][0]], [lat.pos[sa.goal][1]], s=170, marker="s",
               facecolor="none", edgecolor="black", lw=1.3, zorder=7)
    handles = [Line2D([], [], marker="o", ms=11, mfc="none", mec="black", ls="none",
                      label="start state s = %d" % sa.s),
               Line2D([], [], marker="s", ms=10, mfc="none", mec="black", ls="none",
                      label="intended goal = %d" % sa.goal),
               Line2D([], [], color=colour, lw=2, label="observed outcomes (label: T)")]
    handles += [Line2D([], [], ls="none", label="arrow width:")] + width_key_handles()
    legend_ax.legend(handles=handles, loc="upper left", frameon=False, fontsize=9)
    if sa.off_goal == 0:
        note = "no arm state-action was ever deflected; showing the most tried"
    else:
        note = "%d distinct outcomes over %d tries" % (sa.distinct_outcomes, sa.tries)
    fig.suptitle("Transition distribution of the most varied arm state-action: %s s=%d a=%d\n"
                 "%s; %s after %d transitions" % (name, sa.s, sa.a, note, run.title,
                                                  run.transitions), y=0.985, fontsize=12)
    save(fig, out, "interesting_outcomes.png", written)


def table_figures(run, out):
    models = {name: run.load_model("model_%s.json" % name, ag)
              for name, ag in run.agents.items() if "arm" in name}
    if not models:
        run.rd.fail("summary.json: 'agents' has no arm (an agent named *arm*)")
    for name, model in models.items():  # validate before writing
        Lattice(run.rd, model, run.agents[name]["joints"], "model_%s.json" % name)
    out = prepare_out(out)
    written = []
    fig_tries_per_agent(run, out, written)
    fig_interesting_outcomes(run, models, out, written)
    if run.parent and run.parent["began"]:
        fig_parent(run, out, written)
    return written


# ----------------------------------------------------------------------------- comparisons

def _whole(value):
    """1.0 -> 1, so that runs writing the same setting differently still match."""
    if isinstance(value, float) and value.is_integer():
        return int(value)
    return value


def _variant_key(value):
    return json.dumps(value, sort_keys=True)


def _variant_text(word, value):
    if value is None:
        return "no %s" % word
    return "%s %s" % (word, value if isinstance(value, str) else json.dumps(value))


def _shade(colour, amount):
    """colour mixed with black (amount > 0) or white (amount < 0)."""
    rgb = np.array(matplotlib.colors.to_rgb(colour))
    target = np.zeros(3) if amount > 0 else np.ones(3)
    return matplotlib.colors.to_hex(rgb + abs(amount) * (target - rgb))


class Group:
    """Runs of one explorer with the same tie_rule / imperfection / schedule, drawn alike.
    variant: the text of the settings that differ among the runs compared ("" if none)."""

    def __init__(self, explorer, variant, index):
        self.explorer, self.variant = explorer, variant
        colour, ls, marker, name = explorer_style(explorer)
        if index:  # a second setting of the same explorer: other shade and line style
            colour = _shade(colour, (0.45, -0.45, 0.7, -0.7)[(index - 1) % 4])
            ls = [x for x in VARIANT_STYLES if x != ls][(index - 1) % 3]
            marker = ["D", "v", "P", "X"][(index - 1) % 4]
        self.name = name
        self.label = "%s (%s)" % (name, variant) if variant else name
        self.style = (colour, ls, marker, self.label)


def by_explorer(runs):
    """Groups of runs, by explorer and by any tie_rule / imperfection / schedule that the
    given runs do not all share, each group's runs by seed."""
    differ = [(key, word) for key, word, _ in VARIANT_FIELDS
              if len({_variant_key(r.variant[key]) for r in runs}) > 1]
    groups = {}
    for r in runs:
        vkey = tuple(_variant_key(r.variant[key]) for key, _ in differ)
        groups.setdefault((r.explorer, vkey), []).append(r)
    out, seen = {}, {}
    for e, vkey in sorted(groups, key=lambda g: (explorer_sort_key(g[0]), g[1])):
        rs = sorted(groups[(e, vkey)], key=lambda r: r.seed)
        variant = ", ".join(_variant_text(word, rs[0].variant[key]) for key, word in differ)
        index = seen.get(e, 0)
        seen[e] = index + 1
        out[Group(e, variant, index)] = rs
    return out


def median_curve(curves):
    """Element-wise median of (x, y) curves over the x range they all cover."""
    n = min(len(c[0]) for c in curves)
    return curves[0][0][:n], np.median(np.array([c[1][:n] for c in curves]), axis=0)


def plot_runs(ax, groups, curve_of):
    """Individual runs thin, the median across seeds thick, coloured by explorer."""
    handles = []
    for g, runs in groups.items():
        colour, ls, _, label = g.style
        curves = [curve_of(r) for r in runs]
        if len(curves) > 1:
            for x, y in curves:
                ax.plot(x, y, color=colour, lw=0.8, alpha=0.45, ls="-")
            x, y = median_curve(curves)
            ax.plot(x, y, color=colour, lw=2.4, ls=ls)
            text = "%s: median of %d seeds" % (label, len(curves))
        else:
            x, y = curves[0]
            ax.plot(x, y, color=colour, lw=2.0, ls=ls)
            text = "%s: seed %d" % (label, runs[0].seed)
        handles.append(Line2D([], [], color=colour, lw=2.4, ls=ls, label=text))
    if any(len(r) > 1 for r in groups.values()):
        handles.append(Line2D([], [], color="#555555", lw=0.8, alpha=0.6,
                              label="thin: individual seeds"))
    return handles


def fig_coverage_compare(runs, out, written):
    groups = by_explorer(runs)
    fig, ax = plt.subplots(figsize=(7.5, 4.8), constrained_layout=True)
    handles = plot_runs(ax, groups, lambda r: (r.arm["coverage"][:, 0], r.arm["coverage"][:, 2]))
    totals = sorted({r.arm["state_actions_total"] for r in runs})
    for total in totals:
        ax.axhline(total, color="black", ls=":", lw=1.0)
    handles.append(Line2D([], [], color="black", ls=":", lw=1.0,
                          label="all state-actions (%s)" % ", ".join(map(str, totals))))
    xmax = max(r.arm["coverage"][-1, 0] for r in runs)
    firsts = [r.arm["first_full_coverage"] for r in runs]
    covered = [f for f in firsts if f is not None]
    if covered and None not in firsts:
        xmax = min(xmax, int(max(covered) * 1.15) + 1)
    xmin_pos = max(1, min(covered) if covered else xmax)
    if xmax / xmin_pos > 8:
        ax.set_xscale("log")
        ax.set_xlim(1, xmax)
    else:
        ax.set_xlim(0, xmax)
    ax.set_ylim(0, max(totals) * 1.06)
    ax.set_xlabel("time (state transitions)")
    ax.set_ylabel("state-actions tried")
    ax.grid(alpha=0.25, which="both")
    ax.legend(handles=handles, loc="lower right")
    agents = sorted({r.agent_name for r in runs})
    ax.set_title("State-action space coverage, %d runs (%s)" % (len(runs), ", ".join(agents)))
    save(fig, out, "coverage_compare.png", written)


def fig_first_coverage(runs, out, written):
    groups = by_explorer(runs)
    width = 6.5 if not any(g.variant for g in groups) else max(6.5, 1.9 * len(groups) + 1.0)
    fig, ax = plt.subplots(figsize=(width, 4.8), constrained_layout=True)
    rng = np.random.default_rng(0)
    labels = []
    top = max(r.transitions for r in runs)
    for i, (g, rs) in enumerate(groups.items()):
        colour, _, marker, _ = g.style
        jitter = rng.uniform(-0.12, 0.12, len(rs)) if len(rs) > 1 else np.zeros(1)
        done = [(j, r.arm["first_full_coverage"]) for j, r in zip(jitter, rs)
                if r.arm["first_full_coverage"] is not None]
        never = [(j, r.transitions) for j, r in zip(jitter, rs)
                 if r.arm["first_full_coverage"] is None]
        if done:
            ax.scatter([i + j for j, _ in done], [v for _, v in done], s=42, color=colour,
                       marker=marker, edgecolor="black", lw=0.5, alpha=0.55, zorder=3)
        # The median over every seed, a run that never covered counting as longer than
        # any that did (as scripts/study_stats.py counts it); none if it is such a run.
        ranked = sorted([v for _, v in done]) + [math.inf] * len(never)
        med = float(np.median(ranked)) if ranked else math.inf
        if math.isfinite(med):
            ax.plot([i - 0.28, i + 0.28], [med, med], color="black", lw=2.6, zorder=2.5)
        for j, n in never:
            ax.scatter([i + j], [n], s=70, marker="X", facecolor="white", edgecolor=colour,
                       lw=1.4, alpha=0.8, zorder=3)
        for n in sorted({n for _, n in never}):  # one label per run length
            count = sum(1 for _, m in never if m == n)
            right = max(j for j, m in never if m == n)
            ax.annotate(">%d%s" % (n, " (%d runs)" % count if count > 1 else ""), (i + right, n),
                        xytext=(8, 0), textcoords="offset points", fontsize=8, va="center")
        variant = g.variant.replace(", ", "\n") + "\n" if g.variant else ""
        labels.append("%s\n%s%d of %d covered" % (g.name, variant, len(done), len(rs)))
    ax.set_xticks(range(len(groups)))
    ax.set_xticklabels(labels)
    ax.set_xlim(-0.6, len(groups) - 0.1)
    ax.set_ylim(0, top * 1.25)  # headroom: the legend sits above the longest run
    ax.set_ylabel("transitions until every state-action\nwas tried once")
    ax.grid(axis="y", alpha=0.25)
    handles = [Line2D([], [], color="#555555", marker="o", ls="none", alpha=0.55,
                      label="one seed"),
               Line2D([], [], color="black", lw=2.6, label="median (uncovered count as longest)"),
               Line2D([], [], marker="X", mfc="white", mec="#555555", ls="none",
                      label="never covered: run length (>N)")]
    ax.legend(handles=handles, loc="upper center", ncol=3, fontsize=8)
    ax.set_title("First full coverage of the state-action space (%d runs)" % len(runs))
    save(fig, out, "first_coverage.png", written)


def cv(values):
    m = float(np.mean(values))
    return float(np.std(values)) / m if m > 0 else float("nan")


def fig_distributions_compare(runs, out, written):
    groups = by_explorer(runs)
    same_length = len({r.transitions for r in runs}) == 1
    fig, axes = plt.subplots(1, 2, figsize=(11.0, 4.6), constrained_layout=True)
    for ax, key, what in ((axes[0], "tries", "state-action"), (axes[1], "visits", "state")):
        handles = []
        for g, rs in groups.items():
            colour, ls, _, label = g.style
            cvs, curves = [], []
            for r in rs:
                v = r.arm[key].astype(float)
                cvs.append(cv(v))
                if not same_length:
                    v = v / max(v.mean(), 1e-12)
                curves.append(((np.arange(len(v)) + 1.0) / len(v), np.sort(v)[::-1]))
            if len(curves) > 1:  # every seed faint, the median over seeds (rank by rank) bold
                for x, y in curves:
                    ax.plot(x, y, color=colour, ls="-", lw=0.8, alpha=0.4)
                grid = max((c[0] for c in curves), key=len)
                ax.plot(grid, np.median([np.interp(grid, x, y) for x, y in curves], axis=0),
                        color=colour, ls=ls, lw=2.4)
                text = "%s: median of %d seeds, CV %.2f" % (label, len(rs), float(np.median(cvs)))
            else:
                ax.plot(*curves[0], color=colour, ls=ls, lw=1.8)
                text = "%s: seed %d, CV %.2f" % (label, rs[0].seed, cvs[0])
            handles.append(Line2D([], [], color=colour, ls=ls, lw=2.4, label=text))
        if any(len(rs) > 1 for rs in groups.values()):
            handles.append(Line2D([], [], color="#555555", lw=0.8, alpha=0.6,
                                  label="thin: individual seeds"))
        if same_length:
            mean = float(np.mean([r.arm[key].mean() for r in runs]))
            ax.axhline(mean, color="black", ls=":", lw=1.0)
            handles.append(Line2D([], [], color="black", ls=":", label="uniform (mean %.3g)" % mean))
            ax.set_ylabel(key)
            integer_axis(ax)
        else:
            ax.axhline(1.0, color="black", ls=":", lw=1.0)
            handles.append(Line2D([], [], color="black", ls=":", label="uniform"))
            ax.set_ylabel("%s / mean %s of the run" % (key, key))
        ax.set_xlabel("rank of the %s, most %s first (fraction of all)"
                      % (what, "tried" if key == "tries" else "visited"))
        ax.set_xlim(0, 1)
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.25)
        ax.legend(handles=handles, loc="upper right", title="CV = std/mean: lower is more uniform",
                  title_fontsize=8)
        ax.set_title("%s per %s, sorted" % ("Tries" if key == "tries" else "Visits", what))
    length = ("after %d transitions" % runs[0].transitions if same_length
              else "runs of different lengths, normalised by each run's mean")
    fig.suptitle("Uniformity of exploration: %d runs, %s" % (len(runs), length))
    save(fig, out, "distributions_compare.png", written)


def fig_near_table_compare(runs, out, written):
    arms = []
    for r in runs:
        for name in r.agents:
            if "near_table" in r.agents[name] and name not in arms:
                arms.append(name)
    groups = by_explorer(runs)
    fig, axes = plt.subplots(1, len(arms), figsize=(5.2 * len(arms) + 0.6, 4.6),
                             constrained_layout=True, sharey=True, squeeze=False)
    for ax, arm in zip(axes[0], arms):
        sub = {e: [r for r in rs if arm in r.agents] for e, rs in groups.items()}
        sub = {e: rs for e, rs in sub.items() if rs}
        handles = plot_runs(ax, sub, lambda r: (r.agents[arm]["near_curve"][:, 0],
                                                r.agents[arm]["near_curve"][:, 1]))
        ax.set_title(arm)
        ax.set_xlabel("time (state transitions)")
        ax.set_xlim(left=0)
        ax.grid(alpha=0.25)
        ax.legend(handles=handles, loc="upper left")
    top = max([int(r.agents[a]["near_curve"][:, 1].max()) for r in runs for a in arms
               if a in r.agents and len(r.agents[a]["near_curve"])] + [1])
    axes[0][0].set_ylim(0, top * 1.05)
    axes[0][0].set_ylabel("near-table events so far")
    integer_axis(axes[0][0])
    fig.suptitle("Touching the table: near-table events over time, %d runs" % len(runs))
    save(fig, out, "near_table_compare.png", written)


def read_missing_information(path):
    """A `curious missing-information` CSV: (transition, total) arrays, checked."""
    try:
        with open(path) as f:
            header = f.readline().strip().split(",")
            rows = [line.strip().split(",") for line in f if line.strip()]
    except OSError as e:
        raise BadInput(path, "cannot read (%s)" % e.strerror)
    if header[:5] != ["transition", "total", "untried", "deterministic", "varying"]:
        raise BadInput(path, "not a missing-information CSV (header %s)" % ",".join(header))
    try:
        t = np.array([int(r[0]) for r in rows])
        total = np.array([float(r[1]) for r in rows])
    except (ValueError, IndexError):
        raise BadInput(path, "holds a row that is not numbers")
    if len(t) == 0 or not np.all(np.isfinite(total)):
        raise BadInput(path, "holds no rows, or a total that is not finite")
    return t, total


def fig_missing_information(runs, curves, out, written):
    """Missing information against transitions: seeds faint, the median bold."""
    for r, c in zip(runs, curves):
        r.missing_information = c
    groups = by_explorer(runs)
    fig, ax = plt.subplots(figsize=(7.5, 4.8), constrained_layout=True)
    handles = plot_runs(ax, groups, lambda r: r.missing_information)
    ax.set_xlabel("time (state transitions)")
    ax.set_ylabel("missing information (nats)")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.25, which="both")
    ax.legend(handles=handles, loc="upper right")
    ax.set_title("Missing information against the oracle, %d runs" % len(runs))
    save(fig, out, "missing_information.png", written)


def comparison_figures(runs, out):
    written = []
    singles = [r for r in runs if r.kind == "single-arm"]
    tables = [r for r in runs if r.kind == "table"]
    if singles:
        fig_coverage_compare(singles, out, written)
        fig_first_coverage(singles, out, written)
        fig_distributions_compare(singles, out, written)
    if tables:
        fig_near_table_compare(tables, out, written)
    return written


# ----------------------------------------------------------------------------- main

class Parser(argparse.ArgumentParser):
    def error(self, message):
        raise BadInput("usage", message.replace("\n", " "))


def prepare_out(path):
    if os.path.isdir(path):
        return path
    parent = os.path.dirname(os.path.abspath(path))
    if os.path.exists(path):
        raise BadInput(path, "exists and is not a directory")
    if not os.path.isdir(parent):
        raise BadInput(path, "parent directory does not exist")
    try:
        os.mkdir(path)
    except OSError as e:
        raise BadInput(path, "cannot create (%s)" % e.strerror)
    return path


def main(argv):
    p = Parser(prog="report", description="Figures for curious runs (see the module docstring).")
    p.add_argument("runs", nargs="+", metavar="RUN_DIR")
    p.add_argument("--out", metavar="FIG_DIR",
                   help="where to write the PNGs (default with one run: RUN_DIR/figures)")
    p.add_argument("--missing-information", metavar="CSV", nargs="+", default=[],
                   help="each run's `curious missing-information` CSV, in the runs' order")
    args = p.parse_args(argv)
    runs = [Run(d) for d in args.runs]
    if args.missing_information and len(args.missing_information) != len(runs):
        raise BadInput("usage", "--missing-information needs one CSV per run (%d runs, %d CSVs)"
                       % (len(runs), len(args.missing_information)))
    curves = [read_missing_information(c) for c in args.missing_information]
    if len(runs) == 1:
        run = runs[0]
        # Each reads and checks everything before writing the first figure.
        out = args.out or os.path.join(run.path, "figures")
        if run.kind == "single-arm":
            written = single_arm_figures(run, out)
        else:
            written = table_figures(run, out)
    else:
        if not args.out:
            raise BadInput("usage", "--out FIG_DIR is required with several runs")
        written = comparison_figures(runs, prepare_out(args.out))  # summaries only
    if curves:
        fig_missing_information(runs, curves, out if len(runs) == 1 else args.out, written)
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except BadInput as e:
        print("report: %s: %s" % (e.where, e.what), file=sys.stderr)
        sys.exit(2)
    except Exception as e:  # a bug, or input the checks above let through
        if os.environ.get("REPORT_DEBUG"):
            raise
        print("report: internal error: %s: %s (REPORT_DEBUG=1 shows the traceback)"
              % (type(e).__name__, str(e).splitlines()[0] if str(e) else ""), file=sys.stderr)
        sys.exit(1)
