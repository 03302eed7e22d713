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
#include "common/state_buffer.h"
#include "evaluation/paired_tests.h"
#include "evaluation/plan_validity.h"
#include "evaluation/run_model.h"
#include "exploration/body_events.h"
#include "exploration/exploration.h"
#include "cli/figure_scripts.h"
#include "run_store/output_dir.h"
#include "exploration/part_agent.h"
#include "exploration/world.h"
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
             const std::vector<experiments::EventSpec>& events, std::uint64_t seed)
      : rig_(std::move(rig)),
        controller_(*rig_.controller),
        arm_space_(space),
        torso_rng_(seed * 31 + 7) {
    arm_ = std::make_unique<PartAgent>(agent, controller_, agent, joints);
    arm_->check_space(arm_space_);
    if (!events.empty()) {
      events_ = std::make_unique<experiments::BodyEventObserver>(controller_, events,
                                                                 std::vector<std::string>{agent});
    }
    for (const auto& name : joints) learned_robot_.push_back(controller_.robot().joint_index(name));
    if (disturber) {
      // The disturbing part's state space is the one its agent explored in that world.
      const AgentSpec& torso = *disturber;
      torso_ =
          std::make_unique<PartAgent>(torso.name, controller_, torso.part, torso.learned_joints);
      torso_space_ = experiments::state_space_for(torso, seed);
      torso_->check_space(*torso_space_);
      // It starts its wandering from its middle state, the PRM is built there.
      const std::vector<double> middle(torso.learned_joints.size(), 0.5);
      torso_state_ = torso_space_->nearest_state(middle);
      controller_.run_action(torso_->part(), torso_->attractor_for(*torso_space_, torso_state_));
    }
    settle();
  }

  reactive::ReactiveController& controller() { return controller_; }
  const PartAgent& arm() const { return *arm_; }
  // The planned part's attractor toward `state` of the model's space.
  std::vector<double> arm_attractor_for(int state) const {
    return arm_->attractor_for(arm_space_, state);
  }
  // The state of the planned part's configuration (degrees, the part's order).
  int arm_state_of_part(std::span<const double> part_q_deg) const {
    return arm_->state_of_part(arm_space_, part_q_deg);
  }
  const std::vector<int>& learned_robot_joints() const { return learned_robot_; }
  // The arm's learned joints as the encoders read them, degrees, the model's order.
  std::vector<double> learned_deg() const { return arm_->learned_deg(controller_.positions_deg()); }
  double robot_s() const { return controller_.robot().time_s(); }
  // Torso actions started while the workspace was disturbed.
  int torso_moves() const { return torso_moves_; }

  // The moment every trial starts from: the robot at rest where the bench put it.
  void keep_start() {
    common::StateWriter out;
    rig_.robot->save_state(out);
    controller_.save_state(out);
    start_state_ = out.data();
    start_torso_state_ = torso_state_;
  }
  // Back to that moment, with chance drawn afresh from `seed` (the encoders' noise, the
  // moving bodies, the torso's wandering): every planner's trial t starts from the same
  // state and meets the same chance, so the trials pair.
  void return_to_start(std::uint64_t seed) {
    common::StateReader in(start_state_);
    rig_.robot->restore_state(in);
    controller_.restore_state(in);
    rig_.robot->reseed(seed);
    torso_state_ = start_torso_state_;
    torso_rng_.seed(seed * 31 + 7);
  }

  // The whole configuration the PRM holds the other joints at (PartAgent::held_configuration).
  std::vector<double> held_configuration() const {
    return arm_->held_configuration(arm_space_, controller_.positions_deg());
  }

  // What one arm action did.
  struct Step {
    int state = 0;  // the arm's state at the end
    reactive::ActionEnd end = reactive::ActionEnd::kSettled;
    bool contact = false;  // one of the world's events (the hand near the table) happened
  };

  // Runs one arm action; with `wander` the torso keeps moving meanwhile.
  Step act(const std::vector<double>& attractor, bool wander) {
    if (wander && torso_ && !controller_.action_running(torso_->part())) start_torso_move();
    controller_.start_action(arm_->part(), attractor);
    while (true) {
      const std::vector<reactive::ActionOutcome> outcomes = controller_.tick();
      if (events_) events_->on_tick(controller_);
      for (const reactive::ActionOutcome& outcome : outcomes) {
        if (torso_ && outcome.part == torso_->part()) {
          torso_state_ = torso_->state_of_part(*torso_space_, outcome.final_deg);
          if (wander) start_torso_move();
        } else if (outcome.part == arm_->part()) {
          Step step{arm_state_of_part(outcome.final_deg), outcome.end, false};
          if (events_) {
            for (const auto& [name, happened] : events_->on_transition(0, 0, 0)) {
              step.contact = step.contact || happened;
            }
          }
          return step;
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
    const agent::StateSpace& space = *torso_space_;
    const int action =
        std::uniform_int_distribution<int>(0, space.num_actions(torso_state_) - 1)(torso_rng_);
    controller_.start_action(torso_->part(),
                             torso_->attractor_for(space, space.goal(torso_state_, action)));
    ++torso_moves_;
  }

  Rig rig_;
  reactive::ReactiveController& controller_;
  agent::StateSpace arm_space_;  // the loaded model's, which the trials never change
  std::unique_ptr<PartAgent> arm_;
  std::unique_ptr<PartAgent> torso_;
  std::optional<agent::StateSpace> torso_space_;
  int torso_state_ = 0;
  int torso_moves_ = 0;
  std::mt19937_64 torso_rng_;
  std::string start_state_;  // keep_start's checkpoint
  int start_torso_state_ = 0;
  std::vector<int> learned_robot_;
  std::unique_ptr<experiments::BodyEventObserver> events_;  // the world's events of the arm
};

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
  if (options.planner != Planner::kMdp && options.off_plan_cost != 0.0) {
    throw std::invalid_argument("--off-plan-cost applies to the mdp planner only");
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
  std::vector<experiments::EventSpec> events;  // the world's events of the planned agent
};

bool has_agent(const spec::ExperimentSpec& spec, const std::string& name) {
  return std::any_of(spec.agents.begin(), spec.agents.end(),
                     [&](const AgentSpec& agent) { return agent.name == name; });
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
  TrialSetup setup{agent, path, load_model_file(path), {}, std::nullopt, {}, {}};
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
  if (!options.obstacles_move) {
    if (setup.world.scene.moving_bodies.empty()) {
      throw std::invalid_argument("--hold-obstacles: the world of '" + world.name +
                                  "' has no moving bodies");
    }
    setup.world.scene.moving_bodies.clear();
  }
  for (const experiments::EventSpec& event : world.events) {
    if (event.agent == agent) setup.events.push_back(event);
  }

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
  setup.world.imperfection = model_imperfection(loaded, path);
  return setup;
}

// Stage 3, the bench: the robot the model was learned on, the model's joints checked
// against its arm, everything at rest. The first stage that moves the robot.
TrialBench make_bench(const PlanTrialOptions& options, const TrialSetup& setup) {
  Rig rig = experiments::make_rig(setup.world, options.seed);
  const std::vector<std::string> joints =
      checked_joints(setup.loaded, setup.path, setup.agent, *rig.controller);
  return TrialBench(std::move(rig), setup.loaded.space(), setup.agent, joints, setup.disturber,
                    setup.events, options.seed);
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

// The planner under test (a discrete one, or the PRM), and the validity check that both
// the PRM and the fair goals use.
struct TrialPlanners {
  std::unique_ptr<planning::DiscretePlanner> discrete;
  std::unique_ptr<PartValidity> validity;
  std::unique_ptr<planning::PrmPlanner> prm;
  std::optional<PrmBuildStats> build;
};

// Stage 4, the planner: the PRM is built here, once, before any trial, with the other
// joints where the bench holds them and the moving bodies where they are; its build cost is
// part of the result.
TrialPlanners make_planners(const PlanTrialOptions& options, const TrialSetup& setup,
                            TrialBench& bench, const std::vector<planning::JointInterval>& bounds) {
  TrialPlanners planners;
  planners.validity = std::make_unique<PartValidity>(
      experiments::world_model(setup.world), bench.controller(), bench.arm().part(),
      bench.learned_robot_joints(), bench.held_configuration(), options.prm.clearance_m);
  planners.validity->set_moving_bodies(bench.controller().robot().moving_obstacles());
  if (options.planner == Planner::kMdp) {
    planning::MdpPlannerOptions mdp;
    mdp.off_plan_cost = options.off_plan_cost;
    planners.discrete = std::make_unique<planning::MdpPlanner>(setup.loaded.model, mdp);
  } else if (options.planner == Planner::kGraph) {
    planners.discrete = std::make_unique<planning::GraphPlanner>(setup.loaded.space());
  } else {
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
      state = bench.act(bench.arm_attractor_for(start), false).state;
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
  std::uint64_t query_checks = 0;  // the PRM queries' validity checks
  int queries = 0;                 // planning queries made
};

// The steps of one trial and what they did, for every planner alike.
struct StepCounter {
  TrialBench& bench;
  bool wander;
  TrialRun& run;
  // One action toward `attractor`, meant to end in `intended`; returns the state it ended in.
  int step(const std::vector<double>& attractor, int intended) {
    const TrialBench::Step done = bench.act(attractor, wander);
    ++run.steps;
    run.off_plan_steps += done.state != intended ? 1 : 0;
    run.contacts += done.contact ? 1 : 0;
    run.timeouts += done.end == reactive::ActionEnd::kTimedOut ? 1 : 0;
    return done.state;
  }
};

// The discrete planners: closed loop on states. Actions into the goal state aim at the
// goal's configuration (its sample, or the fair goal that replaces an invalid one).
void execute_discrete(const TrialPlanners& planners, const agent::StateSpace& space,
                      TrialBench& bench, StepCounter& counter, int start, int goal,
                      const std::vector<double>& goal_attractor, int limit, TrialOutcome& outcome) {
  const auto plan_start = Clock::now();
  planners.discrete->plan(goal);
  outcome.run.plan_wall_ms += ms_since(plan_start);
  outcome.queries = 1;
  const planning::Execution run = planning::execute_plan(
      *planners.discrete, start,
      [&](int state, int action) {
        const int intended = space.goal(state, action);
        return counter.step(intended == goal ? goal_attractor : bench.arm_attractor_for(intended),
                            intended);
      },
      limit);
  outcome.final_state = run.states.back();
  if (!run.reached_goal) {
    outcome.run.cause = outcome.run.steps >= limit ? "step limit" : "no action from here";
  }
}

// The PRM: a path from the arm's measured configuration to the goal's, its waypoints sent
// one by one; a step that ends off the plan starts a new query from where the arm is.
void execute_prm(const TrialPlanners& planners, const PlanTrialOptions& options, TrialBench& bench,
                 StepCounter& counter, int start, int goal, const std::vector<double>& goal_deg,
                 int limit, TrialOutcome& outcome) {
  const PartAgent& arm = bench.arm();
  int state = start;
  while (state != goal) {
    if (outcome.run.steps >= limit) {
      outcome.run.cause = "step limit";
      break;
    }
    const auto plan_start = Clock::now();
    const planning::PrmQueryResult query =
        planners.prm->plan(bench.learned_deg(), goal_deg, options.prm.query_time_limit_s);
    outcome.run.plan_wall_ms += ms_since(plan_start);
    outcome.query_checks += query.validity_checks;
    outcome.run.replans += outcome.queries > 0 ? 1 : 0;
    ++outcome.queries;
    if (!query.found()) {
      outcome.run.cause = std::string("prm: ") + planning::to_string(query.status);
      break;
    }
    bool on_plan = true;
    for (size_t w = 1; w < query.waypoints_deg.size() && on_plan && state != goal; ++w) {
      if (outcome.run.steps >= limit) break;
      const std::vector<double> attractor = arm.attractor_at(query.waypoints_deg[w]);
      const int intended = bench.arm_state_of_part(attractor);  // the waypoint's state
      state = counter.step(attractor, intended);
      on_plan = state == intended;
    }
    // A path that ended on plan ends in the goal's region, so the loop ends; one that went
    // off plan is planned again.
  }
  outcome.final_state = state;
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
  if (planners.discrete) {
    // An unprojected goal is aimed at as every other state is, at its sample.
    const std::vector<double> goal_attractor =
        goal_configuration.projected ? bench.arm().attractor_at(goal_configuration.q_deg)
                                     : bench.arm_attractor_for(goal);
    execute_discrete(planners, space, bench, counter, start, goal, goal_attractor, limit, outcome);
  } else {
    execute_prm(planners, options, bench, counter, start, goal, goal_configuration.q_deg, limit,
                outcome);
  }
  outcome.run.reached = outcome.final_state == goal;
  if (outcome.run.reached) outcome.run.cause.clear();
  outcome.run.first_attempt = outcome.run.reached && outcome.run.off_plan_steps == 0;
  outcome.run.robot_seconds = bench.robot_s() - robot_start;
  return outcome;
}

// The q-th quantile (0..1) of sorted values, linearly between order statistics.
double quantile(const std::vector<double>& sorted, double q) {
  const double at = q * static_cast<double>(sorted.size() - 1);
  const size_t low = static_cast<size_t>(at);
  const size_t high = std::min(low + 1, sorted.size() - 1);
  return sorted[low] + (at - static_cast<double>(low)) * (sorted[high] - sorted[low]);
}

// Stage 7, the summary: counts and means over the trials, in trial order (so the sums, and
// the printed numbers, are the same as when they were summed while running).
void summarise(PlanTrialResult& result, std::uint64_t query_checks, int queries, bool prm) {
  const int trials = static_cast<int>(result.runs.size());
  int reached = 0, steps = 0, off_plan = 0;
  double steps_sum = 0.0, robot_sum = 0.0, plan_ms_sum = 0.0;
  std::vector<double> robot_times;
  result.first_attempt_success = 0;
  result.contacts = result.trials_with_contact = result.timeouts = result.replans = 0;
  result.goals_projected = 0;
  result.failures.clear();
  for (const TrialRun& run : result.runs) {
    plan_ms_sum += run.plan_wall_ms;
    steps += run.steps;
    off_plan += run.off_plan_steps;
    result.first_attempt_success += run.first_attempt ? 1 : 0;
    result.contacts += run.contacts;
    result.trials_with_contact += run.contacts > 0 ? 1 : 0;
    result.timeouts += run.timeouts;
    result.replans += run.replans;
    result.goals_projected += run.goal_projected ? 1 : 0;
    if (run.reached) {
      ++reached;
      steps_sum += run.steps;
      robot_sum += run.robot_seconds;
      robot_times.push_back(run.robot_seconds);
    } else {
      ++result.failures[run.cause];
    }
  }
  result.trials = trials;
  result.reached = reached;
  result.reach_rate = trials > 0 ? static_cast<double>(reached) / trials : 0.0;
  result.first_attempt_rate =
      trials > 0 ? static_cast<double>(result.first_attempt_success) / trials : 0.0;
  result.off_plan_step_share.reset();
  if (steps > 0) result.off_plan_step_share = static_cast<double>(off_plan) / steps;
  result.mean_steps.reset();
  result.mean_robot_seconds.reset();
  result.robot_seconds_quartiles.reset();
  if (reached > 0) {
    result.mean_steps = steps_sum / reached;
    result.mean_robot_seconds = robot_sum / reached;
    std::sort(robot_times.begin(), robot_times.end());
    result.robot_seconds_quartiles = std::array<double, 3>{
        quantile(robot_times, 0.25), quantile(robot_times, 0.5), quantile(robot_times, 0.75)};
  }
  result.queries = queries;
  result.plan_wall_ms = queries > 0 ? plan_ms_sum / queries : 0.0;
  if (prm) {
    result.query_validity_checks = queries > 0 ? static_cast<double>(query_checks) / queries : 0.0;
  }
}

std::string scenario_of(const PlanTrialOptions& options, const experiments::WorldSpec& world) {
  if (!options.disturb_part.empty()) return "wandering-" + options.disturb_part;
  if (options.obstacles_move && !world.scene.moving_bodies.empty()) return "moving-obstacles";
  return "static";
}

}  // namespace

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
    runs.push_back({{"pair", run.pair},
                    {"start", run.start},
                    {"goal", run.goal},
                    {"reached", run.reached},
                    {"first_attempt", run.first_attempt},
                    {"steps", run.steps},
                    {"off_plan_steps", run.off_plan_steps},
                    {"replans", run.replans},
                    {"contacts", run.contacts},
                    {"timeouts", run.timeouts},
                    {"goal_projected", run.goal_projected},
                    {"graph_steps", run.graph_steps},
                    {"robot_seconds", run.robot_seconds},
                    {"plan_wall_ms", run.plan_wall_ms},
                    {"cause", run.cause}});
  }
  nlohmann::json failed = nlohmann::json::array();
  for (const TrialFailure& failure : result.failed_trials) {
    failed.push_back({{"trial", failure.trial},
                      {"start", failure.start},
                      {"goal", failure.goal},
                      {"final_state", failure.final_state},
                      {"steps", failure.steps},
                      {"cause", failure.cause}});
  }
  nlohmann::json failures = nlohmann::json::object();
  for (const auto& [cause, count] : result.failures) failures[cause] = count;
  j["planner"] = planner_name(result.planner);
  if (result.planner == Planner::kMdp) j["off_plan_cost"] = result.off_plan_cost;
  j["agent"] = result.agent;
  j["model"] = result.model;
  j["scene"] = result.scene;
  j["scenario"] = result.scenario;
  j["disturb"] = result.disturb_part.empty() ? "none" : result.disturb_part;
  j["seed"] = result.seed;
  j["trials"] = result.trials;
  j["reached"] = result.reached;
  j["reach_rate"] = result.reach_rate;
  j["first_attempt_success"] = result.first_attempt_success;
  j["first_attempt_rate"] = result.first_attempt_rate;
  j["off_plan_step_share"] = or_null(result.off_plan_step_share);
  j["mean_steps"] = or_null(result.mean_steps);
  j["mean_robot_seconds"] = or_null(result.mean_robot_seconds);
  j["robot_seconds_quartiles"] = result.robot_seconds_quartiles
                                     ? nlohmann::json(*result.robot_seconds_quartiles)
                                     : nlohmann::json();
  j["contacts"] = result.contacts;
  j["trials_with_contact"] = result.trials_with_contact;
  j["timeouts"] = result.timeouts;
  j["replans"] = result.replans;
  j["goals_projected"] = result.goals_projected;
  j["goals_skipped"] = result.goals_skipped;
  j["failures"] = std::move(failures);
  j["plan_wall_ms"] = result.plan_wall_ms;
  j["queries"] = result.queries;
  if (result.query_validity_checks) j["query_validity_checks"] = *result.query_validity_checks;
  if (result.disturb_moves) j["torso_moves"] = *result.disturb_moves;
  j["start_redraws"] = result.start_redraws;
  j["failed_trials"] = std::move(failed);
  j["runs"] = std::move(runs);
  return j;
}

PlanTrialResult run_plan_trials(const PlanTrialOptions& options) {
  check_options(options);
  if (!(options.off_plan_cost >= 0.0 && options.off_plan_cost <= 100.0)) {
    throw std::invalid_argument("--off-plan-cost must be in [0, 100]");
  }
  const TrialSetup setup = resolve_setup(options);
  const agent::StateSpace& space = setup.loaded.space();
  TrialBench bench = make_bench(options, setup);
  const std::vector<planning::JointInterval> bounds = joint_bounds(setup.loaded);
  planning::GraphPlanner distances(space);
  const TrialPlanners planners = make_planners(options, setup, bench, bounds);

  PlanTrialResult result;
  result.planner = options.planner;
  result.off_plan_cost = options.off_plan_cost;
  result.agent = setup.agent;
  result.model = setup.path;
  result.scene = setup.world.scene.name;
  result.scenario = scenario_of(options, setup.world);
  result.disturb_part = options.disturb_part;
  result.seed = options.seed;
  result.build = planners.build;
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
  bench.keep_start();
  for (size_t t = 0; t < setup.pairs.size(); ++t) {
    const std::optional<GoalConfiguration>& goal_configuration = goals.at(setup.pairs[t].goal);
    if (!goal_configuration) {
      ++result.goals_skipped;
      continue;
    }
    // Common random numbers: trial t of every planner from the same state and chance.
    bench.return_to_start(options.seed * 0xD1B54A32D192ED03ull + t);
    const int start = reach_start(bench, options, visited, t, setup.pairs[t], result.start_redraws);
    const int goal = setup.pairs[t].goal;
    TrialOutcome outcome =
        run_trial(bench, planners, distances, space, options, start, goal, *goal_configuration);
    outcome.run.pair = static_cast<int>(t);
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
  summarise(result, query_checks, queries, planners.prm != nullptr);
  if (!options.disturb_part.empty()) result.disturb_moves = bench.torso_moves();
  return result;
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

std::string planner_label(Planner planner, double off_plan_cost) {
  std::string label = planner_name(planner);
  if (planner == Planner::kMdp && off_plan_cost > 0.0) {
    std::ostringstream cost;
    cost << off_plan_cost;
    label += " (cost " + cost.str() + ")";
  }
  return label;
}

// "min-max" of the per-model values, as percentages or plain numbers.
std::string spread(const std::vector<double>& values, double scale, int digits) {
  if (values.empty()) return "-";
  const auto [low, high] = std::minmax_element(values.begin(), values.end());
  return fixed(scale * *low, digits) + "-" + fixed(scale * *high, digits);
}

std::string causes(const std::map<std::string, int>& failures) {
  std::string text;
  for (const auto& [cause, count] : failures) {
    text += (text.empty() ? "" : ", ") + cause + " " + std::to_string(count);
  }
  return text.empty() ? "-" : text;
}

std::string markdown_tables(const PlannerComparison& comparison) {
  std::ostringstream md;
  md << "# Planners on the same start/goal pairs\n\n"
     << "Agent " << comparison.agent << "; " << comparison.models.size() << " model(s), "
     << comparison.trials << " pairs each, model i's pairs and world from seed " << comparison.seed
     << " + i:";
  for (const ModelComparison& model : comparison.models) md << " `" << model.model << "`";
  md << ".\n\nFirst attempt: reached with no step off the plan (per model: min-max). Off plan: "
        "the share of steps that ended elsewhere than the state they aimed at. Steps and robot "
        "time: over the trials that reached (robot time: median and quartiles). Contacts: steps "
        "during which one of the world's events happened (the spec's events: bodies near each "
        "other). "
        "Goals projected: invalid goal samples replaced by the nearest valid configuration in "
        "their region, for every planner alike.\n\n";
  std::string scenario;
  for (const PlannerSummary& summary : comparison.summaries) {
    if (summary.scenario != scenario) {
      scenario = summary.scenario;
      md << "\n## " << scenario << "\n\n"
         << "| planner | reached | first attempt | per model | off plan | mean steps | "
            "robot time (s) | contacts | timeouts | replans | goals projected | failures |\n"
         << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    }
    const PlanTrialResult& r = summary.pooled;
    const std::string robot = r.robot_seconds_quartiles
                                  ? fixed((*r.robot_seconds_quartiles)[1], 1) + " (" +
                                        fixed((*r.robot_seconds_quartiles)[0], 1) + "-" +
                                        fixed((*r.robot_seconds_quartiles)[2], 1) + ")"
                                  : "-";
    md << "| " << planner_label(summary.planner, summary.off_plan_cost) << " | " << r.reached << "/"
       << r.trials << " | " << fixed(100.0 * r.first_attempt_rate, 0) << " % | "
       << spread(summary.first_attempt_rate, 100.0, 0) << " % | "
       << (r.off_plan_step_share ? fixed(100.0 * *r.off_plan_step_share, 1) + " %" : "-") << " | "
       << number_or_dash(r.mean_steps, 2) << " | " << robot << " | " << r.contacts << " | "
       << r.timeouts << " | " << r.replans << " | " << r.goals_projected << " | "
       << causes(r.failures) << " |\n";
  }
  if (!comparison.tests.empty()) {
    md << "\n## Paired tests on the shared pairs\n\n"
       << "McNemar (exact) on first-attempt success over every pair; Wilcoxon signed-rank "
          "(exact) on robot time over the pairs both reached, difference first - second.\n\n"
       << "| scenario | first | second | pairs | only first / only second | McNemar p | both "
          "reached | median difference (s) | Wilcoxon p |\n"
       << "|---|---|---|---|---|---|---|---|---|\n";
    int unpaired = 0;
    for (const PairedComparison& t : comparison.tests) unpaired += t.unpaired;
    for (const PairedComparison& t : comparison.tests) {
      md << "| " << t.scenario << " | " << planner_label(t.first, t.first_cost) << " | "
         << planner_name(t.second) << " | " << t.pairs << " | " << t.first_attempt.only_first
         << " / " << t.first_attempt.only_second << " | " << fixed(t.first_attempt.p_value, 4)
         << " | " << t.both_reached << " | " << fixed(t.robot_seconds.median_difference, 2) << " | "
         << fixed(t.robot_seconds.p_value, 4) << " |\n";
    }
    if (unpaired > 0) {
      md << "\n"
         << unpaired << " trial(s) left out of the tests above: the two planners' "
         << "starts differ (a start one of them could not reach was redrawn).\n";
    }
  }
  md << "\n## PRM build cost (once per model and scenario, before any query)\n\n"
     << "| model | scenario | validity checks | wall time (s) | vertices | edges | components |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const ModelComparison& model : comparison.models) {
    for (const PlanTrialResult& run : model.runs) {
      if (!run.build) continue;
      const PrmBuildStats& b = *run.build;
      md << "| `" << model.run_dir << "` | " << run.scenario << " | " << b.validity_checks << " | "
         << fixed(b.wall_s, 2) << " | " << b.vertices << " | " << b.edges << " | " << b.components
         << " |\n";
    }
  }
  if (!comparison.skipped.empty()) {
    md << "\nSkipped:\n\n";
    for (const std::string& why : comparison.skipped) md << "- " << why << "\n";
  }
  return md.str();
}

// One scenario of a comparison: how its trials run.
struct Scenario {
  std::string disturb;          // the wandering agent, or empty
  bool obstacles_move = false;  // the scene's moving bodies move
};

// The scenarios that apply to a run's world, and why the others do not.
std::vector<Scenario> scenarios_of(const spec::ExperimentSpec& run_spec, const std::string& agent,
                                   std::vector<std::string>& skipped) {
  std::vector<Scenario> scenarios = {{"", false}};
  if (!run_spec.disturbance.empty() && run_spec.disturbance != agent) {
    scenarios.push_back({run_spec.disturbance, false});
  } else {
    skipped.push_back("wandering: the run's experiment '" + run_spec.name +
                      "' names no disturbance agent besides '" + agent + "'");
  }
  if (!run_spec.world.scene.moving_bodies.empty()) {
    scenarios.push_back({"", true});
  } else {
    skipped.push_back("moving-obstacles: the run's scene '" + run_spec.world.scene.name +
                      "' has no moving bodies");
  }
  return scenarios;
}

// Every model's result for one planner, cost and scenario, as one result: the trials in
// model order, counts summed, means over all trials.
PlannerSummary pool(const std::vector<const PlanTrialResult*>& parts) {
  PlannerSummary summary;
  const PlanTrialResult& first = *parts.front();
  summary.planner = first.planner;
  summary.off_plan_cost = first.off_plan_cost;
  summary.scenario = first.scenario;
  PlanTrialResult& pooled = summary.pooled;
  pooled.planner = first.planner;
  pooled.off_plan_cost = first.off_plan_cost;
  pooled.agent = first.agent;
  pooled.model = parts.size() == 1 ? first.model : "(pooled)";
  pooled.scene = first.scene;
  pooled.scenario = first.scenario;
  pooled.disturb_part = first.disturb_part;
  pooled.seed = first.seed;
  double checks = 0.0, plan_ms = 0.0;
  int queries = 0;
  for (size_t model = 0; model < parts.size(); ++model) {
    const PlanTrialResult* part = parts[model];
    for (const TrialRun& run : part->runs) {
      pooled.runs.push_back(run);
      summary.run_model.push_back(static_cast<int>(model));
    }
    for (TrialFailure failure : part->failed_trials) pooled.failed_trials.push_back(failure);
    pooled.goals_skipped += part->goals_skipped;
    pooled.start_redraws += part->start_redraws;
    summary.reach_rate.push_back(part->reach_rate);
    summary.first_attempt_rate.push_back(part->first_attempt_rate);
    summary.off_plan_step_share.push_back(part->off_plan_step_share);
    summary.mean_robot_seconds.push_back(part->mean_robot_seconds);
    // Means per query, weighted by each part's queries.
    plan_ms += part->plan_wall_ms * part->queries;
    if (part->query_validity_checks) checks += *part->query_validity_checks * part->queries;
    queries += part->queries;
  }
  summarise(pooled, 0, 0, false);
  pooled.queries = queries;
  pooled.plan_wall_ms = queries > 0 ? plan_ms / queries : 0.0;
  if (first.planner == Planner::kPrm && queries > 0)
    pooled.query_validity_checks = checks / queries;
  return summary;
}

// Two planners' pooled trials, matched by model and pair.
PairedComparison paired(const PlannerSummary& a, const PlannerSummary& b) {
  PairedComparison test;
  test.scenario = a.scenario;
  test.first = a.planner;
  test.first_cost = a.off_plan_cost;
  test.second = b.planner;
  std::vector<bool> first_ok, second_ok;
  std::vector<double> first_s, second_s;
  // Runs are in model order, each model's in pair order; a pair one planner skipped the
  // other skipped too (fair goals are decided before any trial, the same for both).
  if (a.pooled.runs.size() != b.pooled.runs.size()) {
    throw std::logic_error("paired test: the planners ran different numbers of trials");
  }
  const size_t n = a.pooled.runs.size();
  for (size_t i = 0; i < n; ++i) {
    const TrialRun& x = a.pooled.runs[i];
    const TrialRun& y = b.pooled.runs[i];
    if (a.run_model[i] != b.run_model[i] || x.pair != y.pair || x.goal != y.goal) {
      throw std::logic_error("paired test: the planners' trials are not on the same pairs");
    }
    if (x.start != y.start) {
      ++test.unpaired;
      continue;
    }
    first_ok.push_back(x.first_attempt);
    second_ok.push_back(y.first_attempt);
    if (x.reached && y.reached) {
      first_s.push_back(x.robot_seconds);
      second_s.push_back(y.robot_seconds);
    }
  }
  test.pairs = static_cast<int>(first_ok.size());
  test.both_reached = static_cast<int>(first_s.size());
  test.first_attempt = mcnemar_exact(first_ok, second_ok);
  test.robot_seconds = wilcoxon_signed_rank(first_s, second_s);
  return test;
}

nlohmann::json per_model_json(const PlannerSummary& summary) {
  const auto list = [](const std::vector<std::optional<double>>& values) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& v : values) out.push_back(v ? nlohmann::json(*v) : nlohmann::json());
    return out;
  };
  return {{"reach_rate", summary.reach_rate},
          {"first_attempt_rate", summary.first_attempt_rate},
          {"off_plan_step_share", list(summary.off_plan_step_share)},
          {"mean_robot_seconds", list(summary.mean_robot_seconds)}};
}

}  // namespace

nlohmann::json to_json(const PlannerComparison& comparison) {
  nlohmann::json j;
  j["agent"] = comparison.agent;
  j["trials"] = comparison.trials;
  j["seed"] = comparison.seed;
  j["models"] = nlohmann::json::array();
  for (const ModelComparison& model : comparison.models) {
    nlohmann::json pair_list = nlohmann::json::array();
    for (const TrialPair& pair : model.pairs) pair_list.push_back({pair.start, pair.goal});
    nlohmann::json runs = nlohmann::json::array();
    for (const PlanTrialResult& run : model.runs) runs.push_back(to_json(run));
    j["models"].push_back({{"run_dir", model.run_dir},
                           {"model", model.model},
                           {"seed", model.seed},
                           {"pairs", pair_list},
                           {"runs", runs}});
  }
  j["runs"] = nlohmann::json::array();
  for (const PlannerSummary& summary : comparison.summaries) {
    nlohmann::json run = to_json(summary.pooled);
    run.erase("runs");
    run.erase("failed_trials");
    run["models"] = summary.reach_rate.size();
    run["per_model"] = per_model_json(summary);
    j["runs"].push_back(std::move(run));
  }
  j["tests"] = nlohmann::json::array();
  for (const PairedComparison& t : comparison.tests) {
    j["tests"].push_back({{"scenario", t.scenario},
                          {"first", planner_name(t.first)},
                          {"first_off_plan_cost", t.first_cost},
                          {"second", planner_name(t.second)},
                          {"pairs", t.pairs},
                          {"unpaired", t.unpaired},
                          {"both_reached", t.both_reached},
                          {"mcnemar",
                           {{"only_first", t.first_attempt.only_first},
                            {"only_second", t.first_attempt.only_second},
                            {"p_value", t.first_attempt.p_value}}},
                          {"wilcoxon_robot_seconds",
                           {{"pairs", t.robot_seconds.pairs},
                            {"positive_rank_sum", t.robot_seconds.positive_rank_sum},
                            {"median_difference_s", t.robot_seconds.median_difference},
                            {"p_value", t.robot_seconds.p_value}}}});
  }
  j["skipped"] = comparison.skipped;
  return j;
}

namespace {

// What a comparison settles before any trial: the scenarios of the runs' world and the
// planners to run, mdp at each extra cost after the three.
struct ComparisonSetup {
  std::vector<Scenario> scenarios;
  bool moving_bodies = false;  // the world has some to hold still in the static scenario
  std::vector<std::pair<Planner, double>> planners;  // planner, off-plan cost
};

// Stage 1: everything that can be refused is refused before anything runs: the options,
// every model, and the scenarios, which must be the same for all (one experiment's seeds).
// Fills the comparison's agent, models (with their pairs) and skipped scenarios.
ComparisonSetup resolve_comparison(const ComparisonOptions& options,
                                   PlannerComparison& comparison) {
  if (options.run_dirs.empty()) throw std::invalid_argument("--model: no run directory given");
  if (options.trials < 1) throw std::invalid_argument("--trials must be a whole number >= 1");
  ComparisonSetup setup;
  setup.planners = {{Planner::kMdp, 0.0}, {Planner::kGraph, 0.0}, {Planner::kPrm, 0.0}};
  for (double cost : options.off_plan_costs) {
    if (!(cost > 0.0 && cost <= 100.0)) {
      throw std::invalid_argument("--off-plan-costs: each cost must be in (0, 100]");
    }
    setup.planners.push_back({Planner::kMdp, cost});
  }
  comparison.trials = options.trials;
  comparison.seed = options.seed;
  std::string experiment;
  std::vector<fs::path> seen;
  for (const std::string& run_dir : options.run_dirs) {
    std::error_code error;
    const fs::path canonical = fs::weakly_canonical(run_dir, error);
    if (std::find(seen.begin(), seen.end(), canonical) != seen.end()) {
      throw std::invalid_argument("--model " + run_dir +
                                  ": given twice; its pairs would count twice in the tests");
    }
    seen.push_back(canonical);
    const spec::ExperimentSpec run_spec = read_run_spec(run_dir, options.robots_dir);
    if (comparison.agent.empty()) {
      comparison.agent = options.agent.empty() ? run_spec.agents.at(0).name : options.agent;
      experiment = run_spec.name;
      setup.scenarios = scenarios_of(run_spec, comparison.agent, comparison.skipped);
      setup.moving_bodies = !run_spec.world.scene.moving_bodies.empty();
    } else if (run_spec.name != experiment) {
      throw std::invalid_argument("--model " + run_dir + ": a run of experiment '" + run_spec.name +
                                  "', the first is of '" + experiment +
                                  "'; compare models of one experiment");
    }
    ModelComparison model;
    model.run_dir = run_dir;
    model.model = find_model_file(run_dir, comparison.agent);
    const agent::LoadedModel loaded = load_model_file(model.model);
    // Each model its own pairs and world seed: the models are replicates, and a planner
    // that ignores the model (prm) must not see the same trials once per model.
    model.seed = options.seed + comparison.models.size();
    model.pairs = draw_trial_pairs(loaded.model, std::nullopt, options.trials, model.seed);
    comparison.models.push_back(std::move(model));
  }
  return setup;
}

// Stage 2: every planner in every scenario on each model's pairs.
void run_comparison_trials(const ComparisonOptions& options, const ComparisonSetup& setup,
                           PlannerComparison& comparison) {
  for (ModelComparison& model : comparison.models) {
    for (const Scenario& scenario : setup.scenarios) {
      for (const auto& [planner, cost] : setup.planners) {
        PlanTrialOptions trial;
        trial.run_dir = model.run_dir;
        trial.agent = comparison.agent;
        trial.seed = model.seed;
        trial.planner = planner;
        trial.off_plan_cost = cost;
        trial.disturb_part = scenario.disturb;
        // Only a world with moving bodies has any to hold still.
        trial.obstacles_move = scenario.obstacles_move || !setup.moving_bodies;
        trial.pairs = model.pairs;
        trial.prm = options.prm;
        trial.robots_dir = options.robots_dir;
        trial.reactive_config_path = options.reactive_config_path;
        model.runs.push_back(run_plan_trials(trial));
      }
    }
  }
}

// Stage 3: pooled per planner and scenario, in the runs' order; then the paired tests.
void summarise_comparison(const ComparisonSetup& setup, PlannerComparison& comparison) {
  const size_t per_model = comparison.models.front().runs.size();
  for (size_t r = 0; r < per_model; ++r) {
    std::vector<const PlanTrialResult*> parts;
    for (const ModelComparison& model : comparison.models) parts.push_back(&model.runs[r]);
    comparison.summaries.push_back(pool(parts));
  }
  const size_t planners = setup.planners.size();
  for (size_t s = 0; s < setup.scenarios.size(); ++s) {
    const PlannerSummary* base = &comparison.summaries[s * planners];
    comparison.tests.push_back(paired(base[0], base[1]));  // mdp, graph
    comparison.tests.push_back(paired(base[0], base[2]));  // mdp, prm
    comparison.tests.push_back(paired(base[1], base[2]));  // graph, prm
    // The knob: mdp at each extra cost against graph.
    for (size_t c = 3; c < planners; ++c) comparison.tests.push_back(paired(base[c], base[1]));
  }
}

// Stage 4, the edge: JSON and Markdown files, and the figures.
void write_comparison(const ComparisonOptions& options, const PlannerComparison& comparison,
                      const fs::path& out) {
  write_file_atomically((out / "planners.json").string(), to_json(comparison).dump(1) + "\n");
  write_file_atomically((out / "planners.md").string(), markdown_tables(comparison));
  if (options.python.empty()) return;
  const int status =
      run_figure_script("plot_planners.py",
                        {(out / "planners.json").string(), (out / "planners.png").string(),
                         (out / "planner_tradeoff.png").string()},
                        options.python);
  if (status != 0) {
    throw std::runtime_error("scripts/plot_planners.py failed (exit " + std::to_string(status) +
                             "); planners.md and planners.json are written in '" + out.string() +
                             "'");
  }
}

}  // namespace

PlannerComparison run_planner_comparison(const ComparisonOptions& options,
                                         const std::string& out_dir) {
  if (out_dir.empty()) throw std::invalid_argument("--out: no output directory given");
  PlannerComparison comparison;
  const ComparisonSetup setup = resolve_comparison(options, comparison);
  const fs::path out(out_dir);
  std::error_code error;
  if (!fs::is_directory(out)) {
    fs::create_directory(out, error);
    if (error || !fs::is_directory(out)) {
      throw std::runtime_error("--out: cannot create directory '" + out_dir + "'");
    }
  }
  run_comparison_trials(options, setup, comparison);
  summarise_comparison(setup, comparison);
  write_comparison(options, comparison, out);
  return comparison;
}

}  // namespace curious::evaluation
