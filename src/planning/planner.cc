#include "planning/planner.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace curious::planning {
namespace {

void check_goal(std::string_view who, int goal_state, int num_states) {
  if (goal_state < 0 || goal_state >= num_states) {
    throw std::invalid_argument(std::string(who) + "::plan: goal state " +
                                std::to_string(goal_state) + " is not a state of the model (" +
                                std::to_string(num_states) + " states)");
  }
}

void check_query(std::string_view who, const std::optional<int>& goal, int state, int num_states) {
  if (!goal) {
    throw std::logic_error(std::string(who) + "::next_action: no plan yet; call plan(goal) first");
  }
  if (state < 0 || state >= num_states) {
    throw std::invalid_argument(std::string(who) + "::next_action: state " + std::to_string(state) +
                                " out of range (" + std::to_string(num_states) + " states)");
  }
}

std::optional<int> action_or_none(int action) {
  if (action < 0) return std::nullopt;
  return action;
}

}  // namespace

void DiscretePlanner::set_excluded(std::vector<bool> excluded) {
  const int n = space().num_state_actions();
  if (!excluded.empty() && excluded.size() != static_cast<size_t>(n)) {
    throw std::invalid_argument("set_excluded: " + std::to_string(excluded.size()) + " flags for " +
                                std::to_string(n) + " state-actions");
  }
  excluded_ = std::move(excluded);
}

MdpPlanner::MdpPlanner(const agent::TransitionModel& model, MdpPlannerOptions options)
    : model_(model), options_(options) {
  // value_iteration checks these too, but only at the first plan(); a bad option is a
  // construction mistake and should surface here.
  if (!(options_.gamma >= 0.0 && options_.gamma < 1.0)) {
    throw std::invalid_argument("MdpPlanner: gamma must be in [0,1)");
  }
  if (!(options_.delta > 0.0)) throw std::invalid_argument("MdpPlanner: delta must be > 0");
  if (options_.max_sweeps < 1) throw std::invalid_argument("MdpPlanner: max_sweeps must be >= 1");
  if (!(options_.off_plan_cost >= 0.0 && options_.off_plan_cost <= 100.0)) {
    throw std::invalid_argument("MdpPlanner: off_plan_cost must be in [0, 100]");
  }
}

void MdpPlanner::plan(int goal_state) {
  const agent::StateSpace& space = model_.space();
  check_goal("MdpPlanner", goal_state, space.num_states());

  agent::ValueIterationOptions vi;
  vi.gamma = options_.gamma;
  vi.delta = options_.delta;
  vi.max_sweeps = options_.max_sweeps;
  vi.goal_state = goal_state;
  // An empty reward in goal mode is "reaching the goal earns 1, nothing else counts": the
  // intrinsic reward that drove exploration is dropped.
  if (options_.off_plan_cost > 0.0) {
    factor_.assign(static_cast<size_t>(space.num_state_actions()), 1.0);
    for (int s = 0; s < space.num_states(); ++s) {
      for (int a = 0; a < space.num_actions(s); ++a) {
        const double off_plan = 1.0 - model_.probability(s, a, space.goal(s, a));
        factor_[space.state_action_index(s, a)] = std::exp(-options_.off_plan_cost * off_plan);
      }
    }
    vi.action_factor = factor_;
  }
  if (excluded().empty()) {
    agent::value_iteration(model_, {}, vi, solution_);
  } else {
    agent::value_iteration(without_excluded(), {}, vi, solution_);
  }

  const int m = space.num_states();
  policy_.assign(m, -1);
  for (int s = 0; s < m; ++s) {
    if (s == goal_state || !(solution_.state_values[s] > 0.0)) continue;
    const double* q = solution_.state_action_values.data() + space.state_action_index(s, 0);
    int best = 0;
    // Within 1e-12 counts as a tie (as in agent::greedy_action); the first such action wins.
    for (int a = 1; a < space.num_actions(s); ++a) {
      if (q[a] > q[best] + 1e-12) best = a;
    }
    policy_[s] = best;
  }
  goal_ = goal_state;
}

// An excluded state-action is given no outcomes, as agent::tried_model gives one never tried:
// it leads nowhere, so value iteration gives it no value and no plan takes it.
agent::TransitionModel MdpPlanner::without_excluded() const {
  const agent::StateSpace& space = model_.space();
  const int n = space.num_state_actions();
  std::vector<std::vector<agent::Bin>> outcomes(n);
  for (int sa = 0; sa < n; ++sa) {
    if (is_excluded(sa)) continue;
    const std::span<const agent::Bin> bins = model_.outcomes(sa);
    outcomes[sa].assign(bins.begin(), bins.end());
  }
  const std::span<const int> tries = model_.tries();
  const std::span<const int> visits = model_.visits();
  return agent::TransitionModel(
      space, std::move(outcomes), std::vector<int>(tries.begin(), tries.end()),
      std::vector<double>(n, 0.0), std::vector<int>(visits.begin(), visits.end()));
}

std::optional<int> MdpPlanner::next_action(int state) const {
  check_query("MdpPlanner", goal_, state, model_.space().num_states());
  return action_or_none(policy_[state]);
}

GraphPlanner::GraphPlanner(const agent::StateSpace& space, std::vector<bool> usable)
    : space_(space), usable_(std::move(usable)) {
  if (!usable_.empty() && usable_.size() != static_cast<size_t>(space.num_state_actions())) {
    throw std::invalid_argument("GraphPlanner: " + std::to_string(usable_.size()) +
                                " usable flags for " + std::to_string(space.num_state_actions()) +
                                " state-actions");
  }
  const int m = space.num_states();
  predecessor_begin_.assign(m + 1, 0);
  for (int s = 0; s < m; ++s) {
    for (int a = 0; a < space.num_actions(s); ++a) {
      if (is_edge(s, a)) ++predecessor_begin_[space.goal(s, a) + 1];
    }
  }
  for (int t = 0; t < m; ++t) predecessor_begin_[t + 1] += predecessor_begin_[t];
  predecessors_.resize(predecessor_begin_[m]);
  predecessor_actions_.resize(predecessor_begin_[m]);
  std::vector<int> fill(predecessor_begin_.begin(), predecessor_begin_.end() - 1);
  for (int s = 0; s < m; ++s) {
    for (int a = 0; a < space.num_actions(s); ++a) {
      if (!is_edge(s, a)) continue;
      const int slot = fill[space.goal(s, a)]++;
      predecessors_[slot] = s;
      predecessor_actions_[slot] = space.state_action_index(s, a);
    }
  }
}

void GraphPlanner::plan(int goal_state) {
  const int m = space_.num_states();
  check_goal("GraphPlanner", goal_state, m);

  // Breadth-first from the goal along reversed edges: each state's distance is final the
  // first time it is reached.
  steps_.assign(m, -1);
  std::vector<int> queue;
  queue.reserve(m);
  steps_[goal_state] = 0;
  queue.push_back(goal_state);
  for (size_t head = 0; head < queue.size(); ++head) {
    const int t = queue[head];
    for (int i = predecessor_begin_[t]; i < predecessor_begin_[t + 1]; ++i) {
      const int s = predecessors_[i];
      if (steps_[s] >= 0 || is_excluded(predecessor_actions_[i])) continue;
      steps_[s] = steps_[t] + 1;
      queue.push_back(s);
    }
  }

  // The action is chosen afterwards rather than recorded during the search so that ties go
  // to the lowest action index, independent of the order predecessors were visited in.
  policy_.assign(m, -1);
  for (int s = 0; s < m; ++s) {
    if (s == goal_state || steps_[s] < 0) continue;
    for (int a = 0; a < space_.num_actions(s); ++a) {
      if (is_edge(s, a) && !is_excluded(space_.state_action_index(s, a)) &&
          steps_[space_.goal(s, a)] == steps_[s] - 1) {
        policy_[s] = a;
        break;
      }
    }
  }
  goal_ = goal_state;
}

std::optional<int> GraphPlanner::next_action(int state) const {
  check_query("GraphPlanner", goal_, state, space_.num_states());
  return action_or_none(policy_[state]);
}

Execution execute_plan(DiscretePlanner& planner, int start,
                       const std::function<int(int state, int action)>& act, int max_actions,
                       const ExecutionOptions& options) {
  if (!planner.goal()) {
    throw std::logic_error("execute_plan: the planner has no plan; call plan(goal) first");
  }
  if (max_actions < 0) throw std::invalid_argument("execute_plan: max_actions must be >= 0");
  const int goal = *planner.goal();
  const std::vector<bool> callers_excluded = planner.excluded();
  std::vector<bool> excluded = callers_excluded;
  Execution run;
  run.states.push_back(start);
  int state = start;
  for (int taken = 0; taken < max_actions; ++taken) {
    const std::optional<int> action = planner.next_action(state);
    if (!action) break;
    const int from = state;
    state = act(state, *action);
    run.actions.push_back(*action);
    run.states.push_back(state);
    const agent::StateSpace& space = planner.space();
    if (options.set_aside_failed_steps && state != space.goal(from, *action)) {
      // Retried from where it left the arm, a failed step nearly always fails again.
      if (excluded.empty()) excluded.assign(space.num_state_actions(), false);
      const int sa = space.state_action_index(from, *action);
      excluded[sa] = true;
      run.set_aside.push_back(sa);
      planner.set_excluded(excluded);
      planner.plan(goal);
    }
  }
  if (!run.set_aside.empty()) {
    planner.set_excluded(callers_excluded);
    planner.plan(goal);
  }
  run.reached_goal = state == goal;
  return run;
}

Execution execute_trial_plan(DiscretePlanner& planner, int start,
                             const std::function<int(int state, int action)>& act,
                             int max_actions) {
  return execute_plan(planner, start, act, max_actions,
                      ExecutionOptions{.set_aside_failed_steps = true});
}

}  // namespace curious::planning
