#include "experiments/exploration.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "agent/model_io.h"
#include "experiments/output_dir.h"

namespace curious::experiments {
namespace {

const std::vector<std::string> kArmLearned = {"shoulder_pitch", "shoulder_roll", "shoulder_yaw",
                                              "elbow"};

std::vector<std::string> with_prefix(const std::string& prefix,
                                     const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (const auto& name : names) out.push_back(prefix + name);
  return out;
}

bool is_snapshot(int transitions) {
  if (transitions == 0 || transitions == 250 || transitions == 500) return true;
  return transitions >= 1000 && transitions % 1000 == 0;
}

// Everything recorded about one agent during a run.
struct AgentRun {
  std::unique_ptr<PartAgent> agent;
  int state = 0, action = 0, goal = 0;
  double action_started_s = 0.0;
  int transitions = 0;
  int settled = 0, timeouts = 0, deflected = 0;
  std::set<int> states_visited;
  int state_actions_tried = 0;
  std::optional<int> first_full_coverage;
  nlohmann::json coverage = nlohmann::json::array();
  std::ofstream transitions_csv;
  std::ofstream rewards_csv;
  std::string model_path;

  void write_reward_snapshot() {
    const auto rewards = agent->explorer().model().rewards();
    for (size_t sa = 0; sa < rewards.size(); ++sa) {
      rewards_csv << transitions << ',' << sa << ',' << std::setprecision(10) << rewards[sa]
                  << '\n';
    }
    rewards_csv.flush();
  }
};

std::ofstream open_for_writing(const std::string& path) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  return out;
}

void draw_progress(int done, int total, double wall_s) {
  const int width = 40;
  const int filled = total > 0 ? width * done / total : width;
  std::fprintf(stderr, "\r[%.*s%*s] %d/%d transitions, %.1f s", filled,
               "########################################", width - filled, "", done, total, wall_s);
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace

AgentSpec single_arm_agent() {
  return {"right_arm", "right_arm", with_prefix("r_", kArmLearned), ""};
}

std::vector<AgentSpec> table_agents() {
  return {{"torso", "torso", {"torso_pitch", "torso_roll", "torso_yaw"}, ""},
          {"left_arm", "left_arm", with_prefix("l_", kArmLearned), ""},
          {"right_arm", "right_arm", with_prefix("r_", kArmLearned), ""}};
}

ExplorationResult run_exploration(Rig& rig, const std::vector<AgentSpec>& specs,
                                  const ExplorationOptions& options, RunObserver* observer) {
  if (options.transitions <= 0) throw std::invalid_argument("--transitions must be positive");
  if (specs.empty()) throw std::invalid_argument("an exploration needs at least one agent");
  reactive::ReactiveController& controller = *rig.controller;
  const bool several = specs.size() > 1;
  // Agents (state spaces, sample files, explorer names) are made before the directory is
  // touched, so that bad input leaves an existing run as it was.
  std::vector<AgentRun> runs(specs.size());
  for (size_t i = 0; i < specs.size(); ++i) {
    const AgentSpec& spec = specs[i];
    const int dims = static_cast<int>(spec.learned_joints.size());
    const auto space = spec.samples_path.empty() ? agent::StateSpace::lattice(dims)
                                                 : agent::StateSpace::from_file(spec.samples_path);
    // Each agent draws from its own stream, derived from the run's seed.
    const std::uint64_t seed = options.seed * 0x9E3779B97F4A7C15ull + i + 1;
    runs[i].agent = std::make_unique<PartAgent>(spec.name, controller, spec.part,
                                                spec.learned_joints, space, options.explorer, seed);
  }
  prepare_run_directory(options.out_dir, options.overwrite);
  for (size_t i = 0; i < specs.size(); ++i) {
    const AgentSpec& spec = specs[i];
    AgentRun& run = runs[i];
    const std::string suffix = several ? "_" + spec.name : "";
    run.transitions_csv = open_for_writing(options.out_dir + "/transitions" + suffix + ".csv");
    run.transitions_csv
        << "transition,state,action,goal,next_state,start_robot_s,duration_s,end,reward\n";
    run.rewards_csv = open_for_writing(options.out_dir + "/rewards" + suffix + ".csv");
    run.rewards_csv << "transition,sa,reward\n";
    run.model_path = options.out_dir + "/model" + suffix + ".json";
    run.write_reward_snapshot();
  }

  auto start_next = [&](AgentRun& run) {
    agent::Explorer& explorer = run.agent->explorer();
    run.action = explorer.choose_action(run.state);
    run.goal = explorer.space().goal(run.state, run.action);
    run.action_started_s = controller.robot().time_s();
    controller.start_action(run.agent->part(), run.agent->attractor_for(run.goal));
  };
  for (AgentRun& run : runs) {
    run.state = run.agent->state_of_robot(controller.positions_deg());
    run.states_visited.insert(run.state);
    start_next(run);
  }

  const auto wall_start = std::chrono::steady_clock::now();
  const double robot_start_s = controller.robot().time_s();

  // The robot's pose once a second of robot time, for pictures of the run (Figure 8).
  std::ofstream poses_csv = open_for_writing(options.out_dir + "/poses.csv");
  poses_csv << "robot_s";
  for (const auto& spec : controller.robot().joints()) poses_csv << ',' << spec.name;
  poses_csv << '\n' << std::fixed << std::setprecision(2);
  double next_pose_s = robot_start_s;
  auto record_pose = [&] {
    const double now = controller.robot().time_s();
    if (now + 1e-9 < next_pose_s) return;
    next_pose_s += options.pose_interval_s;
    poses_csv << now;
    for (double q : controller.positions_deg()) poses_csv << ',' << q;
    poses_csv << '\n';
  };
  auto wall_seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  int total = 0;
  bool interrupted = false;
  const int progress_step = std::max(1, options.transitions / 200);
  while (total < options.transitions) {
    if (options.stop && options.stop->load()) {
      interrupted = true;
      break;
    }
    const auto ended = controller.tick();
    record_pose();
    if (observer) observer->on_tick(controller);
    for (const reactive::ActionOutcome& outcome : ended) {
      if (total >= options.transitions) break;
      size_t index = 0;
      while (runs[index].agent->part() != outcome.part) ++index;
      AgentRun& run = runs[index];
      agent::Explorer& explorer = run.agent->explorer();
      const int next_state = run.agent->state_of_part(outcome.final_deg);
      explorer.observe(run.state, run.action, next_state);
      ++run.transitions;
      ++total;
      const bool settled = outcome.end == reactive::ActionEnd::kSettled;
      settled ? ++run.settled : ++run.timeouts;
      if (next_state != run.goal) ++run.deflected;
      if (explorer.model().tries(run.state, run.action) == 1) ++run.state_actions_tried;
      run.states_visited.insert(next_state);
      if (!run.first_full_coverage &&
          run.state_actions_tried == explorer.space().num_state_actions()) {
        run.first_full_coverage = run.transitions;
      }
      run.coverage.push_back(
          {run.transitions, static_cast<int>(run.states_visited.size()), run.state_actions_tried});
      run.transitions_csv << run.transitions << ',' << run.state << ',' << run.action << ','
                          << run.goal << ',' << next_state << ',' << std::fixed
                          << std::setprecision(3) << run.action_started_s << ','
                          << outcome.duration_s << ',' << (settled ? "settled" : "timeout") << ','
                          << std::defaultfloat << std::setprecision(10)
                          << explorer.model().reward(run.state, run.action) << '\n';
      if (run.transitions % 100 == 0) run.transitions_csv.flush();
      if (is_snapshot(run.transitions)) run.write_reward_snapshot();
      if (observer) observer->on_transition(static_cast<int>(index), run.transitions, total);
      run.state = next_state;
      if (options.progress && (total % progress_step == 0 || total == options.transitions)) {
        draw_progress(total, options.transitions, wall_seconds());
      }
      if (total < options.transitions) start_next(run);
    }
    if (options.until_covered) {
      bool all_covered = true;
      for (const AgentRun& run : runs) all_covered = all_covered && run.first_full_coverage;
      if (all_covered) break;
    }
  }
  if (options.progress && interrupted) std::fprintf(stderr, "\ninterrupted\n");

  poses_csv.flush();
  const double wall_s = wall_seconds();
  const double robot_s = controller.robot().time_s() - robot_start_s;
  nlohmann::json agents = nlohmann::json::object();
  for (size_t i = 0; i < runs.size(); ++i) {
    AgentRun& run = runs[i];
    if (!is_snapshot(run.transitions)) run.write_reward_snapshot();
    run.transitions_csv.flush();
    const agent::TransitionModel& model = run.agent->explorer().model();
    nlohmann::json metadata = run.agent->metadata();
    metadata["experiment"] = options.experiment;
    metadata["explorer"] = options.explorer;
    metadata["seed"] = options.seed;
    metadata["scene"] = scene_name(options.scene);
    agent::save_model(run.model_path, run.agent->name(), model, metadata);

    nlohmann::json section;
    section["agent"] = run.agent->name();
    section["joints"] = run.agent->learned_joints();
    section["transitions"] = run.transitions;
    section["states_total"] = model.space().num_states();
    section["state_actions_total"] = model.space().num_state_actions();
    section["k"] = model.space().k();
    section["first_full_coverage"] =
        run.first_full_coverage ? nlohmann::json(*run.first_full_coverage) : nlohmann::json();
    section["states_visited"] = run.states_visited.size();
    section["state_actions_tried"] = run.state_actions_tried;
    section["settled"] = run.settled;
    section["timeouts"] = run.timeouts;
    section["deflected"] = run.deflected;
    section["coverage"] = run.coverage;
    section["tries"] = std::vector<int>(model.tries().begin(), model.tries().end());
    section["visits"] = std::vector<int>(model.visits().begin(), model.visits().end());
    if (observer) observer->add_to_summary(static_cast<int>(i), section);
    agents[run.agent->name()] = section;
  }

  nlohmann::json summary;
  summary["experiment"] = options.experiment;
  summary["explorer"] = options.explorer;
  summary["seed"] = options.seed;
  summary["scene"] = scene_name(options.scene);
  summary["transitions"] = total;
  summary["interrupted"] = interrupted;
  summary["until_covered"] = options.until_covered;
  summary["wall_seconds"] = wall_s;
  summary["robot_seconds"] = robot_s;
  if (several) {
    summary["agents"] = agents;
  } else {
    for (auto& [key, value] : agents.begin().value().items()) {
      if (key != "transitions") summary[key] = value;
    }
  }
  write_file_atomically(options.out_dir + "/summary.json", summary.dump(1) + "\n");
  return {summary, interrupted};
}

}  // namespace curious::experiments
