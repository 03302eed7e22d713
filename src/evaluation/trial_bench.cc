#include "evaluation/trial_bench.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

#include "common/seed_streams.h"
#include "common/state_buffer.h"
#include "exploration/exploration.h"

namespace curious::evaluation {

namespace {

// The disturbing part's wandering stream. Kept as it was first written: changing it would
// change every published disturbed trial.
std::uint64_t wander_seed(std::uint64_t seed) { return common::legacy::disturber_wandering(seed); }

// The disturbing agent's choices: uniform among its state's actions, by the standard
// library's distribution on its own generator, as the wandering always drew them.
class Wanderer : public agent::Explorer {
 public:
  Wanderer(const agent::StateSpace& space, std::uint64_t seed)
      : Explorer(space, wander_seed(seed)) {}
  std::string_view name() const override { return "wandering"; }
  int choose_action(int state) override {
    return std::uniform_int_distribution<int>(0, space().num_actions(state) - 1)(rng_);
  }
  void reseed(std::uint64_t seed) { rng_.seed(wander_seed(seed)); }
};

}  // namespace

TrialBench::TrialBench(experiments::Rig rig, const agent::StateSpace& space,
                       const std::string& agent, const std::string& part,
                       const std::vector<std::string>& joints,
                       const std::optional<experiments::AgentSpec>& disturber,
                       const std::vector<experiments::EventSpec>& events, std::uint64_t seed)
    : rig_(std::move(rig)), controller_(*rig_.controller) {
  experiments::AgentSpec planned;
  planned.name = agent;
  planned.part = part;
  planned.learned_joints = joints;
  planned_ = std::make_unique<experiments::AgentStepper>(planned, controller_, space);
  planned_->relocate(controller_.positions_deg());
  if (!events.empty()) {
    events_ = std::make_unique<experiments::BodyEventObserver>(controller_, events,
                                                               std::vector<std::string>{agent});
  }
  for (const auto& name : joints) learned_robot_.push_back(controller_.robot().joint_index(name));
  if (disturber) {
    // The disturbing part's state space is the one its agent explored in that world.
    experiments::AgentSpec wandering = *disturber;
    wandering.growth.reset();  // a space growing here would not return to the trials' start
    disturber_ = std::make_unique<experiments::AgentStepper>(
        wandering, controller_,
        std::make_unique<Wanderer>(experiments::state_space_for(*disturber, seed), seed));
    // It starts its wandering from its middle state, the PRM is built there.
    const std::vector<double> middle(disturber->learned_joints.size(), 0.5);
    const int state = disturber_->space().nearest_state(middle);
    controller_.run_action(disturber_->part(),
                           disturber_->part_map().attractor_for(disturber_->space(), state));
    disturber_->relocate(controller_.positions_deg());
  }
  settle();
}

std::vector<double> TrialBench::attractor_for(int state) const {
  return planned_->part_map().attractor_for(planned_->space(), state);
}

int TrialBench::state_of_part(std::span<const double> part_q_deg) const {
  return planned_->part_map().state_of_part(planned_->space(), part_q_deg);
}

std::vector<double> TrialBench::learned_deg() const {
  return planned_->part_map().learned_deg(controller_.positions_deg());
}

std::vector<double> TrialBench::held_configuration() const {
  return planned_->part_map().held_configuration(planned_->space(), controller_.positions_deg());
}

void TrialBench::keep_start() {
  common::StateWriter out;
  rig_.robot->save_state(out);
  controller_.save_state(out);
  if (disturber_) disturber_->save_state(out);
  start_state_ = out.data();
  disturber_moves_ = 0;
  moves_before_start_ = disturber_transitions();
}

void TrialBench::return_to_start(std::uint64_t seed) {
  common::StateReader in(start_state_);
  rig_.robot->restore_state(in);
  controller_.restore_state(in);
  rig_.robot->reseed(seed);
  if (disturber_) {
    disturber_->restore_state(in, true);
    static_cast<Wanderer&>(disturber_->explorer()).reseed(seed);
  }
}

int TrialBench::disturber_transitions() const {
  return disturber_ ? disturber_->counts().transitions : 0;
}

int TrialBench::disturber_moves() const { return disturber_moves_; }

BenchStep TrialBench::act(const std::vector<double>& attractor, bool disturbed) {
  if (disturbed && disturber_ && !controller_.action_running(disturber_->part())) {
    start_disturber_move();
  }
  planned_->start_toward(controller_, attractor);
  while (true) {
    const std::vector<reactive::ActionOutcome> outcomes = controller_.tick();
    if (events_) events_->on_tick(controller_);
    if (recorder_) recorder_->record();
    for (const reactive::ActionOutcome& outcome : outcomes) {
      if (disturber_ && outcome.part == disturber_->part()) {
        disturber_->finish(outcome);
        if (disturbed) start_disturber_move();
      } else if (outcome.part == planned_->part()) {
        const experiments::AgentTransition t = planned_->finish(outcome);
        BenchStep step{t.next_state, t.end, false};
        if (events_) {
          for (const auto& [name, happened] : events_->on_transition(0, 0, 0)) {
            step.event = step.event || happened;
          }
        }
        return step;
      } else {
        experiments::throw_no_agent_of_part(outcome.part);
      }
    }
  }
}

void TrialBench::start_recording(double rate_hz) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    throw std::invalid_argument("recording rate must be a positive number of samples a second");
  }
  recorder_.emplace(controller_, rate_hz);
  recorder_->record();
}

std::vector<experiments::PoseRow> TrialBench::stop_recording() {
  if (!recorder_) return {};
  std::vector<experiments::PoseRow> poses = recorder_->take();
  recorder_.reset();
  return poses;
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
  disturber_->start(controller_, disturber_->explorer().choose_action(disturber_->state()));
  ++disturber_moves_;
}

}  // namespace curious::evaluation
