// Planning to configurations that are not samples (issue 16): `curious plan --target`.
// A trial draws a target configuration of the agent's learned joints (or takes the one
// given) and a start configuration, both valid (PartValidity: in range, no contact, every
// rule kept), from the seed alone; a fresh rig moves the arm to the start (not timed);
// the learned model plans to the state whose region contains the target
// (planning::plan_to_target, closed loop, executed as plan trials execute theirs: a step
// that ends off plan is set aside for the rest of the trial); then the attractor is set on
// the target itself.
// Measured: whether the arm ends within `tolerance_deg` of the target, the final distance,
// and the robot time from the plan's start to the end of the last action. Beside it, the
// same trial without a model: from the same start on a fresh rig, the attractor set on the
// target at once (`direct_*`), which says what the reactive layer alone reaches.
//
// Every model planned with the same seed gets the same targets and starts, so models of
// different state spaces (a fixed lattice, a finer one, a grown one) meet the same trials.
//
// Units: joint angles in degrees; distances are Euclidean over the learned joints, in
// degrees; robot time in seconds of simulated time. Invalid options and unusable model
// files throw std::invalid_argument or std::runtime_error with a one-line message naming
// the option (TargetTrialOptions' field), not a command-line flag.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace curious::evaluation {

struct TargetTrialOptions {
  std::string run_dir;  // a run directory: model_<agent>.json or model.json in it
  std::string agent;    // empty: the run's first agent
  // The target, degrees, one per learned joint in the model's order; unset: random valid
  // targets, one per trial.
  std::optional<std::vector<double>> target_deg;
  int trials = 10;
  std::uint64_t seed = 1;
  double tolerance_deg = 5.0;  // within it of the target counts as reached
  int max_actions = 30;        // of the plan, before the last move to the target
  // The world: empty is the run's own (its spec.yaml); otherwise the shipped experiment of
  // the run's robot whose scene this is (run_model.h's shipped_world).
  std::string scene;
  std::string robots_dir;  // robot descriptions; empty: spec::default_robots_dir()
};

// One trial (JSON: an entry of "runs").
struct TargetTrialRun {
  std::vector<double> target_deg, start_deg, final_deg;  // learned joints
  int start_state = 0;
  int goal_state = 0;               // the state containing the target
  bool reached_goal_state = false;  // the plan ended in it
  int steps = 0;                    // the plan's actions (the last move not counted)
  // The plan's steps that ended off plan and were then left out of its later plans
  // (planning::execute_trial_plan), as plan trials count theirs.
  int set_aside = 0;
  double final_distance_deg = 0;
  bool within_tolerance = false;
  double robot_seconds = 0;  // the plan and the last move
  // Without a model: the attractor on the target straight from the start.
  double direct_final_distance_deg = 0;
  bool direct_within_tolerance = false;
  double direct_robot_seconds = 0;  // the one action's robot time
};

struct TargetTrialResult {
  std::string agent;
  std::string model;  // the model file's path
  std::string scene;
  std::uint64_t seed = 0;
  int states = 0;  // of the model
  double tolerance_deg = 0;
  int trials = 0;
  int within = 0;  // trials that ended within tolerance
  double within_rate = 0;
  double mean_final_distance_deg = 0;
  double median_final_distance_deg = 0;
  double mean_robot_seconds = 0;
  // The same of the direct moves (TargetTrialRun::direct_*).
  int direct_within = 0;
  double direct_within_rate = 0;
  double direct_mean_final_distance_deg = 0;
  double direct_mean_robot_seconds = 0;
  std::vector<TargetTrialRun> runs;
};

// The JSON `curious plan --target` prints: the fields above by name, runs as objects of
// TargetTrialRun's fields.
nlohmann::json to_json(const TargetTrialResult& result);

// Parses --target: "random" (unset) or whitespace- or comma-separated degrees. Throws
// std::invalid_argument naming what is wrong.
std::optional<std::vector<double>> parse_target(const std::string& text);

// Refuses options out of range (trials, tolerance_deg, max_actions) with
// std::invalid_argument naming the option. run_target_trials calls it first.
void check_options(const TargetTrialOptions& options);

// Runs the trials. Prints nothing.
TargetTrialResult run_target_trials(const TargetTrialOptions& options);

}  // namespace curious::evaluation
