"""The agent layer's bindings: the paper's Tables 1-3, state spaces, value iteration."""

import math

import numpy as np
import pytest

import curious


def lattice_model():
    space = curious.StateSpace.lattice(2)  # 9 states, k = 4
    return space, curious.TransitionModel(space)


def test_table1_initialisation():
    # Table 1 (its P column is the counts after each pseudo-observation): "stayed in s"
    # gives {2} against {1}, R 0; "reached the goal" {2,2} against {2,1}, R 0.0589.
    assert curious.kl_divergence([2], [1]) == 0.0
    assert round(curious.kl_divergence([2, 2], [2, 1]), 4) == 0.0589
    space, model = lattice_model()
    for s in range(space.num_states):
        for a in range(space.k):
            assert round(model.reward(s, a), 4) == 0.0589
    assert model.outcomes(4, 0) == [(4, 2), (space.goal(4, 0), 2)]


def test_table2_predictable_action_ends_in_predicted_state():
    space, model = lattice_model()
    goal = space.goal(4, 0)
    rewards = [round(model.observe(4, 0, goal), 4) for _ in range(3)]
    assert rewards == [0.0201, 0.0095, 0.0052]
    assert model.outcomes(4, 0) == [(4, 2), (goal, 5)]
    np.testing.assert_allclose(model.T(4, 0)[[4, goal]], [2 / 7, 5 / 7])


def test_table3_predictable_action_ends_in_surprising_state():
    space, model = lattice_model()
    surprise = next(s for s in range(space.num_states) if s not in (4, space.goal(4, 0)))
    rewards = [round(model.observe(4, 0, surprise), 4) for _ in range(3)]
    assert rewards == [0.0487, 0.0196, 0.0103]
    assert model.tries(4, 0) == 3 and model.visits(surprise) == 3
    assert model.T(4, 0).sum() == pytest.approx(1.0)


def test_state_space_lattice_shapes():
    space = curious.StateSpace.lattice(4)
    assert (space.dims, space.num_states, space.k, space.num_state_actions) == (4, 81, 16, 1296)
    assert space.samples.shape == (81, 4)
    goals = space.goals(40)
    assert goals.shape == (16,) and 40 not in goals
    assert space.locate([0.5, 0.5, 0.5, 0.5]) == 40
    assert space.locate(space.sample(7)) == 7
    assert space.ties == "random"
    assert curious.StateSpace.lattice(4, ties="index").graph_shape()["in_degree_max"] > \
        curious.StateSpace.lattice(4, ties="balanced").graph_shape()["in_degree_max"]


def test_state_space_from_samples_and_k():
    samples = np.array([[0.1, 0.1], [0.9, 0.1], [0.1, 0.9], [0.9, 0.9], [0.5, 0.5]])
    space = curious.StateSpace.from_samples(samples, k=2)
    assert space.num_states == 5 and space.k == 2
    # The centre is nearest the corner; the two next corners are equidistant (a tie).
    goals = space.goals(0)
    assert goals[0] == 4 and goals[1] in (1, 2)


def test_value_iteration_matches_the_bellman_equation():
    space, model = lattice_model()
    model.observe(4, 0, 4)
    result = curious.value_iteration(model, gamma=0.9, delta=1e-9)
    assert result["converged"]
    q, v = result["state_action_values"], result["state_values"]
    assert q.shape == (9, 4) and v.shape == (9,)
    np.testing.assert_allclose(v, q.max(axis=1))
    s, a = 4, 0
    expected = model.reward(s, a) + 0.9 * sum(
        p * v[s2] for s2, p in enumerate(model.T(s, a)))
    assert q[s, a] == pytest.approx(expected, abs=1e-7)


def test_value_iteration_with_a_goal_and_external_rewards():
    space, model = lattice_model()
    result = curious.value_iteration(model, goal=8)
    assert result["state_values"][8] == 0.0
    zeros = curious.value_iteration(model, rewards=np.zeros((9, 4)))
    assert np.all(zeros["state_values"] == 0.0)


@pytest.mark.parametrize("call, error", [
    (lambda m, s: m.observe(0, 99, 0), ValueError),
    (lambda m, s: m.observe(0, 0, -1), ValueError),
    (lambda m, s: m.T(9, 0), ValueError),
    (lambda m, s: m.reward("0", 0), TypeError),
    (lambda m, s: s.locate([0.5, math.nan]), ValueError),
    (lambda m, s: s.locate([0.5]), ValueError),
    (lambda m, s: s.goals(-1), ValueError),
    (lambda m, s: curious.value_iteration(m, rewards=np.zeros(5)), ValueError),
    (lambda m, s: curious.value_iteration(m, rewards=np.full((9, 4), math.inf)), ValueError),
    (lambda m, s: curious.value_iteration(m, gamma=1.0), ValueError),
    (lambda m, s: curious.value_iteration(m, goal=9), ValueError),
    (lambda m, s: curious.StateSpace.lattice(2, ties="fair"), ValueError),
    (lambda m, s: curious.StateSpace.lattice(2, k=0), ValueError),
    (lambda m, s: curious.StateSpace.from_samples([[0.1, 0.2], [0.1, 0.2]], k=1), ValueError),
    (lambda m, s: curious.StateSpace.from_samples([0.1, 0.2], k=1), ValueError),
    (lambda m, s: curious.StateSpace.from_file("/nonexistent/samples.txt"), FileNotFoundError),
    (lambda m, s: curious.TransitionModel.load("/nonexistent/model.json"), FileNotFoundError),
])
def test_bad_arguments_raise(call, error):
    space, model = lattice_model()
    with pytest.raises(error) as info:
        call(model, space)
    # pybind11's own TypeErrors list the signatures on further lines, after a first line
    # naming the function; every other error is one line.
    if error is not TypeError:
        assert "\n" not in str(info.value)
    else:
        assert "incompatible function arguments" in str(info.value).splitlines()[0]


def test_a_broken_model_file_is_a_curious_error(tmp_path):
    path = tmp_path / "model.json"
    path.write_text("{not json")
    with pytest.raises(curious.Error, match="model.json"):
        curious.TransitionModel.load(str(path))
