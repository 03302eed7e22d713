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
  // Robot time since the run's start at which the agent made its last transition.
  std::optional<double> finished_s;
  nlohmann::json coverage = nlohmann::json::array();
  std::ofstream transitions_csv;
  std::ofstream rewards_csv;
  std::string model_path;

  bool finished() const { return finished_s.has_value(); }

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

// SplitMix64's finaliser: spreads nearby seeds (1, 2, 3) over the whole range.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Stage 1: agents (state spaces, sample files, explorer names), made before the run
// directory is touched so that bad input leaves an existing run as it was.
std::vector<AgentRun> make_agent_runs(const reactive::ReactiveController& controller,
                                      const std::vector<AgentSpec>& specs,
                                      const ExplorationOptions& options) {
  std::vector<AgentRun> runs(specs.size());
  for (size_t i = 0; i < specs.size(); ++i) {
    const AgentSpec& spec = specs[i];
    const agent::Connectivity connectivity{spec.k, spec.ties, tie_seed_for_run(options.seed)};
    const int dims = static_cast<int>(spec.learned_joints.size());
    const auto space = spec.samples_path.empty()
                           ? agent::StateSpace::lattice(dims, spec.lattice, connectivity)
                           : agent::StateSpace::from_file(spec.samples_path, connectivity);
    const std::uint64_t seed = explorer_seed_for_run(options.seed, static_cast<int>(i));
    runs[i].agent =
        std::make_unique<PartAgent>(spec.name, controller, spec.part, spec.learned_joints, space,
                                    options.explorer, seed, options.value_iteration);
  }
  return runs;
}

// Stage 2: the per-agent files, with their headers and the first reward snapshot.
void open_agent_files(std::vector<AgentRun>& runs, const ExplorationOptions& options) {
  for (AgentRun& run : runs) {
    const std::string suffix = runs.size() > 1 ? "_" + run.agent->name() : "";
    run.transitions_csv = open_for_writing(options.out_dir + "/transitions" + suffix + ".csv");
    run.transitions_csv
        << "transition,state,action,goal,next_state,start_robot_s,duration_s,end,reward\n";
    run.rewards_csv = open_for_writing(options.out_dir + "/rewards" + suffix + ".csv");
    run.rewards_csv << "transition,sa,reward\n";
    run.model_path = options.out_dir + "/model" + suffix + ".json";
    run.write_reward_snapshot();
  }
}

// The robot's pose once per interval of robot time, for pictures of the run (Figure 8).
class PoseRecorder {
 public:
  PoseRecorder(const reactive::ReactiveController& controller, const std::string& path,
               double interval_s)
      : controller_(controller), out_(open_for_writing(path)), interval_s_(interval_s) {
    out_ << "robot_s";
    for (const auto& spec : controller.robot().joints()) out_ << ',' << spec.name;
    out_ << '\n' << std::fixed << std::setprecision(2);
    next_s_ = controller.robot().time_s();
  }

  void record() {
    const double now = controller_.robot().time_s();
    if (now + 1e-9 < next_s_) return;
    next_s_ += interval_s_;
    out_ << now;
    for (double q : controller_.positions_deg()) out_ << ',' << q;
    out_ << '\n';
  }

  void flush() { out_.flush(); }

 private:
  const reactive::ReactiveController& controller_;
  std::ofstream out_;
  double interval_s_;
  double next_s_ = 0.0;
};

// Stage 3, per ended action: the observation (s, a, s') and everything counted about it.
void record_transition(AgentRun& run, const reactive::ActionOutcome& outcome) {
  agent::Explorer& explorer = run.agent->explorer();
  const int next_state = run.agent->state_of_part(outcome.final_deg);
  explorer.observe(run.state, run.action, next_state);
  ++run.transitions;
  const bool settled = outcome.end == reactive::ActionEnd::kSettled;
  settled ? ++run.settled : ++run.timeouts;
  if (next_state != run.goal) ++run.deflected;
  if (explorer.model().tries(run.state, run.action) == 1) ++run.state_actions_tried;
  run.states_visited.insert(next_state);
  if (!run.first_full_coverage && run.state_actions_tried == explorer.space().num_state_actions()) {
    run.first_full_coverage = run.transitions;
  }
  run.coverage.push_back(
      {run.transitions, static_cast<int>(run.states_visited.size()), run.state_actions_tried});
  run.transitions_csv << run.transitions << ',' << run.state << ',' << run.action << ',' << run.goal
                      << ',' << next_state << ',' << std::fixed << std::setprecision(3)
                      << run.action_started_s << ',' << outcome.duration_s << ','
                      << (settled ? "settled" : "timeout") << ',' << std::defaultfloat
                      << std::setprecision(10) << explorer.model().reward(run.state, run.action)
                      << '\n';
  if (run.transitions % 100 == 0) run.transitions_csv.flush();
  if (is_snapshot(run.transitions)) run.write_reward_snapshot();
  run.state = next_state;
}

nlohmann::json graph_json(const agent::StateSpace& space) {
  const agent::GraphShape shape = space.graph_shape();
  return {{"in_degree_min", shape.in_degree_min},
          {"in_degree_median", shape.in_degree_median},
          {"in_degree_max", shape.in_degree_max},
          {"without_reverse", shape.without_reverse}};
}

// Stage 4: one agent's model file and its section of summary.json.
nlohmann::json finish_agent(AgentRun& run, const Rig& rig, const ExplorationOptions& options) {
  if (!is_snapshot(run.transitions)) run.write_reward_snapshot();
  run.transitions_csv.flush();
  const agent::TransitionModel& model = run.agent->explorer().model();
  nlohmann::json metadata = run.agent->metadata();
  metadata["experiment"] = options.experiment;
  metadata["explorer"] = agent::explorer_name(options.explorer);
  metadata["seed"] = options.seed;
  metadata["scene"] = rig.world.scene.name;
  metadata["imperfection"] = rig.world.imperfection;
  agent::save_model(run.model_path, run.agent->name(), model, metadata);

  nlohmann::json section;
  section["agent"] = run.agent->name();
  section["joints"] = run.agent->learned_joints();
  section["transitions"] = run.transitions;
  section["finished_robot_s"] = run.finished_s ? nlohmann::json(*run.finished_s) : nlohmann::json();
  section["states_total"] = model.space().num_states();
  section["state_actions_total"] = model.space().num_state_actions();
  section["k"] = model.space().k();
  section["tie_rule"] = agent::tie_rule_name(model.space().tie_rule());
  section["graph"] = graph_json(model.space());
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
  return section;
}

}  // namespace

const char* schedule_name(Schedule schedule) {
  return schedule == Schedule::kAsync ? "async" : "lockstep";
}

Schedule parse_schedule(const std::string& name) {
  if (name == "lockstep") return Schedule::kLockstep;
  if (name == "async") return Schedule::kAsync;
  throw std::invalid_argument("unknown schedule '" + name + "' (known: lockstep, async)");
}

std::uint64_t tie_seed_for_run(std::uint64_t seed) {
  // A constant of its own ("ties" in ASCII) keeps this stream apart from the explorers'.
  return mix(seed ^ 0x7469657300000000ull);
}

std::uint64_t explorer_seed_for_run(std::uint64_t seed, int agent) {
  // Each agent draws from its own stream, derived from the run's seed.
  return seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(agent) + 1;
}

namespace {

// The agent's next action from where its part is now, started on the controller.
void start_next(reactive::ReactiveController& controller, AgentRun& run) {
  agent::Explorer& explorer = run.agent->explorer();
  run.action = explorer.choose_action(run.state);
  run.goal = explorer.space().goal(run.state, run.action);
  run.action_started_s = controller.robot().time_s();
  controller.start_action(run.agent->part(), run.agent->attractor_for(run.goal));
}

// How the control loop ended.
struct LoopEnd {
  int transitions = 0;  // of all agents
  bool interrupted = false;
};

// Stage 3: the control loop. Every tick, ended actions become transitions; an agent done
// with its transitions holds its part; the schedule says when the others start again.
LoopEnd run_loop(reactive::ReactiveController& controller, std::vector<AgentRun>& runs,
                 const ExplorationOptions& options, RunObserver* observer,
                 const std::function<double()>& wall_seconds) {
  const double robot_start_s = controller.robot().time_s();
  // An agent is done with its N transitions, or (until_covered) at its first full coverage.
  auto done = [&](const AgentRun& run) {
    return run.transitions >= options.transitions ||
           (options.until_covered && run.first_full_coverage.has_value());
  };
  for (AgentRun& run : runs) {
    run.state = run.agent->state_of_robot(controller.positions_deg());
    run.states_visited.insert(run.state);
    start_next(controller, run);
  }
  PoseRecorder poses(controller, options.out_dir + "/poses.csv", options.pose_interval_s);
  const int all_transitions = options.transitions * static_cast<int>(runs.size());
  const int progress_step = std::max(1, all_transitions / 200);
  LoopEnd end;
  int finished = 0;
  while (finished < static_cast<int>(runs.size())) {
    if (options.stop && options.stop->load()) {
      end.interrupted = true;
      break;
    }
    const auto ended = controller.tick();
    poses.record();
    if (observer) observer->on_tick(controller);
    for (const reactive::ActionOutcome& outcome : ended) {
      size_t index = 0;
      while (runs[index].agent->part() != outcome.part) ++index;
      AgentRun& run = runs[index];
      record_transition(run, outcome);
      ++end.transitions;
      if (observer)
        observer->on_transition(static_cast<int>(index), run.transitions, end.transitions);
      if (options.progress &&
          (end.transitions % progress_step == 0 || end.transitions == all_transitions)) {
        draw_progress(end.transitions, all_transitions, wall_seconds());
      }
      if (done(run)) {
        run.finished_s = controller.robot().time_s() - robot_start_s;
        controller.hold_part(run.agent->part());
        ++finished;
      } else if (options.schedule == Schedule::kAsync) {
        start_next(controller, run);
      }
    }
    if (options.schedule == Schedule::kLockstep) {
      bool any_running = false;
      for (const AgentRun& run : runs) {
        any_running = any_running || controller.action_running(run.agent->part());
      }
      if (!any_running) {
        for (AgentRun& run : runs) {
          if (!run.finished()) start_next(controller, run);
        }
      }
    }
  }
  if (options.progress) {
    // A run that ends early (until_covered) or is stopped still ends the bar's line.
    if (end.interrupted)
      std::fprintf(stderr, "\ninterrupted\n");
    else if (end.transitions < all_transitions)
      std::fprintf(stderr, "\n");
  }
  poses.flush();
  return end;
}

// Stage 5: summary.json, the run's settings and every agent's section.
nlohmann::json run_summary(const Rig& rig, const std::vector<AgentSpec>& specs,
                           const std::vector<AgentRun>& runs, nlohmann::json agents,
                           const ExplorationOptions& options, const LoopEnd& end, double wall_s,
                           double robot_s) {
  nlohmann::json summary;
  summary["experiment"] = options.experiment;
  summary["explorer"] = agent::explorer_name(options.explorer);
  summary["seed"] = options.seed;
  summary["scene"] = rig.world.scene.name;
  // One rule for the run when its agents share it (every shipped experiment), else "mixed";
  // each agent's section names its own.
  std::string tie_rule = agent::tie_rule_name(specs[0].ties);
  for (const AgentSpec& spec : specs) {
    if (spec.ties != specs[0].ties) tie_rule = "mixed";
  }
  summary["tie_rule"] = tie_rule;
  summary["tie_seed"] = tie_seed_for_run(options.seed);
  summary["schedule"] = schedule_name(options.schedule);
  summary["imperfection"] = rig.world.imperfection;
  summary["interrupted"] = end.interrupted;
  summary["until_covered"] = options.until_covered;
  summary["wall_seconds"] = wall_s;
  summary["robot_seconds"] = robot_s;
  if (runs.size() > 1) {
    summary["transitions"] = options.transitions;  // per agent; each agent's own count below
    summary["agents"] = agents;
  } else {
    summary["transitions"] = runs[0].transitions;
    for (auto& [key, value] : agents.begin().value().items()) {
      if (key != "transitions") summary[key] = value;
    }
  }
  return summary;
}

}  // namespace

ExplorationResult run_exploration(Rig& rig, const std::vector<AgentSpec>& specs,
                                  const ExplorationOptions& options, RunObserver* observer) {
  if (options.transitions <= 0) throw std::invalid_argument("--transitions must be positive");
  if (specs.empty()) throw std::invalid_argument("an exploration needs at least one agent");
  reactive::ReactiveController& controller = *rig.controller;
  std::vector<AgentRun> runs = make_agent_runs(controller, specs, options);
  prepare_run_directory(options.out_dir, options.overwrite);
  for (const auto& [name, contents] : options.extra_files) {
    write_file_atomically(options.out_dir + "/" + name, contents);
  }
  open_agent_files(runs, options);

  const auto wall_start = std::chrono::steady_clock::now();
  const double robot_start_s = controller.robot().time_s();
  auto wall_seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  const LoopEnd end = run_loop(controller, runs, options, observer, wall_seconds);

  nlohmann::json agents = nlohmann::json::object();
  for (size_t i = 0; i < runs.size(); ++i) {
    nlohmann::json section = finish_agent(runs[i], rig, options);
    if (observer) observer->add_to_summary(static_cast<int>(i), section);
    agents[runs[i].agent->name()] = section;
  }
  const nlohmann::json summary = run_summary(rig, specs, runs, agents, options, end, wall_seconds(),
                                             controller.robot().time_s() - robot_start_s);
  write_file_atomically(options.out_dir + "/summary.json", summary.dump(1) + "\n");
  return {summary, end.interrupted};
}

}  // namespace curious::experiments
