#include "evaluation/plan_trials.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <span>
#include <sstream>
#include <stdexcept>

#include "agent/model_io.h"
#include "agent/tried_outcomes.h"
#include "common/seed_streams.h"
#include "evaluation/plan_statistics.h"
#include "evaluation/plan_validity.h"
#include "evaluation/run_model.h"
#include "evaluation/trial_bench.h"
#include "exploration/part_agent.h"
#include "exploration/world.h"
#include "planning/planner.h"
#include "planning/prm_planner.h"
#include "planning/rrt_connect_planner.h"
#include "spec/experiment_spec.h"

namespace curious::evaluation {

// The experiments layer's rig and agents, by their names there.
using experiments::AgentSpec;
using experiments::PartAgent;
using experiments::Rig;

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The learned joints the model's metadata names, after checking they are this robot's and
// this part's joints with the same ranges: a model of another agent or robot is refused.
std::vector<std::string> checked_joints(const agent::LoadedModel& loaded, const std::string& path,
                                        const std::string& agent, const std::string& part_name,
                                        const reactive::ReactiveController& controller) {
  if (loaded.agent != agent) {
    throw std::runtime_error(path + ": a model of agent '" + loaded.agent + "', not '" + agent +
                             "'");
  }
  const nlohmann::json& joints = loaded.metadata.is_object() && loaded.metadata.contains("joints")
                                     ? loaded.metadata["joints"]
                                     : nlohmann::json();
  if (!joints.is_array() || static_cast<int>(joints.size()) != loaded.space().dims()) {
    throw std::runtime_error(path + ": metadata \"joints\" must list the model's " +
                             std::to_string(loaded.space().dims()) + " learned joints");
  }
  const int part = controller.part_index(part_name);
  const auto& part_joints = controller.part_joints(part);
  const auto& specs = controller.robot().joints();
  std::vector<std::string> names;
  for (const auto& joint : joints) {
    if (!joint.is_object() || !joint.contains("name") || !joint["name"].is_string() ||
        !joint.contains("lower_deg") || !joint["lower_deg"].is_number() ||
        !joint.contains("upper_deg") || !joint["upper_deg"].is_number()) {
      throw std::runtime_error(path +
                               ": metadata \"joints\" entries need name, lower_deg and upper_deg");
    }
    const std::string name = joint["name"];
    int index = -1;
    for (size_t j = 0; j < specs.size(); ++j) {
      if (specs[j].name == name) index = static_cast<int>(j);
    }
    if (index < 0) {
      throw std::runtime_error(path + ": joint '" + name + "' is not a joint of this robot");
    }
    if (std::find(part_joints.begin(), part_joints.end(), index) == part_joints.end()) {
      throw std::runtime_error(path + ": joint '" + name + "' is not a joint of part '" + agent +
                               "'");
    }
    const double lower = joint["lower_deg"], upper = joint["upper_deg"];
    // The file holds ranges converted back from MuJoCo's radians: equal to a rounding error.
    if (std::abs(lower - specs[index].lower_deg) > 1e-3 ||
        std::abs(upper - specs[index].upper_deg) > 1e-3) {
      std::ostringstream message;
      message << path << ": joint '" << name << "' has range [" << lower << ", " << upper
              << "] degrees in the model but [" << specs[index].lower_deg << ", "
              << specs[index].upper_deg << "] on this robot";
      throw std::runtime_error(message.str());
    }
    names.push_back(name);
  }
  return names;
}

std::vector<int> visited_states(const agent::TransitionModel& model) {
  std::vector<int> states;
  for (int s = 0; s < model.space().num_states(); ++s) {
    if (model.visits(s) > 0) states.push_back(s);
  }
  return states;
}

int draw_other(const std::vector<int>& states, int excluded, std::mt19937_64& rng) {
  std::vector<int> candidates;
  for (int s : states) {
    if (s != excluded) candidates.push_back(s);
  }
  if (candidates.empty()) throw std::runtime_error("no start state to draw besides the goal");
  return candidates[std::uniform_int_distribution<size_t>(0, candidates.size() - 1)(rng)];
}

// Per state-action (dense index), whether the exploration tried it.
std::vector<bool> tried_flags(const agent::TransitionModel& model) {
  const std::span<const int> tries = model.tries();
  std::vector<bool> tried(tries.size());
  for (size_t sa = 0; sa < tries.size(); ++sa) tried[sa] = tries[sa] > 0;
  return tried;
}

// The visited starts at least min_distance from `goal` (query distance); with
// min_distance 0, every visited state (draw_other leaves the goal out).
std::vector<int> far_starts(const std::vector<int>& visited, int goal, int min_distance,
                            QueryDistances& distances) {
  if (min_distance == 0) return visited;
  std::vector<int> starts;
  for (int s : visited) {
    const std::optional<int> d = distances(s, goal);
    if (s != goal && d && *d >= min_distance) starts.push_back(s);
  }
  return starts;
}

// draw_trial_pairs with a minimum distance: each goal its far starts, the goals without any
// left out.
std::vector<TrialPair> draw_far_pairs(const agent::TransitionModel& model,
                                      const std::vector<int>& visited, std::optional<int> goal,
                                      int trials, int min_distance, std::mt19937_64& rng) {
  QueryDistances distances(model);
  std::vector<int> goals;
  std::map<int, std::vector<int>> starts;
  int farthest = 0;
  for (int g : goal ? std::vector<int>{*goal} : visited) {
    for (int s : visited) {
      const std::optional<int> d = distances(s, g);
      if (s != g && d) farthest = std::max(farthest, *d);
    }
    std::vector<int> far = far_starts(visited, g, min_distance, distances);
    if (far.empty()) continue;
    goals.push_back(g);
    starts[g] = std::move(far);
  }
  if (goals.empty()) {
    throw std::invalid_argument(
        "min_distance " + std::to_string(min_distance) +
        ": no visited start is that many actions " +
        (goal ? "from goal " + std::to_string(*goal) : std::string("from a visited goal")) +
        " (the farthest is " + std::to_string(farthest) + ")");
  }
  std::vector<TrialPair> pairs;
  for (int t = 0; t < trials; ++t) {
    TrialPair pair;
    pair.goal = goals[std::uniform_int_distribution<size_t>(0, goals.size() - 1)(rng)];
    const std::vector<int>& far = starts.at(pair.goal);
    pair.start = far[std::uniform_int_distribution<size_t>(0, far.size() - 1)(rng)];
    pairs.push_back(pair);
  }
  return pairs;
}

std::optional<int> parse_goal(const std::string& goal, int num_states) {
  if (goal == "random") return std::nullopt;
  size_t used = 0;
  long value = -1;
  try {
    value = std::stol(goal, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (goal.empty() || used != goal.size()) {
    throw std::invalid_argument("goal must be a state index or 'random', not '" + goal + "'");
  }
  if (value < 0 || value >= num_states) {
    throw std::invalid_argument("goal: state " + goal + " does not exist (the model has " +
                                std::to_string(num_states) + " states, 0 to " +
                                std::to_string(num_states - 1) + ")");
  }
  return static_cast<int>(value);
}

}  // namespace

QueryDistances::QueryDistances(const agent::TransitionModel& model)
    : model_(model), graph_(model.space(), tried_flags(model)) {}

std::optional<int> QueryDistances::operator()(int start, int goal) {
  const int m = model_.space().num_states();
  if (start < 0 || start >= m || goal < 0 || goal >= m) {
    throw std::invalid_argument("query distance: state " +
                                std::to_string(start < 0 || start >= m ? start : goal) +
                                " is not a state of the model (" + std::to_string(m) + " states)");
  }
  auto found = steps_.find(goal);
  if (found == steps_.end()) {
    graph_.plan(goal);
    const std::span<const int> steps = graph_.steps_to_goal();
    found = steps_.emplace(goal, std::vector<int>(steps.begin(), steps.end())).first;
  }
  const int steps = found->second[start];
  if (steps < 0) return std::nullopt;
  return steps;
}

std::vector<TrialPair> draw_trial_pairs(const agent::TransitionModel& model,
                                        std::optional<int> goal, int trials, std::uint64_t seed,
                                        int min_distance) {
  const int m = model.space().num_states();
  if (goal && (*goal < 0 || *goal >= m)) {
    throw std::invalid_argument("goal state " + std::to_string(*goal) + " does not exist");
  }
  const std::vector<int> visited = visited_states(model);
  const auto others =
      std::count_if(visited.begin(), visited.end(), [&](int s) { return !goal || s != *goal; });
  if (visited.size() < 2 || others < 1) {
    throw std::invalid_argument("the model's exploration visited " +
                                std::to_string(visited.size()) +
                                " states: too few to draw a start and a different goal");
  }
  if (min_distance < 0) throw std::invalid_argument("min_distance must be >= 0");
  std::mt19937_64 rng(common::legacy::plan_trial_pairs(seed));
  std::vector<TrialPair> pairs;
  if (min_distance > 0) return draw_far_pairs(model, visited, goal, trials, min_distance, rng);
  for (int t = 0; t < trials; ++t) {
    TrialPair pair;
    pair.goal =
        goal ? *goal : visited[std::uniform_int_distribution<size_t>(0, visited.size() - 1)(rng)];
    pair.start = draw_other(visited, pair.goal, rng);
    pairs.push_back(pair);
  }
  return pairs;
}

const char* planner_name(Planner planner) {
  switch (planner) {
    case Planner::kMdp:
      return "mdp";
    case Planner::kGraph:
      return "graph";
    case Planner::kPrm:
      return "prm";
    case Planner::kDirect:
      return "direct";
    case Planner::kRrtConnect:
      return "rrt-connect";
  }
  return "?";
}

std::vector<Planner> all_planners() {
  return {Planner::kDirect, Planner::kMdp, Planner::kGraph, Planner::kPrm, Planner::kRrtConnect};
}

bool is_geometric(Planner planner) {
  return planner == Planner::kPrm || planner == Planner::kRrtConnect;
}

Planner parse_planner(const std::string& name) {
  std::string known;
  for (Planner planner : all_planners()) {
    if (name == planner_name(planner)) return planner;
    known += (known.empty() ? "" : ", ") + std::string(planner_name(planner));
  }
  throw std::invalid_argument("unknown planner '" + name + "' (known: " + known + ")");
}

const char* belief_name(Belief belief) {
  switch (belief) {
    case Belief::kObserved:
      return "observed";
    case Belief::kExplorer:
      return "explorer";
  }
  return "?";
}

Belief parse_belief(const std::string& name) {
  for (Belief belief : {Belief::kObserved, Belief::kExplorer}) {
    if (name == belief_name(belief)) return belief;
  }
  throw std::invalid_argument("unknown belief '" + name + "' (known: observed, explorer)");
}

// Stage 1 of run_plan_trials, the options alone: what a person can get wrong is refused
// before any file is read or anything slow starts.
void check_options(const PlanTrialOptions& options) {
  if (options.pairs.empty() && options.trials < 1) {
    throw std::invalid_argument("trials must be a whole number >= 1");
  }
  if (!(options.off_plan_cost >= 0.0 && options.off_plan_cost <= 100.0)) {
    throw std::invalid_argument("off_plan_cost must be in [0, 100]");
  }
  if (options.planner != Planner::kMdp && options.off_plan_cost != 0.0) {
    throw std::invalid_argument("off_plan_cost applies to the mdp planner only");
  }
  if (options.min_distance < 0) {
    throw std::invalid_argument("min_distance must be a whole number >= 0, not " +
                                std::to_string(options.min_distance));
  }
  if (!(options.tolerance_deg > 0.0) || !std::isfinite(options.tolerance_deg)) {
    throw std::invalid_argument("tolerance_deg must be a number > 0");
  }
  if (options.start_attempts < 1 || options.start_redraws < 0) {
    throw std::invalid_argument("start_attempts must be >= 1 and start_redraws >= 0");
  }
  if (!(options.rrt.time_limit_s > 0.0) || !std::isfinite(options.rrt.time_limit_s)) {
    throw std::invalid_argument("rrt.time_limit_s must be a number of seconds > 0");
  }
  if (!(options.rrt.range_deg >= 0.0) || !std::isfinite(options.rrt.range_deg)) {
    throw std::invalid_argument("rrt.range_deg must be a number of degrees >= 0");
  }
  const int pairs = options.pairs.empty() ? options.trials : static_cast<int>(options.pairs.size());
  std::set<int> recorded;
  for (int t : options.record_trials) {
    if (t < 0 || t >= pairs) {
      throw std::invalid_argument("record_trials: " + std::to_string(t) +
                                  " is not a pair's index (0.." + std::to_string(pairs - 1) + ")");
    }
    if (!recorded.insert(t).second) {
      throw std::invalid_argument("record_trials: " + std::to_string(t) + " given twice");
    }
  }
  if (!(options.record_rate_hz > 0.0) || !std::isfinite(options.record_rate_hz)) {
    throw std::invalid_argument("record_rate_hz must be a number of samples a second > 0");
  }
}

namespace {

// The later stages of run_plan_trials, in the order it runs them. Each is a stage because
// it ends at a point where everything before it is settled, and a trial's robot motion
// never depends on how the results are summed.

// What the run directory and the options settle before the robot exists: the agent, the
// model file, the world (with the robot's imperfection the model was learned with), the
// disturbing agent and the start/goal pairs.
struct TrialSetup {
  std::string agent;
  std::string part;  // the planned agent's body part, as its spec names it
  std::string path;  // the model file
  agent::LoadedModel loaded;
  experiments::WorldSpec world;
  std::optional<AgentSpec> disturber;
  std::vector<TrialPair> pairs;
  std::vector<experiments::EventSpec> events;  // the world's events of the planned agent
  // The observed belief's model (agent::tried_model), for mdp with Belief::kObserved.
  std::optional<agent::TransitionModel> observed;
};

bool has_agent(const spec::ExperimentSpec& spec, const std::string& name) {
  return std::any_of(spec.agents.begin(), spec.agents.end(),
                     [&](const AgentSpec& agent) { return agent.name == name; });
}

// The world of the trials (PlanTrialOptions::scene), read as the experiments read it.
spec::ExperimentSpec trial_world(const PlanTrialOptions& options,
                                 const spec::ExperimentSpec& run_spec, const std::string& agent) {
  const std::string& part = options.disturb_part;
  if (!options.scene.empty()) return shipped_world(options.scene, run_spec, options.robots_dir);
  if (part.empty() || has_agent(run_spec, part)) return run_spec;
  // A disturbing agent the run's own experiment lacks: a shipped world of this robot
  // that has both agents, preferring one that names it as its disturbance.
  std::optional<spec::ExperimentSpec> world =
      shipped_world_with_agents(run_spec, {agent, part}, part, options.robots_dir);
  if (!world) {
    throw std::invalid_argument("disturb_part '" + part + "': the world of '" + run_spec.name +
                                "' has no such agent, nor has any shipped experiment of robot '" +
                                run_spec.world.robot.name + "' agents '" + agent + "' and '" +
                                part + "'; name the world by its scene");
  }
  return *world;
}

// Stage 2, the model and what it says: read and checked before the (slow) rig is made.
TrialSetup resolve_setup(const PlanTrialOptions& options) {
  const spec::ExperimentSpec run_spec = read_run_spec(options.run_dir, options.robots_dir);
  const std::string agent = options.agent.empty() ? run_spec.agents.at(0).name : options.agent;
  if (options.disturb_part == agent) {
    throw std::invalid_argument("disturb_part '" + agent +
                                "' is the planned agent: plan for another");
  }
  const std::string path = find_model_file(options.run_dir, agent);
  TrialSetup setup{agent, "", path, load_model_file(path), {}, std::nullopt, {}, {}, std::nullopt};
  const agent::LoadedModel& loaded = setup.loaded;
  const agent::StateSpace& space = loaded.space();
  const std::optional<int> fixed_goal = parse_goal(options.goal, space.num_states());

  spec::ExperimentSpec world = trial_world(options, run_spec, agent);
  // The planned agent's part, from the world's spec of it, else the run's.
  const std::array<const spec::ExperimentSpec*, 2> sources = {&world, &run_spec};
  for (const spec::ExperimentSpec* source : sources) {
    for (const AgentSpec& candidate : source->agents) {
      if (setup.part.empty() && candidate.name == agent) setup.part = candidate.part;
    }
  }
  if (setup.part.empty()) {
    throw std::invalid_argument("agent '" + agent + "': neither the run's spec nor the world of '" +
                                world.name + "' has it");
  }
  if (!options.disturb_part.empty()) {
    for (const AgentSpec& candidate : world.agents) {
      if (candidate.name == options.disturb_part) {
        setup.disturber = candidate;
        // It wanders on the space it explored with, as the run began it: its growth belongs
        // to that run, and a space growing during the trials would not return to the
        // trials' start.
        setup.disturber->growth.reset();
      }
    }
    if (!setup.disturber) {
      std::string known;
      for (const AgentSpec& a : world.agents) known += (known.empty() ? "" : ", ") + a.name;
      throw std::invalid_argument("disturb_part '" + options.disturb_part + "': the world of '" +
                                  world.name + "' has no such agent (its agents: " + known + ")");
    }
  }
  if (!options.reactive_config_path.empty()) {
    world.world.reactive = reactive::load_reactive_config(
        options.reactive_config_path, world.world.reactive, world.world.robot.strict_constraints);
  }
  setup.world = world.world;
  if (!options.obstacles_move) {
    if (setup.world.scene.moving_bodies.empty()) {
      throw std::invalid_argument("obstacles_move is false, but the world of '" + world.name +
                                  "' has no moving bodies");
    }
    setup.world.scene.moving_bodies.clear();
  }
  for (const experiments::EventSpec& event : world.events) {
    if (event.agent == agent) setup.events.push_back(event);
  }

  setup.pairs = options.pairs.empty() ? draw_trial_pairs(loaded.model, fixed_goal, options.trials,
                                                         options.seed, options.min_distance)
                                      : options.pairs;
  for (const TrialPair& pair : setup.pairs) {
    if (pair.start < 0 || pair.start >= space.num_states() || pair.goal < 0 ||
        pair.goal >= space.num_states() || pair.start == pair.goal) {
      throw std::invalid_argument("start/goal pair (" + std::to_string(pair.start) + ", " +
                                  std::to_string(pair.goal) +
                                  ") names a state that does not exist or one state twice");
    }
  }

  // Plans are tried on the robot the model was learned on, imperfections included.
  setup.world.imperfection = model_imperfection(loaded, path);
  if (options.planner == Planner::kMdp && options.belief == Belief::kObserved) {
    setup.observed = agent::tried_model(loaded.model);
  }
  return setup;
}

// Stage 3, the bench: the robot the model was learned on, the model's joints checked
// against its arm, everything at rest. The first stage that moves the robot.
TrialBench make_bench(const PlanTrialOptions& options, const TrialSetup& setup) {
  Rig rig = experiments::make_rig(setup.world, options.seed);
  const std::vector<std::string> joints =
      checked_joints(setup.loaded, setup.path, setup.agent, setup.part, *rig.controller);
  return TrialBench(std::move(rig), setup.loaded.space(), setup.agent, setup.part, joints,
                    setup.disturber, setup.events, options.seed);
}

// The learned joints' ranges (degrees), in the model's order: the PRM's box and the map
// from a state's sample to degrees. checked_joints has checked the entries.
std::vector<planning::JointInterval> joint_bounds(const agent::LoadedModel& loaded) {
  std::vector<planning::JointInterval> bounds;
  for (const auto& joint : loaded.metadata["joints"]) {
    bounds.push_back({joint["lower_deg"].get<double>(), joint["upper_deg"].get<double>()});
  }
  return bounds;
}

// The planner under test (a discrete one, or a geometric one: the PRM or RRTConnect; the
// direct move needs none), and the validity check that the geometric planners and the fair
// goals use.
struct TrialPlanners {
  std::unique_ptr<planning::DiscretePlanner> discrete;
  std::unique_ptr<PartValidity> validity;
  std::unique_ptr<planning::GeometricPlanner> geometric;
  double query_time_limit_s = 0.0;  // the geometric planner's, per query
  std::optional<planning::PrmBuildCost> build;
};

// RRTConnect's seed, from the trials' seed: a stream of its own (OMPL refuses 0).
std::uint32_t rrt_seed(std::uint64_t seed) {
  return static_cast<std::uint32_t>(common::seed_stream(seed, "plan rrt-connect") % 0xFFFFFFFFull) +
         1;
}

// Stage 4, the planner: the PRM is built here, once, before any trial, with the other
// joints where the bench holds them and the moving bodies where they are; its build cost is
// part of the result.
TrialPlanners make_planners(const PlanTrialOptions& options, const TrialSetup& setup,
                            TrialBench& bench, const std::vector<planning::JointInterval>& bounds) {
  TrialPlanners planners;
  planners.validity = std::make_unique<PartValidity>(
      experiments::world_model(setup.world), bench.controller(), bench.planned().part(),
      bench.learned_robot_joints(), bench.held_configuration(), options.prm.clearance_m);
  planners.validity->set_moving_bodies(bench.controller().robot().moving_obstacles());
  const bool observed = options.belief == Belief::kObserved;
  if (options.planner == Planner::kMdp) {
    planning::MdpPlannerOptions mdp;
    mdp.off_plan_cost = options.off_plan_cost;
    planners.discrete = std::make_unique<planning::MdpPlanner>(
        observed ? *setup.observed : setup.loaded.model, mdp);
  } else if (options.planner == Planner::kGraph) {
    planners.discrete = std::make_unique<planning::GraphPlanner>(
        setup.loaded.space(), observed ? tried_flags(setup.loaded.model) : std::vector<bool>());
  } else if (options.planner == Planner::kPrm) {
    planning::PrmOptions prm_options;
    // OMPL's seed generator refuses 0.
    prm_options.seed = common::legacy::prm_seed(options.seed);
    prm_options.build_vertices = options.prm.vertices;
    prm_options.build_time_s = options.prm.build_cap_s;
    prm_options.resolution_deg = options.prm.resolution_deg;
    auto prm = std::make_unique<planning::PrmPlanner>(bounds, *planners.validity, prm_options);
    prm->build();
    planners.build = prm->build_cost();
    planners.geometric = std::move(prm);
    planners.query_time_limit_s = options.prm.query_time_limit_s;
  } else if (options.planner == Planner::kRrtConnect) {
    planning::RrtConnectOptions rrt_options;
    rrt_options.seed = rrt_seed(options.seed);
    rrt_options.resolution_deg = options.prm.resolution_deg;
    rrt_options.range_deg = options.rrt.range_deg;
    planners.geometric =
        std::make_unique<planning::RrtConnectPlanner>(bounds, *planners.validity, rrt_options);
    planners.query_time_limit_s = options.rrt.time_limit_s;
  }
  return planners;
}

// Stage 5, the start: the arm is moved to the trial's start state. A start the arm cannot
// get to is replaced from a stream of the trial's own, so runs of different planners on
// the same pairs replace it the same way. Returns the start reached; counts the redraws.
int reach_start(TrialBench& bench, const PlanTrialOptions& options, const std::vector<int>& visited,
                size_t t, const TrialPair& pair, QueryDistances& distances, int& redraws) {
  const int goal = pair.goal;
  int start = pair.start;
  std::mt19937_64 redraw_rng(common::legacy::plan_start_redraws(options.seed, t));
  for (int draw = 0;; ++draw) {
    int state = -1;
    for (int attempt = 0; attempt < options.start_attempts && state != start; ++attempt) {
      state = bench.act(bench.attractor_for(start), false).state;
    }
    if (state == start) return start;
    if (draw == options.start_redraws) {
      throw std::runtime_error("trial " + std::to_string(t) + ": no start state reached in " +
                               std::to_string(draw + 1) + " draws");
    }
    ++redraws;
    // Redrawn as far from the goal as the pairs were drawn; the candidates are found only
    // now, since most starts are reached at once.
    start =
        draw_other(far_starts(visited, goal, options.min_distance, distances), goal, redraw_rng);
  }
}

// One trial's execution, with what the result keeps only for failures.
struct TrialOutcome {
  TrialRun run;
  int final_state = 0;
  std::uint64_t query_checks = 0;  // the PRM queries' validity checks
  int queries = 0;                 // planning queries made
};

// The steps of one trial and what they did, for every planner alike.
struct StepCounter {
  TrialBench& bench;
  bool disturbed;
  TrialRun& run;
  reactive::ActionEnd last_end = reactive::ActionEnd::kSettled;
  // One action toward `attractor`, meant to end in `intended`; returns the state it ended in.
  int step(const std::vector<double>& attractor, int intended) {
    const BenchStep done = bench.act(attractor, disturbed);
    last_end = done.end;
    ++run.steps;
    run.off_plan_steps += done.state != intended ? 1 : 0;
    run.contacts += done.event ? 1 : 0;
    run.timeouts += done.end == reactive::ActionEnd::kTimedOut ? 1 : 0;
    run.path.push_back(
        {intended, done.state, reactive::action_end_name(done.end), bench.learned_deg()});
    return done.state;
  }
};

// The discrete planners: closed loop on states. Actions into the goal state aim at the
// goal's configuration (its sample, or the fair goal that replaces an invalid one). A step
// that ends off plan is set aside for the rest of the trial (planning::execute_trial_plan):
// the arm rests where that step left it, and from there it fails again.
void execute_discrete(const TrialPlanners& planners, const agent::StateSpace& space,
                      TrialBench& bench, StepCounter& counter, int start, int goal,
                      const std::vector<double>& goal_attractor, int limit, TrialOutcome& outcome) {
  const auto plan_start = Clock::now();
  planners.discrete->plan(goal);
  outcome.run.plan_wall_ms += ms_since(plan_start);
  outcome.queries = 1;
  const planning::Execution run = planning::execute_trial_plan(
      *planners.discrete, start,
      [&](int state, int action) {
        const int intended = space.goal(state, action);
        return counter.step(intended == goal ? goal_attractor : bench.attractor_for(intended),
                            intended);
      },
      limit);
  outcome.run.set_aside = static_cast<int>(run.set_aside.size());
  outcome.final_state = run.states.back();
  if (!run.reached_goal) {
    outcome.run.cause = outcome.run.steps >= limit ? "step limit" : "no action from here";
  }
}

// A geometric planner (the PRM, RRTConnect): a path from the arm's measured configuration
// to the goal's, its waypoints sent one by one; a step that ends off the plan starts a new
// query from where the arm is.
void execute_geometric(const TrialPlanners& planners, TrialBench& bench, StepCounter& counter,
                       int start, int goal, const std::vector<double>& goal_deg, int limit,
                       TrialOutcome& outcome) {
  const PartAgent& arm = bench.planned();
  int state = start;
  while (state != goal) {
    if (outcome.run.steps >= limit) {
      outcome.run.cause = "step limit";
      break;
    }
    // The check sees the world as the robot measures it now, not as it was when the roadmap
    // was built: the torso a resting hand has pushed back (up to 15 degrees against the
    // shelf) or that has wandered, the moving bodies where they are. Held in the build's
    // snapshot, a start the reactive layer rests in was refused as a hand inside the table.
    // Inside the goal's region the build's snapshot holds too: there the goal was chosen
    // valid, and as measured alone it was refused in 8 of 40 first queries on a shelf
    // model (plan_validity.h).
    planners.validity->set_measured(bench.held_configuration(),
                                    [&bench, &arm, goal](std::span<const double> q_deg) {
                                      return bench.state_of_part(arm.attractor_at(q_deg)) == goal;
                                    });
    planners.validity->set_moving_bodies(bench.controller().robot().moving_obstacles());
    const auto plan_start = Clock::now();
    const planning::PathQueryResult query =
        planners.geometric->plan(bench.learned_deg(), goal_deg, planners.query_time_limit_s);
    outcome.run.plan_wall_ms += ms_since(plan_start);
    outcome.query_checks += query.validity_checks;
    outcome.run.replans += outcome.queries > 0 ? 1 : 0;
    ++outcome.queries;
    if (!query.found()) {
      outcome.run.cause =
          std::string(planners.geometric->name()) + ": " + planners.geometric->failure(query);
      // A refused start is where the robot really rests: the check's reason says which of
      // its tests the reactive layer let the arm past ("range", "rule", "contact").
      // A refused goal is one the moving bodies have since covered: chosen valid in the
      // build's snapshot, it stays valid there while they stay put.
      const std::string why = query.status == planning::PathStatus::kInvalidStart
                                  ? planners.validity->why_invalid(bench.learned_deg())
                              : query.status == planning::PathStatus::kInvalidGoal
                                  ? planners.validity->why_invalid(goal_deg)
                                  : std::string();
      if (!why.empty()) outcome.run.cause += " (" + why + ")";
      break;
    }
    bool on_plan = true;
    for (size_t w = 1; w < query.waypoints_deg.size() && on_plan && state != goal; ++w) {
      if (outcome.run.steps >= limit) break;
      const std::vector<double> attractor = arm.attractor_at(query.waypoints_deg[w]);
      const int intended = bench.state_of_part(attractor);  // the waypoint's state
      state = counter.step(attractor, intended);
      on_plan = state == intended;
    }
    // A path that ended on plan ends in the goal's region, so the loop ends; one that went
    // off plan is planned again.
  }
  outcome.final_state = state;
}

// The direct move: one action to the goal's configuration, with no plan. Its failure is how
// that action ended.
void execute_direct(StepCounter& counter, int goal, const std::vector<double>& goal_attractor,
                    TrialOutcome& outcome) {
  outcome.final_state = counter.step(goal_attractor, goal);
  if (outcome.final_state == goal) return;
  switch (counter.last_end) {
    case reactive::ActionEnd::kBlocked:
      outcome.run.cause = "blocked";
      break;
    case reactive::ActionEnd::kTimedOut:
      outcome.run.cause = "timeout";
      break;
    case reactive::ActionEnd::kSettled:
      outcome.run.cause = "settled elsewhere";
      break;
  }
}

// Stage 6, one trial: plan from the start, execute until the goal or the step limit.
// The planner differs (closed loop on states, or the PRM's waypoints replanned when a step
// goes wrong); the limit and the measures do not.
TrialOutcome run_trial(TrialBench& bench, const TrialPlanners& planners,
                       planning::GraphPlanner& distances, const agent::StateSpace& space,
                       const PlanTrialOptions& options, int start, int goal,
                       const GoalConfiguration& goal_configuration) {
  distances.plan(goal);
  const int graph_steps = distances.steps_to_goal()[start];
  const int limit = 3 * std::max(graph_steps, 0) + 10;
  const double robot_start = bench.robot_s();
  TrialOutcome outcome;
  outcome.final_state = start;
  outcome.run.start = start;
  outcome.run.goal = goal;
  outcome.run.graph_steps = graph_steps;
  outcome.run.goal_projected = goal_configuration.projected;
  StepCounter counter{bench, !options.disturb_part.empty(), outcome.run};
  // An unprojected goal is aimed at as every other state is, at its sample.
  const std::vector<double> goal_attractor =
      goal_configuration.projected ? bench.planned().attractor_at(goal_configuration.q_deg)
                                   : bench.attractor_for(goal);
  if (options.planner == Planner::kDirect) {
    execute_direct(counter, goal, goal_attractor, outcome);
  } else if (planners.discrete) {
    execute_discrete(planners, space, bench, counter, start, goal, goal_attractor, limit, outcome);
  } else {
    execute_geometric(planners, bench, counter, start, goal, goal_configuration.q_deg, limit,
                      outcome);
  }
  outcome.run.reached = outcome.final_state == goal;
  if (outcome.run.reached) outcome.run.cause.clear();
  outcome.run.final_distance_deg = agent::distance(bench.learned_deg(), goal_configuration.q_deg);
  outcome.run.reached_within_tolerance = outcome.run.final_distance_deg <= options.tolerance_deg;
  outcome.run.queries = outcome.queries;
  outcome.run.validity_checks = outcome.query_checks;
  outcome.run.first_attempt = outcome.run.reached && outcome.run.off_plan_steps == 0;
  outcome.run.robot_seconds = bench.robot_s() - robot_start;
  return outcome;
}

std::string scenario_of(const PlanTrialOptions& options, const experiments::WorldSpec& world) {
  if (!options.disturb_part.empty()) return "wandering-" + options.disturb_part;
  if (options.obstacles_move && !world.scene.moving_bodies.empty()) return "moving-obstacles";
  return "static";
}

}  // namespace

PlanTrialResult run_plan_trials(const PlanTrialOptions& options) {
  check_options(options);
  const TrialSetup setup = resolve_setup(options);
  const agent::StateSpace& space = setup.loaded.space();
  TrialBench bench = make_bench(options, setup);
  const std::vector<planning::JointInterval> bounds = joint_bounds(setup.loaded);
  planning::GraphPlanner distances(space);
  const TrialPlanners planners = make_planners(options, setup, bench, bounds);

  PlanTrialResult result;
  result.planner = options.planner;
  result.off_plan_cost = options.off_plan_cost;
  result.belief = options.belief;
  result.tolerance_deg = options.tolerance_deg;
  result.min_distance = options.min_distance;
  result.agent = setup.agent;
  result.model = setup.path;
  result.scene = setup.world.scene.name;
  result.scenario = scenario_of(options, setup.world);
  result.disturb_part = options.disturb_part;
  result.seed = options.seed;
  result.build = planners.build;
  for (const auto& joint : bench.controller().robot().joints()) {
    result.joint_names.push_back(joint.name);
  }
  // Fair goals, decided before any trial and so the same for every planner: the world is
  // where the bench put it, the validity check the PRM's.
  std::map<int, std::optional<GoalConfiguration>> goals;
  for (const TrialPair& pair : setup.pairs) {
    if (!goals.count(pair.goal)) {
      goals[pair.goal] = nearest_valid_in_region(space, pair.goal, bounds, *planners.validity);
    }
  }
  std::uint64_t query_checks = 0;
  int queries = 0;
  const std::vector<int> visited = visited_states(setup.loaded.model);
  QueryDistances query_distances(setup.loaded.model);
  bench.keep_start();
  for (size_t t = 0; t < setup.pairs.size(); ++t) {
    const std::optional<GoalConfiguration>& goal_configuration = goals.at(setup.pairs[t].goal);
    if (!goal_configuration) {
      ++result.goals_skipped;
      result.skipped_distances.push_back(
          query_distances(setup.pairs[t].start, setup.pairs[t].goal));
      continue;
    }
    // Common random numbers: trial t of every planner from the same state and chance.
    bench.return_to_start(common::legacy::plan_trial_chance(options.seed, t));
    int redraws = 0;
    const int start =
        reach_start(bench, options, visited, t, setup.pairs[t], query_distances, redraws);
    result.start_redraws += redraws;
    const int goal = setup.pairs[t].goal;
    const bool recorded = std::find(options.record_trials.begin(), options.record_trials.end(),
                                    static_cast<int>(t)) != options.record_trials.end();
    if (recorded) bench.start_recording(options.record_rate_hz);
    TrialOutcome outcome =
        run_trial(bench, planners, distances, space, options, start, goal, *goal_configuration);
    if (recorded) outcome.run.trajectory = bench.stop_recording();
    outcome.run.pair = static_cast<int>(t);
    outcome.run.start_redraws = redraws;
    outcome.run.distance = query_distances(start, goal);
    query_checks += outcome.query_checks;
    queries += outcome.queries;
    if (!outcome.run.reached) {
      result.failed_trials.push_back({static_cast<int>(result.runs.size()), start, goal,
                                      outcome.final_state, outcome.run.steps, outcome.run.cause});
    }
    result.runs.push_back(outcome.run);
  }
  if (result.runs.empty()) {
    throw std::runtime_error("no trial could be run: no goal's region has a valid configuration");
  }
  summarise_trials(result, query_checks, queries, planners.geometric != nullptr);
  if (!options.disturb_part.empty()) result.disturb_moves = bench.disturber_moves();
  return result;
}

}  // namespace curious::evaluation
