// Simulated hardware: a MuJoCo model behind the Robot interface (the iCub's, or any
// model whose hinge joints each have a motor).
//
// It stands in for the joint boards of a real robot. Each joint has a servo that
// integrates the commanded velocity (or moves toward the commanded position) into a
// reference, and a PD law with a torque limit that pulls the joint toward it. Joints
// named in `cable_joints` are driven through an elastic, slightly slack cable: a softer
// spring with backlash, so with the joint's own friction the same command from slightly
// different starts ends in slightly different places, as on the real iCub's shoulder.
// Encoders add Gaussian noise. Every random effect draws from one seeded generator.
//
// Units: degrees and degrees per second at the interface (like the iCub); radians inside
// MuJoCo; torques in N m; time in seconds of simulated time.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "robot/mjcf.h"
#include "robot/moving_body.h"
#include "robot/robot.h"

namespace curious::robot {

// The version of the simulated hardware's behaviour, recorded in every run's dynamics
// fingerprint beside the reactive layer's (docs/run-format.md): a resume refuses a run
// begun under another. Bump it with any change that can move a joint differently for the
// same commands (the servos' PID or torque limits, the cable's spring and backlash, the
// encoder noise, friction, contact distances), never for refactoring or speed alone.
inline constexpr int kSimulatedHardwareVersion = 1;

enum class Pacing {
  kAsFastAsPossible,  // simulated time runs as fast as the machine allows
  kRealTime,          // advance() waits so simulated time keeps pace with the wall clock
};

// PID gains of one joint's servo: torque = kp * position error + kd * velocity error
// + the integral term, which lets a joint hold its reference against gravity as the
// iCub's boards do. The integral is limited to the motor's torque limit.
struct ServoGains {
  double kp_nm_per_rad = 200.0;
  double kd_nm_s_per_rad = 4.0;
  double ki_nm_per_rad_s = 0.0;
};

// Everything about the simulated hardware that does not change while it runs.
struct SimRobotConfig {
  std::string model_path;  // an MJCF file with one motor actuator per hinge joint
  std::string model_text;  // when not empty, MJCF text standing in for model_path (mjcf.h)
  std::uint64_t seed = 1;
  double encoder_noise_deg = 0.1;  // standard deviation of each encoder reading
  Pacing pacing = Pacing::kAsFastAsPossible;
  double timestep_s = 0.0;            // physics step; 0 keeps the model file's <option timestep>
  double max_velocity_deg_s = 100.0;  // velocity commands are clamped to this
  // The servo reference may run ahead of the joint by at most this much, as a real
  // board's following-error limit, so a blocked joint does not wind up a huge torque.
  double max_following_error_deg = 2.0;
  // Gains by joint name (each name must be a joint of the model); `default_gains` for the
  // joints not named. The robot's description (robots/NAME/robot.yaml) gives its own.
  std::vector<std::pair<std::string, ServoGains>> joint_gains = {};
  ServoGains default_gains = {};
  // Joints driven through an elastic cable: a softer spring and a slack (backlash) band.
  std::vector<std::string> cable_joints = {};
  double cable_stiffness_nm_per_rad = 80.0;
  double cable_backlash_deg = 0.4;
  // Scales the compliance the cable adds to its servo, 1/cable_stiffness - 1/kp: 0 makes
  // a cable joint as stiff as its servo (kp), 1 gives cable_stiffness, 3 a cable three
  // times as compliant. Compliance, not stiffness, is scaled so that 0 means "no cable".
  double cable_compliance_scale = 1.0;
  // Multiplies every joint's frictionloss of the model file (0 removes dry friction).
  double friction_scale = 1.0;
  // Starting pose by joint name, degrees; joints not named start at 0 clamped into range.
  std::vector<std::pair<std::string, double>> initial_positions_deg = {};
  // Obstacles of the scene that move on their own (mocap bodies of the model), each with
  // its own generator from `seed`, so a box's motion does not change the encoder noise.
  std::vector<MovingBodySpec> moving_bodies = {};
};

class SimRobot final : public Robot {
 public:
  // Loads the model and checks that every hinge joint is limited and has a motor.
  // Throws RobotError with a one-line message naming the file and what is wrong.
  explicit SimRobot(const SimRobotConfig& config);
  ~SimRobot() override = default;
  SimRobot(const SimRobot&) = delete;
  SimRobot& operator=(const SimRobot&) = delete;

  const std::vector<JointSpec>& joints() const override { return joint_specs_; }
  void read_encoders(std::span<double> out_deg) override;
  CommandStatus command_velocity(int joint, double velocity_deg_s) override;
  CommandStatus command_position(int joint, double position_deg) override;
  void advance(double seconds) override;
  double time_s() const override { return data_->time; }
  double time_step_s() const override { return model_->opt.timestep; }
  std::vector<Contact> contacts() const override;
  std::span<const ObstaclePosition> moving_obstacles() const override { return obstacles_; }
  // The physics (time, qpos, qvel, act, ctrl, qacc_warmstart, the applied forces), every
  // servo's mode, command, reference, velocity reference and integral, and the encoder
  // noise generator with its cached normal deviate, and each moving body's motion:
  // everything the next step reads.
  bool save_state(common::StateWriter& out) const override;
  // Throws common::StateError for a checkpoint of another model.
  void restore_state(common::StateReader& in) override;

  // Draws every random effect afresh from `seed`: the encoder noise and each moving body's
  // motion (MovingBodyMotion::reset, which moves it to a place drawn from the seed). The
  // physics is left as it is. With restore_state, an evaluation replays one moment with new
  // chance each time, the same for everything it compares (evaluation/plan_trials.h).
  void reseed(std::uint64_t seed);
  // Puts every joint at `positions_deg` (clamped into range), at rest, holding there.
  // Moving bodies stay where their motion has them; it is not reset.
  void reset(std::span<const double> positions_deg);

  // The true joint positions, degrees, without encoder noise: for tests and recording,
  // not for controllers, which see only encoders.
  void true_positions(std::span<double> out_deg) const;

  // Read-only access for rendering and benchmarks.
  const mjModel* model() const { return model_.get(); }
  const mjData* data() const { return data_.get(); }

  // One physics step with the servos: what advance() repeats.
  void step();

 private:
  enum class Mode { kVelocity, kPosition };
  struct JointServo {
    int qpos_address = 0;
    int dof_address = 0;
    int actuator = 0;
    double lower_rad = 0.0;
    double upper_rad = 0.0;
    ServoGains gains;
    bool cable = false;
    double cable_stiffness_nm_per_rad = 0.0;  // its spring, from the compliance scale
    Mode mode = Mode::kPosition;
    double command = 0.0;          // rad/s in velocity mode, rad in position mode
    double reference_rad = 0.0;    // where the servo pulls the joint
    double reference_vel = 0.0;    // rad/s
    double integral_nm = 0.0;      // the integral term's torque
    double torque_limit_nm = 0.0;  // the actuator's gear times its control range
    double gear = 1.0;             // joint torque per unit of the actuator's control
  };

  void check_joint(int joint, const char* what) const;
  // Both command modes: check, clamp into [lower, upper] (degrees or deg/s), switch mode.
  CommandStatus command(int joint, Mode mode, double value, double lower, double upper,
                        const char* what);
  void update_servo(JointServo& servo);
  // Puts each moving body's mocap where its motion is, and reports it in obstacles_.
  void place_moving_bodies();

  SimRobotConfig config_;
  MjModelPtr model_;
  MjDataPtr data_;
  std::vector<JointSpec> joint_specs_;
  std::vector<JointServo> servos_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> encoder_noise_;
  std::vector<MovingBodyMotion> motions_;
  std::vector<int> motion_mocap_;  // each motion's mocap index in the model
  std::vector<ObstaclePosition> obstacles_;
  // The box-box pairs whose depths contacts() computes itself (robot/box_contact.h).
  std::vector<std::array<int, 2>> box_pairs_;
  std::chrono::steady_clock::time_point wall_start_;
  double sim_start_s_ = 0.0;
};

}  // namespace curious::robot
