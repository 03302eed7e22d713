// The learned model as a motion planner (paper, sections 2, 2.4 and 3.2.1), measured on the
// simulated iCub through the reactive layer, side by side with the planners it is compared
// with:
//   - "mdp":   value iteration on the learned model, reward 1 at the goal, the intrinsic
//              reward dropped, optionally a cost on the learned chance of ending off the
//              plan (planning::MdpPlannerOptions::off_plan_cost, the risk-averse knob);
//              closed loop: the policy is asked again in whatever state each action ends in.
//   - "graph": fewest actions on the graph of intended goals (the same states, nothing
//              learned); closed loop like mdp.
//   - "prm":   OMPL's PRM over the agent's learned joints (the joints' ranges of the model
//              file, degrees), checked with the reactive layer's geometry, joint ranges and
//              linear rules (plan_validity.h), built once per world and reused. Its path is
//              planned from the arm's measured configuration and its waypoints are sent as
//              successive attractors; when a step ends off the plan it plans again from
//              where the arm is (the time counts).
// A trial moves the arm to a start state (an action to its sample, a few times if needed; a
// start that cannot be reached is redrawn), plans, and executes until the arm's state is the
// goal or the step limit (3 x the graph distance + 10 actions) passes. Every trial starts
// from the same moment (the robot at rest, checkpointed once), with its chance (encoder
// noise, moving bodies, the disturbing part's wandering) drawn afresh from (seed, trial):
// trial t is the same trial for every planner (common random numbers).
//
// Fair goals, for every planner alike: a goal whose sample PRM's validity check refuses is
// replaced by the nearest valid configuration in its Voronoi region
// (nearest_valid_in_region); the discrete planners' actions into the goal state aim there
// too. A goal whose region has no valid configuration is skipped by every planner.
//
// Off plan, for every planner alike: a step whose end state is not the state it aimed at
// (the intended goal of a discrete action; the state of a PRM waypoint). A first-attempt
// success reaches the goal with no step off the plan.
//
// Scenarios: "static" (the run's own world, every obstacle still), "wandering-PART" (the
// world's disturbance agent, the table experiment's torso, moves between random
// neighbouring states of its lattice during execution, as it does while the arms explore)
// and "moving-obstacles" (the scene's moving bodies move as they did while exploring).
//
// What this header offers: run_plan_trials (one planner, typed options in, a typed
// PlanTrialResult out), draw_trial_pairs, run_planner_comparison (every planner on the same
// pairs, on one or more models, in every scenario that applies, with paired tests, files
// written), and to_json for the results: JSON only at the edges.
//
// Units: joint angles in degrees; robot time in seconds of simulated time; planning time in
// milliseconds of wall-clock time (PRM build time in seconds). Invalid options, missing or
// unusable model files throw std::invalid_argument or std::runtime_error with a one-line
// message.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "agent/transition_model.h"
#include "evaluation/paired_tests.h"
#include "cli/figure_scripts.h"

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
  // neighbouring states of its state space; empty: none.
  std::string disturb_part;
  // Whether the scene's moving bodies move during the trials; false holds them where the
  // scene's model file puts them (the moving box: its first place).
  bool obstacles_move = true;
  // mdp only: the risk-averse knob, planning::MdpPlannerOptions::off_plan_cost.
  double off_plan_cost = 0.0;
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
  int pair = 0;                 // index of its start/goal pair
  int start = 0;                // the start state, after any redraw
  int goal = 0;                 // the goal state
  bool reached = false;         // the arm's state was the goal when execution stopped
  bool first_attempt = false;   // reached with no step off the plan
  int steps = 0;                // actions executed
  int off_plan_steps = 0;       // steps that ended elsewhere than the state they aimed at
  int replans = 0;              // prm: queries after the first
  int contacts = 0;             // steps during which one of the world's events happened
  int timeouts = 0;             // steps that timed out
  bool goal_projected = false;  // the goal's sample was invalid (fair goals)
  int graph_steps = 0;          // fewest actions on the graph of intended goals, start to goal
  double robot_seconds = 0;     // simulated time of execution, s
  double plan_wall_ms = 0;      // wall time of every planning query of the trial, ms
  std::string cause;            // why it did not reach (TrialFailure::cause); empty if it did
};

// A trial that did not reach its goal (JSON: an entry of "failed_trials").
struct TrialFailure {
  int trial = 0;        // index of the trial in runs
  int start = 0;        // state index
  int goal = 0;         // state index
  int final_state = 0;  // where the arm ended
  int steps = 0;        // actions executed
  // "step limit" (execution: arrived nowhere within the limit), "no action from here"
  // (planning: the model knows no way from where the arm is), "prm: <query status>"
  // (planning: the first query or a replanning one found no path).
  std::string cause;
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
  double off_plan_cost = 0.0;       // mdp's knob (JSON only for mdp)
  std::string agent;
  std::string model;         // the model file's path
  std::string scene;         // the scene's name: "alone", "table", "moving-box", ...
  std::string scenario;      // "static", "wandering-PART" or "moving-obstacles"
  std::string disturb_part;  // JSON "disturb": the part's name, or "none" when empty
  std::uint64_t seed = 0;
  int trials = 0;                 // trials run (runs.size())
  int reached = 0;                // trials that reached their goal
  double reach_rate = 0;          // reached / trials
  int first_attempt_success = 0;  // trials reached with no step off the plan
  double first_attempt_rate = 0;  // first_attempt_success / trials
  // Off-plan steps over all steps of all trials (JSON null when no step was taken).
  std::optional<double> off_plan_step_share;
  // Means over the trials that reached (JSON null when none did): actions, and simulated
  // seconds of execution; and the quartiles of the latter (JSON "robot_seconds_quartiles").
  std::optional<double> mean_steps;
  std::optional<double> mean_robot_seconds;
  std::optional<std::array<double, 3>> robot_seconds_quartiles;
  int contacts = 0;             // steps with an event of the world (near the table, the box)
  int trials_with_contact = 0;  // trials with at least one
  int timeouts = 0;             // steps that timed out
  int replans = 0;              // prm's queries after each trial's first
  int goals_projected = 0;      // trials whose goal sample was invalid (fair goals)
  int goals_skipped = 0;        // pairs skipped: no valid configuration in the goal's region
  // Trials that did not reach, by cause (TrialFailure::cause); they add up to
  // trials - reached.
  std::map<std::string, int> failures;
  // Mean wall time of one planning query, ms, over `queries` queries (prm's replanning
  // included). Robot time does not include it: the robot waits while a planner plans.
  double plan_wall_ms = 0;
  int queries = 0;
  // prm only: validity checks per query, mean over the queries.
  std::optional<double> query_validity_checks;
  // With a disturbing part only: its actions started (JSON "torso_moves").
  std::optional<int> disturb_moves;
  int start_redraws = 0;  // starts replaced because the arm could not reach them
  std::vector<TrialFailure> failed_trials;
  std::vector<TrialRun> runs;
  std::optional<PrmBuildStats> build;  // prm only
};

// The JSON object `curious plan` prints: the fields above by their names (bracketed ones
// only when set): agent, [build], contacts, disturb, failed_trials, failures (cause ->
// count), first_attempt_rate, first_attempt_success, goals_projected, goals_skipped,
// mean_robot_seconds, mean_steps, model, [off_plan_cost], off_plan_step_share,
// plan_wall_ms, planner, queries, [query_validity_checks], reach_rate, reached, replans,
// robot_seconds_quartiles, runs, scenario, scene, seed, start_redraws, timeouts,
// [torso_moves], trials, trials_with_contact. Runs hold TrialRun's fields; failed_trials
// TrialFailure's; build PrmBuildStats's.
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
  // Run directories, one model each (the same agent in each). Model i (from 0) has its own
  // pairs and world from seed + i, so the models are replicates; the paired tests pool
  // the pairs of all of them.
  std::vector<std::string> run_dirs;
  std::string agent;  // empty: the first run's first agent
  int trials = 50;    // pairs per model
  std::uint64_t seed = 1;
  // mdp with these off-plan costs besides 0, for the trade-off figure (each in [0, 100]).
  std::vector<double> off_plan_costs;
  PrmTrialOptions prm;
  std::string robots_dir;
  std::string reactive_config_path;
  // The interpreter for the source tree's scripts/plot_planners.py (it needs matplotlib);
  // empty: no figure.
  std::string python = experiments::kFigurePython;  // "" skips the figure
};

// One model's share of a comparison.
struct ModelComparison {
  std::string run_dir;
  std::string model;                  // the model file's path
  std::uint64_t seed = 0;             // of its pairs and its trials' world
  std::vector<TrialPair> pairs;       // JSON: [[start, goal], ...]
  std::vector<PlanTrialResult> runs;  // every planner in every scenario that applies
};

// Planners on one scenario's pooled pairs, and on each model, side by side.
struct PlannerSummary {
  Planner planner = Planner::kMdp;
  double off_plan_cost = 0.0;
  std::string scenario;
  PlanTrialResult pooled;      // every model's trials as one result (its runs in model order)
  std::vector<int> run_model;  // the model (index into models) of each of pooled.runs
  // Per model, in ComparisonOptions::run_dirs' order (JSON "per_model").
  std::vector<double> reach_rate, first_attempt_rate;
  std::vector<std::optional<double>> off_plan_step_share, mean_robot_seconds;
};

// Two planners on the same pairs of one scenario: McNemar on first-attempt success over
// every pair, Wilcoxon on robot time over the pairs both reached. A trial counts as paired
// when both planners ran it on the same model, pair and start; a start redrawn for one
// planner and not the other (the arm could not get there) leaves the pair out.
struct PairedComparison {
  std::string scenario;
  Planner first = Planner::kMdp, second = Planner::kGraph;
  double first_cost = 0.0;  // the first's off-plan cost, when it is mdp (JSON: first_off_plan_cost)
  int pairs = 0;
  int unpaired = 0;  // trials left out: their starts differ
  int both_reached = 0;
  McNemarResult first_attempt;
  WilcoxonResult robot_seconds;  // differences first - second, s
};

struct PlannerComparison {
  std::string agent;
  int trials = 0;  // pairs per model
  std::uint64_t seed = 0;
  std::vector<ModelComparison> models;
  std::vector<PlannerSummary> summaries;  // JSON "runs": one per planner (and cost), scenario
  std::vector<PairedComparison> tests;
  // Scenarios that did not apply, each with why (printed by the CLI).
  std::vector<std::string> skipped;
};

// What planners.json holds: agent, models ([{run_dir, model, seed, pairs, runs}]), runs (one per
// planner and scenario, pooled over the models: to_json of the pooled result, with
// per_model), seed, skipped, tests, trials.
nlohmann::json to_json(const PlannerComparison& comparison);

// Runs mdp, graph and prm (and mdp at each extra off-plan cost) on the same start/goal pairs
// of each model, in each scenario that applies to the runs' world, and writes
// out_dir/planners.json (to_json of the result), out_dir/planners.md (the tables) and, with
// a python, out_dir/planners.png and out_dir/planner_tradeoff.png
// (scripts/plot_planners.py). Creates out_dir if its parent exists.
PlannerComparison run_planner_comparison(const ComparisonOptions& options,
                                         const std::string& out_dir);

}  // namespace curious::evaluation
