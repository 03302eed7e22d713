// The robot layer: the one seam between everything above it and the hardware,
// simulated or real. A real iCub (YARP) or another robot plugs in by implementing Robot.
//
// Units at this interface, as on the iCub's own boards:
//   joint positions in degrees, joint velocities in degrees per second,
//   time in seconds of robot time, contact depths in metres.
// Joints are addressed by index into joints(); joint_index() maps a name to it.
#pragma once

#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "common/state_buffer.h"

namespace curious::robot {

// What a joint is, as the hardware declares it. Does not change while running.
struct JointSpec {
  std::string name;
  double lower_deg = 0.0;  // hardware limit, degrees
  double upper_deg = 0.0;
  double max_velocity_deg_s = 0.0;  // commands beyond this are clamped
};

// One contact that is happening now between two bodies of the robot or its scene.
struct Contact {
  std::string body1;
  std::string body2;
  double depth_m = 0.0;  // penetration depth, metres, >= 0
};

// Where the robot's perception puts an obstacle that moves on its own (a simulator: exactly;
// a real robot: from its vision). World frame, metres.
struct ObstaclePosition {
  std::string body;  // the obstacle's body in the robot's model of its surroundings
  double position_m[3] = {0, 0, 0};
};

// Whether a command was applied as given or clamped into what the hardware accepts.
enum class CommandStatus { kApplied, kClamped };

// Thrown for input the robot refuses: an unknown joint, a command that is not finite,
// a vector of the wrong size. Nothing is sent to the hardware when this is thrown.
class RobotError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class Robot {
 public:
  virtual ~Robot() = default;

  // The joints, in the order every vector at this interface uses.
  virtual const std::vector<JointSpec>& joints() const = 0;

  // Index of the joint called `name`; throws RobotError naming it when there is none.
  int joint_index(std::string_view name) const;

  // Encoder readings, degrees, one per joint; `out` must have joints().size() entries.
  virtual void read_encoders(std::span<double> out_deg) = 0;

  // Velocity control mode for one joint (the mode the reactive layer streams in).
  // Finite commands beyond the joint's maximum velocity are clamped (kClamped).
  virtual CommandStatus command_velocity(int joint, double velocity_deg_s) = 0;

  // Position control mode for one joint: the joint moves to `position_deg` and holds it.
  // Targets outside [lower_deg, upper_deg] are clamped to the range (kClamped).
  virtual CommandStatus command_position(int joint, double position_deg) = 0;

  // Lets `seconds` of robot time pass (a simulator steps; hardware waits).
  virtual void advance(double seconds) = 0;

  // Robot time since start, seconds.
  virtual double time_s() const = 0;

  // The smallest step advance() takes (a simulator's physics step), seconds; durations
  // passed to advance() must be whole multiples of it. 0: time is continuous (hardware).
  virtual double time_step_s() const { return 0.0; }

  // The contacts happening now.
  virtual std::vector<Contact> contacts() const = 0;
  // The obstacles that move on their own, where they are now; the same bodies in the same
  // order for the robot's whole life. None by default.
  virtual std::span<const ObstaclePosition> moving_obstacles() const { return {}; }

  // Checkpoints, for runs that survive a crash. A robot that can give its whole state (a
  // simulator) writes it and returns true; restore_state() then puts it back so that it
  // continues exactly as it would have. A real robot cannot: it returns false, and a
  // resumed run continues from wherever the robot is.
  virtual bool save_state(common::StateWriter& /*out*/) const { return false; }
  virtual void restore_state(common::StateReader& /*in*/) {
    throw RobotError("this robot cannot restore a checkpoint");
  }
};

}  // namespace curious::robot
