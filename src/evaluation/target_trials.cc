#include "evaluation/target_trials.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>

#include "agent/model_io.h"
#include "common/parse_number.h"
#include "common/seed_streams.h"
#include "evaluation/plan_validity.h"
#include "evaluation/run_model.h"
#include "exploration/part_agent.h"
#include "exploration/world.h"
#include "planning/target_plan.h"
#include "spec/experiment_spec.h"

namespace curious::evaluation {

void check_options(const TargetTrialOptions& options) {
  if (options.trials < 1) throw std::invalid_argument("trials must be a whole number >= 1");
  if (!(options.tolerance_deg > 0.0)) throw std::invalid_argument("tolerance_deg must be > 0");
  if (options.max_actions < 0) throw std::invalid_argument("max_actions must be >= 0");
}

namespace {

// What the run directory and the options settle before any rig is made.
struct TargetSetup {
  std::string agent;
  std::string part;
  std::string path;  // the model file
  agent::LoadedModel loaded;
  std::vector<std::string> joints;  // the model's learned joints
  experiments::WorldSpec world;
  std::string scene;
};

TargetSetup resolve(const TargetTrialOptions& options) {
  const spec::ExperimentSpec run_spec = read_run_spec(options.run_dir, options.robots_dir);
  const std::string agent = options.agent.empty() ? run_spec.agents.at(0).name : options.agent;
  const auto spec_agent =
      std::find_if(run_spec.agents.begin(), run_spec.agents.end(),
                   [&](const experiments::AgentSpec& a) { return a.name == agent; });
  if (spec_agent == run_spec.agents.end()) {
    throw std::invalid_argument("agent: the run has no agent '" + agent + "'");
  }
  const std::string path = find_model_file(options.run_dir, agent);
  TargetSetup setup{agent, spec_agent->part, path, load_model_file(path), {}, {}, {}};
  const nlohmann::json& metadata = setup.loaded.metadata;
  if (!metadata.is_object() || !metadata.contains("joints") || !metadata["joints"].is_array()) {
    throw std::runtime_error(path + ": metadata \"joints\" must list the learned joints");
  }
  for (const auto& joint : metadata["joints"]) {
    if (!joint.is_object() || !joint.contains("name") || !joint["name"].is_string()) {
      throw std::runtime_error(path + ": metadata \"joints\" entries need a name");
    }
    setup.joints.push_back(joint["name"]);
  }
  if (options.target_deg && options.target_deg->size() != setup.joints.size()) {
    throw std::invalid_argument("target_deg has " + std::to_string(options.target_deg->size()) +
                                " angles; the model learns " + std::to_string(setup.joints.size()) +
                                " joints");
  }
  const spec::ExperimentSpec world =
      options.scene.empty() ? run_spec : shipped_world(options.scene, run_spec, options.robots_dir);
  setup.world = world.world;
  setup.scene = world.world.scene.name;
  setup.world.imperfection = model_imperfection(setup.loaded, path);
  return setup;
}

// The part's agent on a rig, refusing a model whose joint ranges are not this robot's.
experiments::PartAgent make_arm(const TargetSetup& setup,
                                const reactive::ReactiveController& controller) {
  experiments::PartAgent arm(setup.agent, controller, setup.part, setup.joints);
  arm.check_space(setup.loaded.space());
  const nlohmann::json own = arm.metadata();
  const nlohmann::json& mine = own["joints"];
  const auto& theirs = setup.loaded.metadata["joints"];
  for (size_t i = 0; i < setup.joints.size(); ++i) {
    for (const char* key : {"lower_deg", "upper_deg"}) {
      if (!theirs[i].contains(key) || !theirs[i][key].is_number() ||
          std::abs(theirs[i][key].get<double>() - mine[i][key].get<double>()) > 1e-3) {
        throw std::runtime_error(setup.path + ": joint '" + setup.joints[i] +
                                 "' has another range in the model than on this robot");
      }
    }
  }
  return arm;
}

// Targets and starts, `trials` of each, valid configurations drawn from the seed alone.
struct Draws {
  std::vector<std::vector<double>> targets, starts;
};

Draws draw(const TargetTrialOptions& options, const TargetSetup& setup) {
  experiments::Rig rig = experiments::make_rig(setup.world, options.seed);
  const reactive::ReactiveController& controller = *rig.controller;
  const experiments::PartAgent arm = make_arm(setup, controller);
  std::vector<int> learned;
  for (const auto& name : setup.joints) learned.push_back(controller.robot().joint_index(name));
  const PartValidity validity(
      experiments::world_model(setup.world), controller, arm.part(), learned,
      arm.held_configuration(setup.loaded.space(), controller.positions_deg()));
  std::mt19937_64 rng(common::legacy::target_draws(options.seed));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto valid = [&](const char* what) {
    for (int attempt = 0; attempt < 100000; ++attempt) {
      std::vector<double> point(setup.joints.size());
      for (double& x : point) x = unit(rng);
      std::vector<double> q = arm.learned_deg_of(point);
      if (validity.is_valid(q)) return q;
    }
    throw std::runtime_error(std::string("no valid ") + what + " in 100000 draws");
  };
  Draws draws;
  for (int t = 0; t < options.trials; ++t) {
    draws.targets.push_back(options.target_deg ? *options.target_deg : valid("target"));
    draws.starts.push_back(valid("start"));
  }
  if (options.target_deg && !validity.is_valid(*options.target_deg)) {
    throw std::invalid_argument("target_deg is not a valid configuration: " +
                                validity.why_invalid(*options.target_deg));
  }
  return draws;
}

// The trial's rig, its arm moved to the start: a rig of its own, so the start does not
// depend on where earlier trials ended and every model (and the direct move) meets the
// same one.
struct TrialRig {
  experiments::Rig rig;
  std::unique_ptr<experiments::PartAgent> arm;
};

TrialRig trial_rig(const TargetTrialOptions& options, const TargetSetup& setup,
                   const std::vector<double>& start, int t) {
  TrialRig made{
      experiments::make_rig(setup.world, common::legacy::target_trial_rig(options.seed, t)),
      nullptr};
  made.arm = std::make_unique<experiments::PartAgent>(make_arm(setup, *made.rig.controller));
  made.rig.controller->run_action(made.arm->part(), made.arm->attractor_at(start));
  return made;
}

TargetTrialRun run_trial(const TargetTrialOptions& options, const TargetSetup& setup,
                         const std::vector<double>& target, const std::vector<double>& start,
                         int t) {
  TrialRig made = trial_rig(options, setup, start, t);
  reactive::ReactiveController& controller = *made.rig.controller;
  const experiments::PartAgent& arm = *made.arm;
  const agent::TransitionModel& model = setup.loaded.model;
  const agent::StateSpace& space = model.space();
  TargetTrialRun run;
  run.target_deg = target;
  run.start_deg = arm.learned_deg(controller.positions_deg());
  run.start_state = arm.state_of_robot(space, controller.positions_deg());
  const double robot_start = controller.robot().time_s();
  const std::vector<double> target_point = arm.normalised_part(arm.attractor_at(target));
  const planning::TargetPlan plan = planning::plan_to_target(
      model, target_point, run.start_state,
      [&](int s, int a) {
        const auto outcome =
            controller.run_action(arm.part(), arm.attractor_for(space, space.goal(s, a)));
        return arm.state_of_part(space, outcome.final_deg);
      },
      options.max_actions);
  run.goal_state = plan.goal_state;
  run.reached_goal_state = plan.execution.reached_goal;
  run.steps = static_cast<int>(plan.execution.actions.size());
  run.set_aside = static_cast<int>(plan.execution.set_aside.size());
  controller.run_action(arm.part(), arm.attractor_at(target));
  run.final_deg = arm.learned_deg(controller.positions_deg());
  run.final_distance_deg = agent::distance(run.final_deg, target);
  run.within_tolerance = run.final_distance_deg <= options.tolerance_deg;
  run.robot_seconds = controller.robot().time_s() - robot_start;

  TrialRig direct = trial_rig(options, setup, start, t);
  const double direct_start = direct.rig.controller->robot().time_s();
  direct.rig.controller->run_action(direct.arm->part(), direct.arm->attractor_at(target));
  run.direct_robot_seconds = direct.rig.controller->robot().time_s() - direct_start;
  run.direct_final_distance_deg =
      agent::distance(direct.arm->learned_deg(direct.rig.controller->positions_deg()), target);
  run.direct_within_tolerance = run.direct_final_distance_deg <= options.tolerance_deg;
  return run;
}

}  // namespace

std::optional<std::vector<double>> parse_target(const std::string& text) {
  if (text == "random") return std::nullopt;
  std::string spaced = text;
  std::replace(spaced.begin(), spaced.end(), ',', ' ');
  std::istringstream in(spaced);
  std::vector<double> angles;
  std::string field;
  while (in >> field) {
    const std::optional<double> value = common::parse_number(field);
    if (!value) throw std::invalid_argument("target: '" + field + "' is not an angle in degrees");
    angles.push_back(*value);
  }
  if (angles.empty()) {
    throw std::invalid_argument("target must be 'random' or angles in degrees, \"q1 q2 ...\"");
  }
  return angles;
}

TargetTrialResult run_target_trials(const TargetTrialOptions& options) {
  check_options(options);
  const TargetSetup setup = resolve(options);
  const Draws draws = draw(options, setup);
  TargetTrialResult result;
  result.agent = setup.agent;
  result.model = setup.path;
  result.scene = setup.scene;
  result.seed = options.seed;
  result.states = setup.loaded.space().num_states();
  result.tolerance_deg = options.tolerance_deg;
  std::vector<double> distances;
  double robot_s = 0.0;
  double direct_sum = 0.0, direct_robot_s = 0.0;
  for (int t = 0; t < options.trials; ++t) {
    result.runs.push_back(run_trial(options, setup, draws.targets[t], draws.starts[t], t));
    const TargetTrialRun& run = result.runs.back();
    result.within += run.within_tolerance ? 1 : 0;
    distances.push_back(run.final_distance_deg);
    robot_s += run.robot_seconds;
    result.direct_within += run.direct_within_tolerance ? 1 : 0;
    direct_sum += run.direct_final_distance_deg;
    direct_robot_s += run.direct_robot_seconds;
  }
  result.direct_mean_robot_seconds = direct_robot_s / options.trials;
  result.direct_within_rate = static_cast<double>(result.direct_within) / options.trials;
  result.direct_mean_final_distance_deg = direct_sum / options.trials;
  result.trials = options.trials;
  result.within_rate = static_cast<double>(result.within) / result.trials;
  double sum = 0.0;
  for (double d : distances) sum += d;
  result.mean_final_distance_deg = sum / result.trials;
  std::sort(distances.begin(), distances.end());
  const size_t n = distances.size();
  result.median_final_distance_deg =
      n % 2 ? distances[n / 2] : 0.5 * (distances[n / 2 - 1] + distances[n / 2]);
  result.mean_robot_seconds = robot_s / result.trials;
  return result;
}

nlohmann::json to_json(const TargetTrialResult& result) {
  nlohmann::json runs = nlohmann::json::array();
  for (const TargetTrialRun& run : result.runs) {
    runs.push_back({{"target_deg", run.target_deg},
                    {"start_deg", run.start_deg},
                    {"final_deg", run.final_deg},
                    {"start_state", run.start_state},
                    {"goal_state", run.goal_state},
                    {"reached_goal_state", run.reached_goal_state},
                    {"steps", run.steps},
                    {"set_aside", run.set_aside},
                    {"final_distance_deg", run.final_distance_deg},
                    {"within_tolerance", run.within_tolerance},
                    {"robot_seconds", run.robot_seconds},
                    {"direct_final_distance_deg", run.direct_final_distance_deg},
                    {"direct_within_tolerance", run.direct_within_tolerance},
                    {"direct_robot_seconds", run.direct_robot_seconds}});
  }
  return {{"agent", result.agent},
          {"model", result.model},
          {"scene", result.scene},
          {"seed", result.seed},
          {"states", result.states},
          {"tolerance_deg", result.tolerance_deg},
          {"trials", result.trials},
          {"within", result.within},
          {"within_rate", result.within_rate},
          {"mean_final_distance_deg", result.mean_final_distance_deg},
          {"median_final_distance_deg", result.median_final_distance_deg},
          {"mean_robot_seconds", result.mean_robot_seconds},
          {"direct_within", result.direct_within},
          {"direct_within_rate", result.direct_within_rate},
          {"direct_mean_final_distance_deg", result.direct_mean_final_distance_deg},
          {"direct_mean_robot_seconds", result.direct_mean_robot_seconds},
          {"runs", runs}};
}

}  // namespace curious::evaluation
