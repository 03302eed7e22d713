#include "exploration/agent_stepper.h"

#include <stdexcept>

#include "common/seed_streams.h"

namespace curious::experiments {
namespace {

std::vector<double> part_positions(const reactive::ReactiveController& controller, int part) {
  std::vector<double> q;
  for (int joint : controller.part_joints(part)) {
    q.push_back(controller.positions_deg()[static_cast<size_t>(joint)]);
  }
  return q;
}

}  // namespace

std::uint64_t tie_seed_for_run(std::uint64_t seed) { return common::legacy::tie_rule(seed); }

agent::StateSpace state_space_for(const AgentSpec& spec, std::uint64_t seed) {
  const agent::Connectivity connectivity{spec.k, spec.ties, tie_seed_for_run(seed)};
  const int dims = static_cast<int>(spec.learned_joints.size());
  return spec.samples_path.empty() ? agent::StateSpace::lattice(dims, spec.lattice, connectivity)
                                   : agent::StateSpace::from_file(spec.samples_path, connectivity);
}

std::uint64_t explorer_seed_for_run(std::uint64_t seed, int agent) {
  return common::legacy::explorer(seed, static_cast<std::uint64_t>(agent));
}

AgentStepper::AgentStepper(const AgentSpec& spec, const reactive::ReactiveController& controller,
                           std::unique_ptr<agent::Explorer> explorer, double origin_s)
    : part_(spec.name, controller, spec.part, spec.learned_joints),
      explorer_(std::move(explorer)),
      origin_s_(origin_s) {
  if (!explorer_) throw std::invalid_argument("agent '" + spec.name + "': no explorer");
  part_.check_space(space());
  if (spec.growth) {
    try {
      growth_ = std::make_unique<agent::StateGrowth>(space(), *spec.growth);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("agent '" + spec.name + "': " + e.what());
    }
  }
}

AgentStepper::AgentStepper(const AgentSpec& spec, const reactive::ReactiveController& controller,
                           agent::StateSpace space)
    : part_(spec.name, controller, spec.part, spec.learned_joints),
      driven_space_(std::move(space)) {
  part_.check_space(*driven_space_);
}

agent::Explorer& AgentStepper::explorer() {
  if (!explorer_) throw std::logic_error("agent '" + name() + "' learns nothing: no explorer");
  return *explorer_;
}

const agent::Explorer& AgentStepper::explorer() const {
  if (!explorer_) throw std::logic_error("agent '" + name() + "' learns nothing: no explorer");
  return *explorer_;
}

void AgentStepper::begin(std::span<const double> robot_q_deg) {
  relocate(robot_q_deg);
  counts_.states_visited.insert(state_);
}

void AgentStepper::relocate(std::span<const double> robot_q_deg) {
  state_ = part_.state_of_robot(space(), robot_q_deg);
}

void AgentStepper::start(reactive::ReactiveController& controller, int action) {
  const int n = space().num_actions(state_);
  if (action < 0 || action >= n) {
    throw std::invalid_argument("action " + std::to_string(action) + " out of range [0, " +
                                std::to_string(n) + ") for agent '" + name() + "' in state " +
                                std::to_string(state_));
  }
  action_ = action;
  goal_ = space().goal(state_, action);
  action_started_s_ = controller.robot().time_s();
  start_deg_ = part_positions(controller, part());
  attractor_ = part_.attractor_for(space(), goal_);
  controller.start_action(part(), attractor_);
}

void AgentStepper::start_toward(reactive::ReactiveController& controller,
                                std::vector<double> attractor) {
  if (explorer_) {
    throw std::logic_error("agent '" + name() + "' learns: it steps by its state's actions");
  }
  action_ = -1;
  goal_ = part_.state_of_part(space(), attractor);
  action_started_s_ = controller.robot().time_s();
  start_deg_ = part_positions(controller, part());
  attractor_ = std::move(attractor);
  controller.start_action(part(), attractor_);
}

AgentTransition AgentStepper::ended(const reactive::ActionOutcome& outcome) const {
  AgentTransition t;
  t.state = state_;
  t.action = action_;
  t.goal = goal_;
  t.next_state = part_.state_of_part(space(), outcome.final_deg);
  t.end = outcome.end;
  t.start_robot_s = action_started_s_;
  t.duration_s = outcome.duration_s;
  t.start_deg = start_deg_;
  t.final_deg = outcome.final_deg;
  return t;
}

AgentTransition AgentStepper::finish(const reactive::ActionOutcome& outcome) {
  AgentTransition t = ended(outcome);
  const Observed observed = observe(t);
  t.reward = observed.reward;
  t.grew = observed.grew;
  return t;
}

AgentTransition AgentStepper::finish_moved(const reactive::ActionOutcome& outcome) {
  AgentTransition t = ended(outcome);
  state_ = t.next_state;
  return t;
}

void AgentStepper::check_starts_here(const AgentTransition& transition) const {
  if (transition.state != state_) {
    throw std::invalid_argument("agent '" + name() + "': a transition from state " +
                                std::to_string(transition.state) + " while in state " +
                                std::to_string(state_));
  }
}

void AgentStepper::replay(const AgentTransition& transition) {
  check_starts_here(transition);
  observe(transition);
}

void AgentStepper::replay_moved(const AgentTransition& transition) {
  check_starts_here(transition);
  state_ = transition.next_state;
}

AgentStepper::Observed AgentStepper::observe(const AgentTransition& t) {
  bool grew = false;
  if (!explorer_) {
    // Driven, not learning: counted only.
  } else if (growth_) {
    agent::Explorer& explorer = *explorer_;
    const auto event = agent::observe_and_grow(explorer, *growth_, t.state, t.action, t.next_state,
                                               part_.normalised_part(t.start_deg),
                                               part_.normalised_part(t.final_deg));
    if (event) {
      counts_.growth_robot_s.push_back(t.start_robot_s + t.duration_s - origin_s_);
      grew = true;
    }
  } else {
    explorer_->observe(t.state, t.action, t.next_state);
  }
  AgentCounts& c = counts_;
  ++c.transitions;
  switch (t.end) {
    case reactive::ActionEnd::kSettled:
      ++c.settled;
      break;
    case reactive::ActionEnd::kBlocked:
      ++c.blocked;
      break;
    case reactive::ActionEnd::kTimedOut:
      ++c.timeouts;
      break;
  }
  c.last_ending = reactive::action_end_name(t.end);
  if (t.next_state != t.goal) ++c.deflected;
  if (explorer_ && explorer_->model().tries(t.state, t.action) == 1) ++c.state_actions_tried;
  c.states_visited.insert(t.next_state);
  if (!c.first_full_coverage && c.state_actions_tried == space().num_state_actions()) {
    c.first_full_coverage = c.transitions;
  }
  c.coverage.push_back(
      {c.transitions, static_cast<int>(c.states_visited.size()), c.state_actions_tried});
  // Only a new state can move where the part ended into another region.
  state_ = grew ? part_.state_of_part(space(), t.final_deg) : t.next_state;
  return {explorer_ ? explorer_->model().reward(t.state, t.action) : 0.0, grew};
}

void AgentStepper::save_state(common::StateWriter& out) const {
  if (!explorer_) {
    out.put(std::string());
  } else if (growth_) {
    // The grown space beside the explorer's state, in the same blob, so that a run without
    // growth checkpoints as before.
    common::StateWriter grown;
    grown.tag("grown-explorer");
    grown.put(explorer_->save_state());
    grown.put(growth_->save_state(space()));
    out.put(grown.data());
  } else {
    out.put(explorer_->save_state());
  }
  out.put<int>(state_);
  out.put<int>(action_);
  out.put<int>(goal_);
  out.put(action_started_s_);
  out.put(start_deg_);
}

void AgentStepper::restore_state(common::StateReader& in, bool restore_explorer) {
  // A view never chooses: its explorer's state (generator, the incremental solver's
  // digest) is not needed, and one made by another build need not match.
  const std::string explorer_state = in.get_string();
  if (restore_explorer && explorer_) {
    if (growth_) {
      common::StateReader grown(explorer_state);
      grown.expect("grown-explorer");
      explorer_->restore_state(grown.get_string());
      // Checks that the replay grew the space the checkpoint holds.
      growth_->restore_state(space(), grown.get_string());
    } else {
      explorer_->restore_state(explorer_state);
    }
  }
  state_ = in.get<int>();
  action_ = in.get<int>();
  goal_ = in.get<int>();
  action_started_s_ = in.get<double>();
  start_deg_ = in.get_vector<double>();
  // Derived from the goal, so not in the bytes (an action toward a state's sample: a
  // driven agent's planner steps are never checkpointed).
  if (goal_ >= 0 && goal_ < space().num_states()) attractor_ = part_.attractor_for(space(), goal_);
}

void throw_no_agent_of_part(int part) {
  throw std::logic_error("an action of part " + std::to_string(part) +
                         " ended that no agent started");
}

}  // namespace curious::experiments
