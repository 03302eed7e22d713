// Planning queries in the agent's discrete terms: states and actions of an agent::StateSpace.
//
// A DiscretePlanner is told a goal state (plan) and then answers, for any state, which action
// to take next (next_action). Two implementations:
//   - MdpPlanner: value iteration in goal mode on a learned TransitionModel, with the intrinsic
//     reward dropped (the paper's section 3.2.1): it prefers actions that reliably reach their
//     intended state, so it plans around regions where actions tend to fail.
//   - GraphPlanner: fewest actions on the graph of intended goals (edge s -> goal(s,a), unit
//     cost), ignoring what was learned: the plan a PRM-like roadmap of the same states gives.
//     Optionally on some state-actions only (those tried, say): the others are no edges.
// execute_plan is the execution loop both share; execute_trial_plan, the one every trial runs.
// Both can be told to leave some state-actions out of their plans (set_excluded), which is
// how an execution sets aside a step that went wrong (ExecutionOptions).
//
// Conventions:
//   - States and actions are the StateSpace's indices (actions of a state 0..k-1, closest goal
//     first). Ties between equally good actions go to the lowest action index, so plans are
//     deterministic.
//   - next_action returns std::nullopt at the goal itself and in states from which the goal
//     cannot be reached; it throws std::logic_error before the first plan().
//   - Out-of-range states and goals throw std::invalid_argument with a one-line message.
//   - Planners keep a reference to the model or space they are given, which must outlive them.
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "agent/state_space.h"
#include "agent/transition_model.h"
#include "agent/value_iteration.h"

namespace curious::planning {

class DiscretePlanner {
 public:
  virtual ~DiscretePlanner() = default;

  // Prepares answers for `goal_state`; replaces any previous plan.
  virtual void plan(int goal_state) = 0;
  // The action to take in `state` towards the planned goal (see the conventions above).
  virtual std::optional<int> next_action(int state) const = 0;
  // The goal of the current plan, std::nullopt before the first plan().
  virtual std::optional<int> goal() const = 0;
  // A short lower-case name for reports: "mdp", "graph".
  virtual std::string_view name() const = 0;
  // The states and actions it plans on.
  virtual const agent::StateSpace& space() const = 0;

  // The state-actions (the space's dense index) that every later plan() leaves out, as if
  // they led nowhere; empty: none. Takes effect at the next plan(). A mask of another size
  // than the space's state-actions throws std::invalid_argument.
  void set_excluded(std::vector<bool> excluded);
  const std::vector<bool>& excluded() const { return excluded_; }

 protected:
  bool is_excluded(int state_action) const { return !excluded_.empty() && excluded_[state_action]; }

 private:
  std::vector<bool> excluded_;
};

struct MdpPlannerOptions {
  double gamma = 0.9;
  // Tighter than exploration's 0.001: a plan is solved once per goal, and a coarse solve can
  // leave two routes within delta of each other ordered wrongly.
  double delta = 1e-6;
  int max_sweeps = 10000;
  // The risk-averse knob (issue 13): every action's value is discounted by its learned
  // chance q(s,a) = 1 - T(s,a,goal(s,a)) of ending elsewhere than its intended goal state,
  //   V(s,a) = exp(-off_plan_cost * q(s,a)) (T(s,a,goal) + gamma sum_{s'} T(s,a,s') V(s')),
  // so a larger cost trades longer paths for actions whose outcome is predictable. 0 is the
  // paper's planner (reward only for reaching the goal). A discount rather than a
  // subtracted cost, so that values stay positive wherever the goal can be reached: with a
  // cost, a loop of reliable actions (worth 0) could beat every risky way to the goal, and
  // the arm would never arrive. In [0, 100].
  double off_plan_cost = 0.0;
};

class MdpPlanner final : public DiscretePlanner {
 public:
  explicit MdpPlanner(const agent::TransitionModel& model, MdpPlannerOptions options = {});

  void plan(int goal_state) override;
  std::optional<int> next_action(int state) const override;
  std::optional<int> goal() const override { return goal_; }
  std::string_view name() const override { return "mdp"; }
  const agent::StateSpace& space() const override { return model_.space(); }

  // Per state, the best action, or -1 at the goal and where the goal cannot be reached.
  std::span<const int> policy() const { return policy_; }
  // Per state, the discounted probability of reaching the goal by following the policy: an
  // action that reaches it directly with probability p is worth p, each further step
  // multiplies by gamma (and each action by its off-plan discount). 0 where the model knows
  // no way to the goal (or where it is so many steps away that its value stays below delta
  // before the solve converges), 0 at the goal.
  std::span<const double> values() const { return solution_.state_values; }
  // The value iteration behind the current plan (sweeps, convergence, V(s,a)).
  const agent::ValueIterationResult& solution() const { return solution_; }

 private:
  agent::TransitionModel without_excluded() const;

  const agent::TransitionModel& model_;
  MdpPlannerOptions options_;
  std::optional<int> goal_;
  agent::ValueIterationResult solution_;
  std::vector<double> factor_;  // exp(-off_plan_cost * P(off plan)), per state-action
  std::vector<int> policy_;
};

class GraphPlanner final : public DiscretePlanner {
 public:
  // `usable`, one flag per state-action (the space's dense index), says which are edges;
  // empty: every one. A mask of another size throws std::invalid_argument.
  explicit GraphPlanner(const agent::StateSpace& space, std::vector<bool> usable = {});

  void plan(int goal_state) override;
  std::optional<int> next_action(int state) const override;
  std::optional<int> goal() const override { return goal_; }
  std::string_view name() const override { return "graph"; }
  const agent::StateSpace& space() const override { return space_; }

  // Per state, the best action, or -1 at the goal and where the goal cannot be reached.
  std::span<const int> policy() const { return policy_; }
  // Per state, the fewest actions to the goal, or -1 where it cannot be reached.
  std::span<const int> steps_to_goal() const { return steps_; }

 private:
  bool is_edge(int s, int a) const {
    return usable_.empty() || usable_[space_.state_action_index(s, a)];
  }

  const agent::StateSpace& space_;
  std::vector<bool> usable_;
  // Reverse edges, grouped by target: the (state, action) pairs whose intended goal is t are
  // predecessors_[predecessor_begin_[t] .. predecessor_begin_[t+1]).
  std::vector<int> predecessor_begin_;
  std::vector<int> predecessors_;         // source states
  std::vector<int> predecessor_actions_;  // their state-actions, the space's dense index
  std::optional<int> goal_;
  std::vector<int> steps_;
  std::vector<int> policy_;
};

struct Execution {
  std::vector<int> states;  // the start, then the state after each action
  std::vector<int> actions;
  bool reached_goal = false;
  // ExecutionOptions::set_aside_failed_steps: the state-actions set aside (the space's dense
  // index), in the order their steps failed.
  std::vector<int> set_aside;
};

struct ExecutionOptions {
  // A state-action whose step ended elsewhere than its intended goal is set aside for the
  // rest of the execution: the planner plans again without it, from wherever the arm is.
  // Without this, a closed loop on a fixed plan asks the same question after a blocked step
  // and gets the same answer: in the shelf and panel scenes every failing plan trial had
  // repeated a step that had already failed from the same state until the step limit, and
  // 5 of 954 such repeats arrived (docs/design-notes.md, "Why the plans did not go round").
  // Every trial runs with it (execute_trial_plan); off is the old loop, which the planner
  // tests keep to show the difference.
  bool set_aside_failed_steps = false;
};

// Runs a plan: from `start`, takes next_action and lets `act(state, action)` say where the
// robot ended, until the goal, a state with no action, or `max_actions` actions. With
// options.set_aside_failed_steps the planner is planned again (to its goal) after every
// failed step, and when the execution ends its excluded() mask is restored and it is
// planned once more, so that it leaves the planner as it found it.
Execution execute_plan(DiscretePlanner& planner, int start,
                       const std::function<int(int state, int action)>& act, int max_actions,
                       const ExecutionOptions& options = {});

// The closed loop of every trial that runs a discrete plan on a robot (plan trials' mdp and
// graph, evaluation/plan_trials.cc; `plan --target`, target_plan.h): execute_plan with failed
// steps set aside. One function, so that how a trial treats a step that ended off plan is
// decided in one place.
Execution execute_trial_plan(DiscretePlanner& planner, int start,
                             const std::function<int(int state, int action)>& act, int max_actions);

}  // namespace curious::planning
