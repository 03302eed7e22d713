#include "evaluation/run_model.h"

#include <algorithm>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "common/json_file.h"

namespace curious::evaluation {

namespace fs = std::filesystem;

std::string find_model_file(const std::string& run_dir, const std::string& agent) {
  if (run_dir.empty()) throw std::invalid_argument("run directory: none given");
  if (!fs::is_directory(run_dir)) {
    throw std::runtime_error("'" + run_dir + "' is not a run directory");
  }
  for (const std::string& name : {"model_" + agent + ".json", std::string("model.json")}) {
    const fs::path path = fs::path(run_dir) / name;
    if (fs::exists(path)) return path.string();
  }
  throw std::runtime_error("'" + run_dir + "' holds no model for agent '" + agent +
                           "' (looked for model_" + agent + ".json and model.json)");
}

agent::LoadedModel load_model_file(const std::string& path) {
  try {
    return agent::load_model(path);
  } catch (const std::exception& e) {
    // load_model's messages start with the path; say it if one ever does not.
    std::string message = common::one_line(e.what());
    if (message.find(path) == std::string::npos) message = path + ": " + message;
    throw std::runtime_error(message);
  }
}

spec::ExperimentSpec read_run_spec(const std::string& run_dir, const std::string& robots_dir) {
  if (run_dir.empty()) throw std::invalid_argument("run directory: none given");
  if (!fs::is_directory(run_dir)) {
    throw std::runtime_error("'" + run_dir + "' is not a run directory");
  }
  return spec::load_run_spec(run_dir, robots_dir);
}

double model_imperfection(const agent::LoadedModel& loaded, const std::string& path) {
  if (!loaded.metadata.is_object() || !loaded.metadata.contains("imperfection")) return 1.0;
  const auto& value = loaded.metadata["imperfection"];
  if (!value.is_number() || !(value.get<double>() >= 0.0 && value.get<double>() <= 10.0)) {
    throw std::runtime_error(path + ": metadata 'imperfection' must be a number in [0, 10]");
  }
  return value.get<double>();
}

namespace {

// Every shipped experiment, in file order. A file that does not load is no world to offer;
// one named on the command line gets its own error elsewhere.
std::vector<spec::ExperimentSpec> shipped_experiments(const std::string& robots_dir) {
  std::vector<fs::path> files;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(spec::default_experiments_dir(), error)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<spec::ExperimentSpec> specs;
  for (const fs::path& file : files) {
    try {
      specs.push_back(spec::load_experiment_spec(file.string(), {{}, robots_dir}));
    } catch (const std::exception&) {
    }
  }
  return specs;
}

bool same_robot(const spec::ExperimentSpec& a, const spec::ExperimentSpec& b) {
  return a.world.robot.folder == b.world.robot.folder;
}

bool has_agent(const spec::ExperimentSpec& spec, const std::string& name) {
  return std::any_of(spec.agents.begin(), spec.agents.end(),
                     [&](const experiments::AgentSpec& agent) { return agent.name == name; });
}

}  // namespace

spec::ExperimentSpec shipped_world(const std::string& scene, const spec::ExperimentSpec& run_spec,
                                   const std::string& robots_dir) {
  const std::vector<spec::ExperimentSpec> specs = shipped_experiments(robots_dir);
  const spec::ExperimentSpec* found = nullptr;
  const spec::ExperimentSpec* other_robot = nullptr;
  std::set<std::string> scenes;  // of the run's robot
  // Of several with the scene: the one named like the run's experiment, else the one named
  // like the scene (the table's own experiment, not its variants), else the first.
  const auto rank = [&](const spec::ExperimentSpec& spec) {
    return spec.name == run_spec.name ? 2 : spec.name == scene ? 1 : 0;
  };
  for (const spec::ExperimentSpec& spec : specs) {
    const bool mine = same_robot(spec, run_spec);
    if (mine) scenes.insert(spec.world.scene.name);
    if (spec.world.scene.name != scene) continue;
    if (!mine) {
      other_robot = &spec;
    } else if (!found || rank(spec) > rank(*found)) {
      found = &spec;
    }
  }
  if (found) return *found;
  if (other_robot) {
    throw std::invalid_argument("scene '" + scene + "' is a world of robot '" +
                                other_robot->world.robot.name + "'; this run's robot is '" +
                                run_spec.world.robot.name + "'");
  }
  std::string known;
  for (const std::string& name : scenes) known += (known.empty() ? "" : ", ") + name;
  throw std::invalid_argument("unknown scene '" + scene + "' (the shipped experiments of robot '" +
                              run_spec.world.robot.name + "' have: " + known + ")");
}

std::optional<spec::ExperimentSpec> shipped_world_with_agents(
    const spec::ExperimentSpec& run_spec, const std::vector<std::string>& agents,
    const std::string& disturbance, const std::string& robots_dir) {
  std::optional<spec::ExperimentSpec> found;
  for (spec::ExperimentSpec& spec : shipped_experiments(robots_dir)) {
    if (!same_robot(spec, run_spec) ||
        !std::all_of(agents.begin(), agents.end(),
                     [&](const std::string& name) { return has_agent(spec, name); })) {
      continue;
    }
    if (!found || (found->disturbance != disturbance && spec.disturbance == disturbance)) {
      found = std::move(spec);
    }
  }
  return found;
}

}  // namespace curious::evaluation
