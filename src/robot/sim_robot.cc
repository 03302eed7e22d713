#include "robot/sim_robot.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <thread>

#include "common/seed_streams.h"
#include "robot/box_contact.h"
#include "robot/mjcf.h"

namespace curious::robot {
namespace {

constexpr double kDegPerRad = 180.0 / mjPI;
constexpr double kRadPerDeg = mjPI / 180.0;

// Moving body i's generator, apart from the encoders' (seeded with `seed` itself).
std::uint64_t motion_seed(std::uint64_t seed, size_t i) {
  return common::legacy::moving_body(seed, i);
}

double dead_zone(double x, double half_width) {
  if (x > half_width) return x - half_width;
  if (x < -half_width) return x + half_width;
  return 0.0;
}

}  // namespace

SimRobot::SimRobot(const SimRobotConfig& config)
    : config_(config), rng_(config.seed), encoder_noise_(0.0, 1.0) {
  const std::string& path = config.model_path;
  if (!(config.encoder_noise_deg >= 0.0) || !std::isfinite(config.encoder_noise_deg)) {
    throw RobotError("encoder_noise_deg must be finite and >= 0");
  }
  if (!(config.max_velocity_deg_s > 0.0) || !std::isfinite(config.max_velocity_deg_s)) {
    throw RobotError("max_velocity_deg_s must be finite and > 0");
  }
  for (const auto& [name, value] :
       {std::pair<const char*, double>{"cable_backlash_deg", config.cable_backlash_deg},
        {"cable_compliance_scale", config.cable_compliance_scale},
        {"friction_scale", config.friction_scale}}) {
    if (!(value >= 0.0) || !std::isfinite(value)) {
      throw RobotError(std::string(name) + " must be finite and >= 0");
    }
  }
  if (!(config.cable_stiffness_nm_per_rad > 0.0) ||
      !std::isfinite(config.cable_stiffness_nm_per_rad)) {
    throw RobotError("cable_stiffness_nm_per_rad must be finite and > 0");
  }
  try {
    model_ = load_mjcf(MjcfSource{path, config.model_text});
  } catch (const std::runtime_error& e) {
    throw RobotError(e.what());
  }
  box_pairs_ = box_pairs(model_.get());
  if (config.timestep_s != 0.0) {
    if (!std::isfinite(config.timestep_s) || config.timestep_s < 1e-4 || config.timestep_s > 0.02) {
      throw RobotError("timestep_s must be within [0.0001, 0.02] seconds (or 0 for the model's)");
    }
    model_->opt.timestep = config.timestep_s;
  }
  for (int dof = 0; dof < model_->nv; ++dof) model_->dof_frictionloss[dof] *= config.friction_scale;
  data_.reset(mj_makeData(model_.get()));

  for (int j = 0; j < model_->njnt; ++j) {
    if (model_->jnt_type[j] != mjJNT_HINGE) {
      throw RobotError("model '" + path + "': joint " + std::to_string(j) +
                       " is not a hinge; the simulated robot drives hinge joints only");
    }
    const char* name = mj_id2name(model_.get(), mjOBJ_JOINT, j);
    std::string joint_name = name ? name : "";
    auto fail = [&](const std::string& what) {
      throw RobotError("model '" + path + "': joint '" + joint_name + "' " + what);
    };
    if (joint_name.empty()) fail("has no name");
    if (!model_->jnt_limited[j]) fail("has no range (limited=\"true\" is required)");
    int actuator = -1;
    for (int a = 0; a < model_->nu; ++a) {
      if (model_->actuator_trntype[a] == mjTRN_JOINT && model_->actuator_trnid[2 * a] == j) {
        actuator = a;
      }
    }
    if (actuator < 0) fail("has no motor actuator");
    // A motor: its force is gain times control, no activation dynamics, no bias. A
    // position or velocity servo, or a muscle, would turn our torques into something else.
    if (model_->actuator_dyntype[actuator] != mjDYN_NONE ||
        model_->actuator_gaintype[actuator] != mjGAIN_FIXED ||
        model_->actuator_biastype[actuator] != mjBIAS_NONE ||
        model_->actuator_gainprm[mjNGAIN * actuator] != 1.0) {
      fail(
          "is driven by an actuator that is not a <motor> (position, velocity, muscle or "
          "general with dynamics or bias); the simulated servos need a torque motor");
    }

    JointServo servo;
    servo.qpos_address = model_->jnt_qposadr[j];
    servo.dof_address = model_->jnt_dofadr[j];
    servo.actuator = actuator;
    // A motor's torque is its gear times its control, and the control is limited to
    // ctrlrange: the joint's torque limit is the gear times the range.
    servo.gear = model_->actuator_gear[6 * actuator];
    if (!(std::abs(servo.gear) > 0.0) || !std::isfinite(servo.gear)) {
      fail("has a motor with gear 0 or not finite");
    }
    const double control_limit =
        model_->actuator_ctrllimited[actuator]
            ? std::max(std::abs(model_->actuator_ctrlrange[2 * actuator]),
                       std::abs(model_->actuator_ctrlrange[2 * actuator + 1]))
            : 1e9;
    servo.torque_limit_nm = std::abs(servo.gear) * control_limit;
    servo.lower_rad = model_->jnt_range[2 * j];
    servo.upper_rad = model_->jnt_range[2 * j + 1];
    servo.gains = config.default_gains;
    for (const auto& [joint, gains] : config.joint_gains) {
      if (joint == joint_name) servo.gains = gains;
    }
    servo.cable = std::find(config.cable_joints.begin(), config.cable_joints.end(), joint_name) !=
                  config.cable_joints.end();
    if (servo.cable) {
      const double kp = servo.gains.kp_nm_per_rad;
      const double servo_compliance = kp > 0.0 ? 1.0 / kp : 0.0;
      const double compliance =
          servo_compliance + config.cable_compliance_scale *
                                 (1.0 / config.cable_stiffness_nm_per_rad - servo_compliance);
      if (!(compliance > 0.0)) fail("has a cable no softer than rigid at this compliance scale");
      // At scale 1 the configured stiffness itself, not its round trip through 1/x, so
      // default runs stay bit-identical to those made before the scale existed.
      servo.cable_stiffness_nm_per_rad = config.cable_compliance_scale == 1.0
                                             ? config.cable_stiffness_nm_per_rad
                                             : 1.0 / compliance;
    }
    servos_.push_back(servo);
    joint_specs_.push_back({joint_name, servo.lower_rad * kDegPerRad, servo.upper_rad * kDegPerRad,
                            config.max_velocity_deg_s});
  }
  auto check_named = [&](const std::string& name, const char* what) {
    if (std::none_of(joint_specs_.begin(), joint_specs_.end(),
                     [&](const JointSpec& spec) { return spec.name == name; })) {
      throw RobotError("model '" + path + "' has no joint '" + name + "' (named in " + what + ")");
    }
  };
  for (const auto& [joint, gains] : config.joint_gains) check_named(joint, "the servo gains");
  for (const auto& joint : config.cable_joints) check_named(joint, "the cable joints");
  for (size_t i = 0; i < config.moving_bodies.size(); ++i) {
    const MovingBodySpec& moving = config.moving_bodies[i];
    try {
      check_moving_body(moving);
    } catch (const std::invalid_argument& e) {
      throw RobotError(e.what());
    }
    const int body = mj_name2id(model_.get(), mjOBJ_BODY, moving.body.c_str());
    if (body < 0) throw RobotError("model '" + path + "' has no body '" + moving.body + "'");
    if (model_->body_mocapid[body] < 0) {
      throw RobotError("model '" + path + "': body '" + moving.body +
                       "' moves on its own, so it must be a mocap body (<body mocap=\"true\">)");
    }
    // A stream of its own per body, apart from the encoders': the same seed's noise with or
    // without a box.
    motions_.emplace_back(moving, motion_seed(config.seed, i));
    motion_mocap_.push_back(model_->body_mocapid[body]);
    obstacles_.push_back({moving.body, {0, 0, 0}});
  }
  std::vector<double> start(servos_.size(), 0.0);
  for (const auto& [name, value] : config.initial_positions_deg) {
    if (!std::isfinite(value)) throw RobotError("initial position of '" + name + "' is not finite");
    start[static_cast<size_t>(joint_index(name))] = value;
  }
  reset(start);
}

void SimRobot::reset(std::span<const double> positions_deg) {
  if (positions_deg.size() != servos_.size()) {
    throw RobotError("reset: expected " + std::to_string(servos_.size()) + " positions, got " +
                     std::to_string(positions_deg.size()));
  }
  for (size_t i = 0; i < servos_.size(); ++i) {
    if (!std::isfinite(positions_deg[i])) {
      throw RobotError("reset: position of '" + joint_specs_[i].name + "' is not finite");
    }
  }
  mj_resetData(model_.get(), data_.get());
  place_moving_bodies();
  for (size_t i = 0; i < servos_.size(); ++i) {
    JointServo& servo = servos_[i];
    const double q = std::clamp(positions_deg[i] * kRadPerDeg, servo.lower_rad, servo.upper_rad);
    data_->qpos[servo.qpos_address] = q;
    servo.mode = Mode::kPosition;
    servo.command = q;
    servo.reference_rad = q;
    servo.reference_vel = 0.0;
    servo.integral_nm = 0.0;
  }
  mj_forward(model_.get(), data_.get());
  wall_start_ = std::chrono::steady_clock::now();
  sim_start_s_ = data_->time;
}

void SimRobot::check_joint(int joint, const char* what) const {
  if (joint < 0 || joint >= static_cast<int>(servos_.size())) {
    throw RobotError(std::string(what) + ": no joint with index " + std::to_string(joint));
  }
}

void SimRobot::read_encoders(std::span<double> out_deg) {
  if (out_deg.size() != servos_.size()) {
    throw RobotError("read_encoders: expected room for " + std::to_string(servos_.size()) +
                     " joints, got " + std::to_string(out_deg.size()));
  }
  for (size_t i = 0; i < servos_.size(); ++i) {
    out_deg[i] = data_->qpos[servos_[i].qpos_address] * kDegPerRad +
                 config_.encoder_noise_deg * encoder_noise_(rng_);
  }
}

void SimRobot::true_positions(std::span<double> out_deg) const {
  if (out_deg.size() != servos_.size()) {
    throw RobotError("true_positions: expected room for " + std::to_string(servos_.size()) +
                     " joints, got " + std::to_string(out_deg.size()));
  }
  for (size_t i = 0; i < servos_.size(); ++i) {
    out_deg[i] = data_->qpos[servos_[i].qpos_address] * kDegPerRad;
  }
}

CommandStatus SimRobot::command(int joint, Mode mode, double value, double lower, double upper,
                                const char* what) {
  check_joint(joint, what);
  if (!std::isfinite(value)) {
    throw RobotError(std::string(what) + ": value for '" + joint_specs_[joint].name +
                     "' is not finite");
  }
  const double clamped = std::clamp(value, lower, upper);
  JointServo& servo = servos_[joint];
  if (servo.mode != mode) {
    // Switching mode starts the reference from where the joint is, as a board does,
    // so the switch itself does not jerk the joint.
    servo.reference_rad = data_->qpos[servo.qpos_address];
    servo.mode = mode;
  }
  servo.command = clamped * kRadPerDeg;  // rad/s or rad
  return clamped == value ? CommandStatus::kApplied : CommandStatus::kClamped;
}

CommandStatus SimRobot::command_velocity(int joint, double velocity_deg_s) {
  const double limit = config_.max_velocity_deg_s;
  return command(joint, Mode::kVelocity, velocity_deg_s, -limit, limit, "command_velocity");
}

CommandStatus SimRobot::command_position(int joint, double position_deg) {
  check_joint(joint, "command_position");
  const JointSpec& spec = joint_specs_[joint];
  return command(joint, Mode::kPosition, position_deg, spec.lower_deg, spec.upper_deg,
                 "command_position");
}

void SimRobot::update_servo(JointServo& servo) {
  const double dt = model_->opt.timestep;
  const double q = data_->qpos[servo.qpos_address];
  const double qdot = data_->qvel[servo.dof_address];
  const double max_step = config_.max_velocity_deg_s * kRadPerDeg * dt;
  const double max_error = config_.max_following_error_deg * kRadPerDeg;

  double previous = servo.reference_rad;
  if (servo.mode == Mode::kVelocity) {
    servo.reference_rad += servo.command * dt;
  } else {
    servo.reference_rad += std::clamp(servo.command - servo.reference_rad, -max_step, max_step);
  }
  servo.reference_rad = std::clamp(servo.reference_rad, q - max_error, q + max_error);
  servo.reference_rad = std::clamp(servo.reference_rad, servo.lower_rad, servo.upper_rad);
  servo.reference_vel = (servo.reference_rad - previous) / dt;

  // Through a cable the motor feels the joint only once the slack is taken up, so the
  // spring and the integral both act on the error outside the backlash band.
  double error = servo.reference_rad - q;
  double stiffness = servo.gains.kp_nm_per_rad;
  if (servo.cable) {
    error = dead_zone(error, config_.cable_backlash_deg * kRadPerDeg);
    stiffness = servo.cable_stiffness_nm_per_rad;
  }
  servo.integral_nm = std::clamp(servo.integral_nm + servo.gains.ki_nm_per_rad_s * error * dt,
                                 -servo.torque_limit_nm, servo.torque_limit_nm);
  const double torque = stiffness * error + servo.integral_nm +
                        servo.gains.kd_nm_s_per_rad * (servo.reference_vel - qdot);
  // MuJoCo clamps ctrl to the actuator's ctrlrange: that is the motor's torque limit.
  // With gear 1 (the iCub's) the division is exact, so its runs are as before gear counted.
  data_->ctrl[servo.actuator] = torque / servo.gear;
}

void SimRobot::reseed(std::uint64_t seed) {
  rng_.seed(seed);
  encoder_noise_.reset();
  for (size_t i = 0; i < motions_.size(); ++i) {
    motions_[i].reset(motion_seed(seed, i));
  }
  place_moving_bodies();
  if (!motions_.empty()) mj_forward(model_.get(), data_.get());
}

void SimRobot::place_moving_bodies() {
  for (size_t i = 0; i < motions_.size(); ++i) {
    const auto& p = motions_[i].position();
    for (int c = 0; c < 3; ++c) {
      data_->mocap_pos[3 * motion_mocap_[i] + c] = p[c];
      obstacles_[i].position_m[c] = p[c];
    }
  }
}

void SimRobot::step() {
  for (JointServo& servo : servos_) update_servo(servo);
  if (!motions_.empty()) {
    for (MovingBodyMotion& motion : motions_) motion.step(model_->opt.timestep);
    place_moving_bodies();
  }
  mj_step(model_.get(), data_.get());
}

void SimRobot::advance(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) {
    throw RobotError("advance: duration must be finite and >= 0");
  }
  const double dt = model_->opt.timestep;
  const long steps = std::lround(seconds / dt);
  if (std::abs(static_cast<double>(steps) * dt - seconds) > 1e-9) {
    throw RobotError("advance: " + std::to_string(seconds) +
                     " s is not a whole number of the model's physics steps (" +
                     std::to_string(dt) + " s)");
  }
  for (long i = 0; i < steps; ++i) step();
  if (config_.pacing == Pacing::kRealTime) {
    const auto due = wall_start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                       std::chrono::duration<double>(data_->time - sim_start_s_));
    std::this_thread::sleep_until(due);
  }
}

namespace {

void put_array(common::StateWriter& out, const mjtNum* values, int count) {
  out.put(std::vector<double>(values, values + count));
}

void get_array(common::StateReader& in, mjtNum* values, int count, const char* what) {
  const auto stored = in.get_vector<double>(static_cast<std::size_t>(count), what);
  std::copy(stored.begin(), stored.end(), values);
}

}  // namespace

bool SimRobot::save_state(common::StateWriter& out) const {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  out.tag("sim_robot");
  out.put(d->time);
  put_array(out, d->qpos, m->nq);
  put_array(out, d->qvel, m->nv);
  put_array(out, d->act, m->na);
  put_array(out, d->ctrl, m->nu);
  // The constraint solver starts from it: without it the next step's contact forces differ
  // in the last bits.
  put_array(out, d->qacc_warmstart, m->nv);
  put_array(out, d->qfrc_applied, m->nv);
  put_array(out, d->xfrc_applied, 6 * m->nbody);
  out.put<std::uint64_t>(servos_.size());
  for (const JointServo& servo : servos_) {
    out.put<int>(servo.mode == Mode::kVelocity ? 1 : 0);
    out.put(servo.command);
    out.put(servo.reference_rad);
    out.put(servo.reference_vel);
    out.put(servo.integral_nm);
  }
  // The standard library writes a generator's and a distribution's whole state as text,
  // the distribution's cached second deviate included.
  std::ostringstream generators;
  generators << rng_ << ' ' << encoder_noise_;
  out.put(generators.str());
  // Only with moving bodies, so the checkpoints of a world without any read as before.
  for (const MovingBodyMotion& motion : motions_) motion.save_state(out);
  return true;
}

void SimRobot::restore_state(common::StateReader& in) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  in.expect("sim_robot");
  d->time = in.get<double>();
  get_array(in, d->qpos, m->nq, "joint positions");
  get_array(in, d->qvel, m->nv, "joint velocities");
  get_array(in, d->act, m->na, "actuator activations");
  get_array(in, d->ctrl, m->nu, "controls");
  std::vector<double> warmstart = in.get_vector<double>(static_cast<std::size_t>(m->nv), "dofs");
  get_array(in, d->qfrc_applied, m->nv, "applied forces");
  get_array(in, d->xfrc_applied, 6 * m->nbody, "applied body forces");
  const auto servos = in.get<std::uint64_t>();
  if (servos != servos_.size()) throw common::StateError("checkpoint of another robot's servos");
  for (JointServo& servo : servos_) {
    servo.mode = in.get<int>() == 1 ? Mode::kVelocity : Mode::kPosition;
    servo.command = in.get<double>();
    servo.reference_rad = in.get<double>();
    servo.reference_vel = in.get<double>();
    servo.integral_nm = in.get<double>();
  }
  std::istringstream generators(in.get_string());
  generators >> rng_ >> encoder_noise_;
  if (!generators) throw common::StateError("checkpoint's encoder noise generator is unreadable");
  for (MovingBodyMotion& motion : motions_) motion.restore_state(in);
  place_moving_bodies();
  // Positions, contacts and the rest follow from the state; the solver's warm start is put
  // back after, as mj_forward leaves it to the next step.
  mj_forward(m, d);
  std::copy(warmstart.begin(), warmstart.end(), d->qacc_warmstart);
  wall_start_ = std::chrono::steady_clock::now();
  sim_start_s_ = d->time;
}

std::vector<Contact> SimRobot::contacts() const {
  std::vector<Contact> result;
  auto add = [&](int geom1, int geom2, double distance) {
    const char* body1 = mj_id2name(model_.get(), mjOBJ_BODY, model_->geom_bodyid[geom1]);
    const char* body2 = mj_id2name(model_.get(), mjOBJ_BODY, model_->geom_bodyid[geom2]);
    result.push_back({body1 ? body1 : "", body2 ? body2 : "", -distance});
  };
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& contact = data_->contact[i];
    // MuJoCo's box-box contacts still act in the physics, but their depths are not read.
    if (is_box_box(model_.get(), contact) || contact.dist > 0.0) continue;
    add(contact.geom1, contact.geom2, contact.dist);
  }
  for (const auto& [geom1, geom2] : box_pairs_) {
    const auto separation = box_separation(geom_box(model_.get(), data_.get(), geom1),
                                           geom_box(model_.get(), data_.get(), geom2), 1e-9);
    if (separation && separation->distance_m <= 0.0) add(geom1, geom2, separation->distance_m);
  }
  return result;
}

}  // namespace curious::robot
