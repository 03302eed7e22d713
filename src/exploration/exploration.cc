#include "exploration/exploration.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "agent/model_io.h"
#include "common/duration_text.h"
#include "exploration/pose_recorder.h"
#include "run_store/derived_files.h"
#include "run_store/output_dir.h"
#include "run_store/run_database.h"

namespace curious::experiments {
namespace {

bool is_snapshot(int transitions) {
  if (transitions == 0 || transitions == 250 || transitions == 500) return true;
  return transitions >= 1000 && transitions % 1000 == 0;
}

// One agent during a run: its stepper, which holds everything its transitions give, and
// what the schedule and the run's end need.
struct AgentRun {
  std::unique_ptr<AgentStepper> stepper;
  // Its transition ended and its next action is not started yet (the schedule decides).
  bool pending_start = false;
  // Robot time since the run's start at which the agent made its last transition.
  std::optional<double> finished_s;
  std::string suffix;  // "_<agent>" with several agents

  bool finished() const { return finished_s.has_value(); }
  const AgentCounts& counts() const { return stepper->counts(); }
  const std::string& name() const { return stepper->name(); }
};

// The steppers of the parent's children, in its order.
std::vector<AgentStepper*> children_of(const ParentRun& parent, std::vector<AgentRun>& runs) {
  std::vector<AgentStepper*> children;
  for (int i : parent.child_agents()) children.push_back(runs[i].stepper.get());
  return children;
}

std::vector<const AgentStepper*> read_children(const ParentRun& parent,
                                               const std::vector<AgentRun>& runs) {
  std::vector<const AgentStepper*> children;
  for (int i : parent.child_agents()) children.push_back(runs[i].stepper.get());
  return children;
}

void draw_progress(int done, int total, double wall_s) {
  const int width = 40;
  const int filled = total > 0 ? width * done / total : width;
  // Padded: a shorter time text ("1.0 min" after "59.9 s") must not leave characters behind.
  std::fprintf(stderr, "\r[%.*s%*s] %d/%d transitions, %-9s", filled,
               "########################################", width - filled, "", done, total,
               common::duration_text(wall_s).c_str());
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

// Stage 1: agents (state spaces, sample files, explorer names), made before the run
// directory is touched so that bad input leaves an existing run as it was.
std::vector<AgentRun> make_agent_runs(const reactive::ReactiveController& controller,
                                      const std::vector<AgentSpec>& specs,
                                      const ExplorationOptions& options) {
  std::vector<AgentRun> runs(specs.size());
  const double origin_s = controller.robot().time_s();
  for (size_t i = 0; i < specs.size(); ++i) {
    const AgentSpec& spec = specs[i];
    const agent::StateSpace space = state_space_for(spec, options.seed);
    const std::uint64_t seed = explorer_seed_for_run(options.seed, static_cast<int>(i));
    // An agent's own explorer wins over the run's, the caller's factory included.
    auto explorer = !spec.explorer && options.make_explorer
                        ? options.make_explorer(space, seed, static_cast<int>(i))
                        : agent::make_explorer(spec.explorer.value_or(options.explorer), space,
                                               seed, options.value_iteration);
    if (!explorer) {
      throw std::invalid_argument("agent '" + spec.name + "': the explorer factory gave none");
    }
    runs[i].stepper =
        std::make_unique<AgentStepper>(spec, controller, std::move(explorer), origin_s);
    runs[i].suffix = specs.size() > 1 ? "_" + spec.name : "";
  }
  return runs;
}

RewardSnapshot reward_snapshot(const AgentRun& run) {
  const auto rewards = run.stepper->explorer().model().rewards();
  return {run.name(), run.counts().transitions, {rewards.begin(), rewards.end()}};
}

// Stage 3, per ended action: the transition, observed, and the row that records it.
TransitionRow record_transition(AgentRun& run, const reactive::ActionOutcome& outcome) {
  const AgentTransition t = run.stepper->finish(outcome);
  TransitionRow row;
  row.agent = run.name();
  row.state = t.state;
  row.action = t.action;
  row.goal = t.goal;
  row.outcome = t.next_state;
  row.ending = reactive::action_end_name(t.end);
  row.start_robot_s = t.start_robot_s;
  row.duration_s = t.duration_s;
  row.start_deg = t.start_deg;
  row.final_deg = t.final_deg;
  row.reward = t.reward;
  row.n = run.counts().transitions;
  return row;
}

nlohmann::json graph_json(const agent::StateSpace& space) {
  const agent::GraphShape shape = space.graph_shape();
  return {{"in_degree_min", shape.in_degree_min},
          {"in_degree_median", shape.in_degree_median},
          {"in_degree_max", shape.in_degree_max},
          {"without_reverse", shape.without_reverse}};
}

// The text of the CSV exports, formatted as the run directories always had them.
std::string transitions_csv(const std::vector<TransitionRow>& rows) {
  std::ostringstream out;
  out << "transition,state,action,goal,next_state,start_robot_s,duration_s,end,reward\n";
  for (const TransitionRow& row : rows) {
    out << row.n << ',' << row.state << ',' << row.action << ',' << row.goal << ',' << row.outcome
        << ',' << std::fixed << std::setprecision(3) << row.start_robot_s << ',' << row.duration_s
        << ',' << row.ending << ',' << std::defaultfloat << std::setprecision(10) << row.reward
        << '\n';
  }
  return out.str();
}

std::string rewards_csv(const std::vector<RewardSnapshot>& snapshots) {
  std::ostringstream out;
  out << "transition,sa,reward\n" << std::setprecision(10);
  for (const RewardSnapshot& snapshot : snapshots) {
    for (size_t sa = 0; sa < snapshot.rewards.size(); ++sa) {
      out << snapshot.n << ',' << sa << ',' << snapshot.rewards[sa] << '\n';
    }
  }
  return out.str();
}

// The growth events of one agent: when (transition, robot time), where (the new sample,
// normalised and in degrees), why (the state-action whose final configurations clustered,
// how many, how far from the nearest sample) and what changed (the states that gained an
// action, the new state's goals, the transitions re-binned and state-actions recounted, the
// states it emptied and retired, and the state-actions whose optimism that ended).
nlohmann::json growth_log(const agent::StateGrowth& growth, const std::vector<double>& robot_s,
                          const PartAgent& part) {
  nlohmann::json events = nlohmann::json::array();
  const auto all = growth.events();
  for (size_t i = 0; i < all.size(); ++i) {
    const agent::GrowthEvent& e = all[i];
    events.push_back({{"transition", e.transition},
                      {"robot_s", robot_s[i]},
                      {"state", e.state},
                      {"sample", e.sample},
                      {"sample_deg", part.learned_deg_of(e.sample)},
                      {"from_state", e.from_state},
                      {"from_action", e.from_action},
                      {"from_goal", e.from_goal},
                      {"support", e.support},
                      {"support_state_actions", e.support_state_actions},
                      {"nearest_state", e.nearest_state},
                      {"nearest_distance", e.nearest_distance},
                      {"gained", e.gained},
                      {"goals", e.goals},
                      {"rebinned_transitions", e.rebinned_transitions},
                      {"recounted_state_actions", e.recounted_state_actions},
                      {"retired", e.retired},
                      {"ended_state_actions", e.ended_state_actions}});
  }
  return {{"agent", part.name()}, {"joints", part.learned_joints()}, {"events", events}};
}

// Growth's part of an agent's summary: its options and the states over time.
nlohmann::json growth_summary(const agent::StateGrowth& growth,
                              const std::vector<double>& robot_s) {
  const agent::GrowthOptions& options = growth.options();
  nlohmann::json states = nlohmann::json::array();
  const auto events = growth.events();
  for (size_t i = 0; i < events.size(); ++i) {
    states.push_back({events[i].transition, robot_s[i], events[i].state + 1});
  }
  return {{"max_states", growth.max_states()},
          {"min_spacing", options.min_spacing},
          {"min_support", options.min_support},
          {"cluster_radius", options.cluster_radius},
          {"states_over_time", states}};
}

// Stage 4: one agent's model file, its CSV exports, and its section of summary.json, all
// from what the database holds (and the model it implies).
nlohmann::json finish_agent(AgentRun& run, const Rig& rig, const ExplorationOptions& options,
                            const RunDatabase& database) {
  const std::string dir = options.out_dir + "/";
  const AgentStepper& stepper = *run.stepper;
  const AgentCounts& counts = stepper.counts();
  std::vector<RewardSnapshot> snapshots = database.reward_snapshots(run.name());
  if (!is_snapshot(counts.transitions)) snapshots.push_back(reward_snapshot(run));
  write_file_atomically(dir + "rewards" + run.suffix + ".csv", rewards_csv(snapshots));
  write_file_atomically(dir + "transitions" + run.suffix + ".csv",
                        transitions_csv(database.transitions(run.name())));
  const agent::TransitionModel& model = stepper.explorer().model();
  nlohmann::json metadata = stepper.part_map().metadata();
  metadata["experiment"] = options.experiment;
  metadata["explorer"] = std::string(stepper.explorer().name());
  metadata["seed"] = options.seed;
  metadata["scene"] = rig.world.scene.name;
  metadata["imperfection"] = rig.world.imperfection;
  agent::save_model(dir + "model" + run.suffix + ".json", run.name(), model, metadata);

  nlohmann::json section;
  section["agent"] = run.name();
  section["joints"] = stepper.part_map().learned_joints();
  section["explorer"] = std::string(stepper.explorer().name());
  section["transitions"] = counts.transitions;
  section["finished_robot_s"] = run.finished_s ? nlohmann::json(*run.finished_s) : nlohmann::json();
  section["states_total"] = model.space().num_states();
  section["states_added"] = model.space().states_added();
  if (const agent::StateGrowth* growth = stepper.growth()) {
    section["growth"] = growth_summary(*growth, counts.growth_robot_s);
    write_file_atomically(
        dir + "growth" + run.suffix + ".json",
        growth_log(*growth, counts.growth_robot_s, stepper.part_map()).dump(1) + "\n");
  }
  section["state_actions_total"] = model.space().num_state_actions();
  section["k"] = model.space().k();
  section["tie_rule"] = agent::tie_rule_name(model.space().tie_rule());
  section["graph"] = graph_json(model.space());
  section["first_full_coverage"] =
      counts.first_full_coverage ? nlohmann::json(*counts.first_full_coverage) : nlohmann::json();
  section["states_visited"] = counts.states_visited.size();
  section["state_actions_tried"] = counts.state_actions_tried;
  section["settled"] = counts.settled;
  section["blocked"] = counts.blocked;
  section["timeouts"] = counts.timeouts;
  section["deflected"] = counts.deflected;
  section["coverage"] = counts.coverage;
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

namespace {

// --- checkpoints -------------------------------------------------------------------------
//
// What a resume needs at a commit that the committed rows do not give: the robot's and the
// reactive layer's whole state, every explorer's generator, each agent's action under way
// (its state, action, goal, start time and start pose), whether it waits to start its next
// one, when it finished, where the pose recorder is, and the observer's state. The learned
// models and every counter are the committed transitions replayed (apply_transition).

constexpr int kCheckpointVersion = 2;  // 2: the reactive state in a blob of its own

std::string make_checkpoint(const reactive::ReactiveController& controller,
                            const std::vector<AgentRun>& runs, const PoseRecorder& poses,
                            const RunObserver* observer, const ParentRun* parent) {
  common::StateWriter out;
  out.tag("exploration");
  out.put<int>(kCheckpointVersion);
  common::StateWriter robot;
  const bool physics = controller.robot().save_state(robot);
  out.put<int>(physics ? 1 : 0);
  if (physics) {
    // Each in a blob of its own, so a reader that cannot restore them can skip them.
    out.put(robot.data());
    common::StateWriter reactive;
    controller.save_state(reactive);
    out.put(reactive.data());
  }
  out.put<std::uint64_t>(runs.size());
  for (const AgentRun& run : runs) {
    run.stepper->save_state(out);
    out.put<int>(run.pending_start ? 1 : 0);
    out.put<int>(run.finished_s ? 1 : 0);
    out.put(run.finished_s.value_or(0.0));
  }
  out.put(poses.next_s());
  common::StateWriter observed;
  if (observer) observer->save_state(observed);
  out.put(observed.data());
  // Only a run with a parent has its part, so every other run checkpoints as before.
  if (parent) parent->save_state(out);
  return out.data();
}

// Puts the run back where the checkpoint was taken. The agents' models and counters must
// already hold the committed transitions. A robot that cannot restore its state (real
// hardware) continues from where it is: every agent starts afresh from its current state.
void restore_checkpoint(const std::string& checkpoint, reactive::ReactiveController& controller,
                        std::vector<AgentRun>& runs, PoseRecorder& poses, RunObserver* observer,
                        ParentRun* parent, bool restore_explorers) {
  common::StateReader in(checkpoint);
  in.expect("exploration");
  if (in.get<int>() != kCheckpointVersion) {
    throw common::StateError("checkpoint of another version of this program");
  }
  const bool physics = in.get<int>() == 1;
  bool restored = false;
  if (physics) {
    const std::string robot_state = in.get_string();
    const std::string reactive_state = in.get_string();
    common::StateReader robot_in(robot_state);
    try {
      controller.robot().restore_state(robot_in);
      restored = true;
    } catch (const robot::RobotError&) {
      // A robot that keeps no state (Robot's default): continue from where it is.
    }
    if (restored) {
      common::StateReader reactive_in(reactive_state);
      controller.restore_state(reactive_in);
    }
  }
  if (in.get<std::uint64_t>() != runs.size()) {
    throw common::StateError("checkpoint of another set of agents");
  }
  for (AgentRun& run : runs) {
    run.stepper->restore_state(in, restore_explorers);
    run.pending_start = in.get<int>() == 1;
    const bool finished = in.get<int>() == 1;
    const double finished_s = in.get<double>();
    if (finished) run.finished_s = finished_s;
  }
  poses.set_next_s(in.get<double>());
  const std::string observed = in.get_string();
  if (observer) {
    common::StateReader observer_in(observed);
    observer->restore_state(observer_in);
  }
  if (parent) parent->restore_state(in, restore_explorers, read_children(*parent, runs));
  if (!restored) {
    for (AgentRun& run : runs) {
      run.stepper->relocate(controller.positions_deg());
      run.pending_start = !run.finished();
    }
  }
}

// --- the run -----------------------------------------------------------------------------

// The agent's next action from where its part is now, started on the controller.
void start_next(reactive::ReactiveController& controller, AgentRun& run) {
  AgentStepper& stepper = *run.stepper;
  stepper.start(controller, stepper.explorer().choose_action(stepper.state()));
  run.pending_start = false;
}

// After a commit, the schedule starts the agents that wait: async, each as soon as its own
// transition is committed; lockstep, all together once no part's action is running.
// With a parent, once it began, a lockstep round of the children and one parent transition
// take turns.
void start_pending(reactive::ReactiveController& controller, std::vector<AgentRun>& runs,
                   Schedule schedule, ParentRun* parent) {
  if (schedule == Schedule::kLockstep) {
    for (const AgentRun& run : runs) {
      if (controller.action_running(run.stepper->part())) return;
    }
    if (parent && !parent->began() && parent->ready(read_children(*parent, runs))) {
      parent->begin(read_children(*parent, runs));
      parent->set_turn_next(true);
    }
    bool any_left = false;
    for (const AgentRun& run : runs) any_left = any_left || !run.finished();
    if (parent && parent->turn_next() && any_left) {
      parent->set_turn_next(false);
      parent->start(controller, children_of(*parent, runs));
      return;
    }
    for (AgentRun& run : runs) {
      if (!run.finished()) run.pending_start = true;
    }
    if (parent && parent->began()) parent->set_turn_next(true);
  }
  for (AgentRun& run : runs) {
    if (run.pending_start && !run.finished()) start_next(controller, run);
  }
}

void watch(const reactive::ReactiveController& controller, const std::vector<AgentRun>& runs,
           const RunWatcher& watcher) {
  std::vector<AgentProgress> agents;
  agents.reserve(runs.size());
  for (const AgentRun& run : runs) {
    const AgentStepper& stepper = *run.stepper;
    const bool under_way = controller.action_running(stepper.part());
    agents.push_back({.name = stepper.name(),
                      .part = stepper.part(),
                      .transitions = stepper.counts().transitions,
                      .state = stepper.state(),
                      .goal = stepper.goal(),
                      .under_way = under_way,
                      .attractor_deg = stepper.goal_attractor(),
                      .last_ending = stepper.counts().last_ending,
                      .state_actions_tried = stepper.counts().state_actions_tried,
                      .state_actions_total = stepper.space().num_state_actions()});
  }
  watcher(controller, agents);
}

// How the control loop ended.
struct LoopEnd {
  int transitions = 0;  // of all agents, the resumed run's earlier ones included
  bool interrupted = false;
};

// An agent is done with its N transitions, (until_covered) at its first full coverage, or
// when the robot time budget has passed (`elapsed_s`, since the run's start).
bool done(const AgentRun& run, const ExplorationOptions& options, double elapsed_s) {
  return run.counts().transitions >= options.transitions ||
         (options.until_covered && run.counts().first_full_coverage.has_value()) ||
         (options.robot_seconds > 0.0 && elapsed_s >= options.robot_seconds);
}

// Stage 3: the control loop. Every tick, ended actions become transitions; they are
// committed with a checkpoint before any agent chooses again; an agent done with its
// transitions holds its part; the schedule says when the others start again.
LoopEnd run_loop(reactive::ReactiveController& controller, std::vector<AgentRun>& runs,
                 RunDatabase& database, PoseRecorder& poses, const ExplorationOptions& options,
                 RunObserver* observer, ParentRun* parent, double robot_start_s,
                 int transitions_before, const std::function<double()>& wall_seconds) {
  const int all_transitions = options.transitions * static_cast<int>(runs.size());
  const int progress_step = std::max(1, all_transitions / 200);
  LoopEnd end{transitions_before, false};
  int finished = 0;
  for (const AgentRun& run : runs) finished += run.finished() ? 1 : 0;
  start_pending(controller, runs, options.schedule, parent);
  while (finished < static_cast<int>(runs.size())) {
    if (options.stop && options.stop->load()) {
      end.interrupted = true;
      break;
    }
    const auto ended = controller.tick();
    poses.record();
    if (observer) observer->on_tick(controller);
    if (options.watch) watch(controller, runs, options.watch);
    if (ended.empty()) continue;
    std::vector<TransitionRow> rows;
    std::vector<RewardSnapshot> snapshots;
    for (const reactive::ActionOutcome& outcome : ended) {
      const size_t index =
          index_of_part(runs, outcome.part,
                        [](const AgentRun& run) -> const AgentStepper& { return *run.stepper; });
      AgentRun& run = runs[index];
      if (parent && parent->under_way() &&
          parent->child_agents()[parent->moving_child()] == static_cast<int>(index)) {
        rows.push_back(parent->finish(outcome, children_of(*parent, runs)));
        continue;
      }
      rows.push_back(record_transition(run, outcome));
      ++end.transitions;
      if (observer) {
        rows.back().events = observer->on_transition(static_cast<int>(index),
                                                     run.counts().transitions, end.transitions);
      }
      if (is_snapshot(run.counts().transitions)) snapshots.push_back(reward_snapshot(run));
      if (options.progress &&
          (end.transitions % progress_step == 0 || end.transitions == all_transitions)) {
        draw_progress(end.transitions, all_transitions, wall_seconds());
      }
      run.pending_start = true;
      if (done(run, options, controller.robot().time_s() - robot_start_s)) {
        run.finished_s = controller.robot().time_s() - robot_start_s;
        controller.hold_part(run.stepper->part());
        ++finished;
      }
    }
    database.commit(rows, snapshots, poses.take(),
                    make_checkpoint(controller, runs, poses, observer, parent));
    start_pending(controller, runs, options.schedule, parent);
  }
  if (options.progress) {
    // A run that ends early (until_covered) or is stopped still ends the bar's line.
    if (end.interrupted)
      std::fprintf(stderr, "\ninterrupted\n");
    else if (end.transitions < all_transitions)
      std::fprintf(stderr, "\n");
  }
  // Poses since the last transition, and where the recorder is, for a later resume.
  database.commit({}, {}, poses.take(), make_checkpoint(controller, runs, poses, observer, parent));
  return end;
}

// The run's explorer, which every agent that names none of its own has: as an agent that
// has it names it (a caller's factory gives its own name), else the built-in kind's.
std::string default_explorer_name(const std::vector<AgentSpec>& specs,
                                  const std::vector<AgentRun>& runs,
                                  const ExplorationOptions& options) {
  for (size_t i = 0; i < specs.size(); ++i) {
    if (!specs[i].explorer) return std::string(runs[i].stepper->explorer().name());
  }
  return agent::explorer_name(options.explorer);
}

// Stage 5: summary.json, the run's settings and every agent's section.
nlohmann::json run_summary(const Rig& rig, const std::vector<AgentSpec>& specs,
                           const std::vector<AgentRun>& runs, nlohmann::json agents,
                           const ExplorationOptions& options, const LoopEnd& end, double wall_s,
                           double robot_s) {
  nlohmann::json summary;
  summary["experiment"] = options.experiment;
  summary["explorer"] = default_explorer_name(specs, runs, options);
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
  if (options.robot_seconds > 0.0) summary["robot_seconds_budget"] = options.robot_seconds;
  summary["wall_seconds"] = wall_s;
  summary["robot_seconds"] = robot_s;
  if (runs.size() > 1) {
    summary["transitions"] = options.transitions;  // per agent; each agent's own count below
    summary["agents"] = agents;
  } else {
    summary["transitions"] = runs[0].counts().transitions;
    for (auto& [key, value] : agents.begin().value().items()) {
      if (key != "transitions") summary[key] = value;
    }
  }
  return summary;
}

// Stage 1 with a hierarchy: the parent over its children, checked before anything is
// touched. Throws std::invalid_argument naming what is wrong.
std::optional<ParentRun> make_parent_run(const std::vector<AgentSpec>& specs,
                                         const ExplorationOptions& options) {
  if (!options.hierarchy) return std::nullopt;
  const HierarchySpec& spec = *options.hierarchy;
  if (options.schedule != Schedule::kLockstep) {
    throw std::invalid_argument("hierarchy: a parent agent needs the lockstep schedule");
  }
  std::vector<int> children;
  for (const std::string& name : spec.children) {
    int found = -1;
    for (size_t i = 0; i < specs.size(); ++i) {
      if (specs[i].name == name) found = static_cast<int>(i);
    }
    if (found < 0) throw std::invalid_argument("hierarchy: no agent '" + name + "'");
    if (specs[found].growth) {
      throw std::invalid_argument("hierarchy: agent '" + name +
                                  "' grows its state space; a parent needs fixed ones");
    }
    children.push_back(found);
  }
  for (const AgentSpec& agent : specs) {
    if (agent.name == kParentAgent) {
      throw std::invalid_argument(std::string("hierarchy: an agent is named '") + kParentAgent +
                                  "', the parent's name in the run's records");
    }
  }
  return ParentRun(spec, children,
                   explorer_seed_for_run(options.seed, static_cast<int>(specs.size())),
                   options.value_iteration);
}

// Stage 2 of a new run: the directory, the database with the run's meta, the first reward
// snapshots and a checkpoint before anything moved, and the extra files.
RunDatabase create_run(const reactive::ReactiveController& controller, std::vector<AgentRun>& runs,
                       const PoseRecorder& poses, const ExplorationOptions& options,
                       const RunObserver* observer, const ParentRun* parent) {
  prepare_run_directory(options.out_dir, options.overwrite);
  RunDatabase database = RunDatabase::create(options.out_dir, options.meta);
  std::vector<RewardSnapshot> snapshots;
  for (AgentRun& run : runs) {
    run.stepper->begin(controller.positions_deg());
    run.pending_start = true;
    snapshots.push_back(reward_snapshot(run));
  }
  database.commit({}, snapshots, {}, make_checkpoint(controller, runs, poses, observer, parent));
  return database;
}

// Stage 2 of a resumed run: the committed transitions replayed into the agents (models,
// counters, the observer's counts), then the last checkpoint. Returns how many there were
// (the agents', not the parent's). In commit order, because a parent's transition moves
// a child between two of the child's own.
int replay_run(RunDatabase& database, reactive::ReactiveController& controller,
               std::vector<AgentRun>& runs, PoseRecorder& poses, RunObserver* observer,
               ParentRun* parent, bool restore_explorers) {
  for (AgentRun& run : runs) run.stepper->begin(controller.positions_deg());
  const auto fault = [&](const TransitionRow& row, const std::string& what) {
    return RunDatabaseError("run database '" + database.path() + "': transition " +
                            std::to_string(row.n) + " of agent '" + row.agent + "' " + what);
  };
  int replayed = 0;
  for (const TransitionRow& row : database.transitions()) {
    if (parent && row.agent == kParentAgent) {
      try {
        parent->replay(row, children_of(*parent, runs));
      } catch (const std::invalid_argument& e) {
        throw fault(row, std::string("cannot be replayed: ") + e.what());
      }
      continue;
    }
    size_t i = 0;
    while (i < runs.size() && runs[i].name() != row.agent) ++i;
    if (i == runs.size()) throw fault(row, "belongs to no agent of the run");
    AgentStepper& stepper = *runs[i].stepper;
    if (row.n != stepper.counts().transitions + 1 || row.state != stepper.state()) {
      throw fault(row, "does not follow the one before it");
    }
    const auto end = reactive::action_end_from_name(row.ending);
    if (!end) throw fault(row, "has an unknown ending '" + row.ending + "'");
    stepper.replay({.state = row.state,
                    .action = row.action,
                    .goal = row.goal,
                    .next_state = row.outcome,
                    .end = *end,
                    .start_robot_s = row.start_robot_s,
                    .duration_s = row.duration_s,
                    .start_deg = row.start_deg,
                    .final_deg = row.final_deg});
    if (observer) {
      observer->replay_transition(static_cast<int>(i), stepper.counts().transitions, row.events);
    }
    ++replayed;
  }
  const std::optional<std::string> checkpoint = database.checkpoint();
  if (!checkpoint) {
    throw RunDatabaseError("run database '" + database.path() + "' holds no checkpoint");
  }
  try {
    restore_checkpoint(*checkpoint, controller, runs, poses, observer, parent, restore_explorers);
  } catch (const common::StateError& e) {
    throw RunDatabaseError("run database '" + database.path() + "': " + e.what());
  } catch (const std::invalid_argument& e) {
    throw RunDatabaseError("run database '" + database.path() + "': " + e.what());
  }
  return replayed;
}

}  // namespace

ExplorationResult run_exploration(Rig& rig, const std::vector<AgentSpec>& specs,
                                  const ExplorationOptions& options, RunObserver* observer) {
  if (options.transitions <= 0) throw std::invalid_argument("transitions must be positive");
  if (specs.empty()) throw std::invalid_argument("an exploration needs at least one agent");
  if (!(options.trajectory_hz >= 0.01 && options.trajectory_hz <= 1000.0)) {
    throw std::invalid_argument("trajectory_hz must be within [0.01, 1000]");
  }
  reactive::ReactiveController& controller = *rig.controller;
  std::vector<AgentRun> runs = make_agent_runs(controller, specs, options);
  std::optional<ParentRun> parent_run = make_parent_run(specs, options);
  ParentRun* parent = parent_run ? &*parent_run : nullptr;
  // Robot time is counted from the run's start: a new rig's, also when resuming.
  const double robot_start_s = controller.robot().time_s();
  PoseRecorder poses(controller, options.trajectory_hz);
  int before = 0;
  const bool view = !options.view_of.empty();
  RunDatabase database = [&] {
    if (view) {
      RunDatabase opened = RunDatabase::open_for_reading(options.view_of);
      before = replay_run(opened, controller, runs, poses, observer, parent, false);
      return opened;
    }
    if (!options.resume) return create_run(controller, runs, poses, options, observer, parent);
    RunDatabase opened = RunDatabase::open_for_writing(options.out_dir);
    for (const auto& [key, value] : options.meta) opened.set_meta(key, value);
    // Until it ends again, the directory holds a partial run.
    opened.erase_meta(RunDatabase::kEndedKey);
    // The files are rewritten when it ends: until then no digest vouches for them.
    opened.set_derived_files({});
    std::filesystem::remove(options.out_dir + "/summary.json");
    before = replay_run(opened, controller, runs, poses, observer, parent, true);
    // An agent that was done may have more to do now (a larger --transitions).
    for (AgentRun& run : runs) {
      if (run.finished() && !done(run, options, *run.finished_s)) {
        run.finished_s.reset();
        run.pending_start = true;
      }
    }
    return opened;
  }();
  for (const auto& [name, contents] : options.extra_files) {
    write_file_atomically(options.out_dir + "/" + name, contents);
  }

  const auto wall_start = std::chrono::steady_clock::now();
  auto wall_seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  const LoopEnd end = view ? LoopEnd{before, true}
                           : run_loop(controller, runs, database, poses, options, observer, parent,
                                      robot_start_s, before, wall_seconds);

  nlohmann::json agents = nlohmann::json::object();
  for (size_t i = 0; i < runs.size(); ++i) {
    nlohmann::json section = finish_agent(runs[i], rig, options, database);
    if (observer) observer->add_to_summary(static_cast<int>(i), section);
    agents[runs[i].name()] = section;
  }
  nlohmann::json summary = run_summary(rig, specs, runs, agents, options, end, wall_seconds(),
                                       controller.robot().time_s() - robot_start_s);
  if (parent) {
    summary["parent"] = parent->summary(read_children(*parent, runs));
    write_file_atomically(options.out_dir + "/transitions_" + kParentAgent + ".csv",
                          transitions_csv(database.transitions(kParentAgent)));
  }
  write_file_atomically(options.out_dir + "/summary.json", summary.dump(1) + "\n");
  // Last, once every file of the run is written: a run whose process dies before this has
  // no end in its database, and a study's runner continues it.
  if (!view) {
    database.set_derived_files(digest_derived_files(options.out_dir));
    database.set_meta(RunDatabase::kEndedKey, end.interrupted ? "interrupted" : "complete");
  }
  return {summary, end.interrupted, before};
}

}  // namespace curious::experiments
