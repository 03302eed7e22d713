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
// goal or the step limit (3 x the graph distance + 10 actions) passes. With a disturbing
// part (today the torso) that part moves between random neighbouring states of its 3-D
// lattice during execution, as the torso agent does in the table experiment, so the
// workspace is not static.
//
// What this header offers: run_plan_trials (one planner, typed options in, a typed
// PlanTrialResult out), draw_trial_pairs, run_planner_comparison (all planners on the same
// pairs, files written), and to_json for the results: JSON only at the edges.
//
// Units: joint angles in degrees; robot time in seconds of simulated time; planning time in
// milliseconds of wall-clock time (PRM build time in seconds). Invalid options, missing or
// unusable model files throw std::invalid_argument or std::runtime_error with a one-line
// message.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "agent/transition_model.h"
#include "experiments/figure_scripts.h"

namespace curious::evaluation {

enum class Planner {
  kMdp,    // "mdp": value iteration on the learned model, closed loop
  kGraph,  // "graph": fewest actions on the graph of intended goals, closed loop
  kPrm,    // "prm": OMPL's PRM on the learned joints, open loop
};

// "mdp", "graph", "prm".
const char* planner_name(Planner planner);
// The inverse of planner_name. Throws std::invalid_argument
// "unknown planner 'x' (known: mdp, graph, prm)".
Planner parse_planner(const std::string& name);

struct TrialPair {
  int start = 0;  // state index
  int goal = 0;   // state index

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
  std::string agent;    // empty: the run's first agent
  // "random" (drawn among the states the exploration visited) or a state index.
  std::string goal = "random";
  int trials = 10;
  std::uint64_t seed = 1;
  Planner planner = Planner::kMdp;
  // The world the plans are tried in: empty is the run's own (its spec.yaml); otherwise
  // a shipped experiment's, by its scene: "alone" (single-arm) or "table". With a
  // disturbing part the run's own experiment lacks, the table experiment's.
  std::string scene;
  // The agent of that world whose part moves on its own during execution, between random
  // neighbouring states of its state space; empty: none, the workspace is static.
  std::string disturb_part;
  // Start/goal pairs to use instead of drawing them from the seed (trials is then their
  // number); for comparing planners on the same pairs.
  std::vector<TrialPair> pairs;
  // Attempts to reach a start state before it is redrawn, and redraws per trial allowed.
  int start_attempts = 3;
  int start_redraws = 20;
  PrmTrialOptions prm;
  std::string robots_dir;            // robot descriptions; empty: spec::default_robots_dir()
  std::string reactive_config_path;  // optional JSON overriding the world's reactive parameters
};

// One trial as it ran (JSON: an entry of "runs").
struct TrialRun {
  int start = 0;             // the start state, after any redraw
  int goal = 0;              // the goal state
  bool reached = false;      // the arm's state was the goal when execution stopped
  int steps = 0;             // actions executed
  int graph_steps = 0;       // fewest actions on the graph of intended goals, start to goal
  double robot_seconds = 0;  // simulated time of execution, s
  double plan_wall_ms = 0;   // wall time of the planning query, ms
  // Discrete planners (mdp, graph): actions that ended elsewhere than their intended goal
  // state. The goal reached with none is a first-attempt success. Unset for prm, whose
  // steps aim at configurations, not states.
  std::optional<int> off_plan_steps;
};

// A trial that did not reach its goal (JSON: an entry of "failures").
struct TrialFailure {
  int trial = 0;        // index of the trial in runs
  int start = 0;        // state index
  int goal = 0;         // state index
  int final_state = 0;  // where the arm ended
  int steps = 0;        // actions executed
  std::string reason;   // "step limit", "no action from here", "path ended elsewhere",
                        // or "prm: <query status>"
};

// The PRM's build cost, once per run before any query (JSON: "build").
struct PrmBuildStats {
  std::uint64_t validity_checks = 0;  // configurations checked
  double wall_s = 0;                  // wall time of the build, s
  int vertices = 0;                   // roadmap vertices
  int edges = 0;                      // roadmap edges
  int components = 0;                 // connected components, isolated vertices included
};

// What run_plan_trials measured. JSON keys (to_json) are the field names unless noted.
struct PlanTrialResult {
  Planner planner = Planner::kMdp;  // JSON: planner_name
  std::string agent;
  std::string model;         // the model file's path
  std::string scene;         // the scene's name: "alone" or "table"
  std::string disturb_part;  // JSON "disturb": the part's name, or "none" when empty
  std::uint64_t seed = 0;
  int trials = 0;         // trials run (runs.size())
  int reached = 0;        // trials that reached their goal
  double reach_rate = 0;  // reached / trials
  // Means over the trials that reached (JSON null when none did): actions, and simulated
  // seconds of execution.
  std::optional<double> mean_steps;
  std::optional<double> mean_robot_seconds;
  // Discrete planners: trials that reached their goal with no step off the plan, over all
  // trials (TrialRun::off_plan_steps).
  std::optional<double> first_attempt_rate;
  double plan_wall_ms = 0;  // mean wall time of one planning query, ms
  // prm only: validity checks per query, mean over the trials.
  std::optional<double> query_validity_checks;
  // With a disturbing part only: its actions started (JSON "torso_moves").
  std::optional<int> disturb_moves;
  int start_redraws = 0;  // starts replaced because the arm could not reach them
  std::vector<TrialFailure> failures;
  std::vector<TrialRun> runs;
  std::optional<PrmBuildStats> build;  // prm only
};

// The JSON object `curious plan` prints: agent, [build], disturb, failures,
// first_attempt_rate (null for prm), mean_robot_seconds, mean_steps, model, plan_wall_ms,
// planner, [query_validity_checks],
// reach_rate, reached, runs, scene, seed, start_redraws, [torso_moves], trials (bracketed:
// only when set). Runs hold goal, graph_steps, off_plan_steps (null for prm), plan_wall_ms,
// reached, robot_seconds, start, steps; failures hold final_state, goal, reason, start, steps,
// trial; build holds components, edges, validity_checks, vertices, wall_s.
nlohmann::json to_json(const PlanTrialResult& result);

// Runs the trials. Prints nothing.
PlanTrialResult run_plan_trials(const PlanTrialOptions& options);

// The start/goal pairs of `trials` trials from `seed`: goals uniformly among the states with
// visits > 0 (or `goal` itself when given), starts uniformly among visited states other
// than the goal. The same arguments give the same pairs. Throws std::invalid_argument when
// fewer than two states were visited (or none besides a given goal).
std::vector<TrialPair> draw_trial_pairs(const agent::TransitionModel& model,
                                        std::optional<int> goal, int trials, std::uint64_t seed);

struct ComparisonOptions {
  std::string run_dir;
  std::string agent;  // empty: the run's first agent
  int trials = 50;
  std::uint64_t seed = 1;
  // The static runs' world: empty is the run's own (PlanTrialOptions::scene).
  std::string static_scene;
  // The disturbed runs' world, and the agent in it that disturbs: its spec's
  // `disturbance`. Empty: the run's own world if its spec names a disturbance, else the
  // table experiment's (its torso) for a run of that experiment's robot;
  // else there are no disturbed runs.
  std::string disturbed_scene;
  PrmTrialOptions prm;
  std::string robots_dir;
  std::string reactive_config_path;
  // The interpreter for the source tree's scripts/plot_planners.py (it needs matplotlib);
  // empty: no figure.
  std::string python = experiments::kFigurePython;  // "" skips the figure
};

// Every planner on the same pairs, static and disturbed.
struct PlannerComparison {
  std::string model;  // the model file's path
  std::string agent;
  int trials = 0;  // pairs
  std::uint64_t seed = 0;
  std::vector<TrialPair> pairs;       // JSON: [[start, goal], ...]
  std::vector<PlanTrialResult> runs;  // mdp, graph, prm static, then the same disturbed
};

// What planners.json holds: agent, model, pairs, runs (to_json of each), seed, trials.
nlohmann::json to_json(const PlannerComparison& comparison);

// Runs mdp, graph and prm on the same start/goal pairs (drawn once from the seed), static
// and disturbed, and writes out_dir/planners.json (to_json of the result),
// out_dir/planners.md (the table) and out_dir/planners.png (scripts/plot_planners.py).
// Creates out_dir if its parent exists.
PlannerComparison run_planner_comparison(const ComparisonOptions& options,
                                         const std::string& out_dir);

}  // namespace curious::evaluation
