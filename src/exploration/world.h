// The experiments layer wires learning agents to a robot through the reactive layer, and
// records what happens. This file is the robot side of an experiment, as data: which robot
// (its description), in which scene, starting where, split into which body parts, with
// which reactive parameters; and the rig built from it, the simulated hardware with the
// reactive controller on it. Nothing here knows a particular robot: the iCub is one
// description among others (robots/README.md), read by src/spec from robots/NAME/robot.yaml.
//
// Units: joint angles in degrees, lengths in metres, torques in N m, as in the layers below.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "reactive/controller.h"
#include "robot/mjcf.h"
#include "robot/sim_robot.h"

namespace curious::experiments {

// One move of `curious demo`: a part's attractor, degrees, one per joint of the part.
struct DemoMove {
  std::string part;
  std::string what;  // what it shows, printed with the outcome
  std::vector<double> attractor_deg;
};

// Where pictures of the robot are taken from, in render::Camera's terms (metres, degrees,
// the model's world frame).
struct CameraView {
  std::array<double, 3> lookat_m = {0.0, 0.0, 0.0};
  double distance_m = 1.0;
  double azimuth_deg = 0.0;
  double elevation_deg = 0.0;
  // The azimuth of a camera that faces the robot's front: where `curious render`'s front,
  // side and top views look from.
  double front_azimuth_deg = 0.0;
};

// What a robot is, as data: its model, how to hold it, its joint groups, its hardware's
// servos and imperfections, the rules the reactive layer enforces on it, and named bodies.
struct RobotDescription {
  std::string name;              // the folder's name, by convention
  std::string folder;            // the folder it was read from
  std::string description_file;  // the file it was read from (robot.yaml), absolute
  std::string mjcf_path;
  // Its own edits to the model (a root fixed to the world, body pairs never in contact);
  // a scene's obstacles are added by the world, not here.
  robot::MjcfEdits edits;
  // Named groups of joints: the body parts an experiment uses unless it names its own.
  std::vector<reactive::BodyPartSpec> joint_groups;
  // Names for bodies an experiment may refer to ("right_hand" -> "r_hand").
  std::vector<std::pair<std::string, std::string>> bodies;
  // The hardware: servo gains, cable joints, encoder noise. model_path, seed, pacing and
  // the initial pose are the world's, set by make_rig.
  robot::SimRobotConfig hardware;
  // The reactive layer's parameters for this robot (the layer's defaults where it names
  // none); its parts and constraints are the fields here.
  reactive::ReactiveConfig reactive;
  std::vector<reactive::LinearConstraint> constraints;         // always enforced
  std::vector<reactive::LinearConstraint> strict_constraints;  // on request (strict_constraints)
  // What `curious demo` shows; empty: each part to 30 % and 70 % of its ranges and back.
  std::vector<DemoMove> demo_moves;
  // How `curious render` frames it; unset: from the model's extent.
  std::optional<CameraView> camera;
};

// Obstacles and surroundings added to the robot's model.
struct SceneSpec {
  std::string name = "alone";               // for the record: summary.json and the model's metadata
  std::vector<std::string> fragment_files;  // files with a <mujoco> root (robot/mjcf.h)
  std::vector<std::string> worldbody_fragments;  // MJCF elements added to <worldbody>
  // Bodies of the additions that move on their own between places (robot/moving_body.h):
  // the simulated world moves them, and the reactive layer sees them where the robot's
  // perception reports them.
  std::vector<robot::MovingBodySpec> moving_bodies;
};

struct WorldSpec {
  RobotDescription robot;
  SceneSpec scene;
  // Starting pose by joint name, degrees; joints not named start at 0 clamped into range.
  std::vector<std::pair<std::string, double>> initial_positions_deg;
  // Everything of the reactive layer: parameters, body parts (the robot's joint groups
  // unless the experiment names its own), the robot's constraints and any added ones.
  // model_path and model_text are set by make_rig.
  reactive::ReactiveConfig reactive;
  // Scales every imperfection of the simulated hardware together: encoder noise, cable
  // backlash, cable compliance (robot::SimRobotConfig::cable_compliance_scale) and joint
  // friction. 0 is an ideal, repeatable robot; 1 the description's; in [0, 10].
  double imperfection = 1.0;
};

// The robot's model with its own edits and the scene's: what both the hardware and the
// reactive layer's geometric model load. Throws std::runtime_error with one line.
robot::MjcfSource world_model(const WorldSpec& world);

struct Rig {
  WorldSpec world;  // what it was made with, for the record
  std::uint64_t seed = 1;
  std::unique_ptr<robot::SimRobot> robot;
  std::unique_ptr<reactive::ReactiveController> controller;
};

// Both the hardware and the reactive layer's geometric model load the same world model:
// the layer knows the robot and its surroundings as MoBeE did, but reads only encoders.
// `seed` seeds every random effect of the hardware. Throws std::invalid_argument or
// std::runtime_error (robot::RobotError for the hardware) with one line.
Rig make_rig(const WorldSpec& world, std::uint64_t seed,
             robot::Pacing pacing = robot::Pacing::kAsFastAsPossible);

}  // namespace curious::experiments
