"""curious.Env and curious.MultiAgentEnv: the gymnasium-shaped API over the rig."""

import math
import os

import numpy as np
import pytest

import curious


@pytest.fixture(scope="module")
def env():
    return curious.Env("single-arm", seed=1)


def test_reset_and_step_return_the_documented_types(env):
    obs, info = env.reset()
    assert set(obs) == {"state", "q_deg", "num_actions"}
    assert isinstance(obs["state"], int) and isinstance(obs["num_actions"], int)
    assert isinstance(obs["q_deg"], np.ndarray) and obs["q_deg"].shape == (4,)
    assert obs["num_actions"] == env.space.k == 16
    assert info["robot_seconds"] == 0.0
    obs2, reward, terminated, truncated, info = env.step(0)
    assert isinstance(reward, float) and reward > 0.0
    assert terminated is False and truncated is False
    assert info["goal"] == env.space.goal(obs["state"], 0)
    assert info["ending"] in ("settled", "timeout", "blocked")
    assert info["robot_seconds"] > 0.0 and info["duration_s"] > 0.0
    for key in ("limits", "constraints", "fields"):
        assert isinstance(info[key], list)
    assert obs2["state"] == info["next_state"]
    assert env.joints == ["r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw", "r_elbow"]


def test_reward_is_the_environments_model(env):
    obs, _ = env.reset(seed=2)
    s = obs["state"]
    _, reward, _, _, info = env.step(3)
    model = env.model
    assert model.tries(s, 3) == 1
    assert reward == pytest.approx(model.reward(s, 3))
    # The model was initialised optimistically and then saw one transition (Algorithm 1).
    expected = curious.TransitionModel(env.space)
    assert reward == pytest.approx(expected.observe(s, 3, info["next_state"]))


def test_reset_with_a_seed_repeats_the_episode(env):
    def episode(seed):
        env.reset(seed=seed)
        return [env.step(a % 16)[4]["next_state"] for a in (5, 9, 2)]
    first = episode(7)
    assert episode(7) == first
    assert episode(8) != first
    env.reset(seed=7)
    env.reset()  # no seed: the last one again
    again = [env.step(a % 16)[4]["next_state"] for a in (5, 9, 2)]
    assert again == first


def test_the_arm_moves_to_its_goal(env):
    obs, _ = env.reset(seed=1)
    goal = env.space.goal(obs["state"], 0)
    obs, _, _, _, info = env.step(0)
    # This first action of seed 1 meets no rule on its way.
    assert info["ending"] == "settled" and not info["constraints"]
    assert obs["state"] == goal


def test_truncated_after_max_transitions():
    env = curious.Env("single-arm", seed=1, max_transitions=2)
    env.reset()
    assert env.step(0)[3] is False
    assert env.step(0)[3] is True


@pytest.mark.parametrize("action, error", [
    (16, ValueError), (-1, ValueError), (2**40, ValueError), ("3", TypeError), (1.5, TypeError),
    (math.nan, TypeError), (True, TypeError), (None, TypeError),
])
def test_bad_actions_raise_and_change_nothing(env, action, error):
    obs, _ = env.reset(seed=1)
    with pytest.raises(error) as info:
        env.step(action)
    assert "\n" not in str(info.value)
    assert env.model.tries_array.sum() == 0
    # The environment is still usable.
    assert env.step(0)[4]["goal"] == env.space.goal(obs["state"], 0)


@pytest.mark.parametrize("kwargs, error, text", [
    ({"experiment": "no-such-experiment"}, ValueError, "no-such-experiment"),
    ({"experiment": "/nonexistent/spec.yaml"}, FileNotFoundError, "spec.yaml"),
    ({"experiment": "single-arm", "set": {"explorer.gamma": 2}}, ValueError, "gamma"),
    ({"experiment": "single-arm", "set": {"no_such_key": 1}}, ValueError, "no_such_key"),
    ({"experiment": "single-arm", "imperfection": "much"}, ValueError, "imperfection"),
    ({"experiment": "single-arm", "seed": -1}, ValueError, "seed"),
    ({"experiment": "single-arm", "seed": "1"}, TypeError, "seed"),
    ({"experiment": "single-arm", "robots_dir": "/nonexistent"}, FileNotFoundError, "robots"),
    ({"experiment": "table"}, ValueError, "MultiAgentEnv"),
    ({"experiment": "single-arm", "set": {"seed": 5}}, ValueError, "seed"),
])
def test_bad_construction_raises(kwargs, error, text):
    with pytest.raises(error, match=text) as info:
        curious.Env(**kwargs)
    assert "\n" not in str(info.value)


def test_options_override_the_spec():
    env = curious.Env("single-arm", seed=1, set={"agents.right_arm.k": 8}, imperfection=0)
    assert env.space.k == 8


def test_multi_agent_steps_return_when_any_action_ends():
    env = curious.MultiAgentEnv("table", seed=1)
    obs, info = env.reset()
    assert sorted(obs) == sorted(env.agents) and len(env.agents) == 3
    assert sorted(info["ready"]) == sorted(env.agents)
    obs, rewards, terminated, truncated, info = env.step({a: 0 for a in env.agents})
    ended = sorted(rewards)
    assert ended and set(ended) == set(info["agents"]) == set(terminated) == set(truncated)
    # Exactly the ended agents are ready; the others are still moving.
    assert sorted(info["ready"]) == ended
    busy = [a for a in env.agents if a not in ended]
    assert busy  # seed 1's first actions do not all end on the same tick
    with pytest.raises(ValueError, match="not ready"):
        env.step({busy[0]: 0})
    # Nothing given: the robot runs until the next action ends.
    _, rewards2, _, _, info2 = env.step({})
    assert rewards2 and set(rewards2) <= set(busy)
    with pytest.raises(ValueError, match="no agent"):
        env.step({"left_leg": 0})


def test_nothing_to_move_raises():
    env = curious.MultiAgentEnv("single-arm", seed=1)
    env.reset()
    with pytest.raises(ValueError, match="nothing would move"):
        env.step({})


def test_env_makes_the_transitions_an_exploration_makes(tmp_path, reference_run_bin):
    # The C++ exploration with least-tried, ties to the lowest index, against the same rule
    # stepped through Env: the same robot, graph and transitions.
    import csv
    import subprocess
    run = tmp_path / "cpp"
    subprocess.run([reference_run_bin, "single-arm", str(run), "25", "5"], check=True)
    with open(run / "transitions.csv") as f:
        expected = [(int(r["state"]), int(r["action"]), int(r["next_state"]), r["end"])
                    for r in csv.DictReader(f)]
    env = curious.Env("single-arm", seed=5)
    obs, _ = env.reset()
    made = []
    for _ in range(25):
        model = env.model
        tries = [model.tries(obs["state"], a) for a in range(obs["num_actions"])]
        action = tries.index(min(tries))
        state = obs["state"]
        obs, reward, _, _, info = env.step(action)
        made.append((state, action, obs["state"], info["ending"]))
    assert made == expected


class _LeastTriedFirst:
    """Deterministic: the state's least-tried action, the lowest index among equals."""

    name = "least-tried-first"

    def choose(self, state, model):
        k = model.space.num_actions(state)
        return min(range(k), key=lambda a: (model.tries(state, a), a))


def test_env_on_a_growing_spec_grows_as_explore_does(tmp_path):
    grow = {"agents.right_arm.grow.min_support": 2}
    n = 300
    curious.explore("single-arm", explorer=_LeastTriedFirst(), transitions=n, seed=1,
                    out=tmp_path / "run", set=grow)
    run = curious.load_run(tmp_path / "run")
    env = curious.Env("single-arm", seed=1, set=grow)
    obs, _ = env.reset()
    chooser = _LeastTriedFirst()
    rows, grew = [], 0
    for _ in range(n):
        action = chooser.choose(obs["state"], env.model)
        obs, _, _, _, info = env.step(action)
        rows.append((info["next_state"], info["goal"], info["ending"]))
        grew += info["grew"]
    t = run.transitions
    assert rows == list(zip(t["next_state"].tolist(), t["goal"].tolist(), t["ending"].tolist()))
    assert grew == run.summary["states_added"] > 0
    assert env.space.num_states == run.model.space.num_states > 81
    assert np.array_equal(np.asarray(env.space.samples), np.asarray(run.model.space.samples))


@pytest.mark.parametrize("option", [
    {"until_covered": True}, {"transitions": 10}, {"schedule": "async"},
    {"set": {"explorer.kind": "random"}}, {"set": {"agents.right_arm.explorer.kind": "random"}},
])
def test_env_refuses_what_only_a_run_can_do_in_one_line(option):
    with pytest.raises(ValueError) as info:
        curious.Env("single-arm", seed=1, **option)
    assert "an environment cannot take it" in str(info.value)
    assert "\n" not in str(info.value)


def test_env_refuses_a_spec_files_stopping_rule_in_one_line(tmp_path):
    source = os.path.join(os.environ["CURIOUS_SOURCE_DIR"], "experiments", "icub-single-arm.yaml")
    spec = tmp_path / "covered.yaml"
    spec.write_text(open(source).read() + "\nuntil_covered: true\n")
    with pytest.raises(ValueError) as info:
        curious.Env(str(spec), seed=1)
    assert str(info.value).startswith("until_covered: an environment cannot take it")
    assert "\n" not in str(info.value)


def test_env_refuses_a_spec_files_agent_explorer_in_one_line(tmp_path):
    source = os.path.join(os.environ["CURIOUS_SOURCE_DIR"], "experiments", "icub-single-arm.yaml")
    spec = tmp_path / "own.yaml"
    text = open(source).read().replace("../", os.environ["CURIOUS_SOURCE_DIR"] + "/")
    spec.write_text(text.replace("    ties: random", "    ties: random\n    explorer: {kind: random}"))
    with pytest.raises(ValueError) as info:
        curious.Env(str(spec), seed=1)
    assert str(info.value).startswith("agents.right_arm.explorer: an environment cannot take it")
    assert "\n" not in str(info.value)
