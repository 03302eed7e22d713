// Exploration experiments (paper, section 3): one or more PartAgents act through one
// reactive controller at the same time. An agent's transition ends when its own part's
// action settles or times out; it then observes (s, a, s'). When it starts its next
// action is the schedule (Schedule). Each agent makes its own number of transitions; one
// that has made them holds its part still, and the run ends when all have.
//
// A run directory holds run.sqlite, the run database (docs/run-format.md), and, written from
// it at the end, per agent (suffix "_<agent>" when there are several):
//   transitions.csv   transition,state,action,goal,next_state,start_robot_s,duration_s,end,reward
//   rewards.csv       transition,sa,reward: the intrinsic reward of every state-action at
//                     snapshots 0, 250, 500, 1000, 2000, 3000, ... of that agent's transitions
//   model.json        the learned model (docs/model-format.md)
//   growth.json       with growth on: every growth event (when, where, why, what changed)
// and summary.json (see docs/run-format.md) and options.extra_files (spec.yaml); with a
// parent agent (options.hierarchy), transitions_parent.csv too. The
// trajectory (every joint at trajectory_hz of robot time) stays in the database only.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "agent/explorer.h"
#include "common/state_buffer.h"
#include "exploration/agent_stepper.h"
#include "exploration/hierarchy.h"
#include "exploration/world.h"

namespace curious::experiments {

// Events that happened during a transition (name, happened), as its row records them.
using TransitionEvents = std::vector<std::pair<std::string, bool>>;

// Watches a run tick by tick, for measures an experiment adds (near-table events, say).
// Its state is part of the run's checkpoints: a resumed run replays the committed
// transitions' events into it and restores what was under way.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // After every control tick, with the agents whose transitions are under way.
  virtual void on_tick(const reactive::ReactiveController& controller) = 0;
  // When agent `agent` ends a transition (its count of transitions so far given): the
  // transition's events, for its row.
  virtual TransitionEvents on_transition(int agent, int agent_transitions,
                                         int total_transitions) = 0;
  // A committed transition of a resumed run, with the events its row recorded.
  virtual void replay_transition(int agent, int agent_transitions,
                                 const TransitionEvents& events) = 0;
  // Adds the observer's fields to the agent's section of summary.json.
  virtual void add_to_summary(int agent, nlohmann::json& section) const = 0;
  // What is under way between transitions.
  virtual void save_state(common::StateWriter& out) const = 0;
  virtual void restore_state(common::StateReader& in) = 0;
};

// When agents start their actions, with several agents.
enum class Schedule {
  // As the original multi-agent program: every agent waits until all parts' actions
  // have ended, then each chooses from its own state and all start together.
  kLockstep,
  // An agent starts its next action as soon as its own has ended, while the others
  // still move; its outcomes then depend on where a moving part happens to be.
  kAsync,
};
// "lockstep" or "async"; parse_schedule throws std::invalid_argument for anything else.
const char* schedule_name(Schedule schedule);
Schedule parse_schedule(const std::string& name);

// Makes agent `agent`'s explorer on its state space with its seed: an explorer the program
// does not have (one written in Python, say). It must not return null.
using ExplorerFactory = std::function<std::unique_ptr<agent::Explorer>(
    const agent::StateSpace& space, std::uint64_t seed, int agent)>;

// What a watcher of a run (the live viewer) is told of one agent after every tick.
struct AgentProgress {
  std::string name;
  int part = -1;  // the reactive controller's part
  int transitions = 0;
  int state = 0, goal = 0;            // of the transition under way, or the last one
  bool under_way = false;             // a transition is under way
  std::vector<double> attractor_deg;  // its goal's attractor, the part's joints' order
  std::string last_ending;            // "settled", "blocked", "timeout", "" before the first
  int state_actions_tried = 0, state_actions_total = 0;
};
// Called after every control tick with every agent's progress. It holds nothing of the run
// (nothing of it is in the checkpoint) and changes nothing in it.
using RunWatcher = std::function<void(const reactive::ReactiveController& controller,
                                      const std::vector<AgentProgress>& agents)>;

struct ExplorationOptions {
  std::string experiment;  // written into summary.json
  // The built-in explorer of every agent, unless make_explorer is set; summary.json and the
  // models name the explorer by its name().
  agent::ExplorerKind explorer = agent::ExplorerKind::kCurious;
  ExplorerFactory make_explorer = {};
  agent::ValueIterationOptions value_iteration = {};  // the curious explorer's
  int transitions = 4000;  // per agent, as in the paper's 18 000 for each of three learners
  std::uint64_t seed = 1;
  Schedule schedule = Schedule::kLockstep;
  std::string out_dir;
  bool overwrite = false;
  bool progress = false;  // a progress bar on stderr
  // An agent stops once it has tried each of its state-actions (then `transitions` is a
  // cap): how the paper's comparison of explorers measures coverage time.
  bool until_covered = false;
  // An agent also stops once this much robot time (seconds since the run's start) has
  // passed at the end of one of its transitions (then `transitions` is a cap); 0: no such
  // budget. For comparing state spaces at equal robot time of exploration (issue 16).
  double robot_seconds = 0.0;
  // Samples of every joint per second of robot time in the run database's trajectory (at
  // most one per control tick), so that a run can be replayed as motion.
  double trajectory_hz = 10.0;
  // Set from outside (a signal handler) to stop after the transitions under way; the
  // run is then written out with "interrupted": true.
  const std::atomic<bool>* stop = nullptr;
  RunWatcher watch = {};
  // Files written into the run directory with the others (name, contents): the filled
  // spec the run was made from, say.
  std::vector<std::pair<std::string, std::string>> extra_files = {};
  // The run's configuration for the run database's meta table (key, value), written when
  // the run is created.
  std::vector<std::pair<std::string, std::string>> meta = {};
  // A parent agent over some of the agents (exploration/hierarchy.h); unset: none. It needs
  // the lockstep schedule and built-in explorers for its children.
  std::optional<HierarchySpec> hierarchy = std::nullopt;
  // Continue the run in out_dir from its database's last checkpoint, to `transitions` per
  // agent, instead of starting a new one (run_database.h; docs/run-format.md). The meta
  // above then replaces the stored values (a larger `transitions`).
  bool resume = false;
  // Neither run nor resume: read the run database in `view_of` (read-only, beside a run
  // that may be going on) and write into out_dir the files a finished run would have, from
  // the transitions committed so far. For reports of a run in progress.
  std::string view_of = {};
};

struct ExplorationResult {
  nlohmann::json summary;
  bool interrupted = false;
  int resumed_from = 0;  // with resume: the transitions (of all agents) already committed
};

// Runs the agents on `rig` and writes the run directory. Every ended action is committed
// to the run database (run.sqlite) with a checkpoint before its agent chooses the next
// one; summary.json, the models and the CSV exports are written from it at the end. With
// options.resume the run continues from its last checkpoint and ends as it would have
// without the interruption. Throws std::runtime_error for an unusable output directory or
// database (before anything moves).
ExplorationResult run_exploration(Rig& rig, const std::vector<AgentSpec>& agents,
                                  const ExplorationOptions& options,
                                  RunObserver* observer = nullptr);

}  // namespace curious::experiments
