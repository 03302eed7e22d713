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
//   - "rrt-connect": OMPL's RRTConnect (MoveIt's default) over the same joints, with the
//              same validity check, the same world as measured at each query (and the
//              roadmap's inside the goal's region, plan_validity.h) and the same execution
//              as prm's (the two share one seam, planning/geometric_planner.h); it builds
//              nothing ahead: every query grows its own trees, in at most
//              RrtTrialOptions::time_limit_s. prm and rrt-connect are told the scene's true
//              geometry: they know what the learner had to find out by acting.
//   - "direct": the direct move, the first thing a user would try and the baseline every
//              plan must beat: one action whose attractor is the goal's configuration, the
//              reactive layer alone keeping the arm safe. It uses no model. It fails as the
//              action ended: "blocked" (at rest, pushed back short of the goal), "timeout",
//              or "settled elsewhere" (at rest in another state).
//
// What the planners believe (Belief): "observed", the outcome frequencies of real tries
// only (agent::tried_model), so that a state-action tried once and successfully is
// certain rather than 40 % off plan, and state-actions never tried are left out of every
// plan (mdp and graph alike); or "explorer", the explorer's own estimate, Algorithm 2's
// two optimistic start-up observations included, every state-action an edge. prm,
// rrt-connect and direct use no model, whatever the belief.
// Query distance: the fewest actions from start to goal on the graph of the intended goals
// of the state-actions the exploration tried (QueryDistances), whatever the belief. With a
// minimum distance, pairs are drawn among visited states at least that far apart.
//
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
// (the intended goal of a discrete action; the state of a PRM or RRTConnect waypoint). A
// first-attempt success reaches the goal with no step off the plan. mdp and graph set an off-plan
// step's state-action aside for the rest of the trial and plan again without it (from where the arm
// rests it fails again: docs/design-notes.md, "Why the plans did not go round"); with no way left,
// the trial ends "no action from here".
//
// Reached, at two levels: the goal state (the arm's state is the goal when execution
// stops), and within tolerance (the learned joints end within tolerance_deg, Euclidean, of
// the goal's configuration: its sample or its fair goal). A lattice's regions are large, so
// the first alone is lenient.
//
// Scenarios: "static" (the run's own world, every obstacle still), "wandering-AGENT" (a
// disturbing agent of the world moves its part between random neighbouring states of its
// state space during execution, as it does while the planned agent explores) and
// "moving-obstacles" (the scene's moving bodies move as they did while exploring).
//
// What this header offers: run_plan_trials (one planner, typed options in, a typed
// PlanTrialResult out) and draw_trial_pairs. The robot driver is trial_bench.h; sums and
// paired tests plan_statistics.h; every planner on the same pairs planner_comparison.h; the
// JSON and Markdown plan_report.h.
//
// Units: joint angles in degrees; robot time in seconds of simulated time; planning time in
// milliseconds of wall-clock time (PRM build time in seconds). Invalid options, missing or
// unusable model files throw std::invalid_argument or std::runtime_error with a one-line
// message that names the option (PlanTrialOptions' field), not a command-line flag.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "agent/transition_model.h"
#include "planning/planner.h"
#include "planning/prm_planner.h"
#include "run_store/run_database.h"

namespace curious::evaluation {

enum class Planner {
  kMdp,         // "mdp": value iteration on the learned model, closed loop
  kGraph,       // "graph": fewest actions on the graph of intended goals, closed loop
  kPrm,         // "prm": OMPL's PRM on the learned joints, open loop
  kDirect,      // "direct": one action to the goal's configuration, no model
  kRrtConnect,  // "rrt-connect": OMPL's RRTConnect on the learned joints, open loop
};

// "mdp", "graph", "prm", "direct", "rrt-connect".
const char* planner_name(Planner planner);
// The inverse of planner_name. Throws std::invalid_argument
// "unknown planner 'x' (known: direct, mdp, graph, prm, rrt-connect)".
Planner parse_planner(const std::string& name);
// Every planner, in the order a comparison runs them: direct, mdp, graph, prm, rrt-connect.
std::vector<Planner> all_planners();
// prm and rrt-connect: OMPL's planners over joint angles, told the scene's geometry.
bool is_geometric(Planner planner);

enum class Belief {
  kObserved,  // "observed": outcome frequencies of real tries; untried state-actions left out
  kExplorer,  // "explorer": the explorer's estimate, with Algorithm 2's start-up observations
};

// "observed", "explorer".
const char* belief_name(Belief belief);
// The inverse of belief_name. Throws std::invalid_argument
// "unknown belief 'x' (known: observed, explorer)".
Belief parse_belief(const std::string& name);

// The query distance of every start/goal pair of a model (see the top of this file): the
// fewest actions on the graph of the intended goals of its tried state-actions. Keeps a
// reference to the model, which must outlive it; answers each goal's distances once.
class QueryDistances {
 public:
  explicit QueryDistances(const agent::TransitionModel& model);
  // std::nullopt when no path of tried state-actions leads from start to goal; 0 when they
  // are one state. Out-of-range states throw std::invalid_argument.
  std::optional<int> operator()(int start, int goal);

 private:
  const agent::TransitionModel& model_;
  planning::GraphPlanner graph_;
  std::map<int, std::vector<int>> steps_;  // per goal asked, GraphPlanner::steps_to_goal
};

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

// Options of RRTConnect that are the experiment's to choose (planning::RrtConnectOptions;
// its edge checking step and its seed are the PRM's resolution_deg and the trials' seed).
struct RrtTrialOptions {
  // Wall time one query may take, s, before it fails as "rrt-connect: no path in T s".
  double time_limit_s = 5.0;
  // The longest edge its trees grow by, degrees; 0: OMPL's (a fifth of the box's diagonal).
  double range_deg = 0.0;
};

struct PlanTrialOptions {
  std::string run_dir;  // a run directory: model_<agent>.json or model.json in it
  std::string agent;    // empty: the run's first agent
  // "random" (drawn among the states the exploration visited) or a state index.
  std::string goal = "random";
  int trials = 10;
  std::uint64_t seed = 1;
  Planner planner = Planner::kMdp;
  // What mdp and graph believe of the model's outcomes (see the top of this file).
  Belief belief = Belief::kObserved;
  // Pairs are drawn among visited states at least this many actions apart (query
  // distance); 0: any two visited states. >= 0.
  int min_distance = 0;
  // Degrees from the goal's configuration within which a trial also counts as reached
  // within tolerance. > 0.
  double tolerance_deg = 5.0;
  // The world the plans are tried in: empty is the run's own (its spec.yaml); otherwise
  // the shipped experiment of the run's robot whose scene this is (run_model.h's
  // shipped_world). Empty with a disturbing agent the run's own experiment lacks: the
  // shipped experiment of the run's robot that has both agents, if one does.
  std::string scene;
  // The agent of that world whose part moves on its own during execution, between random
  // neighbouring states of its state space; empty: none. Not the planned agent.
  std::string disturb_part;
  // Whether the scene's moving bodies move during the trials; false holds them where the
  // scene's model file puts them (the moving box: its first place).
  bool obstacles_move = true;
  // mdp only: the risk-averse knob, planning::MdpPlannerOptions::off_plan_cost.
  double off_plan_cost = 0.0;
  // Start/goal pairs to use instead of drawing them from the seed (trials is then their
  // number); for comparing planners on the same pairs. min_distance then limits only the
  // starts redrawn.
  std::vector<TrialPair> pairs;
  // Attempts to reach a start state before it is redrawn, and redraws per trial allowed.
  int start_attempts = 3;
  int start_redraws = 20;
  PrmTrialOptions prm;
  RrtTrialOptions rrt;
  std::string robots_dir;            // robot descriptions; empty: spec::default_robots_dir()
  std::string reactive_config_path;  // optional JSON overriding the world's reactive parameters
  // The pairs (indices, from 0) whose trials are recorded as motion (TrialRun::trajectory),
  // every joint at record_rate_hz of robot time: to watch a trial (render --video). Each
  // index < trials, none twice.
  std::vector<int> record_trials;
  double record_rate_hz = 10.0;  // > 0
};

// One action of a trial (JSON: an entry of a run's "path"), so that a failing trial can be
// read step by step: where it aimed, where it came to rest and how.
struct TrialStep {
  int aimed = 0;            // the state the step aimed at (the goal for the direct move)
  int state = 0;            // the state it ended in
  std::string end;          // reactive::action_end_name: "settled", "blocked", "timeout"
  std::vector<double> deg;  // the learned joints where it ended, degrees, the model's order
};

// One trial as it ran (JSON: an entry of "runs").
struct TrialRun {
  int pair = 0;                 // index of its start/goal pair
  int start = 0;                // the start state, after any redraw
  int goal = 0;                 // the goal state
  std::optional<int> distance;  // query distance of start to goal; JSON null: no path
  bool reached = false;         // the arm's state was the goal when execution stopped
  // The learned joints ended within tolerance_deg of the goal's configuration.
  bool reached_within_tolerance = false;
  double final_distance_deg = 0;      // from the goal's configuration where execution stopped
  bool first_attempt = false;         // reached with no step off the plan
  int steps = 0;                      // actions executed
  int off_plan_steps = 0;             // steps that ended elsewhere than the state they aimed at
  int replans = 0;                    // prm, rrt-connect: queries after the first
  int queries = 0;                    // planning queries made (0 for direct)
  std::uint64_t validity_checks = 0;  // prm, rrt-connect: the queries' validity checks
  int start_redraws = 0;              // starts replaced before this one was reached
  int contacts = 0;                   // steps during which one of the world's events happened
  int timeouts = 0;                   // steps that timed out
  // mdp and graph: state-actions set aside after their step ended off plan, each then left
  // out of the trial's later plans (planning::execute_trial_plan).
  int set_aside = 0;
  bool goal_projected = false;  // the goal's sample was invalid (fair goals)
  int graph_steps = 0;          // fewest actions on the graph of intended goals, start to goal
  double robot_seconds = 0;     // simulated time of execution, s
  double plan_wall_ms = 0;      // wall time of every planning query of the trial, ms
  std::string cause;            // why it did not reach (TrialFailure::cause); empty if it did
  std::vector<TrialStep> path;  // every action executed, in order (steps of them)
  // Only for the pairs of PlanTrialOptions::record_trials (not in its JSON): every joint of
  // the robot (PlanTrialResult::joint_names' order, degrees) from the moment the start was
  // reached to the trial's end, robot time as the world's clock reads it.
  std::vector<experiments::PoseRow> trajectory;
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
  // (planning: the first query or a replanning one found no path), "rrt-connect: no path
  // in T s" (its query ran out of time) or "rrt-connect: <query status>"; direct: "blocked",
  // "timeout" or "settled elsewhere" (how its one action ended).
  std::string cause;
};

// What run_plan_trials measured. JSON keys (to_json) are the field names unless noted.
struct PlanTrialResult {
  Planner planner = Planner::kMdp;    // JSON: planner_name
  double off_plan_cost = 0.0;         // mdp's knob (JSON only for mdp)
  Belief belief = Belief::kObserved;  // JSON: belief_name
  double tolerance_deg = 0;
  int min_distance = 0;
  // A distance bin (an entry of another result's by_distance) is of the trials whose query
  // distance is `distance` (JSON "distance", only in a bin; null: no path).
  bool distance_bin = false;
  std::optional<int> distance;
  std::string agent;
  std::string model;         // the model file's path
  std::string scene;         // the world's scene, by its name in the spec
  std::string scenario;      // "static", "wandering-AGENT" or "moving-obstacles"
  std::string disturb_part;  // JSON "disturb": the part's name, or "none" when empty
  std::uint64_t seed = 0;
  int trials = 0;                    // trials run (runs.size())
  int reached = 0;                   // trials that reached their goal state
  double reach_rate = 0;             // reached / trials
  int reached_within_tolerance = 0;  // trials that ended within tolerance_deg of its goal
  double within_tolerance_rate = 0;  // reached_within_tolerance / trials
  int first_attempt_success = 0;     // trials reached with no step off the plan
  double first_attempt_rate = 0;     // first_attempt_success / trials
  // Off-plan steps over all steps of all trials (JSON null when no step was taken).
  std::optional<double> off_plan_step_share;
  // Means over the trials that reached (JSON null when none did): actions, and simulated
  // seconds of execution; and the quartiles of the latter (JSON "robot_seconds_quartiles").
  std::optional<double> mean_steps;
  std::optional<double> mean_robot_seconds;
  std::optional<std::array<double, 3>> robot_seconds_quartiles;
  int contacts = 0;             // steps with one of the world's events of the planned agent
  int trials_with_contact = 0;  // trials with at least one
  int timeouts = 0;             // steps that timed out
  int replans = 0;              // prm's, rrt-connect's queries after each trial's first
  int goals_projected = 0;      // trials whose goal sample was invalid (fair goals)
  int goals_skipped = 0;        // pairs skipped: no valid configuration in the goal's region
  // Trials that did not reach, by cause (TrialFailure::cause); they add up to
  // trials - reached.
  std::map<std::string, int> failures;
  // Mean wall time of one planning query, ms, over `queries` queries (prm's replanning
  // included). Robot time does not include it: the robot waits while a planner plans.
  double plan_wall_ms = 0;
  int queries = 0;
  // prm and rrt-connect only: validity checks per query, mean over the queries.
  std::optional<double> query_validity_checks;
  // With a disturbing part only: its actions started.
  std::optional<int> disturb_moves;
  int start_redraws = 0;  // starts replaced because the arm could not reach them
  std::vector<TrialFailure> failed_trials;
  std::vector<TrialRun> runs;
  // Every joint of the robot, in its order: the columns of the runs' trajectories (not in
  // the JSON).
  std::vector<std::string> joint_names;
  // The query distance of each pair skipped (goals_skipped), for the bins' counts.
  std::vector<std::optional<int>> skipped_distances;
  // The same measures per query distance (JSON "by_distance", each without runs and
  // failed_trials): one result per distance its trials have, in increasing distance, no
  // path last; its failures add up to its trials less its reached. Empty in a bin.
  std::vector<PlanTrialResult> by_distance;
  // prm only: the roadmap's cost, once per run before any query (JSON "build", its
  // wall_time_s as "wall_s").
  std::optional<planning::PrmBuildCost> build;
};

// Refuses options that contradict each other or are out of range (trials, the off-plan
// cost, min_distance, tolerance_deg, the start's attempts and redraws) with std::invalid_argument
// naming the option. run_plan_trials calls it first; what needs the run (the agent, the world's
// agents and moving bodies, the goal's state) it checks once it has read the run.
void check_options(const PlanTrialOptions& options);

// Runs the trials. Prints nothing.
PlanTrialResult run_plan_trials(const PlanTrialOptions& options);

// The start/goal pairs of `trials` trials from `seed`: goals uniformly among the states with
// visits > 0 (or `goal` itself when given), starts uniformly among visited states other
// than the goal. With min_distance > 0, goals only among the visited states that some
// visited start is at least min_distance from (query distance, a path needed), and starts
// among those. The same arguments give the same pairs (none for trials < 1). Throws
// std::invalid_argument when fewer than two states were visited (or none besides a given
// goal), and when no visited pair is min_distance apart (naming the farthest there is).
std::vector<TrialPair> draw_trial_pairs(const agent::TransitionModel& model,
                                        std::optional<int> goal, int trials, std::uint64_t seed,
                                        int min_distance = 0);

}  // namespace curious::evaluation
