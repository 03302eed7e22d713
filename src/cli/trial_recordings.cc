#include "cli/trial_recordings.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "render/trajectory.h"

namespace curious::cli {

namespace {

std::string recording_name(std::size_t model, const evaluation::PlanTrialResult& result, int pair) {
  std::string name = "model" + std::to_string(model) + "-" + planner_name(result.planner);
  if (result.planner == evaluation::Planner::kMdp && result.off_plan_cost > 0.0) {
    char cost[32];
    std::snprintf(cost, sizeof cost, "-cost%g", result.off_plan_cost);
    name += cost;
  }
  return name + "-" + result.scenario + "-trial" + std::to_string(pair);
}

// What the directory's name says, as data: a reader of the recording (trial_strip.py)
// takes its planner from here instead of parsing the name.
void write_trial_json(const std::filesystem::path& path, std::size_t model,
                      const evaluation::PlanTrialResult& result, int pair) {
  const nlohmann::json trial = {{"model", model},
                                {"planner", planner_name(result.planner)},
                                {"off_plan_cost", result.off_plan_cost},
                                {"scenario", result.scenario},
                                {"pair", pair}};
  std::ofstream file(path);
  file << trial.dump(1) << "\n";
  if (!file) throw std::runtime_error("'" + path.string() + "': cannot write");
}

}  // namespace

void write_trial_recordings(const evaluation::PlannerComparison& comparison,
                            const std::string& out_dir, std::ostream& out) {
  namespace fs = std::filesystem;
  for (std::size_t m = 0; m < comparison.models.size(); ++m) {
    const evaluation::ModelComparison& model = comparison.models[m];
    // The trials ran in the model run's own world (compare-planners takes no other), so its
    // spec is what render needs to rebuild it.
    const fs::path spec = fs::path(model.run_dir) / "spec.yaml";
    if (!fs::is_regular_file(spec)) {
      throw std::runtime_error("'" + model.run_dir + "' has no spec.yaml to replay its trials in");
    }
    for (const evaluation::PlanTrialResult& result : model.runs) {
      for (const evaluation::TrialRun& run : result.runs) {
        if (run.trajectory.empty()) continue;
        const fs::path dir = fs::path(out_dir) / "trials" / recording_name(m, result, run.pair);
        std::error_code error;
        fs::create_directories(dir, error);
        fs::copy_file(spec, dir / "spec.yaml", fs::copy_options::overwrite_existing, error);
        if (error) throw std::runtime_error("'" + dir.string() + "': " + error.message());
        render::Trajectory trajectory;
        trajectory.joint_names = result.joint_names;
        for (const auto& pose : run.trajectory) {
          trajectory.robot_s.push_back(pose.robot_s);
          trajectory.q_deg.push_back(pose.q_deg);
        }
        render::write_pose_csv((dir / "poses.csv").string(), trajectory);
        write_trial_json(dir / "trial.json", m, result, run.pair);
        out << dir.string() << "\n";
      }
    }
  }
}

}  // namespace curious::cli
