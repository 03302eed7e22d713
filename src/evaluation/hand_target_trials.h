// Whole-body reaching with a parent agent (issue 31): `curious plan --model DIR
// --target-hand x,y,z|random`. The run must have a parent (`hierarchy:` with a `hand`).
//
// The parent's model is made as in the run: its children's models (model_<child>.json),
// its interesting sets (summary.json's `parent`) and its own transitions replayed from the
// run database. Every product state's hand position is the forward kinematics of the
// world's model at the children's samples (the rest of the robot at the run's starting
// pose). A target's goal set is the product states whose hand lies within the tolerance;
// value iteration plans to it (agent::ValueIterationOptions::goal_states) and the greedy
// action moves one child, closed loop, until the children are in the set or max_actions
// have been taken. A trial reaches its target when the hand, measured on the robot at the
// end, lies within the tolerance. Beside each, the baseline that needs no learning: from
// the same start on a fresh rig, an inverse-kinematics solution (damped least squares on
// MuJoCo's Jacobian) over the children's learned joints, one attractor of each part, set
// together (`direct_*`); and the children alone (`alone_*`), each planning on its own
// model, blind to the others: the first child (the torso) walks to its state that, with
// some state of the others, puts the hand nearest the target, then each next child to its
// state nearest with the earlier ones where they ended.
//
// Random targets are drawn, from the seed alone, among the hand positions the robot itself
// reached in the run (its trajectory), keeping those that no product state with the first
// child at its starting state (the torso upright, for the shipped spec) brings within the
// tolerance: only moving that child brings them in reach. Each trial starts on a fresh rig
// at the world's starting pose.
//
// Units: positions in metres in the robot's base frame (its root body's); robot time in
// seconds. Invalid options and unusable runs throw std::invalid_argument or
// std::runtime_error with one line naming the option (HandTargetOptions' field) or file.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace curious::evaluation {

struct HandTargetOptions {
  std::string run_dir;
  // Targets: empty, random ones, one per trial; one, for every trial; several, one a trial
  // (then trials must be their number).
  std::vector<std::array<double, 3>> targets_m;
  // A run without a parent: the agent that plans the reach with its own model (the flat
  // baseline); must be empty for a run with one.
  std::string agent;
  std::string hand;  // the body; empty: the run's hierarchy.hand
  int trials = 5;
  std::uint64_t seed = 1;
  double tolerance_m = 0.05;
  int max_actions = 30;
  std::string robots_dir;  // robot descriptions; empty: spec::default_robots_dir()
};

struct HandTargetRun {
  std::array<double, 3> target_m{}, final_m{};
  int start_state = 0;  // product state
  int goal_states = 0;  // product states within the tolerance of the target
  bool reached_goal_set = false;
  int steps = 0;
  double final_distance_m = 0.0;
  bool reached = false;  // the final hand within tolerance_m of the target
  double robot_seconds = 0.0;
  std::string failure;  // "", "no state reaches it", "step limit", "ended off target"
  // Without a model, from the same start: an inverse-kinematics solution over the
  // children's learned joints (ik_residual_m short of the target), one attractor a part.
  double ik_residual_m = 0.0;
  double direct_final_distance_m = 0.0;
  bool direct_reached = false;
  double direct_robot_seconds = 0.0;
  // The children alone, each on its own model (alone_*): the first walks to its state
  // nearest the target for some state of the others, then each next one to its nearest.
  double alone_final_distance_m = 0.0;
  bool alone_reached = false;
  int alone_steps = 0;
  double alone_robot_seconds = 0.0;
};

struct HandTargetResult {
  std::string planner;  // "parent" or "flat"
  std::string hand;
  std::uint64_t seed = 0;
  double tolerance_m = 0.0;
  int product_states = 0;
  int parent_transitions = 0;  // replayed into the parent's model
  int trials = 0;
  int reached = 0;
  double mean_robot_seconds = 0.0;
  int direct_reached = 0;  // the inverse-kinematics baseline's
  int alone_reached = 0;   // the children alone's
  std::vector<HandTargetRun> runs;
};

// "x,y,z" in metres (one target), "random" (none: drawn), or "@FILE", the targets of an
// earlier result's JSON (its runs' target_m, in order), so that several planners meet the
// same ones. Throws std::invalid_argument, one line.
std::vector<std::array<double, 3>> parse_hand_targets(const std::string& text);

HandTargetResult run_hand_target_trials(const HandTargetOptions& options);

// `trials` and `reached` as `plan` prints them, with every trial under `runs`.
nlohmann::json to_json(const HandTargetResult& result);

}  // namespace curious::evaluation
