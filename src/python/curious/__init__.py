"""curious: a robot learns a Markov model of its configuration space by curiosity.

Python bindings over the C++ layers (docs/python.md). Everything here is a thin layer over
curious._core: the environment is the C++ rig with its reactive layer, explorations write
the same run directories as `curious explore`, and the agent layer's classes are the C++
ones.

Errors: ValueError for bad values and specs, FileNotFoundError for a path that is not
there, TypeError for a wrong type, curious.Error for everything else; each message is one
line that names the keyword argument, or the spec key, at fault (never a command-line
flag). curious.stats: statistics over a study's seeds.
"""

import json
import math
import numbers
import os

import numpy as np

from ._core import (  # noqa: F401  (the public names of the package)
    Error,
    StateSpace,
    TransitionModel,
    explorer_names,
    kl_divergence,
    value_iteration,
)
from . import _core

__all__ = [
    "Env",
    "MultiAgentEnv",
    "Error",
    "Run",
    "StateSpace",
    "TransitionModel",
    "broken_rules",
    "explore",
    "explorer_names",
    "kl_divergence",
    "load_run",
    "missing_information",
    "oracle",
    "stats",
    "value_iteration",
]


def _spec_value(key, value):
    """One override as the spec's YAML reads it (a value of `set`)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        if not math.isfinite(value):
            raise ValueError(f"{key}: {value} is not a finite number")
        return repr(float(value))
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_spec_value(key, v) for v in value) + "]"
    raise TypeError(f"{key}: expected a number, a string, a bool or a list, not "
                    f"{type(value).__name__}")


def _overrides(set, options):
    """(key, value) pairs from `set` (dotted keys) and keyword options (top-level keys)."""
    if set is None:
        set = {}
    if not isinstance(set, dict):
        raise TypeError(f"set: expected a dict of spec keys, not {type(set).__name__}")
    pairs = []
    for key, value in list(set.items()) + list(options.items()):
        if not isinstance(key, str):
            raise TypeError(f"set: keys are spec keys (str), not {type(key).__name__}")
        pairs.append((key, _spec_value(key, value)))
    return pairs


# Spec keys of a run that an environment cannot honour, and why: whoever steps it decides.
_RUN_ONLY_KEYS = {
    "explorer": "the caller chooses every action",
    "transitions": "the caller decides when to stop (max_transitions truncates)",
    "until_covered": "the caller decides when to stop",
    "robot_seconds": "the caller decides when to stop",
    "schedule": "the caller decides when each agent starts",
    "trajectory_hz": "an environment records no trajectory",
}


def _refuse_run_only(pairs):
    """An environment refuses, in one line, a run's option it cannot honour."""
    for key, _ in pairs:
        parts = key.split(".")
        # An agent's own explorer (agents.NAME.explorer) is the run's explorer key too.
        top = "explorer" if parts[0] == "agents" and parts[2:3] == ["explorer"] else parts[0]
        if top in _RUN_ONLY_KEYS:
            raise ValueError(f"{key}: an environment cannot take it: {_RUN_ONLY_KEYS[top]}")
    return pairs


def _check_seed(seed):
    return _check_key_number(seed, "seed")


def _check_int(value, what, kind="an int"):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{what}: expected {kind}, not {type(value).__name__}")
    value = int(value)
    if not -2**31 <= value < 2**31:
        raise ValueError(f"{what}: {value} is out of range")
    return value


def _check_key_number(value, key):
    """A whole-number argument that sets the spec key `key`, within the key's range: the range
    the spec and the command line check, said in the same form."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{key}: expected an int, not {type(value).__name__}")
    lower, upper, text = _core._key_range(key)
    if not lower <= value <= upper:
        raise ValueError(f"{key}: {value} is out of range ({text})")
    return int(value)


def _check_action(action, what="action"):
    return _check_int(action, what, "an action index (int)")


def _robots_dir(robots_dir):
    if robots_dir is None:
        return ""
    if not os.path.isdir(robots_dir):
        raise FileNotFoundError(f"robots_dir: robots directory '{robots_dir}' does not exist")
    return os.fspath(robots_dir)


class MultiAgentEnv:
    """The embodied robot with its reactive layer, several agents driven independently.

    `experiment` is a shipped experiment's name ("single-arm", "table") or a spec file;
    `set` overrides dotted spec keys and keyword options top-level ones, as `curious
    explore --set` does. Observations, rewards and infos are dicts keyed by agent name.

    step(actions) starts the actions given ({agent: action index}) for agents that are
    ready, then runs the robot until any agent's action ends, and returns at once:
    `rewards`, `terminated`, `truncated` and `info["agents"]` hold the agents whose action
    ended; `info["ready"]` lists every agent ready for its next action.
    Rewards are intrinsic (Equation 6, nats) from the environment's own model of each
    agent. Episodes do not terminate; an agent is truncated after `max_transitions`.
    """

    def __init__(self, experiment="single-arm", seed=1, *, set=None, robots_dir=None,
                 max_transitions=None, **options):
        self._seed = _check_seed(seed)
        if "seed" in options or (isinstance(set, dict) and "seed" in set):
            raise ValueError("seed: give it as the environment's argument (seed=...), "
                             "which reset(seed) changes")
        self._core = _core._Environment(os.fspath(experiment), self._seed,
                                        _refuse_run_only(_overrides(set, options)),
                                        _robots_dir(robots_dir))
        if max_transitions is not None:
            max_transitions = _check_int(max_transitions, "max_transitions")
            if max_transitions < 1:
                raise ValueError("max_transitions must be positive")
        self.max_transitions = max_transitions
        self.agents = [self._core.agent_name(i) for i in range(self._core.num_agents)]

    def _index(self, agent):
        if not isinstance(agent, str):
            raise TypeError(f"agents are named by str, not {type(agent).__name__}")
        return self._core.agent_index(agent)

    def reset(self, seed=None):
        """Starts afresh: a new robot at the starting pose and fresh optimistic models.

        seed=None uses the last seed again, so reset() repeats the episode exactly."""
        if seed is not None:
            self._seed = _check_seed(seed)
        self._core.reset(self._seed)
        return self._observations(), {"ready": list(self.agents), "robot_seconds": 0.0}

    def _observations(self):
        return {name: self._core.observation(i) for i, name in enumerate(self.agents)}

    def step(self, actions):
        if not isinstance(actions, dict):
            raise TypeError(f"actions: expected a dict {{agent: action}}, not "
                            f"{type(actions).__name__}")
        pairs = [(self._index(agent), _check_action(action, f"action of agent '{agent}'"))
                 for agent, action in actions.items()]
        ended = self._core.step(pairs)
        rewards, terminated, truncated, per_agent = {}, {}, {}, {}
        for index, info in ended:
            name = self.agents[index]
            rewards[name] = info.pop("reward")
            terminated[name] = False
            truncated[name] = (self.max_transitions is not None
                               and self._core.transitions(index) >= self.max_transitions)
            per_agent[name] = info
        info = {
            "agents": per_agent,
            "ready": [n for i, n in enumerate(self.agents) if self._core.ready(i)],
            "robot_seconds": self._core.robot_seconds(),
        }
        return self._observations(), rewards, terminated, truncated, info

    def space(self, agent):
        """The agent's StateSpace."""
        return self._core.space(self._index(agent))

    def model(self, agent):
        """A copy of the agent's TransitionModel as it is now."""
        return self._core.model(self._index(agent))

    def joints(self, agent):
        """The agent's learned joints, in the order of its q_deg."""
        return list(self._core.learned_joints(self._index(agent)))


class Env:
    """The embodied robot with its reactive layer and one agent (gymnasium-shaped).

    reset(seed=None) -> (obs, info); step(action) -> (obs, reward, terminated, truncated,
    info). obs: {"state": int, "q_deg": array of the agent's joints (degrees),
    "num_actions": int}. info: "goal", "ending" (an open list: "settled", "blocked", "timeout", ...),
    "robot_seconds" (since reset), "duration_s", "next_state", and what pushed back on the
    way: "limits" (joints), "constraints" (rule names), "fields" ("body1|body2" pairs);
    "events" ({name: happened} for the spec's events) and "grew" (the state space grew:
    with `grow` in the agent's spec it grows as in a run, and obs["state"] is then the
    state of where the arm ended in the grown space).
    A run's options an environment cannot honour (explorer, transitions, until_covered,
    robot_seconds, schedule, trajectory_hz) raise ValueError: the caller decides them.
    reward: the intrinsic reward of Equation 6 (nats) from the environment's own model.
    An experiment of several agents raises ValueError: use MultiAgentEnv.
    """

    def __init__(self, experiment="single-arm", seed=1, *, set=None, robots_dir=None,
                 max_transitions=None, **options):
        self._env = MultiAgentEnv(experiment, seed, set=set, robots_dir=robots_dir,
                                  max_transitions=max_transitions, **options)
        if len(self._env.agents) != 1:
            raise ValueError(f"experiment '{experiment}' has {len(self._env.agents)} agents "
                             f"({', '.join(self._env.agents)}): use curious.MultiAgentEnv")
        self.agent = self._env.agents[0]

    def reset(self, seed=None):
        obs, info = self._env.reset(seed)
        return obs[self.agent], {"robot_seconds": info["robot_seconds"]}

    def step(self, action):
        obs, rewards, terminated, truncated, info = self._env.step({self.agent: action})
        step_info = info["agents"][self.agent]
        step_info["robot_seconds"] = info["robot_seconds"]
        return (obs[self.agent], rewards[self.agent], terminated[self.agent],
                truncated[self.agent], step_info)

    @property
    def space(self):
        return self._env.space(self.agent)

    @property
    def model(self):
        return self._env.model(self.agent)

    @property
    def joints(self):
        return self._env.joints(self.agent)

    @property
    def max_transitions(self):
        return self._env.max_transitions


def explore(experiment=None, explorer=None, transitions=None, seed=None, out=None, *,
            overwrite=False, resume=False, allow_changed_dynamics=False, set=None,
            robots_dir=None, progress=False, **options):
    """Runs an exploration and writes its run directory, as `curious explore` does.

    explorer: a built-in one's name (explorer_names()), or an object with
    choose(state, model) -> action and optionally observe(state, action, next_state),
    get_state() -> bytes and set_state(bytes) (saved in every checkpoint, so that a
    resumed run continues as if never stopped), and `name` (else its class's name).
    None: the spec's. resume=True continues the run in `out` from its last checkpoint;
    only `transitions` (more of them) may then differ, and a run whose dynamics changed
    since it began (its robot description, model, scene, reactive layer or MuJoCo: the
    run's dynamics fingerprint) is refused with ValueError unless
    allow_changed_dynamics=True, which the run records. Ctrl-C stops after the transitions
    under way and raises KeyboardInterrupt once the run is written. Returns summary.json
    as a dict.
    """
    if out is None:
        raise ValueError("out: a run directory is required")
    if resume and experiment is not None:
        raise ValueError("resume takes the run's own spec: drop experiment")
    if experiment is None:
        experiment = "single-arm"
    if explorer is not None and not isinstance(explorer, str) and not hasattr(explorer, "choose"):
        raise TypeError("explorer: expected a built-in explorer's name or an object with "
                        "choose(state, model)")
    if isinstance(explorer, str) and explorer not in explorer_names():
        raise ValueError(f"explorer: '{explorer}' is not a built-in explorer (known: "
                         f"{', '.join(explorer_names())}); or give an object with "
                         "choose(state, model)")
    if transitions is not None:
        transitions = _check_key_number(transitions, "transitions")
    if seed is not None:
        seed = _check_seed(seed)
    pairs = _overrides(set, options)
    summary, interrupted = _core._explore(
        os.fspath(experiment), explorer,
        transitions, seed, os.fspath(out), bool(overwrite), bool(resume),
        bool(allow_changed_dynamics), pairs,
        _robots_dir(robots_dir), bool(progress))
    summary = json.loads(summary)
    if interrupted:
        raise KeyboardInterrupt(f"stopped; the run in '{out}' is written: resume it with "
                                f"curious.explore(out='{out}', resume=True)")
    return summary


class Run:
    """A run directory as loaded by load_run().

    summary: summary.json as a dict (None for a run in progress).
    transitions: a numpy structured array of every transition in commit order, fields
      agent, transition (1-based, per agent), state, action, goal, next_state,
      start_robot_s, duration_s, ending, reward.
    configurations: per agent, {"start_deg": (N, joints), "final_deg": (N, joints)}: every
      joint of its body part (degrees), learned or held, in the part's order.
    events: per transition, {event name: happened}.
    models: per agent, its learned TransitionModel; model: the only agent's.
    trajectory: {"robot_s": (N,), "q_deg": (N, joints)}: every joint of the robot, in the
      robot interface's order, at the spec's trajectory_hz of robot time (a run made
      before trajectories: its poses, once a second).
    """

    def __init__(self, path, summary, transitions, configurations, events, models,
                 trajectory):
        self.path = path
        self.summary = summary
        self.transitions = transitions
        self.configurations = configurations
        self.events = events
        self.models = models
        self.trajectory = trajectory

    @property
    def agents(self):
        return list(self.models)

    @property
    def model(self):
        if len(self.models) != 1:
            raise ValueError(f"the run has {len(self.models)} agents: use run.models[name]")
        return next(iter(self.models.values()))

    def of(self, agent):
        """The transitions of one agent, or of the parent agent ("parent", issue 31), whose
        states and actions are the product's (docs/run-format.md)."""
        rows = self.transitions[self.transitions["agent"] == agent]
        if agent not in self.models and not (agent == "parent" and len(rows)):
            raise ValueError(f"no agent '{agent}' (agents: {', '.join(self.models)})")
        return rows


def _transition_fields(columns):
    """The structured array's fields; the text fields as wide as their longest value."""
    def width(name):
        return max([1] + [len(value) for value in columns[name]])
    return [("agent", f"U{width('agent')}"), ("transition", "i4"), ("state", "i4"),
            ("action", "i4"), ("goal", "i4"), ("next_state", "i4"), ("start_robot_s", "f8"),
            ("duration_s", "f8"), ("ending", f"U{width('ending')}"), ("reward", "f8")]


def load_run(path, robots_dir=None):
    """Loads a run directory the CLI or explore() wrote, finished or not (docs/python.md)."""
    path = os.fspath(path)
    if not os.path.isdir(path):
        raise FileNotFoundError(f"path: run directory '{path}' does not exist")
    _core._require_path(os.path.join(path, "run.sqlite"), "run database")
    columns = _core._run_transitions(path)
    fields = _transition_fields(columns)
    table = np.zeros(len(columns["state"]), dtype=fields)
    for name, _ in fields:
        table[name] = columns[name]
    summary = None
    summary_path = os.path.join(path, "summary.json")
    if os.path.exists(summary_path):
        with open(summary_path, encoding="utf-8") as f:
            try:
                summary = json.load(f)
            except json.JSONDecodeError as e:
                raise Error(f"run summary '{summary_path}': not JSON ({e})") from None
    if summary is not None:
        names = _core._run_agents(path)
        models = {}
        for name in names:
            file = "model.json" if len(names) == 1 else f"model_{name}.json"
            models[name] = TransitionModel.load(os.path.join(path, file))
    else:
        models = dict(_core._replayed_models(path, _robots_dir(robots_dir)))
    configurations = {}
    for name in models:
        rows = [i for i, a in enumerate(columns["agent"]) if a == name]
        configurations[name] = {
            "start_deg": np.array([columns["start_deg"][i] for i in rows]),
            "final_deg": np.array([columns["final_deg"][i] for i in rows]),
        }
    robot_s, q_deg = _core._run_trajectory(path)
    trajectory = {"robot_s": robot_s, "q_deg": q_deg}
    return Run(path, summary, table, configurations, list(columns["events"]), models,
               trajectory)


def broken_rules(run, agent, samples=None, robots_dir=None):
    """For each state of one agent of a run, the reactive layer's rules its sample breaks.

    A list, one entry per sample (default: the states of the agent's model file), each the
    names of the rules (the robot's cable rules, the spec's added ones) whose margin is
    negative there, as the layer that enforces them computes it (ReactiveController::
    constraint_margins), with the learned joints at the sample, the part's held joints where
    the agent holds them and the rest of the robot at the run's starting pose. An action
    whose goal breaks a rule is a constrained one: it runs the part into that rule.
    samples: normalised configurations of the learned joints (rows of [0, 1] values).
    """
    run = os.fspath(run)
    if not os.path.isdir(run):
        raise FileNotFoundError(f"run: run directory '{run}' does not exist")
    if samples is None:
        names = _core._run_agents(run)
        if agent not in names:
            raise ValueError(f"agent: the run in '{run}' has no agent '{agent}' (agents: "
                             f"{', '.join(names)})")
        file = "model.json" if len(names) == 1 else f"model_{agent}.json"
        samples = TransitionModel.load(os.path.join(run, file)).space.samples
    rows = [[float(x) for x in row] for row in np.asarray(samples, dtype=float)]
    return _core._broken_rules(run, agent, rows, _robots_dir(robots_dir))


def oracle(out, experiment=None, *, repeats=20, seed=1, agent=None, states=None, starts=None,
           reference_transitions=2000, start_attempts=5, set=None, robots_dir=None):
    """The oracle model of a world in directory `out` (docs/oracle-format.md), as numpy arrays.

    With `experiment` (a shipped experiment's name or a spec file) it is built first, or
    resumed, as `curious oracle` builds it; `states=(A, B)` does states A to B only, a shard,
    and returns None unless that completed the oracle. Without, the oracle in `out` is read.
    Returns a dict: one row per (state, goal) entry in `state`, `goal`, `tries`,
    `start_misses` and `probabilities` (entries x states), with `samples`, `k`, `repeats`,
    `seed`, `agent` and `joints`.
    """
    out = os.fspath(out)
    if experiment is not None:
        options = _core._OracleBuildOptions()
        options.experiment = os.fspath(experiment)
        options.set = _overrides(set, {})
        options.robots_dir = _robots_dir(robots_dir)
        options.agent = "" if agent is None else str(agent)
        options.repeats = _check_int(repeats, "repeats")
        if options.repeats < 1:
            raise ValueError(f"repeats must be >= 1, got {repeats}: an oracle of 0 repeats "
                             "estimates nothing")
        options.seed = _check_seed(seed)
        options.out_dir = out
        if states is not None:
            first, last = states
            options.states = (_check_int(first, "states"), _check_int(last, "states"))
        options.starts_run = "" if starts is None else os.fspath(starts)
        options.reference_transitions = _check_int(reference_transitions,
                                                   "reference_transitions")
        options.start_attempts = _check_int(start_attempts, "start_attempts")
        if not _core._build_oracle(options):
            return None
    return _core._read_oracle(out)


def missing_information(run, oracle, every=1, robots_dir=None):
    """A run's missing information against an oracle, after every `every`-th transition
    (docs/run-format.md): a dict of numpy arrays `transition`, `total`, `untried`,
    `deterministic`, `varying` (nats), `own` and `own_infinite` (the explorer's own
    estimate), and `unjudged`. `run` is a run directory or a loaded Run; `oracle` the
    oracle's directory or its oracle.json."""
    path = run.path if isinstance(run, Run) else os.fspath(run)
    every = _check_int(every, "every")
    if every < 1:
        raise ValueError(f"every must be >= 1, got {every}")
    return _core._missing_information(path, os.fspath(oracle), every, _robots_dir(robots_dir))


from . import stats  # noqa: E402,F401  (after load_run and TransitionModel, which it reads with)
