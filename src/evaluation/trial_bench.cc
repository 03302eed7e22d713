#include "evaluation/trial_bench.h"

#include <cmath>
#include <utility>

#include "common/state_buffer.h"
#include "experiments/exploration.h"

namespace curious::evaluation {

namespace {

// The disturbing part's wandering stream. Kept as it was first written: changing it would
// change every published disturbed trial.
std::uint64_t wander_seed(std::uint64_t seed) { return seed * 31 + 7; }

}  // namespace

TrialBench::TrialBench(experiments::Rig rig, const agent::StateSpace& space,
                       const std::string& agent, const std::vector<std::string>& joints,
                       const std::optional<experiments::AgentSpec>& disturber,
                       const std::vector<experiments::EventSpec>& events, std::uint64_t seed)
    : rig_(std::move(rig)), controller_(*rig_.controller), disturber_rng_(wander_seed(seed)) {
  planned_ = std::make_unique<experiments::PartAgent>(agent, controller_, agent, joints, space);
  if (!events.empty()) {
    events_ = std::make_unique<experiments::BodyEventObserver>(controller_, events,
                                                               std::vector<std::string>{agent});
  }
  for (const auto& name : joints) learned_robot_.push_back(controller_.robot().joint_index(name));
  if (disturber) {
    // The disturbing part's state space is the one its agent explored in that world.
    disturber_ = std::make_unique<experiments::PartAgent>(
        disturber->name, controller_, disturber->part, disturber->learned_joints,
        experiments::state_space_for(*disturber, seed));
    // It starts its wandering from its middle state, the PRM is built there.
    const std::vector<double> middle(disturber->learned_joints.size(), 0.5);
    disturber_state_ = disturber_->space().nearest_state(middle);
    controller_.run_action(disturber_->part(), disturber_->attractor_for(disturber_state_));
  }
  settle();
}

std::vector<double> TrialBench::learned_deg() const {
  return planned_->learned_deg(controller_.positions_deg());
}

std::vector<double> TrialBench::held_configuration() const {
  return planned_->held_configuration(controller_.positions_deg());
}

void TrialBench::keep_start() {
  common::StateWriter out;
  rig_.robot->save_state(out);
  controller_.save_state(out);
  start_state_ = out.data();
  start_disturber_state_ = disturber_state_;
}

void TrialBench::return_to_start(std::uint64_t seed) {
  common::StateReader in(start_state_);
  rig_.robot->restore_state(in);
  controller_.restore_state(in);
  rig_.robot->reseed(seed);
  disturber_state_ = start_disturber_state_;
  disturber_rng_.seed(wander_seed(seed));
}

BenchStep TrialBench::act(const std::vector<double>& attractor, bool disturbed) {
  if (disturbed && disturber_ && !controller_.action_running(disturber_->part())) {
    start_disturber_move();
  }
  controller_.start_action(planned_->part(), attractor);
  while (true) {
    const std::vector<reactive::ActionOutcome> outcomes = controller_.tick();
    if (events_) events_->on_tick(controller_);
    for (const reactive::ActionOutcome& outcome : outcomes) {
      if (disturber_ && outcome.part == disturber_->part()) {
        disturber_state_ = disturber_->state_of_part(outcome.final_deg);
        if (disturbed) start_disturber_move();
      } else if (outcome.part == planned_->part()) {
        BenchStep step{planned_->state_of_part(outcome.final_deg), outcome.end, false};
        if (events_) {
          for (const auto& [name, happened] : events_->on_transition(0, 0, 0)) {
            step.event = step.event || happened;
          }
        }
        return step;
      }
    }
  }
}

// Lets the robot come to rest where the reactive layer holds it before anything is
// planned: a starting pose may put a body inside an obstacle until the fields push it out.
void TrialBench::settle() {
  const double start = robot_s();
  const double threshold = controller_.config().settle_velocity_deg_s;
  while (robot_s() < start + 10.0) {
    controller_.tick();
    bool still = true;
    for (double v : controller_.velocities_deg_s()) still = still && std::abs(v) < threshold;
    if (still && robot_s() > start + 1.0) break;
  }
}

// As the disturbing agent explores: an action toward one of its state's neighbours.
void TrialBench::start_disturber_move() {
  const agent::StateSpace& space = disturber_->space();
  const int action = std::uniform_int_distribution<int>(
      0, space.num_actions(disturber_state_) - 1)(disturber_rng_);
  controller_.start_action(disturber_->part(),
                           disturber_->attractor_for(space.goal(disturber_state_, action)));
  ++disturber_moves_;
}

}  // namespace curious::evaluation
