// The collision fields on the iCub itself: an arm kept off the table when the torso leans
// over it, and one arm kept off the other when both reach across the chest.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "common/shipped.h"
#include "reactive/controller.h"
#include "robot/sim_robot.h"

namespace curious::reactive {
namespace {

// The iCub of the shipped experiments, at the zero pose.
struct Icub {
  explicit Icub(const std::string& experiment) {
    experiments::WorldSpec world = testing_support::shipped(experiment).world;
    world.initial_positions_deg.clear();
    rig = experiments::make_rig(world, 1);
    robot = rig.robot.get();
    controller = rig.controller.get();
  }
  // Runs the action to its end, returning it and the deepest contact on the way: the
  // bodies themselves touching, which the fields should prevent altogether.
  std::pair<ActionOutcome, double> run(const std::string& part, std::vector<double> q) {
    controller->start_action(controller->part_index(part), q);
    double deepest = -1.0;  // no contact at all
    while (true) {
      const auto ended = controller->tick();
      for (const auto& contact : robot->contacts()) deepest = std::max(deepest, contact.depth_m);
      for (const auto& outcome : ended) {
        if (outcome.part == controller->part_index(part)) return {outcome, deepest};
      }
    }
  }
  experiments::Rig rig;
  robot::SimRobot* robot = nullptr;
  ReactiveController* controller = nullptr;
};

bool names_pair(const std::set<std::string>& fields, const std::string& a, const std::string& b) {
  return std::any_of(fields.begin(), fields.end(), [&](const std::string& pair) {
    return pair.find(a) != std::string::npos && pair.find(b) != std::string::npos;
  });
}

TEST(IcubFields, LeaningOverTheTableKeepsTheHandOffIt) {
  Icub icub("table");
  // A low arm pose that clears the table upright and goes into it at 47.5 degrees of lean.
  const auto [arm, arm_depth] = icub.run("right_arm", {-42.8, 40.2, 21.5, 37.8, 0, 0, 0});
  EXPECT_LT(arm_depth, 0.0) << "no contact";
  const auto [lean, depth] = icub.run("torso", {47.5, 0, 0});
  EXPECT_LT(depth, 0.0) << "the hand never touched the table";
  EXPECT_TRUE(names_pair(lean.fields, "r_", "table"));
}

TEST(IcubFields, OneArmIsKeptOffTheOther) {
  Icub icub("single-arm");
  // Both arms raised forward and turned in: without the fields the forearms intersect.
  const std::vector<double> across = {-40, 20, 60, 60, 0, 0, 0};
  icub.run("left_arm", across);
  const auto [outcome, depth] = icub.run("right_arm", across);
  EXPECT_LT(depth, 0.0) << "the arms never touched";
  EXPECT_TRUE(names_pair(outcome.fields, "r_", "l_"));
  std::vector<double> q(icub.robot->joints().size());
  icub.robot->true_positions(q);
  const int yaw = icub.robot->joint_index("r_shoulder_yaw");
  const int elbow = icub.robot->joint_index("r_elbow");
  const int roll = icub.robot->joint_index("r_shoulder_roll");
  const double miss = std::abs(q[yaw] - 60) + std::abs(q[elbow] - 60) + std::abs(q[roll] - 20);
  EXPECT_GT(miss, 3.0) << "the right arm was deflected short of its attractor";
}

}  // namespace
}  // namespace curious::reactive
