// The robot a plan trial drives (plan_trials.h): the rig, the planned part's agent (its map
// between states and joint angles), the disturbing part's wandering, and the moment every
// trial starts from. It knows no planner and sums nothing: it moves the robot and says
// where the planned part ended. Both parts are driven through the exploration's
// AgentStepper, as a run drives its agents: the planned one without learning, the
// disturbing one choosing at random among its state's actions.
//
// Units: joint angles in degrees, robot time in seconds of simulated time. Constructing it
// moves the robot (the disturbing part to its middle state, then everything to rest).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "agent/state_space.h"
#include "exploration/agent_stepper.h"
#include "exploration/body_events.h"
#include "exploration/part_agent.h"
#include "exploration/pose_recorder.h"
#include "exploration/world.h"
#include "reactive/controller.h"
#include "run_store/run_database.h"

namespace curious::evaluation {

// What one action of the planned part did.
struct BenchStep {
  int state = 0;  // the planned part's state where the action ended
  reactive::ActionEnd end = reactive::ActionEnd::kSettled;
  bool event = false;  // one of the world's events of the planned agent happened meanwhile
};

class TrialBench {
 public:
  // `rig` is the world of the trials; `agent` the planned agent, acting with `part`,
  // `joints` its learned joints in the model's order and `space` the model's states.
  // `disturber`, when set, is an agent of the same world whose part wanders during
  // disturbed actions, on the state space it explored with (from `seed`; its growth is not
  // applied: its space must stay as the trials' start has it); `events` are the
  // world's events of the planned agent, counted per action.
  TrialBench(experiments::Rig rig, const agent::StateSpace& space, const std::string& agent,
             const std::string& part, const std::vector<std::string>& joints,
             const std::optional<experiments::AgentSpec>& disturber,
             const std::vector<experiments::EventSpec>& events, std::uint64_t seed);

  reactive::ReactiveController& controller() { return controller_; }
  const experiments::PartAgent& planned() const { return planned_->part_map(); }
  // The planned part's attractor toward `state` of the model's space (degrees, the part's
  // joints).
  std::vector<double> attractor_for(int state) const;
  // The state of the model's space that holds a configuration of the planned part
  // (degrees, the part's joints).
  int state_of_part(std::span<const double> part_q_deg) const;
  // The planned part's learned joints as indices into the robot's joints.
  const std::vector<int>& learned_robot_joints() const { return learned_robot_; }
  // The learned joints as the encoders read them, degrees, the model's order.
  std::vector<double> learned_deg() const;
  // The whole configuration the PRM holds the other joints at
  // (PartAgent::held_configuration), degrees.
  std::vector<double> held_configuration() const;
  double robot_s() const { return controller_.robot().time_s(); }
  // Actions of the disturbing part started since construction.
  int disturber_moves() const;

  // Checkpoints the moment every trial starts from: the robot at rest where it is now.
  void keep_start();
  // Back to keep_start's moment, with chance drawn afresh from `seed` (the encoders' noise,
  // the moving bodies, the disturbing part's wandering): every planner's trial t starts
  // from the same state and meets the same chance, so the trials pair.
  void return_to_start(std::uint64_t seed);

  // Runs one action of the planned part toward `attractor` (a whole part attractor,
  // degrees) to its end: settled, blocked or timed out. With `disturbed` and a disturbing
  // part, that part keeps wandering meanwhile (an action to a random neighbouring state of
  // its own each time one ends); without, it stays where it is. Returns where the planned
  // part ended and whether one of its events happened.
  BenchStep act(const std::vector<double>& attractor, bool disturbed);

  // Records every joint (the robot's order, as the encoders read them) once per 1/rate_hz of
  // robot time during the actions from now on, from a first sample now: one trial's motion,
  // to be replayed as a run's trajectory is (render). rate_hz > 0.
  void start_recording(double rate_hz);
  // Ends the recording, returning its samples (empty if none was started).
  std::vector<experiments::PoseRow> stop_recording();

 private:
  void settle();
  void start_disturber_move();
  int disturber_transitions() const;

  experiments::Rig rig_;
  reactive::ReactiveController& controller_;
  std::unique_ptr<experiments::AgentStepper> planned_;
  std::unique_ptr<experiments::AgentStepper> disturber_;  // null without one
  int moves_before_start_ = 0;  // the disturber's moves before the trials' start moment
  int disturber_moves_ = 0;     // and since, summed over the trials
  std::string start_state_;     // keep_start's checkpoint
  std::vector<int> learned_robot_;
  std::unique_ptr<experiments::BodyEventObserver> events_;
  std::optional<experiments::PoseRecorder> recorder_;  // set while recording
};

}  // namespace curious::evaluation
