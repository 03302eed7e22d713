#include "experiments/environment.h"

#include <stdexcept>

namespace curious::experiments {

Environment::Environment(WorldSpec world, std::vector<AgentSpec> agents, std::uint64_t seed)
    : world_(std::move(world)), specs_(std::move(agents)) {
  if (specs_.empty()) throw std::invalid_argument("an environment needs at least one agent");
  reset(seed);
}

void Environment::reset(std::uint64_t seed) {
  // Everything is made before anything is replaced, so a failure leaves the old one.
  Rig rig = make_rig(world_, seed);
  std::vector<Agent> agents(specs_.size());
  for (size_t i = 0; i < specs_.size(); ++i) {
    const AgentSpec& spec = specs_[i];
    agents[i].part = std::make_unique<PartAgent>(spec.name, *rig.controller, spec.part,
                                                 spec.learned_joints, state_space_for(spec, seed));
    agents[i].model = std::make_unique<agent::TransitionModel>(agents[i].part->space());
    agents[i].model->initialise_optimistic();
    agents[i].state = agents[i].part->state_of_robot(rig.controller->positions_deg());
  }
  rig_ = std::move(rig);
  agents_ = std::move(agents);
  seed_ = seed;
  start_s_ = rig_.controller->robot().time_s();
}

void Environment::check_agent(int agent) const {
  if (agent < 0 || agent >= num_agents()) {
    throw std::invalid_argument("agent " + std::to_string(agent) + " out of range [0, " +
                                std::to_string(num_agents()) + ")");
  }
}

const std::string& Environment::agent_name(int agent) const {
  check_agent(agent);
  return specs_[agent].name;
}

int Environment::agent_index(const std::string& name) const {
  std::string known;
  for (int i = 0; i < num_agents(); ++i) {
    if (specs_[i].name == name) return i;
    known += (i ? ", " : "") + specs_[i].name;
  }
  throw std::invalid_argument("no agent '" + name + "' (agents: " + known + ")");
}

const agent::StateSpace& Environment::space(int agent) const {
  check_agent(agent);
  return agents_[agent].part->space();
}

const agent::TransitionModel& Environment::model(int agent) const {
  check_agent(agent);
  return *agents_[agent].model;
}

const std::vector<std::string>& Environment::learned_joints(int agent) const {
  check_agent(agent);
  return specs_[agent].learned_joints;
}

AgentObservation Environment::observation(int agent) const {
  check_agent(agent);
  const Agent& a = agents_[agent];
  return {a.state, a.part->learned_deg(rig_.controller->positions_deg()),
          a.part->space().num_actions(a.state)};
}

bool Environment::ready(int agent) const {
  check_agent(agent);
  return !agents_[agent].running;
}

int Environment::transitions(int agent) const {
  check_agent(agent);
  return agents_[agent].transitions;
}

double Environment::robot_seconds() const { return rig_.controller->robot().time_s() - start_s_; }

std::vector<AgentStep> Environment::step(const std::vector<std::pair<int, int>>& actions) {
  std::vector<bool> given(agents_.size(), false);
  for (const auto& [agent, action] : actions) {
    check_agent(agent);
    const Agent& a = agents_[agent];
    if (given[agent]) throw std::invalid_argument("agent '" + agent_name(agent) + "' given twice");
    given[agent] = true;
    if (a.running) {
      throw std::invalid_argument("agent '" + agent_name(agent) +
                                  "' is not ready: its action is under way");
    }
    const int n = a.part->space().num_actions(a.state);
    if (action < 0 || action >= n) {
      throw std::invalid_argument("action " + std::to_string(action) + " out of range [0, " +
                                  std::to_string(n) + ") for agent '" + agent_name(agent) +
                                  "' in state " + std::to_string(a.state));
    }
  }
  reactive::ReactiveController& controller = *rig_.controller;
  for (const auto& [agent, action] : actions) {
    Agent& a = agents_[agent];
    a.action = action;
    a.goal = a.part->space().goal(a.state, action);
    a.started_s = robot_seconds();
    a.running = true;
    controller.start_action(a.part->part(), a.part->attractor_for(a.goal));
  }
  bool moving = false;
  for (const Agent& a : agents_) moving = moving || a.running;
  if (!moving) {
    throw std::invalid_argument("no action given and none under way: nothing would move");
  }

  std::vector<AgentStep> steps;
  while (steps.empty()) {
    for (const reactive::ActionOutcome& outcome : controller.tick()) {
      int index = 0;
      while (agents_[index].part->part() != outcome.part) ++index;
      Agent& a = agents_[index];
      AgentStep step;
      step.agent = index;
      step.state = a.state;
      step.action = a.action;
      step.goal = a.goal;
      step.next_state = a.part->state_of_part(outcome.final_deg);
      step.reward = a.model->observe(a.state, a.action, step.next_state);
      step.ending = reactive::action_end_name(outcome.end);
      step.started_s = a.started_s;
      step.duration_s = outcome.duration_s;
      step.limits.assign(outcome.joint_limits.begin(), outcome.joint_limits.end());
      step.constraints.assign(outcome.constraints.begin(), outcome.constraints.end());
      step.fields.assign(outcome.fields.begin(), outcome.fields.end());
      a.state = step.next_state;
      a.running = false;
      ++a.transitions;
      steps.push_back(std::move(step));
    }
  }
  return steps;
}

}  // namespace curious::experiments
