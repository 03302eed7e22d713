// Obstacles that move on their own: a body of the simulated world that travels between
// places and waits at each for a random time. The robot does not drive them and its
// state does not include them; the reactive layer learns where they are from the robot's
// perception (Robot::moving_obstacles), as MoBeE learned obstacle positions from vision.
//
// Motion: the body starts at places[0] and waits there; every wait is drawn afresh from an
// exponential distribution of mean mean_dwell_s (so a switch is equally likely at any
// moment: nothing in the robot's past predicts it). It then travels in a straight line at
// speed_m_s to another place, drawn uniformly among the others, and waits again.
//
// Units: metres, seconds of robot time, the model's world frame.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "common/state_buffer.h"

namespace curious::robot {

struct MovingBodySpec {
  std::string body;                             // a mocap body of the model (<body mocap="true">)
  std::vector<std::array<double, 3>> places_m;  // at least two, world frame
  double mean_dwell_s = 20.0;                   // mean wait at a place, > 0
  double speed_m_s = 0.2;                       // travel speed between places, > 0
};

// Throws std::invalid_argument with one line naming the body and what is wrong: fewer
// than two places, a place that is not finite, two places that coincide, a dwell or
// speed that is not finite and > 0.
void check_moving_body(const MovingBodySpec& spec);

// One body's motion, advanced one physics step at a time.
class MovingBodyMotion {
 public:
  MovingBodyMotion(MovingBodySpec spec, std::uint64_t seed);

  // Starts afresh from `seed`: at a place drawn uniformly, waiting a fresh exponential
  // time. For evaluations that replay one moment many times with the box's motion drawn
  // anew for each (SimRobot::reseed).
  void reset(std::uint64_t seed);
  // Lets dt seconds pass; returns the position at the end of the step.
  const std::array<double, 3>& step(double dt);
  const std::array<double, 3>& position() const { return position_; }
  const MovingBodySpec& spec() const { return spec_; }
  // The place it waits at or travels to, index into places_m.
  int target() const { return target_; }
  bool travelling() const { return travelling_; }

  // Everything the next step reads: position, target, phase, the wait left, the generator.
  void save_state(common::StateWriter& out) const;
  // Throws common::StateError for a checkpoint of another body's motion.
  void restore_state(common::StateReader& in);

 private:
  double draw_dwell();

  MovingBodySpec spec_;
  std::mt19937_64 rng_;
  std::array<double, 3> position_{};
  int target_ = 0;
  bool travelling_ = false;
  double wait_left_s_ = 0.0;
};

}  // namespace curious::robot
