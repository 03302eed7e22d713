#include "experiments/plan_trials.h"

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
#include "experiments/exploration.h"
#include "experiments/figure_scripts.h"
#include "experiments/icub_rig.h"
#include "experiments/output_dir.h"
#include "experiments/part_agent.h"
#include "experiments/plan_validity.h"
#include "planning/planner.h"
#include "planning/prm_planner.h"
#include "robot/mjcf.h"

namespace curious::experiments {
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

agent::LoadedModel load_model_file(const std::string& path) {
  try {
    return agent::load_model(path);
  } catch (const std::exception& e) {
    // load_model's messages start with the path; say it if one ever does not.
    std::string message = robot::one_line(e.what());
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

nlohmann::json mean_or_null(double sum, int count) {
  return count > 0 ? nlohmann::json(sum / count) : nlohmann::json();
}

// Everything one call of run_plan_trials drives: the rig, the arm's map between states and
// joints, and the torso's wandering when the workspace is disturbed.
class TrialBench {
 public:
  TrialBench(Rig rig, const agent::StateSpace& space, const std::string& agent,
             const std::vector<std::string>& joints, bool disturb, std::uint64_t seed)
      : rig_(std::move(rig)), controller_(*rig_.controller), torso_rng_(seed * 31 + 7) {
    arm_ = std::make_unique<PartAgent>(agent, controller_, agent, joints, space,
                                       agent::ExplorerKind::kRandom, seed);
    const auto& part_joints = controller_.part_joints(arm_->part());
    for (const auto& name : joints) {
      const int robot_index = controller_.robot().joint_index(name);
      learned_robot_.push_back(robot_index);
      learned_in_part_.push_back(static_cast<int>(
          std::find(part_joints.begin(), part_joints.end(), robot_index) - part_joints.begin()));
    }
    if (disturb) {
      const AgentSpec torso = table_agents()[0];
      torso_ = std::make_unique<PartAgent>(
          torso.name, controller_, torso.part, torso.learned_joints,
          agent::StateSpace::lattice(3, {0.25, 0.5, 0.75},
                                     {-1, agent::TieRule::kRandom, tie_seed_for_run(seed)}),
          agent::ExplorerKind::kRandom, seed);
      // The torso starts its wandering from its middle state, the PRM is built there.
      const std::vector<double> middle = {0.5, 0.5, 0.5};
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
    const int action = std::uniform_int_distribution<int>(0, space.k() - 1)(torso_rng_);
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

nlohmann::json run_plan_trials(const PlanTrialOptions& options) {
  if (options.planner != "mdp" && options.planner != "graph" && options.planner != "prm") {
    throw std::invalid_argument("--planner must be mdp, graph or prm, not '" + options.planner +
                                "'");
  }
  if (!options.disturb.empty() && options.disturb != "torso") {
    throw std::invalid_argument("--disturb must be torso, not '" + options.disturb + "'");
  }
  const bool disturb = !options.disturb.empty();
  if (disturb && options.agent == "torso") {
    throw std::invalid_argument("--disturb torso moves the torso: plan for an arm");
  }
  if (options.pairs.empty() && options.trials < 1) {
    throw std::invalid_argument("--trials must be a whole number >= 1");
  }
  if (options.start_attempts < 1 || options.start_redraws < 0) {
    throw std::invalid_argument("start_attempts must be >= 1 and start_redraws >= 0");
  }

  const std::string path = find_model_file(options.run_dir, options.agent);
  const agent::LoadedModel loaded = load_model_file(path);
  const agent::StateSpace& space = loaded.space();
  const std::optional<int> fixed_goal = parse_goal(options.goal, space.num_states());

  std::string scene_text = options.scene;
  if (scene_text.empty()) {
    const auto& metadata = loaded.metadata;
    const bool has_scene =
        metadata.is_object() && metadata.contains("scene") && metadata["scene"].is_string();
    scene_text = disturb ? "table" : has_scene ? metadata["scene"].get<std::string>() : "alone";
  }
  const Scene scene = parse_scene(scene_text);
  if (disturb && scene != Scene::kTable) {
    throw std::invalid_argument(
        "--disturb torso needs the table scene: alone, the torso carries the arm and disturbs "
        "nothing");
  }

  const std::vector<TrialPair> pairs =
      options.pairs.empty()
          ? draw_trial_pairs(loaded.model, fixed_goal, options.trials, options.seed)
          : options.pairs;
  for (const TrialPair& pair : pairs) {
    if (pair.start < 0 || pair.start >= space.num_states() || pair.goal < 0 ||
        pair.goal >= space.num_states() || pair.start == pair.goal) {
      throw std::invalid_argument("start/goal pair (" + std::to_string(pair.start) + ", " +
                                  std::to_string(pair.goal) +
                                  ") names a state that does not exist or one state twice");
    }
  }

  // Plans are tried on the robot the model was learned on, imperfections included.
  double recorded = 1.0;
  if (loaded.metadata.is_object() && loaded.metadata.contains("imperfection")) {
    const auto& value = loaded.metadata["imperfection"];
    if (!value.is_number() || !(value.get<double>() >= 0.0 && value.get<double>() <= 10.0)) {
      throw std::runtime_error(path + ": metadata 'imperfection' must be a number in [0, 10]");
    }
    recorded = value.get<double>();
  }
  Rig rig = make_icub_rig({.scene = scene,
                           .seed = options.seed,
                           .model_dir = options.models_dir,
                           .reactive_config_path = options.reactive_config_path,
                           .imperfection = recorded});
  const std::vector<std::string> joints =
      checked_joints(loaded, path, options.agent, *rig.controller);
  TrialBench bench(std::move(rig), space, options.agent, joints, disturb, options.seed);

  std::vector<planning::JointInterval> bounds;
  for (const auto& joint : loaded.metadata["joints"]) {
    bounds.push_back({joint["lower_deg"].get<double>(), joint["upper_deg"].get<double>()});
  }

  planning::GraphPlanner distances(space);
  std::unique_ptr<planning::DiscretePlanner> discrete;
  std::unique_ptr<PartValidity> validity;
  std::unique_ptr<planning::PrmPlanner> prm;
  nlohmann::json result;
  if (options.planner == "mdp") {
    discrete = std::make_unique<planning::MdpPlanner>(loaded.model);
  } else if (options.planner == "graph") {
    discrete = std::make_unique<planning::GraphPlanner>(space);
  } else {
    const std::string scene_path = scene_model_path(scene, options.models_dir);
    validity = std::make_unique<PartValidity>(scene_path, bench.controller(), bench.arm().part(),
                                              bench.learned_robot_joints(),
                                              bench.held_configuration(), options.prm.clearance_m);
    planning::PrmOptions prm_options;
    // OMPL's seed generator refuses 0.
    prm_options.seed = static_cast<std::uint32_t>(options.seed % 0xFFFFFFFFull) + 1;
    prm_options.build_vertices = options.prm.vertices;
    prm_options.build_time_s = options.prm.build_cap_s;
    prm_options.resolution_deg = options.prm.resolution_deg;
    prm = std::make_unique<planning::PrmPlanner>(bounds, *validity, prm_options);
    prm->build();
    const planning::PrmBuildCost& cost = prm->build_cost();
    result["build"] = {{"validity_checks", cost.validity_checks},
                       {"wall_s", cost.wall_time_s},
                       {"vertices", cost.vertices},
                       {"edges", cost.edges},
                       {"components", cost.components}};
  }

  nlohmann::json runs = nlohmann::json::array();
  nlohmann::json failures = nlohmann::json::array();
  int reached = 0, redraws = 0;
  double steps_sum = 0.0, robot_sum = 0.0, plan_ms_sum = 0.0;
  std::uint64_t query_checks = 0;
  const std::vector<int> visited = visited_states(loaded.model);
  for (size_t t = 0; t < pairs.size(); ++t) {
    const int goal = pairs[t].goal;
    int start = pairs[t].start;
    // A start the arm cannot get to is replaced from a stream of the trial's own, so runs of
    // different planners on the same pairs replace it the same way.
    std::mt19937_64 redraw_rng(options.seed * 0x2545F4914F6CDD1Dull + t);
    for (int draw = 0;; ++draw) {
      int state = -1;
      for (int attempt = 0; attempt < options.start_attempts && state != start; ++attempt) {
        state = bench.act(bench.arm().attractor_for(start), false);
      }
      if (state == start) break;
      if (draw == options.start_redraws) {
        throw std::runtime_error("trial " + std::to_string(t) + ": no start state reached in " +
                                 std::to_string(draw + 1) + " draws");
      }
      ++redraws;
      start = draw_other(visited, goal, redraw_rng);
    }

    distances.plan(goal);
    const int graph_steps = distances.steps_to_goal()[start];
    const int limit = 3 * std::max(graph_steps, 0) + 10;
    const double robot_start = bench.robot_s();
    int steps = 0;
    int final_state = start;
    std::string reason;
    double plan_ms = 0.0;
    if (discrete) {
      const auto plan_start = Clock::now();
      discrete->plan(goal);
      plan_ms = ms_since(plan_start);
      const planning::Execution run = planning::execute_plan(
          *discrete, start,
          [&](int state, int action) {
            return bench.act(bench.arm().attractor_for(space.goal(state, action)), disturb);
          },
          limit);
      steps = static_cast<int>(run.actions.size());
      final_state = run.states.back();
      if (!run.reached_goal) reason = steps >= limit ? "step limit" : "no action from here";
    } else {
      const auto start_deg = sample_deg(space, start, bounds);
      const auto goal_deg = sample_deg(space, goal, bounds);
      const auto plan_start = Clock::now();
      const planning::PrmQueryResult query =
          prm->plan(start_deg, goal_deg, options.prm.query_time_limit_s);
      plan_ms = ms_since(plan_start);
      query_checks += query.validity_checks;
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
    const bool ok = final_state == goal;
    plan_ms_sum += plan_ms;
    if (ok) {
      ++reached;
      steps_sum += steps;
      robot_sum += robot_s;
    } else {
      failures.push_back({{"trial", t},
                          {"start", start},
                          {"goal", goal},
                          {"final_state", final_state},
                          {"steps", steps},
                          {"reason", reason}});
    }
    runs.push_back({{"start", start},
                    {"goal", goal},
                    {"reached", ok},
                    {"steps", steps},
                    {"graph_steps", graph_steps},
                    {"robot_seconds", robot_s},
                    {"plan_wall_ms", plan_ms}});
  }

  const int trials = static_cast<int>(pairs.size());
  result["planner"] = options.planner;
  result["agent"] = options.agent;
  result["model"] = path;
  result["scene"] = scene_name(scene);
  result["disturb"] = disturb ? options.disturb : "none";
  result["seed"] = options.seed;
  result["trials"] = trials;
  result["reached"] = reached;
  result["reach_rate"] = static_cast<double>(reached) / trials;
  result["mean_steps"] = mean_or_null(steps_sum, reached);
  result["mean_robot_seconds"] = mean_or_null(robot_sum, reached);
  result["plan_wall_ms"] = plan_ms_sum / trials;
  if (prm) result["query_validity_checks"] = static_cast<double>(query_checks) / trials;
  if (disturb) result["torso_moves"] = bench.torso_moves();
  result["start_redraws"] = redraws;
  result["failures"] = failures;
  result["runs"] = runs;
  return result;
}

namespace {

std::string fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, value);
  return buffer;
}

std::string number_or_dash(const nlohmann::json& value, int digits) {
  return value.is_number() ? fixed(value.get<double>(), digits) : "-";
}

std::string markdown_table(const nlohmann::json& comparison) {
  std::ostringstream md;
  md << "# Planners on the same start/goal pairs\n\n"
     << "Model: `" << comparison["model"].get<std::string>() << "`, agent "
     << comparison["agent"].get<std::string>() << ", " << comparison["trials"]
     << " pairs from seed " << comparison["seed"]
     << ". Steps and robot time are means over the trials that reached; "
     << "plan time is the mean wall time of one query.\n\n"
     << "| planner | scene | reach rate | mean steps | mean robot time (s) | plan time per query "
        "(ms) |\n"
     << "|---|---|---|---|---|---|\n";
  for (const auto& run : comparison["runs"]) {
    const std::string scene = run["scene"].get<std::string>() +
                              (run["disturb"] == "none" ? " (static)" : " + moving torso");
    md << "| " << run["planner"].get<std::string>() << " | " << scene << " | "
       << run["reached"].get<int>() << "/" << run["trials"].get<int>() << " ("
       << fixed(100.0 * run["reach_rate"].get<double>(), 0) << " %) | "
       << number_or_dash(run["mean_steps"], 2) << " | "
       << number_or_dash(run["mean_robot_seconds"], 1) << " | "
       << fixed(run["plan_wall_ms"].get<double>(), 3) << " |\n";
  }
  md << "\nPRM build cost (once per scene, before any query):\n\n"
     << "| scene | validity checks | wall time (s) | vertices | edges | components |\n"
     << "|---|---|---|---|---|---|\n";
  for (const auto& run : comparison["runs"]) {
    if (!run.contains("build")) continue;
    const auto& b = run["build"];
    const std::string scene = run["scene"].get<std::string>() +
                              (run["disturb"] == "none" ? " (static)" : " + moving torso");
    md << "| " << scene << " | " << b["validity_checks"] << " | "
       << fixed(b["wall_s"].get<double>(), 2) << " | " << b["vertices"] << " | " << b["edges"]
       << " | " << b["components"] << " |\n";
  }
  return md.str();
}

}  // namespace

nlohmann::json run_planner_comparison(const ComparisonOptions& options,
                                      const std::string& out_dir) {
  if (out_dir.empty()) throw std::invalid_argument("--out: no output directory given");
  // Everything that can be refused is refused before anything runs.
  const std::string path = find_model_file(options.run_dir, options.agent);
  const agent::LoadedModel loaded = load_model_file(path);
  const std::vector<TrialPair> pairs =
      draw_trial_pairs(loaded.model, std::nullopt, options.trials, options.seed);
  if (!options.static_scene.empty()) parse_scene(options.static_scene);
  const fs::path out(out_dir);
  std::error_code error;
  if (!fs::is_directory(out)) {
    fs::create_directory(out, error);
    if (error || !fs::is_directory(out)) {
      throw std::runtime_error("--out: cannot create directory '" + out_dir + "'");
    }
  }

  nlohmann::json comparison;
  comparison["model"] = path;
  comparison["agent"] = options.agent;
  comparison["trials"] = options.trials;
  comparison["seed"] = options.seed;
  nlohmann::json pair_list = nlohmann::json::array();
  for (const TrialPair& pair : pairs) pair_list.push_back({pair.start, pair.goal});
  comparison["pairs"] = pair_list;
  comparison["runs"] = nlohmann::json::array();
  for (const std::string disturb : {"", "torso"}) {
    for (const std::string planner : {"mdp", "graph", "prm"}) {
      PlanTrialOptions trial;
      trial.run_dir = options.run_dir;
      trial.agent = options.agent;
      trial.seed = options.seed;
      trial.planner = planner;
      trial.scene = disturb.empty() ? options.static_scene : "table";
      trial.disturb = disturb;
      trial.pairs = pairs;
      trial.prm = options.prm;
      trial.models_dir = options.models_dir;
      trial.reactive_config_path = options.reactive_config_path;
      comparison["runs"].push_back(run_plan_trials(trial));
    }
  }

  write_file_atomically((out / "planners.json").string(), comparison.dump(1) + "\n");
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

}  // namespace curious::experiments
