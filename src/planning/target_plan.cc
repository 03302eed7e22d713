#include "planning/target_plan.h"

namespace curious::planning {

TargetPlan plan_to_target(const agent::TransitionModel& model, std::span<const double> target,
                          int start, const std::function<int(int state, int action)>& act,
                          int max_actions, const MdpPlannerOptions& options) {
  TargetPlan result;
  result.goal_state = model.space().nearest_state(target);  // checks the target's size
  MdpPlanner planner(model, options);
  planner.plan(result.goal_state);
  result.execution = execute_trial_plan(planner, start, act, max_actions);
  return result;
}

}  // namespace curious::planning
