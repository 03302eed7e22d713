// One agent acting on its body part: the one place where an agent's action is started on
// the reactive layer and where the action's end becomes a transition (s, a, s'), observed
// by the agent's explorer (with growth when the agent's spec asks for it) and counted. The
// exploration loop, Environment (Python's curious.Env) and the plan trials all drive their
// agents through it, so whatever an agent's spec asks (its held joints, growth) applies to
// every one of them alike.
//
// The explorer owns the agent's model and so its state space, grown or not; the stepper
// reads both from it and keeps no copy.
//
// Units: joint angles in degrees (a part's joints in the part's order, learned joints in
// the spec's order); time in seconds of robot time on the robot's own clock.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "agent/explorer.h"
#include "agent/state_growth.h"
#include "common/state_buffer.h"
#include "exploration/part_agent.h"
#include "reactive/controller.h"

namespace curious::experiments {

// One learning agent: which body part it acts with, which of the part's joints it learns
// (the others are held), and its state space.
struct AgentSpec {
  std::string name;  // the agent's name in records
  std::string part;  // the reactive controller's body part
  std::vector<std::string> learned_joints;
  // The lattice's levels on every learned joint, normalised (0 the lower limit, 1 the
  // upper): the paper's 25/50/75 % by default, 3^n states.
  std::vector<double> lattice = {0.25, 0.5, 0.75};
  // A file of samples (agent::StateSpace::from_file: one normalised configuration per
  // line) instead of the lattice; empty for the lattice.
  std::string samples_path;
  int k = -1;  // actions per state: nearest goals; -1 is the paper's 2^n
  agent::TieRule ties = agent::TieRule::kRandom;
  // Growing the state space where experience shows the lattice is blind (issue 16,
  // agent/state_growth.h); unset: the space stays as it starts, and the run is what it
  // was before growth existed.
  std::optional<agent::GrowthOptions> growth;
  // The agent's own built-in explorer (a mixed run: curious torso, random arms); unset: the
  // run's (ExplorationOptions::explorer or make_explorer), so a run whose agents name none
  // is what it was before agents could.
  std::optional<agent::ExplorerKind> explorer;
};

// The seed of the tie rule's generator for a run (agent::Connectivity::tie_seed): from
// the run's seed alone, apart from every explorer's generator, so every explorer run with
// one seed gets the same graphs and agents with identical sample sets share one graph.
std::uint64_t tie_seed_for_run(std::uint64_t seed);
// The agent's state space in a run with `seed`: its lattice or sample file, its k and tie
// rule, the tie rule's generator seeded by tie_seed_for_run(seed).
agent::StateSpace state_space_for(const AgentSpec& spec, std::uint64_t seed);
// The seed of agent `agent`'s explorer (0 for the first or only agent) in a run.
std::uint64_t explorer_seed_for_run(std::uint64_t seed, int agent);

// Everything one ended action of an agent was.
struct AgentTransition {
  int state = 0, action = 0, goal = 0;
  // The state of the final configuration in the space as it was when the action ended
  // (before any growth it caused): the outcome the model counted.
  int next_state = 0;
  reactive::ActionEnd end = reactive::ActionEnd::kSettled;
  double start_robot_s = 0.0;  // the robot's clock when the action started
  double duration_s = 0.0;
  std::vector<double> start_deg, final_deg;  // the part's joints
  double reward = 0.0;                       // R(state, action) after it, nats
  bool grew = false;                         // it made the state space grow
};

// What follows from an agent's transitions. A resumed run rebuilds it by replaying its
// committed transitions, so none of it is in a checkpoint.
struct AgentCounts {
  int transitions = 0;
  int settled = 0, blocked = 0, timeouts = 0;
  int deflected = 0;  // ended outside the intended goal state
  std::set<int> states_visited;
  int state_actions_tried = 0;
  std::optional<int> first_full_coverage;  // the transition at which every one was tried
  // After every transition: (transitions, states visited, state-actions tried).
  std::vector<std::array<int, 3>> coverage;
  std::string last_ending;  // of the last transition, "" before the first
  // With growth: the robot time (since the stepper's origin) of every growth event.
  std::vector<double> growth_robot_s;
};

class AgentStepper {
 public:
  // The agent `spec` on its part of `controller`'s robot, learning with `explorer`, which
  // holds the agent's state space. Its held joints are held where the robot is now.
  // `origin_s` is the robot time from which growth events are timed (the run's start).
  // Throws std::invalid_argument naming the agent for an unknown part or joint, a state
  // space of another dimension than the learned joints, or growth options out of range.
  AgentStepper(const AgentSpec& spec, const reactive::ReactiveController& controller,
               std::unique_ptr<agent::Explorer> explorer, double origin_s = 0.0);
  // An agent that is driven but learns nothing (a planned part in plan trials): its state
  // space is `space`, which it owns; its transitions are counted, never observed, and
  // growth is not applied. Throws as above.
  AgentStepper(const AgentSpec& spec, const reactive::ReactiveController& controller,
               agent::StateSpace space);

  const std::string& name() const { return part_.name(); }
  int part() const { return part_.part(); }
  // The map between the agent's normalised space and its part's joints.
  const PartAgent& part_map() const { return part_; }
  // It learns: it has an explorer. explorer() throws std::logic_error when it has none.
  bool learns() const { return explorer_ != nullptr; }
  agent::Explorer& explorer();
  const agent::Explorer& explorer() const;
  const agent::StateSpace& space() const { return explorer_ ? explorer_->space() : *driven_space_; }
  // Null without growth.
  const agent::StateGrowth* growth() const { return growth_.get(); }
  const AgentCounts& counts() const { return counts_; }

  // The state it is in (after its last transition), and the action under way or the last.
  int state() const { return state_; }
  int action() const { return action_; }
  int goal() const { return goal_; }
  double action_started_s() const { return action_started_s_; }
  const std::vector<double>& start_deg() const { return start_deg_; }
  // The attractor of the action under way or the last (the part's joints).
  const std::vector<double>& goal_attractor() const { return attractor_; }

  // Where the agent begins: the state of the robot's configuration `robot_q_deg`, counted
  // as visited.
  void begin(std::span<const double> robot_q_deg);
  // The agent continues from the state of `robot_q_deg` without counting a visit: a robot
  // that could not restore a checkpoint (real hardware) is wherever it is.
  void relocate(std::span<const double> robot_q_deg);
  // Starts action `action` of its state toward that action's goal. Throws
  // std::invalid_argument naming the agent when the action is not one of the state's.
  void start(reactive::ReactiveController& controller, int action);
  // Starts a step toward `attractor` (the part's joints, degrees), aimed at the state that
  // holds it: a planner's step, which need not be one of the state's actions (a fair goal's
  // configuration, a PRM waypoint). Only for an agent that does not learn: throws
  // std::logic_error otherwise, since its explorer could not observe it.
  void start_toward(reactive::ReactiveController& controller, std::vector<double> attractor);
  // Its part's action ended with `outcome`: the transition, observed, grown and counted;
  // the agent is then in the state of the final configuration.
  AgentTransition finish(const reactive::ActionOutcome& outcome);
  // A transition a record holds, observed and counted as finish() did it (a resumed run's
  // replay). Throws std::invalid_argument when it does not start where the agent is.
  void replay(const AgentTransition& transition);
  // Its part's action ended, one that another agent chose (a parent, exploration/hierarchy.h)
  // and started with start(): the agent is then in the state of the final configuration,
  // but the transition is the other's, so its explorer observes nothing and nothing is
  // counted. The reward is 0.
  AgentTransition finish_moved(const reactive::ActionOutcome& outcome);
  // The same for a record's transition (a resumed run's replay); throws as replay().
  void replay_moved(const AgentTransition& transition);

  // The checkpoint's part of this agent that its transitions do not give: the explorer's
  // state (with growth, the grown space beside it), the action under way and its start.
  // restore_state with `restore_explorer` false skips the explorer's (a read-only view).
  // Throws common::StateError for bytes that are not such a state.
  void save_state(common::StateWriter& out) const;
  void restore_state(common::StateReader& in, bool restore_explorer);

 private:
  // The observation and everything counted about it: R(s, a) after it, and whether the
  // space grew.
  struct Observed {
    double reward = 0.0;
    bool grew = false;
  };
  Observed observe(const AgentTransition& transition);
  // The transition an ended action of its part was, before anything learns from it.
  AgentTransition ended(const reactive::ActionOutcome& outcome) const;
  // Throws std::invalid_argument when `transition` does not start where the agent is.
  void check_starts_here(const AgentTransition& transition) const;

  PartAgent part_;
  std::unique_ptr<agent::Explorer> explorer_;
  std::optional<agent::StateSpace> driven_space_;  // without an explorer
  std::unique_ptr<agent::StateGrowth> growth_;
  double origin_s_ = 0.0;
  AgentCounts counts_;
  int state_ = 0, action_ = 0, goal_ = 0;
  double action_started_s_ = 0.0;
  std::vector<double> start_deg_;  // the part's joints when the action under way started
  std::vector<double> attractor_;  // its attractor
};

[[noreturn]] void throw_no_agent_of_part(int part);

// The index of the one among `agents` whose stepper (`stepper_of(agent)`) acts with `part`.
// Throws std::logic_error when none does: the reactive layer ended an action that no agent
// started.
template <typename Agents, typename StepperOf>
size_t index_of_part(const Agents& agents, int part, StepperOf stepper_of) {
  for (size_t i = 0; i < agents.size(); ++i) {
    if (stepper_of(agents[i]).part() == part) return i;
  }
  throw_no_agent_of_part(part);
}

}  // namespace curious::experiments
