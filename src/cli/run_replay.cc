#include "cli/run_replay.h"

#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include "exploration/exploration.h"
#include "run_store/run_database.h"
#include "exploration/world.h"
#include "render/renderer.h"

namespace curious::cli {

RunReplay read_run_replay(const std::string& run_dir, const spec::ExperimentSpec& spec) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(run_dir)) {
    throw std::runtime_error("run directory '" + run_dir + "' does not exist");
  }
  const std::vector<std::string> model_joints =
      render::hinge_joint_names(experiments::world_model(spec.world));
  RunReplay replay;
  if (!experiments::RunDatabase::exists(run_dir)) {
    const std::string csv = (fs::path(run_dir) / "poses.csv").string();
    replay.trajectory = render::read_pose_csv(csv, model_joints);
    return replay;
  }
  const auto database = experiments::RunDatabase::open_for_reading(run_dir);
  // Pictures of a damaged run would hide the damage: refused as a resume refuses it.
  database.check_integrity();
  // The database's vectors are in the robot's joint order: the robot tells their names.
  const experiments::Rig rig = experiments::make_rig(spec.world, spec.seed);
  for (const auto& joint : rig.robot->joints()) replay.trajectory.joint_names.push_back(joint.name);
  for (experiments::PoseRow& row : database.trajectory()) {
    replay.trajectory.robot_s.push_back(row.robot_s);
    replay.trajectory.q_deg.push_back(std::move(row.q_deg));
  }
  render::check_trajectory(replay.trajectory, model_joints, database.path());

  std::map<std::string, int> totals;
  for (const auto& agent : spec.agents) {
    totals[agent.name] = experiments::state_space_for(agent, spec.seed).num_state_actions();
  }
  std::map<std::string, std::set<std::pair<int, int>>> tried;
  for (const experiments::TransitionRow& row : database.transitions()) {
    tried[row.agent].insert({row.state, row.action});
    replay.transitions.push_back({.agent = row.agent,
                                  .n = row.n,
                                  .state = row.state,
                                  .goal = row.goal,
                                  .outcome = row.outcome,
                                  .ending = row.ending,
                                  .start_s = row.start_robot_s,
                                  .duration_s = row.duration_s,
                                  .state_actions_tried = static_cast<int>(tried[row.agent].size()),
                                  .state_actions_total = totals[row.agent]});
  }
  return replay;
}

}  // namespace curious::cli
