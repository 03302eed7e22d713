#!/usr/bin/python3
"""Write a FAKE run directory for testing scripts/report.py.  TESTS ONLY.

Nothing here comes from the robot or the simulator.  The files have the exact layout the
C++ program writes (summary.json, model.json per docs/model-format.md, rewards.csv,
transitions.csv; for the table experiment one model/rewards/transitions file per agent),
and the numbers are plausible because a toy world is explored with the real learning
rules: the optimistic initialisation and KL reward of src/agent/transition_model.cc and
the three explorers of src/agent/explorer.h (curious = greedy on value iteration over the
intrinsic reward, gamma 0.9, delta 0.001).  The toy world is a lattice where every action
reaches its goal except a fixed handful that a "cable constraint" deflects (always or
sometimes) and, in the table experiment, arm actions that a forward-leaning torso makes
hit the table.  Do not mistake its figures for results.

Usage:
    /usr/bin/python3 scripts/make_fake_run.py OUT_DIR [--experiment single-arm|table]
        [--explorer curious|random|least-tried] [--seed N] [--transitions N]
        [--tie-rule index|random] [--imperfection N]

--tie-rule breaks the ties among equidistant lattice neighbours by lower index or at random
(seeded by --seed) and records "tie_rule" in summary.json; --imperfection is only recorded
("imperfection" in summary.json), the toy world ignores it.  Without them neither field is
written, as in runs made before they existed.

Standard library and numpy only.
"""

import argparse
import csv
import json
import math
import os
import sys

import numpy as np

LEVELS = (0.25, 0.5, 0.75)
GAMMA = 0.9
DELTA = 0.001

JOINT_LIMITS_DEG = {
    "torso_pitch": (-20.0, 70.0),
    "torso_roll": (-30.0, 30.0),
    "torso_yaw": (-50.0, 50.0),
    "shoulder_pitch": (-95.5, 10.0),
    "shoulder_roll": (0.0, 160.8),
    "shoulder_yaw": (-37.0, 80.0),
    "elbow": (15.0, 106.0),
}
ARM_JOINTS = ["shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow"]
TORSO_JOINTS = ["torso_pitch", "torso_roll", "torso_yaw"]


def joints_of(agent):
    if agent == "torso":
        return list(TORSO_JOINTS)
    side = "r_" if agent == "right_arm" else "l_"
    return [side + j for j in ARM_JOINTS]


def limits_of(joint):
    for key, value in JOINT_LIMITS_DEG.items():
        if joint.endswith(key):
            return value
    raise KeyError(joint)


class Space:
    """The 3-level lattice with k = 2^dims nearest goals, as StateSpace::lattice builds it."""

    def __init__(self, dims, tie_rng=None):
        self.dims = dims
        self.k = 2 ** dims
        self.m = len(LEVELS) ** dims
        self.index = []  # lattice index per state, last dimension fastest
        self.samples = []
        for j in range(self.m):
            rest, idx = j, [0] * dims
            for d in range(dims - 1, -1, -1):
                idx[d] = rest % len(LEVELS)
                rest //= len(LEVELS)
            self.index.append(tuple(idx))
            self.samples.append([LEVELS[i] for i in idx])
        pts = np.array(self.samples)
        self.goals = np.zeros((self.m, self.k), dtype=int)
        for s in range(self.m):
            dist = ((pts - pts[s]) ** 2).sum(axis=1)
            tie = tie_rng.permutation(self.m) if tie_rng is not None else np.arange(self.m)
            order = sorted((j for j in range(self.m) if j != s), key=lambda j: (dist[j], tie[j]))
            self.goals[s] = order[: self.k]

    def state_of(self, idx):
        s = 0
        for i in idx:
            s = s * len(LEVELS) + i
        return s


class Model:
    """TransitionModel with the optimistic initialisation and closed-form KL reward."""

    def __init__(self, space):
        self.space = space
        n = space.m * space.k
        self.bins = [dict() for _ in range(n)]  # insertion order = order first observed
        self.totals = np.zeros(n)
        self.counts = np.zeros((n, space.m))
        self.rewards = np.zeros(n)
        self.tries = np.zeros(n, dtype=int)
        self.visits = np.zeros(space.m, dtype=int)
        for s in range(space.m):
            for a in range(space.k):
                sa = s * space.k + a
                self._update(sa, s)
                self._update(sa, int(space.goals[s, a]))

    def _update(self, sa, s_next):
        bins = self.bins[sa]
        if s_next not in bins:
            bins[s_next] = 1
            self.counts[sa, s_next] += 1
            self.totals[sa] += 1
        n, c = self.totals[sa], bins[s_next]
        others = (n - c) / (n + 1.0)
        observed = (c + 1.0) / (n + 1.0)
        reward = observed * math.log(observed / (c / n))
        if others > 0.0:
            reward += others * math.log(n / (n + 1.0))
        bins[s_next] += 1
        self.counts[sa, s_next] += 1
        self.totals[sa] += 1
        self.rewards[sa] = reward
        return reward

    def observe(self, s, a, s_next):
        sa = s * self.space.k + a
        self.tries[sa] += 1
        self.visits[s_next] += 1
        return self._update(sa, s_next)


class Explorer:
    def __init__(self, name, space, rng):
        self.name, self.space, self.rng = name, space, rng
        self.model = Model(space)
        self.values = np.zeros(space.m)

    def choose(self, s):
        k = self.space.k
        if self.name == "random":
            return int(self.rng.integers(k))
        if self.name == "least-tried":
            tries = self.model.tries[s * k:(s + 1) * k]
            return int(self.rng.choice(np.flatnonzero(tries == tries.min())))
        q = self._q()[s * k:(s + 1) * k]
        return int(self.rng.choice(np.flatnonzero(q >= q.max() - 1e-12)))

    def _q(self):
        t = self.model.counts / self.model.totals[:, None]
        return self.model.rewards + GAMMA * (t @ self.values)

    def observe(self, s, a, s_next):
        reward = self.model.observe(s, a, s_next)
        if self.name == "curious":  # value iteration, warm-started from the last solution
            for _ in range(10000):
                new = self._q().reshape(self.space.m, self.space.k).max(axis=1)
                change = np.abs(new - self.values).max()
                self.values = new
                if change < DELTA:
                    break
        return reward


class ArmWorld:
    """Every action reaches its goal, except a fixed few deflected by a 'cable constraint'
    (the same robot whatever the explorer's seed) and, with a table, low reaches while
    the torso leans forward."""

    def __init__(self, space, table):
        self.space, self.table = space, table
        fixed = np.random.default_rng(20140117)
        # Cable constraint: reaching goals with the shoulder raised and abducted.
        region = [sa for sa in range(space.m * space.k)
                  if space.index[space.goals[sa // space.k, sa % space.k]][:2] == (2, 0)]
        picked = fixed.choice(region, size=9, replace=False)
        self.deflect = {}
        for n, sa in enumerate(sorted(int(x) for x in picked)):
            s, goal = sa // space.k, int(space.goals[sa // space.k, sa % space.k])
            idx = list(space.index[goal])
            idx[1] = 1  # the cable stops the abduction half way
            other = space.state_of(idx)
            if other in (s, goal):
                other = s  # blocked at the start: stays put
            p_goal = (0.0, 0.0, 0.4, 0.0, 0.6)[n % 5]
            self.deflect[sa] = (other, p_goal)

    def outcome(self, s, a, rng, torso_idx=None):
        """(next state, ended by timeout, near the table)."""
        sa = s * self.space.k + a
        goal = int(self.space.goals[s, a])
        if self.table and torso_idx is not None and torso_idx[0] >= 1:
            gidx = list(self.space.index[goal])
            # Shoulder pitched forward-down with a stretched elbow reaches the table top.
            if gidx[0] == 0 and gidx[3] >= 1 + (torso_idx[0] == 1):
                choices = []
                for d, step in ((3, -1), (0, +1), (2, -1 if gidx[2] else 1)):
                    alt = list(gidx)
                    alt[d] += step
                    choices.append(self.space.state_of(alt))
                pick = choices[(torso_idx[1] + torso_idx[2] + int(rng.integers(2))) % 3]
                if rng.random() < 0.8:
                    return pick, bool(rng.random() < 0.5), True
        if sa in self.deflect:
            other, p_goal = self.deflect[sa]
            if rng.random() >= p_goal:
                return other, True, False
        return goal, False, False


def duration(rng, timeout):
    return 6.0 if timeout else float(np.clip(rng.lognormal(math.log(2.2), 0.3), 0.6, 5.9))


class Agent:
    def __init__(self, name, explorer, rng, table, tie_rng=None):
        dims = 3 if name == "torso" else 4
        self.name = name
        self.space = Space(dims, tie_rng)
        self.explorer = Explorer(explorer, self.space, rng)
        self.world = None if name == "torso" else ArmWorld(self.space, table)
        self.state = self.space.state_of([1] * dims)  # starts in the middle
        self.coverage = []
        self.rows = []
        self.first_full = None
        self.near_table = 0
        self.near_curve = []
        self.snapshots = []

    def step(self, t, rng, clock, torso_idx=None, blocked=False):
        s = self.state
        a = self.explorer.choose(s)
        goal = int(self.space.goals[s, a])
        near = False
        if self.world is None:
            s_next, timeout = (s, True) if blocked and self.space.index[goal][0] > self.space.index[s][0] else (goal, False)
        else:
            s_next, timeout, near = self.world.outcome(s, a, rng, torso_idx)
        reward = self.explorer.observe(s, a, s_next)
        dur = duration(rng, timeout)
        self.rows.append([t, s, a, goal, s_next, round(clock, 3), round(dur, 3),
                          "timeout" if timeout else "settled", repr(reward)])
        self.state = s_next
        model = self.explorer.model
        tried = int((model.tries > 0).sum())
        self.coverage.append([t, int((model.visits > 0).sum()), tried])
        if self.first_full is None and tried == len(model.tries):
            self.first_full = t
        self.near_table += near
        self.near_curve.append([t, self.near_table])
        return dur

    def snapshot(self, t):
        self.snapshots.append((t, self.explorer.model.rewards.copy()))

    def summary_fields(self, transitions):
        model = self.explorer.model
        fields = {
            "agent": self.name,
            "joints": joints_of(self.name),
            "k": self.space.k,
            "transitions": transitions,
            "states_total": self.space.m,
            "state_actions_total": self.space.m * self.space.k,
            "first_full_coverage": self.first_full,
            "coverage": self.coverage,
            "tries": [int(x) for x in model.tries],
            "visits": [int(x) for x in model.visits],
        }
        if self.name != "torso" and self.world.table:
            fields["near_table"] = self.near_table
            fields["near_table_curve"] = self.near_curve
        return fields

    def write(self, out, suffix, tie_rule=None):
        """The model file; with a tie rule, version 2 with its goal lists (random ties are
        not the nearest-neighbour order version 1 implies, so curious's reader would refuse
        them), else version 1, as runs before tie rules."""
        model = self.explorer.model
        space = self.space
        joints = [{"name": j, "lower_deg": limits_of(j)[0], "upper_deg": limits_of(j)[1]}
                  for j in joints_of(self.name)]
        version = 1 if tie_rule is None else 2
        ties = "" if tie_rule is None else '"tie_rule":%s,"tie_seed":7,' % json.dumps(tie_rule)
        lines = ['{"format":"curious-model","version":%d,"agent":%s,"dims":%d,"k":%d,%s'
                 % (version, json.dumps(self.name), space.dims, space.k, ties),
                 '"metadata":%s,' % json.dumps({"joints": joints}, separators=(",", ":")),
                 '"samples":[']
        lines += [json.dumps(x, separators=(",", ":")) + ("," if i + 1 < space.m else "")
                  for i, x in enumerate(space.samples)]
        if tie_rule is not None:
            lines.append('],"goals":[')
            lines += [json.dumps([int(g) for g in space.goals[st]]) +
                      ("," if st + 1 < space.m else "") for st in range(space.m)]
        lines.append('],"state_actions":[')
        n = space.m * space.k
        for sa in range(n):
            entry = {"state": sa // space.k, "action": sa % space.k,
                     "goal": int(space.goals[sa // space.k, sa % space.k]),
                     "tries": int(model.tries[sa]), "reward": float(model.rewards[sa]),
                     "outcomes": [{"state": st, "count": c} for st, c in model.bins[sa].items()]}
            lines.append(json.dumps(entry, separators=(",", ":")) + ("," if sa + 1 < n else ""))
        lines.append('],"visits":%s}' % json.dumps([int(v) for v in model.visits]))
        with open(os.path.join(out, "model%s.json" % suffix), "w") as f:
            f.write("\n".join(lines) + "\n")
        with open(os.path.join(out, "rewards%s.csv" % suffix), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["transition", "sa", "reward"])
            for t, rewards in self.snapshots:
                for sa, r in enumerate(rewards):
                    w.writerow([t, sa, repr(float(r))])
        with open(os.path.join(out, "transitions%s.csv" % suffix), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["transition", "state", "action", "goal", "next_state",
                        "start_robot_s", "duration_s", "end", "reward"])
            w.writerows(self.rows)


def snapshot_times(transitions):
    times = [t for t in (0, 250, 500) if t <= transitions]
    times += list(range(1000, transitions + 1, 1000))
    return set(times)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("out")
    p.add_argument("--experiment", choices=["single-arm", "table"], default="single-arm")
    p.add_argument("--explorer", choices=["curious", "random", "least-tried"], default="curious")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--transitions", type=int, default=4000)
    p.add_argument("--tie-rule", choices=["index", "random"])
    p.add_argument("--imperfection", type=float)
    args = p.parse_args()
    if args.transitions < 1:
        p.error("--transitions must be >= 1")
    os.makedirs(args.out, exist_ok=True)
    rng = np.random.default_rng(args.seed)
    table = args.experiment == "table"
    names = ["torso", "left_arm", "right_arm"] if table else ["right_arm"]
    tie_rng = np.random.default_rng([args.seed, 7]) if args.tie_rule == "random" else None
    agents = [Agent(n, args.explorer, rng, table, tie_rng) for n in names]
    snaps = snapshot_times(args.transitions)
    clock = 0.0
    for a in agents:
        a.snapshot(0)
    for t in range(1, args.transitions + 1):
        if table:
            torso = agents[0]
            arms_low = any(a.world.space.index[a.state][0] == 0 for a in agents[1:])
            dur = torso.step(t, rng, clock, blocked=arms_low and rng.random() < 0.3)
            tidx = torso.space.index[torso.state]
            dur = max([dur] + [a.step(t, rng, clock, torso_idx=tidx) for a in agents[1:]])
        else:
            dur = agents[0].step(t, rng, clock)
        clock += dur
        if t in snaps:
            for a in agents:
                a.snapshot(t)
    wall = clock / 4.0 + 0.01 * args.transitions
    if table:
        summary = {"experiment": "table", "explorer": args.explorer, "seed": args.seed,
                   "transitions": args.transitions, "wall_seconds": round(wall, 3),
                   "robot_seconds": round(clock, 3),
                   "agents": {a.name: a.summary_fields(args.transitions) for a in agents}}
        for a in agents:
            a.write(args.out, "_" + a.name, args.tie_rule)
    else:
        a = agents[0]
        summary = {"experiment": "single-arm", "explorer": args.explorer, "seed": args.seed}
        summary.update(a.summary_fields(args.transitions))
        summary.update({"wall_seconds": round(wall, 3), "robot_seconds": round(clock, 3)})
        a.write(args.out, "", args.tie_rule)
    if args.tie_rule is not None:
        summary["tie_rule"] = args.tie_rule
    if args.imperfection is not None:
        summary["imperfection"] = (int(args.imperfection) if args.imperfection.is_integer()
                                   else args.imperfection)
    with open(os.path.join(args.out, "summary.json"), "w") as f:
        json.dump(summary, f, separators=(",", ":"))
        f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
