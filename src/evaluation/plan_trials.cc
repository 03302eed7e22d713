#include "evaluation/plan_trials.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>

#include "agent/model_io.h"
#include "common/json_file.h"
#include "evaluation/plan_validity.h"
#include "experiments/exploration.h"
#include "experiments/figure_scripts.h"
#include "experiments/output_dir.h"
#include "experiments/part_agent.h"
#include "experiments/world.h"
#include "planning/planner.h"
#include "planning/prm_planner.h"
#include "spec/experiment_spec.h"

namespace curious::evaluation {

// The experiments layer's rig, agents and files, by their names there.
using experiments::AgentSpec;
using experiments::PartAgent;
using experiments::Rig;
using experiments::run_figure_script;
using experiments::tie_seed_for_run;
using experiments::write_file_atomically;

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// model_<agent>.json (a run of several agents) before model.json (a single agent's run).
std::string find_model_file(const std::string& run_dir, const std::string& agent) {
  if (run_dir.empty()) throw std::invalid_argument("--model: no run directory given");
  if (!fs::is_directory(run_dir)) {
    throw std::runtime_error("--model: '" + run_dir + "' is not a run directory");
  }
  for (const std::string& name : {"model_" + agent + ".json", std::string("model.json")}) {
    const fs::path path = fs::path(run_dir) / name;
    if (fs::exists(path)) return path.string();
  }
  throw std::runtime_error("'" + run_dir + "' holds no model for agent '" + agent +
                           "' (looked for model_" + agent + ".json and model.json)");
}

// The spec of the run the model comes from (its spec.yaml, or its shipped experiment's).
spec::ExperimentSpec read_run_spec(const std::string& run_dir, const std::string& robots_dir) {
  if (run_dir.empty()) throw std::invalid_argument("--model: no run directory given");
  if (!fs::is_directory(run_dir)) {
    throw std::runtime_error("--model: '" + run_dir + "' is not a run directory");
  }
  return spec::load_run_spec(run_dir, robots_dir);
}

agent::LoadedModel load_model_file(const std::string& path) {
  try {
    return agent::load_model(path);
  } catch (const std::exception& e) {
    // load_model's messages start with the path; say it if one ever does not.
    std::string message = common::one_line(e.what());
    if (message.find(path) == std::string::npos) message = path + ": " + message;
    throw std::runtime_error(message);
  }
}

// The learned joints the model's metadata names, after checking they are this robot's and
// this part's joints with the same ranges: a model of another agent or robot is refused.
std::vector<std::string> checked_joints(const agent::LoadedModel& loaded, const std::string& path,
                                        const std::string& agent,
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
  const int part = controller.part_index(agent);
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
  return candidates[std::uniform_int_distribution<size_t>(0, candidates.size() - 1)(rng)];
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
    throw std::invalid_argument("--goal must be a state index or 'random', not '" + goal + "'");
  }
  if (value < 0 || value >= num_states) {
    throw std::invalid_argument("--goal: state " + goal + " does not exist (the model has " +
                                std::to_string(num_states) + " states, 0 to " +
                                std::to_string(num_states - 1) + ")");
  }
  return static_cast<int>(value);
}

// Everything one call of run_plan_trials drives: the rig, the arm's map between states and
// joints, and the torso's wandering when the workspace is disturbed.
class TrialBench {
 public:
  TrialBench(Rig rig, const agent::StateSpace& space, const std::string& agent,
             const std::vector<std::string>& joints, const std::optional<AgentSpec>& disturber,
             std::uint64_t seed)
      : rig_(std::move(rig)), controller_(*rig_.controller), torso_rng_(seed * 31 + 7) {
    arm_ = std::make_unique<PartAgent>(agent, controller_, agent, joints, space);
    const auto& part_joints = controller_.part_joints(arm_->part());
    for (const auto& name : joints) {
      const int robot_index = controller_.robot().joint_index(name);
      learned_robot_.push_back(robot_index);
      learned_in_part_.push_back(static_cast<int>(
          std::find(part_joints.begin(), part_joints.end(), robot_index) - part_joints.begin()));
    }
    if (disturber) {
      // The disturbing part's state space is the one its agent explored in that world.
      const AgentSpec& torso = *disturber;
      torso_ =
          std::make_unique<PartAgent>(torso.name, controller_, torso.part, torso.learned_joints,
                                      experiments::state_space_for(torso, seed));
      // It starts its wandering from its middle state, the PRM is built there.
      const std::vector<double> middle(torso.learned_joints.size(), 0.5);
      torso_state_ = torso_->space().nearest_state(middle);
      controller_.run_action(torso_->part(), torso_->attractor_for(torso_state_));
    }
    settle();
  }

  reactive::ReactiveController& controller() { return controller_; }
  const PartAgent& arm() const { return *arm_; }
  const std::vector<int>& learned_robot_joints() const { return learned_robot_; }
  int arm_state() const { return arm_->state_of_robot(controller_.positions_deg()); }
  double robot_s() const { return controller_.robot().time_s(); }
  // Torso actions started while the workspace was disturbed.
  int torso_moves() const { return torso_moves_; }

  // The whole configuration the PRM holds the other joints at: where they are, the arm's
  // unlearned joints at the agent's held values.
  std::vector<double> held_configuration() const {
    std::vector<double> q(controller_.positions_deg().begin(), controller_.positions_deg().end());
    const auto attractor = arm_->attractor_for(0);
    const auto& part_joints = controller_.part_joints(arm_->part());
    for (size_t i = 0; i < part_joints.size(); ++i) q[part_joints[i]] = attractor[i];
    return q;
  }

  // An arm attractor with the learned joints at `learned_deg` (degrees, learned order).
  std::vector<double> attractor_at(std::span<const double> learned_deg) const {
    std::vector<double> attractor = arm_->attractor_for(0);
    for (size_t i = 0; i < learned_in_part_.size(); ++i) {
      attractor[learned_in_part_[i]] = learned_deg[i];
    }
    return attractor;
  }

  // Runs one arm action; with `wander` the torso keeps moving meanwhile. Returns the arm's
  // state at the end.
  int act(const std::vector<double>& attractor, bool wander) {
    if (wander && torso_ && !controller_.action_running(torso_->part())) start_torso_move();
    controller_.start_action(arm_->part(), attractor);
    while (true) {
      for (const reactive::ActionOutcome& outcome : controller_.tick()) {
        if (torso_ && outcome.part == torso_->part()) {
          torso_state_ = torso_->state_of_part(outcome.final_deg);
          if (wander) start_torso_move();
        } else if (outcome.part == arm_->part()) {
          return arm_->state_of_part(outcome.final_deg);
        }
      }
    }
  }

 private:
  // Lets the robot come to rest where the reactive layer holds it before anything is
  // planned: at the table the starting pose has the hand in the table top until the fields
  // push it out.
  void settle() {
    const double start = robot_s();
    const double threshold = controller_.config().settle_velocity_deg_s;
    while (robot_s() < start + 10.0) {
      controller_.tick();
      bool still = true;
      for (double v : controller_.velocities_deg_s()) still = still && std::abs(v) < threshold;
      if (still && robot_s() > start + 1.0) break;
    }
  }

  // As the torso agent explores: an action toward one of its state's neighbours.
  void start_torso_move() {
    const agent::StateSpace& space = torso_->space();
    const int action =
        std::uniform_int_distribution<int>(0, space.num_actions(torso_state_) - 1)(torso_rng_);
    controller_.start_action(torso_->part(),
                             torso_->attractor_for(space.goal(torso_state_, action)));
    ++torso_moves_;
  }

  Rig rig_;
  reactive::ReactiveController& controller_;
  std::unique_ptr<PartAgent> arm_;
  std::unique_ptr<PartAgent> torso_;
  int torso_state_ = 0;
  int torso_moves_ = 0;
  std::mt19937_64 torso_rng_;
  std::vector<int> learned_robot_;
  std::vector<int> learned_in_part_;
};

std::vector<double> sample_deg(const agent::StateSpace& space, int state,
                               const std::vector<planning::JointInterval>& bounds) {
  const auto sample = space.sample(state);
  std::vector<double> q(sample.size());
  for (size_t i = 0; i < q.size(); ++i) {
    q[i] = bounds[i].low_deg + sample[i] * (bounds[i].high_deg - bounds[i].low_deg);
  }
  return q;
}

}  // namespace

std::vector<TrialPair> draw_trial_pairs(const agent::TransitionModel& model,
                                        std::optional<int> goal, int trials, std::uint64_t seed) {
  if (trials < 1) throw std::invalid_argument("--trials must be a whole number >= 1");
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
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 0x51);
  std::vector<TrialPair> pairs;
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
  }
  return "?";
}

Planner parse_planner(const std::string& name) {
  for (Planner planner : {Planner::kMdp, Planner::kGraph, Planner::kPrm}) {
    if (name == planner_name(planner)) return planner;
  }
  throw std::invalid_argument("unknown planner '" + name + "' (known: mdp, graph, prm)");
}

nlohmann::json to_json(const PlanTrialResult& result) {
  nlohmann::json j;
  if (result.build) {
    const PrmBuildStats& b = *result.build;
    j["build"] = {{"validity_checks", b.validity_checks},
                  {"wall_s", b.wall_s},
                  {"vertices", b.vertices},
                  {"edges", b.edges},
                  {"components", b.components}};
  }
  const auto or_null = [](const std::optional<double>& value) {
    return value ? nlohmann::json(*value) : nlohmann::json();
  };
  nlohmann::json runs = nlohmann::json::array();
  for (const TrialRun& run : result.runs) {
    runs.push_back({{"start", run.start},
                    {"goal", run.goal},
                    {"reached", run.reached},
                    {"steps", run.steps},
                    {"graph_steps", run.graph_steps},
                    {"robot_seconds", run.robot_seconds},
                    {"plan_wall_ms", run.plan_wall_ms},
                    {"off_plan_steps",
                     run.off_plan_steps ? nlohmann::json(*run.off_plan_steps) : nlohmann::json()}});
  }
  nlohmann::json failures = nlohmann::json::array();
  for (const TrialFailure& failure : result.failures) {
    failures.push_back({{"trial", failure.trial},
                        {"start", failure.start},
                        {"goal", failure.goal},
                        {"final_state", failure.final_state},
                        {"steps", failure.steps},
                        {"reason", failure.reason}});
  }
  j["planner"] = planner_name(result.planner);
  j["agent"] = result.agent;
  j["model"] = result.model;
  j["scene"] = result.scene;
  j["disturb"] = result.disturb_part.empty() ? "none" : result.disturb_part;
  j["seed"] = result.seed;
  j["trials"] = result.trials;
  j["reached"] = result.reached;
  j["reach_rate"] = result.reach_rate;
  j["mean_steps"] = or_null(result.mean_steps);
  j["mean_robot_seconds"] = or_null(result.mean_robot_seconds);
  j["first_attempt_rate"] = or_null(result.first_attempt_rate);
  j["plan_wall_ms"] = result.plan_wall_ms;
  if (result.query_validity_checks) j["query_validity_checks"] = *result.query_validity_checks;
  if (result.disturb_moves) j["torso_moves"] = *result.disturb_moves;
  j["start_redraws"] = result.start_redraws;
  j["failures"] = std::move(failures);
  j["runs"] = std::move(runs);
  return j;
}

namespace {

// The stages of run_plan_trials, in the order it runs them. Each is a stage because it
// ends at a point where everything before it is settled: what a person can get wrong is
// refused before anything slow starts, and a trial's robot motion never depends on how
// the results are summed.

// Stage 1, the options alone: mistakes a person makes on the command line are refused
// before any file is read.
void check_options(const PlanTrialOptions& options) {
  const std::string& part = options.disturb_part;
  if (!part.empty() && options.agent == part) {
    throw std::invalid_argument("--disturb " + part + " moves the " + part + ": plan for an arm");
  }
  if (options.pairs.empty() && options.trials < 1) {
    throw std::invalid_argument("--trials must be a whole number >= 1");
  }
  if (options.start_attempts < 1 || options.start_redraws < 0) {
    throw std::invalid_argument("start_attempts must be >= 1 and start_redraws >= 0");
  }
}

// What the run directory and the options settle before the robot exists: the agent, the
// model file, the world (with the robot's imperfection the model was learned with), the
// disturbing agent and the start/goal pairs.
struct TrialSetup {
  std::string agent;
  std::string path;  // the model file
  agent::LoadedModel loaded;
  experiments::WorldSpec world;
  std::optional<AgentSpec> disturber;
  std::vector<TrialPair> pairs;
};

bool has_agent(const spec::ExperimentSpec& spec, const std::string& name) {
  return std::any_of(spec.agents.begin(), spec.agents.end(),
                     [&](const AgentSpec& agent) { return agent.name == name; });
}

// A shipped experiment's world by its scene ("alone", "table"), for a run of the same robot:
// a model is planned with on the robot it was learned on.
spec::ExperimentSpec shipped_world(const std::string& scene, const spec::ExperimentSpec& run_spec,
                                   const std::string& robots_dir) {
  if (scene != "alone" && scene != "table") {
    throw std::invalid_argument("unknown scene '" + scene + "' (known: alone, table)");
  }
  spec::ExperimentSpec world =
      spec::load_experiment_spec(spec::shipped_spec_path(scene), {{}, robots_dir});
  if (world.world.robot.folder != run_spec.world.robot.folder) {
    throw std::invalid_argument("--scene " + scene + " is a world of robot '" +
                                world.world.robot.name + "'; this run's robot is '" +
                                run_spec.world.robot.name + "'");
  }
  return world;
}

// The world of the trials (PlanTrialOptions::scene), read as the experiments read it.
spec::ExperimentSpec trial_world(const PlanTrialOptions& options,
                                 const spec::ExperimentSpec& run_spec) {
  const std::string& part = options.disturb_part;
  if (!options.scene.empty()) return shipped_world(options.scene, run_spec, options.robots_dir);
  if (part.empty() || has_agent(run_spec, part)) return run_spec;
  // A disturbing part the run's own experiment lacks: the table experiment's, if it is
  // this robot's.
  try {
    return shipped_world("table", run_spec, options.robots_dir);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("--disturb " + part + ": the world of '" + run_spec.name +
                                "' has no such agent");
  }
}

// Stage 2, the model and what it says: read and checked before the (slow) rig is made.
TrialSetup resolve_setup(const PlanTrialOptions& options) {
  const spec::ExperimentSpec run_spec = read_run_spec(options.run_dir, options.robots_dir);
  const std::string agent = options.agent.empty() ? run_spec.agents.at(0).name : options.agent;
  const std::string path = find_model_file(options.run_dir, agent);
  TrialSetup setup{agent, path, load_model_file(path), {}, std::nullopt, {}};
  const agent::LoadedModel& loaded = setup.loaded;
  const agent::StateSpace& space = loaded.space();
  const std::optional<int> fixed_goal = parse_goal(options.goal, space.num_states());

  spec::ExperimentSpec world = trial_world(options, run_spec);
  if (!options.disturb_part.empty()) {
    for (const AgentSpec& candidate : world.agents) {
      if (candidate.name == options.disturb_part) setup.disturber = candidate;
    }
    if (!setup.disturber) {
      std::string known;
      for (const AgentSpec& a : world.agents) known += (known.empty() ? "" : ", ") + a.name;
      throw std::invalid_argument("--disturb " + options.disturb_part + ": the world of '" +
                                  world.name + "' has no such agent (its agents: " + known + ")");
    }
  }
  if (!options.reactive_config_path.empty()) {
    world.world.reactive = reactive::load_reactive_config(
        options.reactive_config_path, world.world.reactive, world.world.robot.strict_constraints);
  }
  setup.world = world.world;

  setup.pairs = options.pairs.empty()
                    ? draw_trial_pairs(loaded.model, fixed_goal, options.trials, options.seed)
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
  setup.world.imperfection = 1.0;
  if (loaded.metadata.is_object() && loaded.metadata.contains("imperfection")) {
    const auto& value = loaded.metadata["imperfection"];
    if (!value.is_number() || !(value.get<double>() >= 0.0 && value.get<double>() <= 10.0)) {
      throw std::runtime_error(path + ": metadata 'imperfection' must be a number in [0, 10]");
    }
    setup.world.imperfection = value.get<double>();
  }
  return setup;
}

// Stage 3, the bench: the robot the model was learned on, the model's joints checked
// against its arm, everything at rest. The first stage that moves the robot.
TrialBench make_bench(const PlanTrialOptions& options, const TrialSetup& setup) {
  Rig rig = experiments::make_rig(setup.world, options.seed);
  const std::vector<std::string> joints =
      checked_joints(setup.loaded, setup.path, setup.agent, *rig.controller);
  return TrialBench(std::move(rig), setup.loaded.space(), setup.agent, joints, setup.disturber,
                    options.seed);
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

// The planner under test: a discrete one, or the PRM with its validity check.
struct TrialPlanners {
  std::unique_ptr<planning::DiscretePlanner> discrete;
  std::unique_ptr<PartValidity> validity;
  std::unique_ptr<planning::PrmPlanner> prm;
  std::optional<PrmBuildStats> build;
};

// Stage 4, the planner: the PRM is built here, once, before any trial, with the other
// joints where the bench holds them; its build cost is part of the result.
TrialPlanners make_planners(const PlanTrialOptions& options, const TrialSetup& setup,
                            TrialBench& bench, const std::vector<planning::JointInterval>& bounds) {
  TrialPlanners planners;
  if (options.planner == Planner::kMdp) {
    planners.discrete = std::make_unique<planning::MdpPlanner>(setup.loaded.model);
  } else if (options.planner == Planner::kGraph) {
    planners.discrete = std::make_unique<planning::GraphPlanner>(setup.loaded.space());
  } else {
    planners.validity = std::make_unique<PartValidity>(
        experiments::world_model(setup.world), bench.controller(), bench.arm().part(),
        bench.learned_robot_joints(), bench.held_configuration(), options.prm.clearance_m);
    planning::PrmOptions prm_options;
    // OMPL's seed generator refuses 0.
    prm_options.seed = static_cast<std::uint32_t>(options.seed % 0xFFFFFFFFull) + 1;
    prm_options.build_vertices = options.prm.vertices;
    prm_options.build_time_s = options.prm.build_cap_s;
    prm_options.resolution_deg = options.prm.resolution_deg;
    planners.prm = std::make_unique<planning::PrmPlanner>(bounds, *planners.validity, prm_options);
    planners.prm->build();
    const planning::PrmBuildCost& cost = planners.prm->build_cost();
    planners.build = PrmBuildStats{cost.validity_checks, cost.wall_time_s, cost.vertices,
                                   cost.edges, cost.components};
  }
  return planners;
}

// Stage 5, the start: the arm is moved to the trial's start state. A start the arm cannot
// get to is replaced from a stream of the trial's own, so runs of different planners on
// the same pairs replace it the same way. Returns the start reached; counts the redraws.
int reach_start(TrialBench& bench, const PlanTrialOptions& options, const std::vector<int>& visited,
                size_t t, const TrialPair& pair, int& redraws) {
  const int goal = pair.goal;
  int start = pair.start;
  std::mt19937_64 redraw_rng(options.seed * 0x2545F4914F6CDD1Dull + t);
  for (int draw = 0;; ++draw) {
    int state = -1;
    for (int attempt = 0; attempt < options.start_attempts && state != start; ++attempt) {
      state = bench.act(bench.arm().attractor_for(start), false);
    }
    if (state == start) return start;
    if (draw == options.start_redraws) {
      throw std::runtime_error("trial " + std::to_string(t) + ": no start state reached in " +
                               std::to_string(draw + 1) + " draws");
    }
    ++redraws;
    start = draw_other(visited, goal, redraw_rng);
  }
}

// One trial's execution, with what the result keeps only for failures.
struct TrialOutcome {
  TrialRun run;
  int final_state = 0;
  std::string reason;              // why it did not reach; empty when it did
  std::uint64_t query_checks = 0;  // the PRM query's validity checks
  std::optional<int> off_plan_steps;
};

// Stage 6, one trial: plan from the start, execute until the goal or the step limit.
// The planner differs (closed loop on states, or open loop on the PRM's waypoints); the
// limit and the measures do not.
TrialOutcome run_trial(TrialBench& bench, const TrialPlanners& planners,
                       planning::GraphPlanner& distances, const agent::StateSpace& space,
                       const std::vector<planning::JointInterval>& bounds,
                       const PlanTrialOptions& options, int start, int goal) {
  const bool disturb = !options.disturb_part.empty();
  distances.plan(goal);
  const int graph_steps = distances.steps_to_goal()[start];
  const int limit = 3 * std::max(graph_steps, 0) + 10;
  const double robot_start = bench.robot_s();
  int steps = 0;
  TrialOutcome outcome;
  int& final_state = outcome.final_state;
  std::string& reason = outcome.reason;
  final_state = start;
  double plan_ms = 0.0;
  if (planners.discrete) {
    const auto plan_start = Clock::now();
    planners.discrete->plan(goal);
    plan_ms = ms_since(plan_start);
    const planning::Execution run = planning::execute_plan(
        *planners.discrete, start,
        [&](int state, int action) {
          return bench.act(bench.arm().attractor_for(space.goal(state, action)), disturb);
        },
        limit);
    steps = static_cast<int>(run.actions.size());
    final_state = run.states.back();
    int off_plan = 0;
    for (size_t i = 0; i < run.actions.size(); ++i) {
      off_plan += run.states[i + 1] != space.goal(run.states[i], run.actions[i]) ? 1 : 0;
    }
    outcome.off_plan_steps = off_plan;
    if (!run.reached_goal) reason = steps >= limit ? "step limit" : "no action from here";
  } else {
    const auto start_deg = sample_deg(space, start, bounds);
    const auto goal_deg = sample_deg(space, goal, bounds);
    const auto plan_start = Clock::now();
    const planning::PrmQueryResult query =
        planners.prm->plan(start_deg, goal_deg, options.prm.query_time_limit_s);
    plan_ms = ms_since(plan_start);
    outcome.query_checks = query.validity_checks;
    if (!query.found()) {
      reason = std::string("prm: ") + planning::to_string(query.status);
    } else {
      for (size_t w = 1; w < query.waypoints_deg.size() && final_state != goal; ++w) {
        if (steps >= limit) break;
        final_state = bench.act(bench.attractor_at(query.waypoints_deg[w]), disturb);
        ++steps;
      }
      if (final_state != goal) reason = steps >= limit ? "step limit" : "path ended elsewhere";
    }
  }
  const double robot_s = bench.robot_s() - robot_start;
  outcome.run = {start,   goal,    final_state == goal,   steps, graph_steps,
                 robot_s, plan_ms, outcome.off_plan_steps};
  return outcome;
}

// Stage 7, the summary: means over the trials, in trial order (so the sums, and the
// printed numbers, are the same as when they were summed while running).
void summarise(PlanTrialResult& result, std::uint64_t query_checks, bool prm) {
  const int trials = static_cast<int>(result.runs.size());
  int reached = 0;
  double steps_sum = 0.0, robot_sum = 0.0, plan_ms_sum = 0.0;
  int first_attempt = 0;
  for (const TrialRun& run : result.runs) {
    plan_ms_sum += run.plan_wall_ms;
    if (run.reached && run.off_plan_steps == 0) ++first_attempt;
    if (run.reached) {
      ++reached;
      steps_sum += run.steps;
      robot_sum += run.robot_seconds;
    }
  }
  result.trials = trials;
  result.reached = reached;
  result.reach_rate = static_cast<double>(reached) / trials;
  if (reached > 0) {
    result.mean_steps = steps_sum / reached;
    result.mean_robot_seconds = robot_sum / reached;
  }
  result.plan_wall_ms = plan_ms_sum / trials;
  if (!prm) result.first_attempt_rate = static_cast<double>(first_attempt) / trials;
  if (prm) result.query_validity_checks = static_cast<double>(query_checks) / trials;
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
  result.agent = setup.agent;
  result.model = setup.path;
  result.scene = setup.world.scene.name;
  result.disturb_part = options.disturb_part;
  result.seed = options.seed;
  result.build = planners.build;
  std::uint64_t query_checks = 0;
  const std::vector<int> visited = visited_states(setup.loaded.model);
  for (size_t t = 0; t < setup.pairs.size(); ++t) {
    const int start = reach_start(bench, options, visited, t, setup.pairs[t], result.start_redraws);
    const int goal = setup.pairs[t].goal;
    const TrialOutcome outcome =
        run_trial(bench, planners, distances, space, bounds, options, start, goal);
    query_checks += outcome.query_checks;
    if (!outcome.run.reached) {
      result.failures.push_back({static_cast<int>(t), start, goal, outcome.final_state,
                                 outcome.run.steps, outcome.reason});
    }
    result.runs.push_back(outcome.run);
  }
  summarise(result, query_checks, planners.prm != nullptr);
  if (!options.disturb_part.empty()) result.disturb_moves = bench.torso_moves();
  return result;
}

nlohmann::json to_json(const PlannerComparison& comparison) {
  nlohmann::json j;
  j["model"] = comparison.model;
  j["agent"] = comparison.agent;
  j["trials"] = comparison.trials;
  j["seed"] = comparison.seed;
  nlohmann::json pair_list = nlohmann::json::array();
  for (const TrialPair& pair : comparison.pairs) pair_list.push_back({pair.start, pair.goal});
  j["pairs"] = pair_list;
  j["runs"] = nlohmann::json::array();
  for (const PlanTrialResult& run : comparison.runs) j["runs"].push_back(to_json(run));
  return j;
}

namespace {

std::string fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, value);
  return buffer;
}

std::string number_or_dash(const std::optional<double>& value, int digits) {
  return value ? fixed(*value, digits) : "-";
}

std::string scene_label(const PlanTrialResult& run) {
  return run.scene + (run.disturb_part.empty() ? " (static)" : " + moving " + run.disturb_part);
}

std::string markdown_table(const PlannerComparison& comparison) {
  std::ostringstream md;
  md << "# Planners on the same start/goal pairs\n\n"
     << "Model: `" << comparison.model << "`, agent " << comparison.agent << ", "
     << comparison.trials << " pairs from seed " << comparison.seed
     << ". Steps and robot time are means over the trials that reached; "
     << "plan time is the mean wall time of one query.\n\n"
     << "| planner | scene | reach rate | mean steps | mean robot time (s) | plan time per query "
        "(ms) |\n"
     << "|---|---|---|---|---|---|\n";
  for (const PlanTrialResult& run : comparison.runs) {
    md << "| " << planner_name(run.planner) << " | " << scene_label(run) << " | " << run.reached
       << "/" << run.trials << " (" << fixed(100.0 * run.reach_rate, 0) << " %) | "
       << number_or_dash(run.mean_steps, 2) << " | " << number_or_dash(run.mean_robot_seconds, 1)
       << " | " << fixed(run.plan_wall_ms, 3) << " |\n";
  }
  md << "\nPRM build cost (once per scene, before any query):\n\n"
     << "| scene | validity checks | wall time (s) | vertices | edges | components |\n"
     << "|---|---|---|---|---|---|\n";
  for (const PlanTrialResult& run : comparison.runs) {
    if (!run.build) continue;
    const PrmBuildStats& b = *run.build;
    md << "| " << scene_label(run) << " | " << b.validity_checks << " | " << fixed(b.wall_s, 2)
       << " | " << b.vertices << " | " << b.edges << " | " << b.components << " |\n";
  }
  return md.str();
}

}  // namespace

PlannerComparison run_planner_comparison(const ComparisonOptions& options,
                                         const std::string& out_dir) {
  if (out_dir.empty()) throw std::invalid_argument("--out: no output directory given");
  // Everything that can be refused is refused before anything runs.
  const spec::ExperimentSpec run_spec = read_run_spec(options.run_dir, options.robots_dir);
  const std::string agent = options.agent.empty() ? run_spec.agents.at(0).name : options.agent;
  const std::string path = find_model_file(options.run_dir, agent);
  const agent::LoadedModel loaded = load_model_file(path);
  const std::vector<TrialPair> pairs =
      draw_trial_pairs(loaded.model, std::nullopt, options.trials, options.seed);
  if (!options.static_scene.empty())
    shipped_world(options.static_scene, run_spec, options.robots_dir);
  // The disturbed runs' world: the one asked for, else the run's own if its spec names a
  // disturbance, else the table experiment's if it is this robot's; none, no disturbed runs.
  std::string disturbed_scene = options.disturbed_scene;
  std::string disturbing;
  if (!disturbed_scene.empty()) {
    disturbing = shipped_world(disturbed_scene, run_spec, options.robots_dir).disturbance;
    if (disturbing.empty()) {
      throw std::invalid_argument("the " + disturbed_scene +
                                  " experiment names no disturbance agent");
    }
  } else if (!run_spec.disturbance.empty() && run_spec.disturbance != agent) {
    disturbing = run_spec.disturbance;
  } else {
    try {
      disturbing = shipped_world("table", run_spec, options.robots_dir).disturbance;
      disturbed_scene = "table";
    } catch (const std::invalid_argument&) {
      // Another robot, and its own experiment disturbs nothing: static runs only.
    }
  }
  const fs::path out(out_dir);
  std::error_code error;
  if (!fs::is_directory(out)) {
    fs::create_directory(out, error);
    if (error || !fs::is_directory(out)) {
      throw std::runtime_error("--out: cannot create directory '" + out_dir + "'");
    }
  }

  PlannerComparison comparison;
  comparison.model = path;
  comparison.agent = agent;
  comparison.trials = options.trials;
  comparison.seed = options.seed;
  comparison.pairs = pairs;
  std::vector<std::string> conditions = {std::string()};
  if (!disturbing.empty()) conditions.push_back(disturbing);
  for (const std::string& disturb : conditions) {
    for (const Planner planner : {Planner::kMdp, Planner::kGraph, Planner::kPrm}) {
      PlanTrialOptions trial;
      trial.run_dir = options.run_dir;
      trial.agent = agent;
      trial.seed = options.seed;
      trial.planner = planner;
      trial.scene = disturb.empty() ? options.static_scene : disturbed_scene;
      trial.disturb_part = disturb;
      trial.pairs = pairs;
      trial.prm = options.prm;
      trial.robots_dir = options.robots_dir;
      trial.reactive_config_path = options.reactive_config_path;
      comparison.runs.push_back(run_plan_trials(trial));
    }
  }

  // The edge: JSON and Markdown files.
  write_file_atomically((out / "planners.json").string(), to_json(comparison).dump(1) + "\n");
  write_file_atomically((out / "planners.md").string(), markdown_table(comparison));
  if (!options.python.empty()) {
    const int status = run_figure_script(
        "plot_planners.py", {(out / "planners.json").string(), (out / "planners.png").string()},
        options.python);
    if (status != 0) {
      throw std::runtime_error("scripts/plot_planners.py failed (exit " + std::to_string(status) +
                               "); planners.md and planners.json are written in '" + out_dir + "'");
    }
  }
  return comparison;
}

}  // namespace curious::evaluation
