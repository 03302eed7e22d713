#include "experiments/icub_rig.h"

#include <cstdlib>
#include <stdexcept>

namespace curious::experiments {

Scene parse_scene(const std::string& name) {
  if (name == "alone") return Scene::kAlone;
  if (name == "table") return Scene::kTable;
  throw std::invalid_argument("unknown scene '" + name + "' (known: alone, table)");
}

const char* scene_name(Scene scene) { return scene == Scene::kTable ? "table" : "alone"; }

std::string default_model_dir() {
  if (const char* env = std::getenv("CURIOUS_MODELS"); env && *env) return env;
  return CURIOUS_MODEL_DIR;
}

std::string scene_model_path(Scene scene, const std::string& model_dir) {
  const std::string dir = model_dir.empty() ? default_model_dir() : model_dir;
  return scene == Scene::kTable ? dir + "/scenes/table.xml" : dir + "/icub/icub_upper_body.xml";
}

Rig make_icub_rig(const RigOptions& options) {
  const std::string path = scene_model_path(options.scene, options.model_dir);
  robot::SimRobotConfig robot_config;
  robot_config.model_path = path;
  robot_config.seed = options.seed;
  robot_config.pacing = options.pacing;
  if (!(options.imperfection >= 0.0 && options.imperfection <= 10.0)) {
    throw std::invalid_argument("imperfection must be within [0, 10], got " +
                                std::to_string(options.imperfection));
  }
  robot_config.encoder_noise_deg *= options.imperfection;
  robot_config.cable_backlash_deg *= options.imperfection;
  robot_config.cable_compliance_scale = options.imperfection;
  robot_config.friction_scale = options.imperfection;
  if (options.scene == Scene::kTable) {
    // At the zero pose the hands hang at the table's front edge, inside the collision
    // envelope, and the fields would start by pushing the torso back and forth. Start
    // with the forearms raised instead: every body at least 2 cm from the table.
    for (const std::string side : {"r_", "l_"}) {
      robot_config.initial_positions_deg.push_back({side + "shoulder_pitch", -20.0});
      robot_config.initial_positions_deg.push_back({side + "shoulder_roll", 30.0});
      robot_config.initial_positions_deg.push_back({side + "elbow", 60.0});
    }
  }
  Rig rig;
  rig.options = options;
  rig.robot = std::make_unique<robot::SimRobot>(robot_config);

  reactive::ReactiveConfig config = reactive::icub_reactive_config();
  config.model_path = path;
  if (!options.reactive_config_path.empty()) {
    config = reactive::load_reactive_config(options.reactive_config_path, config);
  }
  rig.controller = std::make_unique<reactive::ReactiveController>(*rig.robot, config);
  return rig;
}

}  // namespace curious::experiments
