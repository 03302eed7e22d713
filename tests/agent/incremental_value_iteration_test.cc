#include "agent/incremental_value_iteration.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "agent/explorer.h"
#include "common/state_buffer.h"

namespace curious::agent {
namespace {

// A random small state space: `states` samples in 3-D, k actions each.
StateSpace random_space(int states, int k, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::vector<double>> samples(states, std::vector<double>(3));
  for (auto& sample : samples) {
    for (double& x : sample) x = unit(rng);
  }
  return StateSpace::from_samples(samples, Connectivity{.k = k, .tie_seed = seed});
}

// Outcomes as exploration meets them: mostly the goal, sometimes staying put, sometimes a
// state nearby the goal (a deflection), sometimes anywhere.
int outcome(const StateSpace& space, int s, int a, std::mt19937_64& rng) {
  const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  const int goal = space.goal(s, a);
  if (u < 0.7) return goal;
  if (u < 0.8) return s;
  if (u < 0.95) return space.goal(goal, static_cast<int>(rng() % space.k()));
  return static_cast<int>(rng() % space.num_states());
}

double max_gap(const std::vector<double>& a, const std::vector<double>& b) {
  double gap = 0.0;
  for (size_t i = 0; i < a.size(); ++i) gap = std::max(gap, std::abs(a[i] - b[i]));
  return gap;
}

struct Agreement {
  int decisive_states = 0;  // states whose best two actions differ by more than 2 bounds
  int swept_updates = 0;    // updates that ended with sweeps (their changes spread widely)
};

// After every observation of a long random sequence, the incremental values against a
// full solve of the same model: within the bound, and the same best action wherever the
// full solve's best two actions differ by more than twice the bound (where |Q - Q_full|
// <= bound guarantees it).
Agreement follow_random_sequence(int states, int k, double delta, std::uint64_t seed,
                                 int observations) {
  const StateSpace space = random_space(states, k, seed);
  TransitionModel model(space);
  model.initialise_optimistic();
  ValueIterationOptions options;
  options.delta = delta;
  IncrementalValueIteration incremental(model, model.rewards(), options);
  std::mt19937_64 rng(seed * 7 + 1);
  Agreement agreement;
  for (int i = 0; i < observations; ++i) {
    const int s = static_cast<int>(rng() % space.num_states());
    const int a = static_cast<int>(rng() % space.k());
    model.observe(s, a, outcome(space, s, a, rng));
    incremental.update(model, model.rewards(), space.state_action_index(s, a));
    agreement.swept_updates += incremental.last_sweeps() > 0 ? 1 : 0;
    const ValueIterationResult full = value_iteration(model, model.rewards(), options);
    const auto& q = incremental.values().state_action_values;
    const double gap = max_gap(q, full.state_action_values);
    EXPECT_LE(gap, incremental.bound()) << "observation " << i;
    for (int state = 0; state < space.num_states(); ++state) {
      const auto begin = full.state_action_values.begin() + space.state_action_index(state, 0);
      std::vector<double> row(begin, begin + space.k());
      const int best = static_cast<int>(std::max_element(row.begin(), row.end()) - row.begin());
      std::vector<double> sorted = row;
      std::sort(sorted.rbegin(), sorted.rend());
      if (sorted[0] - sorted[1] <= 2.0 * incremental.bound()) continue;
      ++agreement.decisive_states;
      const auto qs = q.begin() + space.state_action_index(state, 0);
      EXPECT_EQ(std::max_element(qs, qs + space.k()) - qs, best) << "state " << state;
    }
    if (::testing::Test::HasFailure()) break;
  }
  return agreement;
}

TEST(IncrementalValueIterationTest, StaysWithinItsBoundOfAFullSolveWithThePapersDelta) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const Agreement agreement = follow_random_sequence(30, 4, 0.001, seed, 1500);
    EXPECT_GT(agreement.decisive_states, 0) << "the action check never ran";
    // Both ways of ending an update were met, and both kept the bound.
    EXPECT_GT(agreement.swept_updates, 0);
    EXPECT_LT(agreement.swept_updates, 1500);
  }
}

TEST(IncrementalValueIterationTest, AgreesOnActionsWithASmallDelta) {
  // With delta 1e-5 the bound (1.8e-4) is below most gaps between actions, so the best
  // action is checked in most states after most observations.
  const Agreement agreement = follow_random_sequence(25, 6, 1e-5, 4, 1000);
  EXPECT_GT(agreement.decisive_states, 1000);
}

TEST(IncrementalValueIterationTest, TheSameObservationsGiveTheSameValuesBitForBit) {
  const StateSpace space = random_space(20, 4, 5);
  auto digest_after = [&](const std::vector<std::array<int, 3>>& sequence) {
    TransitionModel model(space);
    model.initialise_optimistic();
    IncrementalValueIteration values(model, model.rewards(), {});
    for (const auto& [s, a, next] : sequence) {
      model.observe(s, a, next);
      values.update(model, model.rewards(), space.state_action_index(s, a));
    }
    return values.digest();
  };
  std::vector<std::array<int, 3>> sequence;
  std::mt19937_64 rng(9);
  for (int i = 0; i < 300; ++i) {
    const int s = static_cast<int>(rng() % 20), a = static_cast<int>(rng() % 4);
    sequence.push_back({s, a, outcome(space, s, a, rng)});
  }
  EXPECT_EQ(digest_after(sequence), digest_after(sequence));
  auto shorter = sequence;
  shorter.pop_back();
  EXPECT_NE(digest_after(shorter), digest_after(sequence));
}

TEST(IncrementalValueIterationTest, RefusesAGoalAndForeignUpdates) {
  const StateSpace space = random_space(10, 3, 6);
  TransitionModel model(space);
  model.initialise_optimistic();
  ValueIterationOptions goal;
  goal.goal_state = 2;
  EXPECT_THROW(IncrementalValueIteration(model, model.rewards(), goal), std::invalid_argument);
  IncrementalValueIteration values(model, model.rewards(), {});
  EXPECT_THROW(values.update(model, model.rewards(), 30), std::invalid_argument);
  EXPECT_THROW(values.update(model, std::vector<double>(5), 0), std::invalid_argument);
}

// The curious explorer with the incremental solver: within the bound of the full solver's
// values on the same observations, and its checkpoint checks the replayed values.
TEST(IncrementalValueIterationTest, CuriousExplorerWithEitherSolver) {
  const StateSpace space = StateSpace::lattice(3);
  ValueIterationOptions incremental_options;
  incremental_options.solver = Solver::kIncremental;
  CuriousExplorer incremental(space, 1, incremental_options);
  CuriousExplorer full(space, 1);
  std::mt19937_64 rng(3);
  int s = 13;
  for (int i = 0; i < 400; ++i) {
    const int a = incremental.choose_action(s);
    const int next = outcome(space, s, a, rng);
    incremental.observe(s, a, next);
    full.observe(s, a, next);
    s = next;
  }
  EXPECT_LE(max_gap(incremental.values().state_action_values, full.values().state_action_values),
            2 * 0.9 * 0.001 / 0.1);
  const std::string state = incremental.save_state();

  // A replay of the same observations restores; a different history is refused.
  CuriousExplorer replayed(space, 1, incremental_options);
  CuriousExplorer other(space, 1, incremental_options);
  std::mt19937_64 again(3);
  s = 13;
  CuriousExplorer chooser(space, 1, incremental_options);
  for (int i = 0; i < 400; ++i) {
    const int a = chooser.choose_action(s);
    const int next = outcome(space, s, a, again);
    chooser.observe(s, a, next);
    replayed.observe(s, a, next);
    if (i != 200) other.observe(s, a, next);
    s = next;
  }
  EXPECT_NO_THROW(replayed.restore_state(state));
  EXPECT_EQ(replayed.save_state(), state);
  EXPECT_THROW(other.restore_state(state), common::StateError);
  EXPECT_THROW(replayed.restore_state(full.save_state()), common::StateError);
}

}  // namespace
}  // namespace curious::agent
