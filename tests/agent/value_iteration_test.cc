#include "agent/value_iteration.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <set>
#include <stdexcept>
#include <vector>

namespace curious::agent {
namespace {

using Bins = std::vector<std::vector<Bin>>;

// A model with hand-made transitions: `bins` per state-action (dense index), no tries.
TransitionModel hand_made(const StateSpace& space, Bins bins) {
  const int n = space.num_state_actions();
  return TransitionModel(space, std::move(bins), std::vector<int>(n), std::vector<double>(n),
                         std::vector<int>(space.num_states()));
}

TEST(ValueIterationTest, DeterministicCycleMatchesClosedForm) {
  // Two states, one action each, 0 -> 1 -> 0, reward 1 for leaving 0:
  // V0 = 1 + g V1, V1 = g V0  =>  V0 = 1 / (1 - g^2), V1 = g V0.
  const StateSpace space = StateSpace::from_samples({{0.0}, {1.0}}, 1);
  const TransitionModel model = hand_made(space, {{{1, 1}}, {{0, 3}}});
  const std::vector<double> reward = {1.0, 0.0};
  ValueIterationOptions options;
  options.delta = 1e-12;
  const ValueIterationResult result = value_iteration(model, reward, options);
  const double v0 = 1.0 / (1.0 - 0.81);
  EXPECT_TRUE(result.converged);
  EXPECT_NEAR(result.state_values[0], v0, 1e-9);
  EXPECT_NEAR(result.state_values[1], 0.9 * v0, 1e-9);
  EXPECT_NEAR(result.state_action_values[0], v0, 1e-9);

  // With the paper's delta = 0.001 the answer is within delta * g / (1 - g) of the truth.
  const ValueIterationResult coarse = value_iteration(model, reward);
  EXPECT_TRUE(coarse.converged);
  EXPECT_LT(coarse.sweeps, result.sweeps);
  EXPECT_NEAR(coarse.state_values[0], v0, 0.001 * 0.9 / 0.1);
  EXPECT_LT(coarse.state_values[0], v0);  // from V = 0 upwards, with positive rewards
}

TEST(ValueIterationTest, ActionFactorsScaleEachValueAsAWhole) {
  // The same cycle with factors f0, f1: V0 = f0 (1 + g V1), V1 = f1 g V0
  //   =>  V0 = f0 / (1 - f0 f1 g^2).
  const StateSpace space = StateSpace::from_samples({{0.0}, {1.0}}, 1);
  const TransitionModel model = hand_made(space, {{{1, 1}}, {{0, 3}}});
  const std::vector<double> reward = {1.0, 0.0};
  const std::vector<double> factor = {0.5, 0.8};
  ValueIterationOptions options;
  options.delta = 1e-12;
  options.action_factor = factor;
  const ValueIterationResult result = value_iteration(model, reward, options);
  const double v0 = 0.5 / (1.0 - 0.5 * 0.8 * 0.81);
  EXPECT_NEAR(result.state_values[0], v0, 1e-9);
  EXPECT_NEAR(result.state_values[1], 0.8 * 0.9 * v0, 1e-9);
  const std::vector<double> zero = {0.0, 1.0}, short_list = {1.0};
  options.action_factor = zero;
  EXPECT_THROW(value_iteration(model, reward, options), std::invalid_argument);
  options.action_factor = short_list;
  EXPECT_THROW(value_iteration(model, reward, options), std::invalid_argument);
}

// Policy evaluation by solving (I - g P) V = R, 3 states, Gaussian elimination.
std::array<double, 3> evaluate(const std::array<std::array<double, 3>, 3>& p,
                               const std::array<double, 3>& r, double g) {
  std::array<std::array<double, 4>, 3> a{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) a[i][j] = (i == j) - g * p[i][j];
    a[i][3] = r[i];
  }
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < 3; ++i) {
      if (i == c) continue;
      const double f = a[i][c] / a[c][c];
      for (int j = c; j < 4; ++j) a[i][j] -= f * a[c][j];
    }
  }
  return {a[0][3] / a[0][0], a[1][3] / a[1][1], a[2][3] / a[2][2]};
}

TEST(ValueIterationTest, StochasticMdpMatchesBestPolicyByEnumeration) {
  // Three states, two actions each, with stochastic outcomes and mixed rewards.
  const StateSpace space = StateSpace::from_samples({{0.0}, {0.5}, {1.0}}, 2);
  const Bins bins = {
      {{1, 3}, {0, 1}},  // s0 a0: mostly to 1
      {{2, 1}, {0, 1}},  // s0 a1: half to 2
      {{2, 2}},          // s1 a0: to 2
      {{0, 1}, {1, 1}},  // s1 a1: 0 or stay
      {{0, 1}},          // s2 a0: to 0
      {{2, 5}, {1, 5}},  // s2 a1: stay or 1
  };
  const std::vector<double> reward = {0.1, 0.3, 0.0, 0.2, 0.5, 0.05};
  const TransitionModel model = hand_made(space, bins);
  ValueIterationOptions options;
  options.delta = 1e-12;
  const ValueIterationResult result = value_iteration(model, reward, options);

  std::array<double, 3> best = {-1e9, -1e9, -1e9};
  for (int policy = 0; policy < 8; ++policy) {
    std::array<std::array<double, 3>, 3> p{};
    std::array<double, 3> r{};
    for (int s = 0; s < 3; ++s) {
      const int a = (policy >> s) & 1;
      const int sa = space.state_action_index(s, a);
      r[s] = reward[sa];
      for (int s_next = 0; s_next < 3; ++s_next) p[s][s_next] = model.probability(s, a, s_next);
    }
    const auto v = evaluate(p, r, 0.9);
    for (int s = 0; s < 3; ++s) best[s] = std::max(best[s], v[s]);
  }
  for (int s = 0; s < 3; ++s) EXPECT_NEAR(result.state_values[s], best[s], 1e-8) << s;
  for (int s = 0; s < 3; ++s) {
    for (int a = 0; a < 2; ++a) {
      double expected = reward[space.state_action_index(s, a)];
      for (int s_next = 0; s_next < 3; ++s_next) {
        expected += 0.9 * model.probability(s, a, s_next) * best[s_next];
      }
      EXPECT_NEAR(result.state_action_values[space.state_action_index(s, a)], expected, 1e-8);
    }
  }
}

TEST(ValueIterationTest, StopsOnDeltaOrMaxSweeps) {
  const StateSpace space = StateSpace::from_samples({{0.0}, {1.0}}, 1);
  const TransitionModel model = hand_made(space, {{{1, 1}}, {{0, 1}}});
  ValueIterationOptions myopic;
  myopic.gamma = 0.0;
  const ValueIterationResult r0 = value_iteration(model, std::vector<double>{0.5, 0.25}, myopic);
  EXPECT_EQ(r0.sweeps, 2);  // the second sweep changes nothing
  EXPECT_DOUBLE_EQ(r0.state_values[0], 0.5);
  EXPECT_DOUBLE_EQ(r0.state_values[1], 0.25);

  ValueIterationOptions short_run;
  short_run.max_sweeps = 3;
  const ValueIterationResult r3 = value_iteration(model, std::vector<double>{1.0, 0.0}, short_run);
  EXPECT_FALSE(r3.converged);
  EXPECT_EQ(r3.sweeps, 3);
  EXPECT_NEAR(r3.state_values[0], 1.0 + 0.81, 1e-12);  // V0 after 3 synchronous sweeps
}

TEST(ValueIterationTest, SymmetricOptimisticLatticeConvergesToUniformValue) {
  // After Algorithm 2's initialisation every state-action has the same reward and shape,
  // so V = R / (1 - g) everywhere.
  TransitionModel model(StateSpace::lattice(4));
  model.initialise_optimistic();
  const ValueIterationResult result = value_iteration(model, model.rewards());
  const double expected = model.reward(0, 0) / (1.0 - 0.9);
  EXPECT_TRUE(result.converged);
  for (double v : result.state_values) EXPECT_NEAR(v, expected, 0.001 * 0.9 / 0.1);
  for (double v : result.state_values) EXPECT_DOUBLE_EQ(v, result.state_values[0]);
}

TEST(ValueIterationTest, ReusingResultGivesTheSameAnswer) {
  TransitionModel model(StateSpace::lattice(3));
  model.initialise_optimistic();
  model.observe(0, 0, 5);
  model.observe(5, 2, 5);
  ValueIterationResult reused = value_iteration(model, model.rewards());
  reused.state_values.assign(reused.state_values.size(), 123.0);
  value_iteration(model, model.rewards(), {}, reused);
  const ValueIterationResult fresh = value_iteration(model, model.rewards());
  EXPECT_EQ(reused.state_action_values, fresh.state_action_values);
  EXPECT_EQ(reused.state_values, fresh.state_values);
  EXPECT_EQ(reused.sweeps, fresh.sweeps);
}

// States: 0 start, 1 midway, 2 goal, 3 trap (no way out).
struct ShortcutWorld {
  StateSpace space = StateSpace::from_samples({{0.0}, {0.3}, {0.6}, {1.0}}, 2);
  static constexpr int kStart = 0, kMid = 1, kGoal = 2, kTrap = 3;
  static constexpr int kShortcut = 0, kDetour = 1;
  TransitionModel model = hand_made(space, {
                                               {{kGoal, 3}, {kTrap, 2}},  // start: shortcut
                                               {{kMid, 4}},               // start: detour
                                               {{kGoal, 7}},              // mid: on to goal
                                               {{kStart, 1}},             // mid: back
                                               {{kGoal, 1}},              // goal
                                               {{kMid, 1}},               // goal
                                               {{kTrap, 1}},              // trap
                                               {{kTrap, 2}},              // trap
                                           });
};

TEST(ValueIterationTest, GoalModePrefersTheReliablePathOverAnUnreliableShortcut) {
  const ShortcutWorld w;
  ValueIterationOptions options;
  options.goal_state = ShortcutWorld::kGoal;
  options.delta = 1e-12;
  const ValueIterationResult result = value_iteration(w.model, {}, options);
  const auto q = [&](int s, int a) {
    return result.state_action_values[w.space.state_action_index(s, a)];
  };
  EXPECT_DOUBLE_EQ(result.state_values[ShortcutWorld::kGoal], 0.0);
  EXPECT_DOUBLE_EQ(result.state_values[ShortcutWorld::kTrap], 0.0);
  EXPECT_NEAR(result.state_values[ShortcutWorld::kMid], 1.0, 1e-12);
  EXPECT_NEAR(q(ShortcutWorld::kStart, ShortcutWorld::kShortcut), 0.6, 1e-12);
  EXPECT_NEAR(q(ShortcutWorld::kStart, ShortcutWorld::kDetour), 0.9, 1e-12);
  std::mt19937_64 rng(1);
  EXPECT_EQ(greedy_action(w.space, result, ShortcutWorld::kStart, rng), ShortcutWorld::kDetour);
  EXPECT_EQ(greedy_action(w.space, result, ShortcutWorld::kMid, rng), 0);

  // Without the goal and with zero reward nothing is preferred.
  const ValueIterationResult flat =
      value_iteration(w.model, std::vector<double>(w.space.num_state_actions(), 0.0));
  for (double v : flat.state_action_values) EXPECT_EQ(v, 0.0);

  // An external reward adds to the goal's: paying 0.5 for the shortcut makes it worth it.
  std::vector<double> bonus(w.space.num_state_actions(), 0.0);
  bonus[w.space.state_action_index(ShortcutWorld::kStart, ShortcutWorld::kShortcut)] = 0.5;
  const ValueIterationResult paid = value_iteration(w.model, bonus, options);
  EXPECT_EQ(greedy_action(w.space, paid, ShortcutWorld::kStart, rng), ShortcutWorld::kShortcut);
}

TEST(ValueIterationTest, GreedyActionBreaksTiesBySeedAmongTheBestOnly) {
  const StateSpace space = StateSpace::from_samples({{0.0}, {0.2}, {0.4}, {0.6}, {0.8}}, 4);
  ValueIterationResult values;
  values.state_action_values.assign(space.num_state_actions(), 0.0);
  values.state_values.assign(space.num_states(), 0.0);
  // State 2: actions 0, 1, 3 tie (within 1e-12), action 2 is worse by 1e-9.
  double* q = values.state_action_values.data() + space.state_action_index(2, 0);
  q[0] = 1.0;
  q[1] = 1.0 - 1e-13;
  q[2] = 1.0 - 1e-9;
  q[3] = 1.0;
  std::set<int> chosen;
  std::mt19937_64 rng(7);
  std::vector<int> first_run;
  for (int i = 0; i < 200; ++i) {
    first_run.push_back(greedy_action(space, values, 2, rng));
    chosen.insert(first_run.back());
  }
  EXPECT_EQ(chosen, (std::set<int>{0, 1, 3}));
  std::mt19937_64 same_seed(7);
  for (int i = 0; i < 200; ++i) EXPECT_EQ(greedy_action(space, values, 2, same_seed), first_run[i]);

  q[3] = 2.0;  // a unique best does not draw from the generator
  std::mt19937_64 untouched(7);
  EXPECT_EQ(greedy_action(space, values, 2, untouched), 3);
  EXPECT_EQ(untouched(), std::mt19937_64(7)());
}

TEST(ValueIterationTest, RejectsBadArguments) {
  const ShortcutWorld w;
  const std::vector<double> reward(w.space.num_state_actions(), 0.0);
  EXPECT_THROW(value_iteration(w.model, std::vector<double>(3, 0.0)), std::invalid_argument);
  EXPECT_THROW(value_iteration(w.model, {}), std::invalid_argument);  // empty only with a goal
  ValueIterationOptions options;
  options.gamma = 1.5;
  EXPECT_THROW(value_iteration(w.model, reward, options), std::invalid_argument);
  options = {};
  options.delta = 0.0;
  EXPECT_THROW(value_iteration(w.model, reward, options), std::invalid_argument);
  options = {};
  options.max_sweeps = 0;
  EXPECT_THROW(value_iteration(w.model, reward, options), std::invalid_argument);
  options = {};
  options.goal_state = 4;
  EXPECT_THROW(value_iteration(w.model, reward, options), std::invalid_argument);

  const ValueIterationResult result = value_iteration(w.model, reward);
  std::mt19937_64 rng(0);
  EXPECT_THROW(greedy_action(w.space, result, 4, rng), std::invalid_argument);
  EXPECT_THROW(greedy_action(StateSpace::lattice(2), result, 0, rng), std::invalid_argument);
}

}  // namespace
}  // namespace curious::agent
