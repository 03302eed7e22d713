#include "exploration/environment.h"

#include <stdexcept>

namespace curious::experiments {

namespace {

// The name an environment's models record as their explorer: whoever steps it chooses.
constexpr const char* kCallerExplorer = "caller";

}  // namespace

Environment::Environment(WorldSpec world, std::vector<AgentSpec> agents, std::uint64_t seed,
                         std::vector<EventSpec> events)
    : world_(std::move(world)), specs_(std::move(agents)), events_(std::move(events)) {
  if (specs_.empty()) throw std::invalid_argument("an environment needs at least one agent");
  reset(seed);
}

void Environment::reset(std::uint64_t seed) {
  // Everything is made before anything is replaced, so a failure leaves the old one.
  Rig rig = make_rig(world_, seed);
  const auto& controller = *rig.controller;
  const double origin_s = controller.robot().time_s();
  std::vector<AgentStepper> agents;
  std::vector<std::string> names;
  for (const AgentSpec& spec : specs_) {
    auto explorer =
        std::make_unique<agent::RecordedExplorer>(state_space_for(spec, seed), kCallerExplorer);
    agents.emplace_back(spec, controller, std::move(explorer), origin_s);
    agents.back().begin(controller.positions_deg());
    names.push_back(spec.name);
  }
  std::unique_ptr<BodyEventObserver> observer;
  if (!events_.empty()) observer = std::make_unique<BodyEventObserver>(controller, events_, names);
  rig_ = std::move(rig);
  agents_ = std::move(agents);
  observer_ = std::move(observer);
  seed_ = seed;
  start_s_ = origin_s;
  total_transitions_ = 0;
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
  return agents_[agent].space();
}

const agent::TransitionModel& Environment::model(int agent) const {
  check_agent(agent);
  return agents_[agent].explorer().model();
}

const std::vector<std::string>& Environment::learned_joints(int agent) const {
  check_agent(agent);
  return specs_[agent].learned_joints;
}

AgentObservation Environment::observation(int agent) const {
  check_agent(agent);
  const AgentStepper& a = agents_[agent];
  return {a.state(), a.part_map().learned_deg(rig_.controller->positions_deg()),
          a.space().num_actions(a.state())};
}

bool Environment::grew(int agent) const {
  check_agent(agent);
  return agents_[agent].growth() && !agents_[agent].growth()->events().empty();
}

bool Environment::ready(int agent) const {
  check_agent(agent);
  return !rig_.controller->action_running(agents_[agent].part());
}

int Environment::transitions(int agent) const {
  check_agent(agent);
  return agents_[agent].counts().transitions;
}

double Environment::robot_seconds() const { return rig_.controller->robot().time_s() - start_s_; }

std::vector<AgentStep> Environment::step(const std::vector<std::pair<int, int>>& actions) {
  reactive::ReactiveController& controller = *rig_.controller;
  std::vector<bool> given(agents_.size(), false);
  for (const auto& [agent, action] : actions) {
    check_agent(agent);
    const AgentStepper& a = agents_[agent];
    if (given[agent]) throw std::invalid_argument("agent '" + agent_name(agent) + "' given twice");
    given[agent] = true;
    if (!ready(agent)) {
      throw std::invalid_argument("agent '" + agent_name(agent) +
                                  "' is not ready: its action is under way");
    }
    const int n = a.space().num_actions(a.state());
    if (action < 0 || action >= n) {
      throw std::invalid_argument("action " + std::to_string(action) + " out of range [0, " +
                                  std::to_string(n) + ") for agent '" + agent_name(agent) +
                                  "' in state " + std::to_string(a.state()));
    }
  }
  bool moving = !actions.empty();
  for (int i = 0; i < num_agents(); ++i) moving = moving || !ready(i);
  if (!moving) {
    throw std::invalid_argument("no action given and none under way: nothing would move");
  }
  for (const auto& [agent, action] : actions) agents_[agent].start(controller, action);

  std::vector<AgentStep> steps;
  while (steps.empty()) {
    const std::vector<reactive::ActionOutcome> outcomes = controller.tick();
    if (observer_) observer_->on_tick(controller);
    for (const reactive::ActionOutcome& outcome : outcomes) {
      const size_t index = index_of_part(
          agents_, outcome.part, [](const AgentStepper& a) -> const AgentStepper& { return a; });
      AgentStepper& a = agents_[index];
      const AgentTransition t = a.finish(outcome);
      ++total_transitions_;
      AgentStep step;
      step.agent = static_cast<int>(index);
      step.state = t.state;
      step.action = t.action;
      step.goal = t.goal;
      step.next_state = t.next_state;
      step.reward = t.reward;
      step.ending = reactive::action_end_name(t.end);
      step.grew = t.grew;
      step.started_s = t.start_robot_s - start_s_;
      step.duration_s = t.duration_s;
      step.limits.assign(outcome.joint_limits.begin(), outcome.joint_limits.end());
      step.constraints.assign(outcome.constraints.begin(), outcome.constraints.end());
      step.fields.assign(outcome.fields.begin(), outcome.fields.end());
      if (observer_) {
        step.events =
            observer_->on_transition(step.agent, a.counts().transitions, total_transitions_);
      }
      steps.push_back(std::move(step));
    }
  }
  return steps;
}

}  // namespace curious::experiments
