// The learned model as a motion planner (paper, sections 2, 2.4 and 3.2.1), measured on the
// simulated iCub through the reactive layer, side by side with the planners it is compared
// with:
//   - "mdp":   value iteration on the learned model, reward 1 at the goal, the intrinsic
//              reward dropped; closed loop: the policy is asked again in whatever state each
//              action ends in.
//   - "graph": fewest actions on the graph of intended goals (the same states, nothing
//              learned); closed loop like mdp.
//   - "prm":   OMPL's PRM over the agent's learned joints (the joints' ranges of the model
//              file, degrees), checked with the reactive layer's geometry, joint ranges and
//              linear rules (plan_validity.h), built once and reused; open loop: the path is
//              planned from the start state's sample to the goal state's and its waypoints are
//              sent as successive attractors.
// A trial moves the arm to a start state (an action to its sample, a few times if needed; a
// start that cannot be reached is redrawn), plans, and executes until the arm's state is the
// goal or the step limit (3 x the graph distance + 10 actions) passes. With disturb "torso"
// the torso moves between random neighbouring states of its 3-D lattice during execution,
// as the torso agent does in the table experiment, so the workspace is not static.
//
// Units: joint angles in degrees; robot time in seconds of simulated time; planning time in
// milliseconds of wall-clock time. Invalid options, missing or unusable model files throw
// std::invalid_argument or std::runtime_error with a one-line message.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "agent/transition_model.h"
#include "experiments/figure_scripts.h"

namespace curious::experiments {

struct TrialPair {
  int start = 0;
  int goal = 0;

  bool operator==(const TrialPair&) const = default;
};

// Options of the PRM that are the experiment's to choose.
struct PrmTrialOptions {
  // The build budget: roadmap vertices (reproducible), with build_cap_s of wall time as a
  // safeguard only.
  int vertices = 1000;
  double build_cap_s = 300.0;
  double resolution_deg = 1.0;  // edge checking step
  // Contacts of the arm closer than this count as collisions: 0 means only bodies that
  // intersect do (the envelope keeps the arm about 2 cm off anyway).
  double clearance_m = 0.0;
  double query_time_limit_s = 5.0;
};

struct PlanTrialOptions {
  std::string run_dir;  // a run directory: model_<agent>.json or model.json in it
  std::string agent = "right_arm";
  // "random" (drawn among the states the exploration visited) or a state index.
  std::string goal = "random";
  int trials = 10;
  std::uint64_t seed = 1;
  std::string planner = "mdp";  // mdp, graph or prm
  // "alone" or "table"; empty: the run's scene (metadata "scene"), or table with disturb.
  std::string scene;
  std::string disturb;  // "" (none) or "torso"
  // Start/goal pairs to use instead of drawing them from the seed (trials is then their
  // number); for comparing planners on the same pairs.
  std::vector<TrialPair> pairs;
  // Attempts to reach a start state before it is redrawn, and redraws per trial allowed.
  int start_attempts = 3;
  int start_redraws = 20;
  PrmTrialOptions prm;
  std::string models_dir;            // MJCF directory; empty: default_model_dir()
  std::string reactive_config_path;  // optional JSON overriding the reactive defaults
};

// Runs the trials and returns one JSON object: planner, agent, model (the file), scene,
// disturb, seed, trials, reached, reach_rate, mean_steps and mean_robot_seconds (actions
// and robot time of execution, over the trials that reached), plan_wall_ms (mean wall time
// of one planning query), failures (per failed trial: trial, start, goal, final_state,
// steps, reason), start_redraws, torso_moves (with disturb: torso actions started), runs
// (per trial: start, goal, reached, steps, graph_steps, robot_seconds, plan_wall_ms) and,
// for prm, build {validity_checks, wall_s, vertices, edges, components} and
// query_validity_checks (mean per query). Prints nothing.
nlohmann::json run_plan_trials(const PlanTrialOptions& options);

// The start/goal pairs of `trials` trials from `seed`: goals uniformly among the states with
// visits > 0 (or `goal` itself when given), starts uniformly among visited states other
// than the goal. The same arguments give the same pairs. Throws std::invalid_argument when
// fewer than two states were visited (or none besides a given goal).
std::vector<TrialPair> draw_trial_pairs(const agent::TransitionModel& model,
                                        std::optional<int> goal, int trials, std::uint64_t seed);

struct ComparisonOptions {
  std::string run_dir;
  std::string agent = "right_arm";
  int trials = 50;
  std::uint64_t seed = 1;
  // The static runs' scene: empty is the run's own; the disturbed runs are always the table
  // with the torso moving.
  std::string static_scene;
  PrmTrialOptions prm;
  std::string models_dir;
  std::string reactive_config_path;
  // The interpreter for the source tree's scripts/plot_planners.py (it needs matplotlib);
  // empty: no figure.
  std::string python = kFigurePython;  // "" skips the figure
};

// Runs mdp, graph and prm on the same start/goal pairs (drawn once from the seed), static
// and disturbed, and writes out_dir/planners.json (everything run_plan_trials returned, per
// run), out_dir/planners.md (the table) and out_dir/planners.png (scripts/plot_planners.py).
// Creates out_dir if its parent exists. Returns what planners.json holds.
nlohmann::json run_planner_comparison(const ComparisonOptions& options, const std::string& out_dir);

}  // namespace curious::experiments
