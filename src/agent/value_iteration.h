// Value iteration over a TransitionModel (the paper's Algorithm 3), and greedy action choice.
//
//   V(s,a) = R(s,a) + gamma * sum_{s'} T(s,a,s') V(s'),   V(s) = max_a V(s,a)
//
// Sweeps are synchronous (every V(s,a) of a sweep uses the V(s) of the previous one), start
// from V = 0, and stop when the largest |change| of any V(s,a) in a sweep is below delta.
// The reward is a vector over state-actions in StateSpace's dense index, so callers can pass
// the intrinsic reward (TransitionModel::rewards()) or an external one.
//
// With options.action_factor, each V(s,a) is multiplied by its factor.
//
// Goal mode (options.goal_state set): the goal is absorbing with V(goal) = 0, and reaching
// it earns 1, i.e. the reward used is reward(s,a) + T(s,a,goal) (reward may be empty, meaning
// zeros). The greedy policy then heads for the goal along the path most likely to get there.
// options.goal_states makes a goal of a set instead (a hand target that several states
// reach): every state of it absorbs, and reaching any earns 1.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string_view>
#include <vector>

#include "agent/transition_model.h"

namespace curious::agent {

// How an explorer keeps its values over many observations (CuriousExplorer).
// value_iteration() itself always solves in full.
enum class Solver {
  // Value iteration from zero after every observation: the paper's Algorithm 3 as written.
  kFull,
  // Prioritized sweeping from the previous values (incremental_value_iteration.h), within
  // its documented bound of the full solve; for large state spaces.
  kIncremental,
};
// "full" or "incremental"; parse_solver throws std::invalid_argument for anything else.
const char* solver_name(Solver solver);
Solver parse_solver(std::string_view name);

struct ValueIterationOptions {
  double gamma = 0.9;
  double delta = 0.001;
  int max_sweeps = 10000;
  std::optional<int> goal_state;
  // Empty, or the states of a goal set (distinct, in range); not with goal_state.
  std::span<const int> goal_states;
  Solver solver = Solver::kFull;
  // Empty, or one factor in (0, 1] per state-action (dense index) that multiplies V(s,a)
  // as a whole: V(s,a) = f(s,a) (R(s,a) + gamma sum T V). A discount of the action's own,
  // which a goal-seeking planner uses to trust unreliable actions less while every value
  // stays positive where the goal can be reached (planning::MdpPlannerOptions).
  std::span<const double> action_factor;
};

struct ValueIterationResult {
  std::vector<double> state_action_values;  // V(s,a), dense state-action index
  std::vector<double> state_values;         // V(s)
  int sweeps = 0;
  bool converged = false;  // false when max_sweeps ran out first
};

ValueIterationResult value_iteration(const TransitionModel& model, std::span<const double> reward,
                                     const ValueIterationOptions& options = {});

// The same, reusing `result`'s storage so repeated solves (one per transition while
// exploring) do not allocate.
void value_iteration(const TransitionModel& model, std::span<const double> reward,
                     const ValueIterationOptions& options, ValueIterationResult& result);

// The action of s with the largest V(s,a); actions within 1e-12 of the largest tie, and a
// tie is broken uniformly at random with `rng` (which is drawn from only when there is one).
int greedy_action(const StateSpace& space, const ValueIterationResult& values, int s,
                  std::mt19937_64& rng);
// The same on any one value per state-action (dense index), such as a reward.
int greedy_action(const StateSpace& space, std::span<const double> state_action_values, int s,
                  std::mt19937_64& rng);

}  // namespace curious::agent
