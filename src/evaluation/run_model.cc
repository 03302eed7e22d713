#include "evaluation/run_model.h"

#include <filesystem>
#include <stdexcept>

#include "common/json_file.h"

namespace curious::evaluation {

namespace fs = std::filesystem;

std::string find_model_file(const std::string& run_dir, const std::string& agent) {
  if (run_dir.empty()) throw std::invalid_argument("--model: no run directory given");
  if (!fs::is_directory(run_dir)) {
    throw std::runtime_error("--model: '" + run_dir + "' is not a run directory");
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
  if (run_dir.empty()) throw std::invalid_argument("--model: no run directory given");
  if (!fs::is_directory(run_dir)) {
    throw std::runtime_error("--model: '" + run_dir + "' is not a run directory");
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

spec::ExperimentSpec shipped_world(const std::string& scene, const spec::ExperimentSpec& run_spec,
                                   const std::string& robots_dir) {
  if (scene != "alone" && scene != "table") {
    throw std::invalid_argument("unknown scene '" + scene + "' (known: alone, table)");
  }
  spec::ExperimentSpec world =
      spec::load_experiment_spec(spec::shipped_spec_path(scene), {{}, robots_dir});
  if (world.world.robot.folder != run_spec.world.robot.folder) {
    throw std::invalid_argument("--scene " + scene + " is a world of robot '" +
                                world.world.robot.name + "'; this run's robot is '" +
                                run_spec.world.robot.name + "'");
  }
  return world;
}

}  // namespace curious::evaluation
