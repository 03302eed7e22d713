#include "exploration/world.h"

#include <stdexcept>

namespace curious::experiments {

robot::MjcfSource world_model(const WorldSpec& world) {
  robot::MjcfEdits edits = world.robot.edits;
  for (const auto& file : world.scene.fragment_files) edits.fragment_files.push_back(file);
  for (const auto& text : world.scene.worldbody_fragments) {
    edits.worldbody_fragments.push_back(text);
  }
  return robot::compose_mjcf(world.robot.mjcf_path, edits);
}

Rig make_rig(const WorldSpec& world, std::uint64_t seed, robot::Pacing pacing) {
  if (!(world.imperfection >= 0.0 && world.imperfection <= 10.0)) {
    throw std::invalid_argument("imperfection must be within [0, 10], got " +
                                std::to_string(world.imperfection));
  }
  const robot::MjcfSource model = world_model(world);
  robot::SimRobotConfig robot_config = world.robot.hardware;
  robot_config.model_path = model.path;
  robot_config.model_text = model.text;
  robot_config.seed = seed;
  robot_config.pacing = pacing;
  robot_config.encoder_noise_deg *= world.imperfection;
  robot_config.cable_backlash_deg *= world.imperfection;
  robot_config.cable_compliance_scale = world.imperfection;
  robot_config.friction_scale = world.imperfection;
  robot_config.initial_positions_deg = world.initial_positions_deg;
  robot_config.moving_bodies = world.scene.moving_bodies;

  Rig rig;
  rig.world = world;
  rig.seed = seed;
  rig.robot = std::make_unique<robot::SimRobot>(robot_config);
  reactive::ReactiveConfig config = world.reactive;
  // The world's model, unless the reactive configuration names a geometric model of its own.
  if (config.model_path.empty()) {
    config.model_path = model.path;
    config.model_text = model.text;
  }
  rig.controller = std::make_unique<reactive::ReactiveController>(*rig.robot, config);
  return rig;
}

}  // namespace curious::experiments
