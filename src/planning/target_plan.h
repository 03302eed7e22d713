// Planning to a configuration that is not a sample (issue 16): plan on the learned model
// to the state whose region contains the target, then the caller sets the attractor on
// the target itself. The discrete part is here; the last, continuous move is the
// caller's (a robot's reactive layer, a test's world).
#pragma once

#include <functional>
#include <span>

#include "agent/transition_model.h"
#include "planning/planner.h"

namespace curious::planning {

struct TargetPlan {
  int goal_state = 0;  // the state whose region contains the target
  Execution execution;
};

// Plans with an MdpPlanner on `model` to the state containing `target` (normalised
// coordinates, the model's dims) and executes it from `start` with `act`, for at most
// `max_actions` actions, as plan trials execute theirs (execute_trial_plan): a step that
// ends off plan is set aside for the rest of the execution (execution.set_aside). Throws
// std::invalid_argument for a target of the wrong size.
TargetPlan plan_to_target(const agent::TransitionModel& model, std::span<const double> target,
                          int start, const std::function<int(int state, int action)>& act,
                          int max_actions, const MdpPlannerOptions& options = {});

}  // namespace curious::planning
