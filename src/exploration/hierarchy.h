// The parent agent in a run (the paper's section 4.4; docs/design-notes.md "Hierarchy"):
// the agent layer's ParentModel and ParentExplorer wired to the children's steppers.
//
// The children explore as without it. Once every child has made `start_after` transitions
// (unset: once every child has tried each of its state-actions), the parent chooses each
// child's interesting state-actions from the children's models, and from then on every
// lockstep round of the children is followed by one parent transition: from the product
// of the children's states it chooses one child's action, that child's part moves while
// the others hold, and the parent observes the product state the children are then in
// (the moved child's new state, the others' where their last transitions left them). The
// child's stepper follows the move (AgentStepper::finish_moved), but its explorer observes
// nothing and its count does not change: the transition is the parent's, recorded under
// the agent name kParentAgent and counted apart.
//
// Units: robot time in seconds; a row's configurations are the moved child's part's
// joints, degrees.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "agent/parent_explorer.h"
#include "agent/parent_model.h"
#include "common/state_buffer.h"
#include "exploration/agent_stepper.h"
#include "reactive/controller.h"
#include "run_store/run_database.h"

namespace curious::experiments {

// The name the parent's transitions are recorded under; no agent of a spec may have it.
inline constexpr const char* kParentAgent = "parent";

// A spec's `hierarchy:` section.
struct HierarchySpec {
  std::vector<std::string> children;  // agents, in the parent's order
  agent::InterestingRule interesting = {};
  agent::ParentExplorerKind explorer = agent::ParentExplorerKind::kCurious;
  // Transitions every child makes before the parent begins; unset: until every child has
  // tried each of its state-actions.
  std::optional<int> start_after;
  // The body whose position whole-body targets name (`plan --target-hand`), a body of the
  // world's model; empty: none.
  std::string hand;
};

// What the parent's transitions give; rebuilt on resume by replaying them.
struct ParentCounts {
  int transitions = 0;
  int settled = 0, blocked = 0, timeouts = 0;
  int deflected = 0;     // ended outside the product state the action aimed at
  double robot_s = 0.0;  // robot time its actions took
  // The children's transitions when it began, in its children's order.
  std::vector<int> began_after;
};

class ParentRun {
 public:
  // child_agents: the run's agent indices of spec.children, in that order; seed: the
  // parent explorer's; options: its value iteration's.
  ParentRun(HierarchySpec spec, std::vector<int> child_agents, std::uint64_t seed,
            agent::ValueIterationOptions options);

  const HierarchySpec& spec() const { return spec_; }
  const std::vector<int>& child_agents() const { return child_agents_; }
  const ParentCounts& counts() const { return counts_; }
  bool began() const { return model_.has_value(); }
  // Every child has made its start_after transitions (or tried each state-action).
  bool ready(const std::vector<const AgentStepper*>& children) const;
  // Chooses the children's interesting state-actions from their models now and makes the
  // parent's model. Throws std::invalid_argument, one line naming the child, when the rule
  // leaves a child none.
  void begin(const std::vector<const AgentStepper*>& children);

  // Whether the next lockstep turn is the parent's (after each of the children's rounds).
  bool turn_next() const { return turn_next_; }
  void set_turn_next(bool turn) { turn_next_ = turn; }
  // Chooses its next action from the children's product state and starts it on the moving
  // child's part. Only once it began.
  void start(reactive::ReactiveController& controller, const std::vector<AgentStepper*>& children);
  // Its action is under way, on the part of child `moving_child()` (index among children).
  bool under_way() const { return under_way_; }
  int moving_child() const { return moving_child_; }
  // Its action ended: the moving child follows, the parent observes, and the row records it.
  TransitionRow finish(const reactive::ActionOutcome& outcome,
                       const std::vector<AgentStepper*>& children);
  // A committed row of a resumed run, replayed as finish() made it (begins the parent at
  // its first row). Throws std::invalid_argument when the row does not follow.
  void replay(const TransitionRow& row, const std::vector<AgentStepper*>& children);

  // What a checkpoint needs that the rows do not give: the explorer's generator, whose
  // turn is next, the action under way, and the interesting sets, which the replay must
  // give again (a check). Throws common::StateError for other bytes or other sets.
  void save_state(common::StateWriter& out) const;
  void restore_state(common::StateReader& in, bool restore_explorer,
                     const std::vector<const AgentStepper*>& children);

  // summary.json's `parent` section.
  nlohmann::json summary(const std::vector<const AgentStepper*>& children) const;

 private:
  int product_state(const std::vector<AgentStepper*>& children) const;
  void count(const TransitionRow& row);

  HierarchySpec spec_;
  std::vector<int> child_agents_;
  agent::ParentExplorer explorer_;
  std::optional<agent::ParentModel> model_;
  ParentCounts counts_;
  bool turn_next_ = false;
  bool under_way_ = false;
  int moving_child_ = -1;
  int state_ = 0, action_ = 0, goal_ = 0;  // of the action under way or the last
};

}  // namespace curious::experiments
