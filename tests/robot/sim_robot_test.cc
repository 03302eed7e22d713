// The simulated hardware, on a small two-joint arm: commands, limits, input checks,
// reproducibility and the cable's start-dependent endpoints.
#include "robot/sim_robot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "common/state_buffer.h"

namespace curious::robot {
namespace {

const std::string kDataDir = std::string(CURIOUS_SOURCE_DIR) + "/tests/robot/data/";

SimRobotConfig two_link_config(std::uint64_t seed = 7) {
  SimRobotConfig config;
  config.model_path = kDataDir + "two_link_arm.xml";
  config.seed = seed;
  config.cable_joints = {"shoulder"};
  // The iCub's shoulder and elbow gains, which these tests were written with.
  config.joint_gains = {{"shoulder", {250.0, 5.0, 500.0}}, {"elbow", {120.0, 2.0, 250.0}}};
  return config;
}

std::vector<double> encoders(SimRobot& robot) {
  std::vector<double> q(robot.joints().size());
  robot.read_encoders(q);
  return q;
}

std::vector<double> truth(const SimRobot& robot) {
  std::vector<double> q(robot.joints().size());
  robot.true_positions(q);
  return q;
}

TEST(SimRobot, ReportsJointsWithRangesInDegrees) {
  SimRobot robot(two_link_config());
  ASSERT_EQ(robot.joints().size(), 2u);
  EXPECT_EQ(robot.joints()[0].name, "shoulder");
  EXPECT_NEAR(robot.joints()[0].lower_deg, -90.0, 1e-9);
  EXPECT_NEAR(robot.joints()[1].upper_deg, 120.0, 1e-9);
  EXPECT_EQ(robot.joint_index("elbow"), 1);
}

TEST(SimRobot, UnknownJointNameIsRefusedWithItsName) {
  SimRobot robot(two_link_config());
  try {
    robot.joint_index("knee");
    FAIL() << "expected RobotError";
  } catch (const RobotError& e) {
    EXPECT_NE(std::string(e.what()).find("knee"), std::string::npos);
  }
}

TEST(SimRobot, MissingMalformedAndMotorlessModelsAreRefused) {
  SimRobotConfig config = two_link_config();
  config.model_path = kDataDir + "does_not_exist.xml";
  EXPECT_THROW(SimRobot{config}, RobotError);
  config.model_path = kDataDir + "malformed.xml";
  EXPECT_THROW(SimRobot{config}, RobotError);
  config.model_path = kDataDir + "no_motor.xml";
  try {
    SimRobot robot(config);
    FAIL() << "expected RobotError";
  } catch (const RobotError& e) {
    EXPECT_NE(std::string(e.what()).find("lonely"), std::string::npos) << e.what();
  }
}

TEST(SimRobot, PositionCommandIsReachedAndHeld) {
  SimRobotConfig config = two_link_config();
  config.encoder_noise_deg = 0.0;
  SimRobot robot(config);
  EXPECT_EQ(robot.command_position(0, 30.0), CommandStatus::kApplied);
  EXPECT_EQ(robot.command_position(1, -45.0), CommandStatus::kApplied);
  robot.advance(3.0);
  auto q = truth(robot);
  // The cable's slack lets the shoulder stop within its backlash band; the elbow is direct.
  EXPECT_NEAR(q[0], 30.0, 1.0);
  EXPECT_NEAR(q[1], -45.0, 1.0);
  robot.advance(2.0);
  auto later = truth(robot);
  // The cable joint may settle within its slack band (0.4 degree) while the integral
  // takes up gravity; the direct joint holds still.
  EXPECT_NEAR(later[0], q[0], 0.4) << "the joint should hold";
  EXPECT_NEAR(later[1], q[1], 0.05);
}

TEST(SimRobot, VelocityCommandMovesAtThatSpeed) {
  SimRobotConfig config = two_link_config();
  config.encoder_noise_deg = 0.0;
  SimRobot robot(config);
  robot.advance(1.0);
  const double start = truth(robot)[1];
  EXPECT_EQ(robot.command_velocity(1, 20.0), CommandStatus::kApplied);
  robot.advance(1.0);
  robot.command_velocity(1, 0.0);
  robot.advance(0.5);
  EXPECT_NEAR(truth(robot)[1] - start, 20.0, 1.5);
}

TEST(SimRobot, OutOfRangeCommandsAreClampedAndSaySo) {
  SimRobotConfig config = two_link_config();
  config.encoder_noise_deg = 0.0;
  SimRobot robot(config);
  EXPECT_EQ(robot.command_position(1, 500.0), CommandStatus::kClamped);
  EXPECT_EQ(robot.command_velocity(0, 1e6), CommandStatus::kClamped);
  robot.command_velocity(0, 0.0);
  robot.advance(4.0);
  EXPECT_LE(truth(robot)[1], 120.0 + 0.5);
}

TEST(SimRobot, NonFiniteCommandsAreRefusedAndNothingMoves) {
  SimRobotConfig config = two_link_config();
  config.encoder_noise_deg = 0.0;
  SimRobot robot(config);
  robot.advance(1.0);
  const auto before = truth(robot);
  EXPECT_THROW(robot.command_velocity(0, std::nan("")), RobotError);
  EXPECT_THROW(robot.command_position(1, INFINITY), RobotError);
  EXPECT_THROW(robot.command_position(5, 0.0), RobotError);
  EXPECT_THROW(robot.advance(-1.0), RobotError);
  robot.advance(1.0);
  const auto after = truth(robot);
  EXPECT_NEAR(after[0], before[0], 0.4);  // within the cable's slack band
  EXPECT_NEAR(after[1], before[1], 0.05);
}

TEST(SimRobot, EncoderNoiseHasTheConfiguredSpread) {
  SimRobotConfig config = two_link_config();
  config.encoder_noise_deg = 0.5;
  SimRobot robot(config);
  const double true_q = truth(robot)[1];
  double sum = 0.0, sum_sq = 0.0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double e = encoders(robot)[1] - true_q;
    sum += e;
    sum_sq += e * e;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 0.05);
  EXPECT_NEAR(std::sqrt(sum_sq / n - mean * mean), 0.5, 0.05);
}

TEST(SimRobot, SameSeedSameRunDifferentSeedDifferentReadings) {
  auto run = [](std::uint64_t seed) {
    SimRobot robot(two_link_config(seed));
    robot.command_velocity(0, 15.0);
    robot.advance(0.7);
    return encoders(robot);
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

TEST(SimRobot, CableEndpointDependsOnWhereTheMotionStarted) {
  // Approaching the same target from below and from above leaves the cable-driven joint
  // on either side of it: the slack and the joint's friction make the robot imperfect.
  auto settle_from = [](double start) {
    SimRobotConfig config = two_link_config();
    config.encoder_noise_deg = 0.0;
    config.initial_positions_deg = {{"shoulder", start}};
    SimRobot robot(config);
    robot.command_position(0, 0.0);
    robot.advance(4.0);
    return truth(robot)[0];
  };
  const double from_below = settle_from(-20.0);
  const double from_above = settle_from(20.0);
  EXPECT_GT(std::abs(from_above - from_below), 0.05);
  EXPECT_LT(std::abs(from_above - from_below), 1.0);
}

TEST(SimRobot, ReportsContactWithTheWall) {
  SimRobotConfig config = two_link_config();
  SimRobot robot(config);
  robot.advance(0.5);
  EXPECT_TRUE(robot.contacts().empty());
  robot.command_position(1, -110.0);
  robot.advance(3.0);
  const auto contacts = robot.contacts();
  ASSERT_FALSE(contacts.empty());
  bool wall = false;
  for (const auto& c : contacts) {
    wall = wall || (c.body1 == "wall" && c.body2 == "lower") ||
           (c.body1 == "lower" && c.body2 == "wall");
    EXPECT_GE(c.depth_m, 0.0);
    EXPECT_LT(c.depth_m, 0.02);
  }
  EXPECT_TRUE(wall);
}

}  // namespace
}  // namespace curious::robot

namespace curious::robot {
namespace {

TEST(SimRobot, ActuatorGearScalesTheTorqueLimit) {
  // The pendulum needs 2.45 N m to hold; its motor gives gear 10 times a control of at
  // most 1. Counted without the gear, the torque limit would be 1 N m and it would sag
  // to hang down; with the gear it holds within a degree of its reference.
  SimRobotConfig config;
  config.model_path = kDataDir + "geared_pendulum.xml";
  config.encoder_noise_deg = 0.0;
  config.joint_gains = {{"hinge", {200.0, 4.0, 200.0}}};
  SimRobot robot(config);
  robot.command_position(0, 0.0);
  robot.advance(3.0);
  EXPECT_NEAR(truth(robot)[0], 0.0, 1.0);
  // A joint driven by a position servo instead of a torque motor is refused.
  SimRobotConfig servo;
  servo.model_path = kDataDir + "position_servo.xml";
  try {
    SimRobot refused(servo);
    ADD_FAILURE() << "a position actuator was accepted";
  } catch (const RobotError& e) {
    EXPECT_NE(std::string(e.what()).find("not a <motor>"), std::string::npos) << e.what();
  }
  // A joint named in the gains that the model does not have is a mistake of the config.
  config.joint_gains = {{"knee", {}}};
  EXPECT_THROW(SimRobot{config}, RobotError);
}

}  // namespace
}  // namespace curious::robot

namespace curious::robot {
namespace {

TEST(SimRobot, ARestoredCheckpointContinuesBitForBit) {
  // Moving, with the cable's slack, the integrals and the noise generator all in play.
  SimRobot original(two_link_config(3));
  original.command_velocity(0, 40.0);
  original.command_position(1, 60.0);
  original.advance(0.4);
  common::StateWriter checkpoint;
  ASSERT_TRUE(original.save_state(checkpoint));
  original.advance(0.6);
  const std::vector<double> expected_truth = truth(original);
  const std::vector<double> expected_encoders = encoders(original);

  SimRobot restored(two_link_config(3));  // the same seed, at rest: all of it overwritten
  common::StateReader in(checkpoint.data());
  restored.restore_state(in);
  EXPECT_TRUE(in.at_end());
  restored.advance(0.6);
  EXPECT_EQ(truth(restored), expected_truth);
  EXPECT_EQ(encoders(restored), expected_encoders);
  EXPECT_EQ(restored.time_s(), original.time_s());

  // A checkpoint cut short, or of another robot, is refused.
  const std::string cut = checkpoint.data().substr(0, checkpoint.data().size() / 2);
  common::StateReader short_in(cut);
  EXPECT_THROW(restored.restore_state(short_in), common::StateError);
  SimRobotConfig pendulum;
  pendulum.model_path = kDataDir + "geared_pendulum.xml";
  SimRobot other(pendulum);
  common::StateReader other_in(checkpoint.data());
  EXPECT_THROW(other.restore_state(other_in), common::StateError);
}

}  // namespace
}  // namespace curious::robot

namespace curious::robot {
namespace {

MovingBodySpec box_motion() { return {"box", {{0.45, 0.6, 1.0}, {0.45, 0.075, 1.0}}, 1.0, 0.5}; }

TEST(MovingBody, WaitsTravelsAtItsSpeedAndWaitsAgain) {
  MovingBodyMotion motion(box_motion(), 9);
  EXPECT_EQ(motion.position(), (std::array<double, 3>{0.45, 0.6, 1.0}));
  const double dt = 0.002;
  int waited = 0;
  while (!motion.travelling()) {
    motion.step(dt);
    ++waited;
    ASSERT_LT(waited, 1000000);
  }
  EXPECT_EQ(motion.target(), 1);
  // Travelling: 0.5 m/s, so 1 mm per step, straight toward the other place.
  const double y = motion.position()[1];
  motion.step(dt);
  EXPECT_NEAR(y - motion.position()[1], 0.001, 1e-12);
  EXPECT_DOUBLE_EQ(motion.position()[0], 0.45);
  int travel = 1;
  while (motion.travelling()) {
    motion.step(dt);
    ++travel;
  }
  EXPECT_NEAR(travel, 0.525 / 0.001, 2.0);
  EXPECT_EQ(motion.position(), (std::array<double, 3>{0.45, 0.075, 1.0}));
  EXPECT_EQ(motion.target(), 1);
}

TEST(MovingBody, WaitsAreExponentialWithTheirMean) {
  // Many waits at 1 kHz steps: their mean is the spec's (standard error 1/sqrt(n) of it).
  MovingBodySpec spec = box_motion();
  spec.speed_m_s = 1000.0;  // arrives in one step
  MovingBodyMotion motion(spec, 4);
  const double dt = 0.001;
  int waits = 0, steps = 0, long_waits = 0, steps_this_wait = 0;
  int target = motion.target();
  while (waits < 2000) {
    motion.step(dt);
    ++steps_this_wait;
    if (motion.target() != target) {  // a wait ended and it went to the other place
      target = motion.target();
      ++waits;
      steps += steps_this_wait;
      long_waits += steps_this_wait * dt > 2.0 ? 1 : 0;  // P = e^-2 = 0.135
      steps_this_wait = 0;
    }
  }
  EXPECT_NEAR(steps * dt / waits, 1.0, 0.08);
  EXPECT_NEAR(long_waits / 2000.0, std::exp(-2.0), 0.03);
}

TEST(MovingBody, ACheckpointContinuesItAndBadSpecsAreRefused) {
  MovingBodyMotion original(box_motion(), 5);
  for (int i = 0; i < 1500; ++i) original.step(0.002);
  common::StateWriter out;
  original.save_state(out);
  MovingBodyMotion restored(box_motion(), 99);  // another seed: all of it overwritten
  common::StateReader in(out.data());
  restored.restore_state(in);
  for (int i = 0; i < 5000; ++i) {
    ASSERT_EQ(original.step(0.002), restored.step(0.002)) << "step " << i;
  }
  MovingBodySpec other = box_motion();
  other.body = "crate";
  MovingBodyMotion wrong(other, 5);
  common::StateReader again(out.data());
  EXPECT_THROW(wrong.restore_state(again), common::StateError);

  auto refused = [](MovingBodySpec spec) {
    try {
      check_moving_body(spec);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  MovingBodySpec one_place = box_motion();
  one_place.places_m.pop_back();
  EXPECT_EQ(refused(one_place), "moving body 'box' needs at least two places");
  MovingBodySpec same = box_motion();
  same.places_m[1] = same.places_m[0];
  EXPECT_EQ(refused(same), "moving body 'box': places 0 and 1 are the same");
  MovingBodySpec still = box_motion();
  still.speed_m_s = 0.0;
  EXPECT_EQ(refused(still), "moving body 'box': speed_m_s must be finite and > 0");
  MovingBodySpec never = box_motion();
  never.mean_dwell_s = std::nan("");
  EXPECT_EQ(refused(never), "moving body 'box': mean_dwell_s must be finite and > 0");
}

SimRobotConfig box_config(std::uint64_t seed = 7) {
  SimRobotConfig config = two_link_config(seed);
  config.model_path = kDataDir + "two_link_arm_box.xml";
  config.moving_bodies = {box_motion()};
  return config;
}

TEST(SimRobot, MovesItsMovingBodiesReportsThemAndCheckpointsThem) {
  SimRobot robot(box_config());
  ASSERT_EQ(robot.moving_obstacles().size(), 1u);
  EXPECT_EQ(robot.moving_obstacles()[0].body, "box");
  EXPECT_DOUBLE_EQ(robot.moving_obstacles()[0].position_m[1], 0.6);
  const int mocap = robot.model()->body_mocapid[mj_name2id(robot.model(), mjOBJ_BODY, "box")];
  double lowest = 1.0;
  for (int i = 0; i < 5000; ++i) {  // 10 s: it waits 1 s on average, travels 1.05 s
    robot.advance(0.002);
    lowest = std::min(lowest, robot.moving_obstacles()[0].position_m[1]);
    ASSERT_DOUBLE_EQ(robot.data()->mocap_pos[3 * mocap + 1],
                     robot.moving_obstacles()[0].position_m[1]);
  }
  EXPECT_DOUBLE_EQ(lowest, 0.075) << "it reached its second place";

  common::StateWriter checkpoint;
  ASSERT_TRUE(robot.save_state(checkpoint));
  SimRobot restored(box_config());
  common::StateReader in(checkpoint.data());
  restored.restore_state(in);
  EXPECT_TRUE(in.at_end());
  for (int i = 0; i < 3000; ++i) {
    robot.advance(0.002);
    restored.advance(0.002);
    ASSERT_EQ(robot.moving_obstacles()[0].position_m[1],
              restored.moving_obstacles()[0].position_m[1]);
  }
  EXPECT_EQ(truth(restored), truth(robot));
  // The box moves on a stream of its own: the encoders' noise is the box-free robot's,
  // reading after reading, while the box is still far from the arm.
  SimRobot plain(two_link_config());
  SimRobot boxed(box_config());
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(encoders(plain), encoders(boxed)) << "reading " << i;
    plain.advance(0.002);
    boxed.advance(0.002);
  }
}

TEST(SimRobot, AReseededMomentReplaysWithTheSameChanceForTheSameSeed) {
  SimRobot robot(box_config());
  robot.advance(0.5);
  common::StateWriter moment;
  ASSERT_TRUE(robot.save_state(moment));
  auto replay = [&](std::uint64_t seed) {
    SimRobot copy(box_config());
    common::StateReader in(moment.data());
    copy.restore_state(in);
    copy.reseed(seed);
    std::vector<double> track;
    for (int i = 0; i < 2000; ++i) {
      copy.advance(0.002);
      track.push_back(copy.moving_obstacles()[0].position_m[1]);
      track.push_back(encoders(copy)[0]);
    }
    return track;
  };
  EXPECT_EQ(replay(11), replay(11));
  // Other seeds, other chance: the box's places and waits, the noise.
  int differ = 0;
  for (std::uint64_t seed = 12; seed < 17; ++seed) differ += replay(seed) != replay(11) ? 1 : 0;
  EXPECT_EQ(differ, 5);
}

TEST(SimRobot, AMovingBodyMustBeAMocapBodyOfTheModel) {
  SimRobotConfig config = box_config();
  config.moving_bodies[0].body = "crate";
  try {
    SimRobot robot(config);
    ADD_FAILURE() << "an unknown body was accepted";
  } catch (const RobotError& e) {
    EXPECT_NE(std::string(e.what()).find("has no body 'crate'"), std::string::npos) << e.what();
  }
  config.moving_bodies[0].body = "wall";
  try {
    SimRobot robot(config);
    ADD_FAILURE() << "a body that is not a mocap body was accepted";
  } catch (const RobotError& e) {
    EXPECT_NE(std::string(e.what()).find("must be a mocap body"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace curious::robot
