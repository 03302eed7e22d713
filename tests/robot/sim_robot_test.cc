// The simulated hardware, on a small two-joint arm: commands, limits, input checks,
// reproducibility and the cable's start-dependent endpoints.
#include "robot/sim_robot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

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
