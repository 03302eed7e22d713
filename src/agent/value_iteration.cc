#include "agent/value_iteration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "agent/portable_random.h"

namespace curious::agent {
namespace {

void check(const TransitionModel& model, std::span<const double> reward,
           const ValueIterationOptions& options) {
  const StateSpace& space = model.space();
  const bool reward_may_be_empty = options.goal_state.has_value() || !options.goal_states.empty();
  if (reward.size() != static_cast<size_t>(space.num_state_actions()) &&
      !(reward.empty() && reward_may_be_empty)) {
    throw std::invalid_argument("value_iteration: reward has " + std::to_string(reward.size()) +
                                " entries, expected one per state-action (" +
                                std::to_string(space.num_state_actions()) + ")");
  }
  if (!(options.gamma >= 0.0 && options.gamma <= 1.0)) {
    throw std::invalid_argument("value_iteration: gamma must be in [0,1]");
  }
  if (!(options.delta > 0.0)) throw std::invalid_argument("value_iteration: delta must be > 0");
  if (options.max_sweeps < 1) {
    throw std::invalid_argument("value_iteration: max_sweeps must be >= 1");
  }
  if (options.goal_state &&
      (*options.goal_state < 0 || *options.goal_state >= space.num_states())) {
    throw std::invalid_argument("value_iteration: goal_state " +
                                std::to_string(*options.goal_state) + " out of range");
  }
  if (options.goal_state && !options.goal_states.empty()) {
    throw std::invalid_argument("value_iteration: goal_state and goal_states both given");
  }
  std::vector<char> seen(options.goal_states.empty() ? 0 : space.num_states(), 0);
  for (int g : options.goal_states) {
    if (g < 0 || g >= space.num_states()) {
      throw std::invalid_argument("value_iteration: goal_states: state " + std::to_string(g) +
                                  " out of range");
    }
    if (seen[g]++) {
      throw std::invalid_argument("value_iteration: goal_states: state " + std::to_string(g) +
                                  " twice");
    }
  }
  if (!options.action_factor.empty()) {
    if (options.action_factor.size() != static_cast<size_t>(space.num_state_actions())) {
      throw std::invalid_argument("value_iteration: action_factor has " +
                                  std::to_string(options.action_factor.size()) +
                                  " entries, expected one per state-action");
    }
    for (double f : options.action_factor) {
      if (!(f > 0.0 && f <= 1.0)) {
        throw std::invalid_argument("value_iteration: every action_factor must be in (0, 1]");
      }
    }
  }
}

}  // namespace

const char* solver_name(Solver solver) { return solver == Solver::kFull ? "full" : "incremental"; }

Solver parse_solver(std::string_view name) {
  if (name == "full") return Solver::kFull;
  if (name == "incremental") return Solver::kIncremental;
  throw std::invalid_argument("unknown solver '" + std::string(name) +
                              "' (known: full, incremental)");
}

ValueIterationResult value_iteration(const TransitionModel& model, std::span<const double> reward,
                                     const ValueIterationOptions& options) {
  ValueIterationResult result;
  value_iteration(model, reward, options, result);
  return result;
}

void value_iteration(const TransitionModel& model, std::span<const double> reward,
                     const ValueIterationOptions& options, ValueIterationResult& result) {
  check(model, reward, options);
  const StateSpace& space = model.space();
  const int m = space.num_states();
  const int n = space.num_state_actions();
  // One goal or a set: each absorbs and is worth 1 to reach.
  const int single_goal = options.goal_state.value_or(-1);
  const std::span<const int> goals =
      single_goal >= 0 ? std::span<const int>(&single_goal, 1) : options.goal_states;

  result.state_action_values.assign(n, 0.0);
  result.state_values.assign(m, 0.0);
  result.sweeps = 0;
  result.converged = false;
  double* q = result.state_action_values.data();
  double* v = result.state_values.data();

  // What one unit of probability of landing in s' is worth this sweep: gamma * V(s'), and
  // for the goal 1 (its reward) + gamma * 0 (it absorbs). Folding the goal's reward into
  // this vector keeps the inner loop one multiply-add per bin with no branch. It lives in
  // the state-value vector during a sweep (V(s) is needed only through it), so a solve
  // allocates nothing once `result` has its size.
  double* worth = v;

  while (result.sweeps < options.max_sweeps) {
    for (int s = 0; s < m; ++s) worth[s] = options.gamma * v[s];
    for (int g : goals) worth[g] = 1.0;

    double max_change = 0.0;
    for (int sa = 0; sa < n; ++sa) {
      double expected = 0.0;
      const int total = model.total_count(sa);
      if (total > 0) {
        double sum = 0.0;
        for (const Bin& bin : model.outcomes(sa)) sum += bin.count * worth[bin.state];
        expected = sum / total;
      }
      double value = (reward.empty() ? 0.0 : reward[sa]) + expected;
      if (!options.action_factor.empty()) value *= options.action_factor[sa];
      max_change = std::max(max_change, std::abs(value - q[sa]));
      q[sa] = value;
    }

    const std::span<const int> offsets = space.action_offsets();
    for (int s = 0; s < m; ++s) v[s] = *std::max_element(q + offsets[s], q + offsets[s + 1]);
    for (int g : goals) v[g] = 0.0;
    ++result.sweeps;
    if (max_change < options.delta) {
      result.converged = true;
      break;
    }
  }
}

int greedy_action(const StateSpace& space, const ValueIterationResult& values, int s,
                  std::mt19937_64& rng) {
  return greedy_action(space, values.state_action_values, s, rng);
}

int greedy_action(const StateSpace& space, std::span<const double> state_action_values, int s,
                  std::mt19937_64& rng) {
  const int k = space.num_actions(s);
  if (state_action_values.size() != static_cast<size_t>(space.num_state_actions())) {
    throw std::invalid_argument("greedy_action: values do not belong to this state space");
  }
  const double* qs = state_action_values.data() + space.state_action_index(s, 0);
  const double best = *std::max_element(qs, qs + k);
  constexpr double kTie = 1e-12;
  int ties = 0;
  for (int a = 0; a < k; ++a) ties += qs[a] >= best - kTie;
  if (ties == 1) return static_cast<int>(std::max_element(qs, qs + k) - qs);
  int pick = uniform_index(rng, ties);
  for (int a = 0; a < k; ++a) {
    if (qs[a] >= best - kTie && pick-- == 0) return a;
  }
  return k - 1;  // unreachable
}

}  // namespace curious::agent
