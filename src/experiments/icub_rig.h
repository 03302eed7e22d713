// The experiments layer: wires the simulated iCub, the reactive layer and learning
// agents together, and records what happens. This file builds the robot side: the
// simulated hardware and the reactive controller on it, for a chosen scene.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "reactive/controller.h"
#include "robot/sim_robot.h"

namespace curious::experiments {

enum class Scene {
  kAlone,  // the upper body by itself (models/icub/icub_upper_body.xml)
  kTable,  // in front of a work table (models/scenes/table.xml)
};

// "alone" or "table"; anything else throws std::invalid_argument naming the valid ones.
Scene parse_scene(const std::string& name);
const char* scene_name(Scene scene);

// The models directory: $CURIOUS_MODELS if set, else the source tree's models/.
std::string default_model_dir();
std::string scene_model_path(Scene scene, const std::string& model_dir);

struct RigOptions {
  Scene scene = Scene::kAlone;
  std::uint64_t seed = 1;
  std::string model_dir = {};  // empty: default_model_dir()
  robot::Pacing pacing = robot::Pacing::kAsFastAsPossible;
  std::string reactive_config_path = {};  // optional JSON overriding the iCub defaults
  // Scales every imperfection of the simulated hardware together: encoder noise, cable
  // backlash, cable compliance (robot::SimRobotConfig::cable_compliance_scale) and joint
  // friction. 0 is an ideal, repeatable robot; 1 the defaults; in [0, 10].
  double imperfection = 1.0;
};

struct Rig {
  RigOptions options;  // what it was made with, for the record
  std::unique_ptr<robot::SimRobot> robot;
  std::unique_ptr<reactive::ReactiveController> controller;
};

// Both the hardware and the reactive layer's geometric model load the same scene file:
// the layer knows the robot and the table as MoBeE did, but reads only encoders. The robot
// starts at the zero pose (elbows at their 15-degree limit), except at the table, where
// the arms start raised forward (shoulder pitch -20, roll 30, elbow 60), clear of it.
Rig make_icub_rig(const RigOptions& options);

}  // namespace curious::experiments
