// The embodied robot as an environment that an outside agent drives one action at a time
// (Python's curious.Env): the rig with its reactive layer, the agents' body parts and
// state spaces, and per agent a transition model of its own, from which each transition's
// intrinsic reward is computed (Equation 6: D_KL(P || T) after the observation, in nats).
//
// With several agents each is driven on its own: step() starts the actions given for
// agents that are ready, then runs the robot until any action ends, and returns the ended
// ones; their agents are ready again, the others still move. One agent: step({{0, a}}).
// Units: joint angles in degrees, the agent's learned joints in its spec's order; time in
// seconds of robot time since reset. Invalid arguments throw std::invalid_argument.
//
// Each agent is driven through the same AgentStepper an exploration uses, so whatever its
// spec asks (held joints, growth: the space grows as it would in a run) applies here too,
// and the world's events are counted per transition as a run's rows record them. When
// agents start is the caller's to decide (a run's schedule), and so is when to stop.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "agent/transition_model.h"
#include "exploration/agent_stepper.h"
#include "exploration/body_events.h"
#include "exploration/exploration.h"
#include "exploration/part_agent.h"
#include "exploration/world.h"

namespace curious::experiments {

// Where one agent is.
struct AgentObservation {
  int state = 0;              // the state whose region holds its learned joints
  std::vector<double> q_deg;  // its learned joints, degrees
  int num_actions = 0;        // actions of `state`
};

// One agent's ended action.
struct AgentStep {
  int agent = 0;
  int state = 0, action = 0, goal = 0, next_state = 0;
  double reward = 0.0;      // R(state, action) after observing next_state, nats
  std::string ending;       // reactive::action_end_name: "settled", "timeout", ...
  bool grew = false;        // the agent's state space grew (growth on): a state was added
  double started_s = 0.0;   // robot time since reset
  double duration_s = 0.0;  // robot time
  // What pushed back on the way (reactive::ActionOutcome): joints whose limit band was
  // entered, constraints whose band was entered, "body1|body2" envelope pairs.
  std::vector<std::string> limits, constraints, fields;
  // The world's events (EventSpec) during the action, by name, as a run's rows hold them.
  TransitionEvents events;
};

class Environment {
 public:
  // Checks the agents and events against the world (as an exploration does) and makes the
  // rig and the models from `seed`. Throws std::invalid_argument or std::runtime_error.
  Environment(WorldSpec world, std::vector<AgentSpec> agents, std::uint64_t seed,
              std::vector<EventSpec> events = {});

  // Starts afresh from `seed`: a new rig at the starting pose (its noise from the seed),
  // the agents' state spaces (the tie rule's generator from the seed, as a run's), and
  // optimistically initialised models (Algorithm 2), the events' counts at zero.
  void reset(std::uint64_t seed);

  int num_agents() const { return static_cast<int>(agents_.size()); }
  const std::string& agent_name(int agent) const;
  // Throws std::invalid_argument naming the agent and the known ones.
  int agent_index(const std::string& name) const;
  const agent::StateSpace& space(int agent) const;
  const agent::TransitionModel& model(int agent) const;
  const std::vector<std::string>& learned_joints(int agent) const;
  AgentObservation observation(int agent) const;
  // Its state space grew during this episode (a reset starts it afresh).
  bool grew(int agent) const;
  // No action of the agent is under way.
  bool ready(int agent) const;
  int transitions(int agent) const;
  std::uint64_t seed() const { return seed_; }
  double robot_seconds() const;

  // Starts each (agent, action) — the agent must be ready and the action in
  // [0, num_actions) of its state; all are checked before any starts — then runs the
  // robot until at least one action ends. Returns the ended ones. Throws
  // std::invalid_argument when nothing would move (no action given, none under way).
  std::vector<AgentStep> step(const std::vector<std::pair<int, int>>& actions);

 private:
  void check_agent(int agent) const;

  WorldSpec world_;
  std::vector<AgentSpec> specs_;
  std::vector<EventSpec> events_;
  std::uint64_t seed_ = 0;
  Rig rig_;
  double start_s_ = 0.0;
  // The agents' one record each: their explorers hold the models (the caller chooses, so
  // an explorer that only observes) and their spaces.
  std::vector<AgentStepper> agents_;
  std::unique_ptr<BodyEventObserver> observer_;  // null without events
  int total_transitions_ = 0;
};

}  // namespace curious::experiments
