// The collision fields on the iCub itself: an arm kept off the table when the torso leans
// over it, and one arm kept off the other when both reach across the chest.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "common/shipped.h"
#include "exploration/world.h"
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

// Issue 14: hands low over the table, then the torso leans past where they meet it, its
// attractor far beyond: the hands are pressed onto the table by the torso's pull. Each
// of these four cases timed out (20 s) before the fields were integrated implicitly, one
// per body pair and rising as a barrier. Now the torso comes to rest on the fields'
// equilibrium, blocked, with a hand near the table and not in it.
struct PressCase {
  std::vector<double> arms, torso;
};

class HandsPressedOntoTheTable : public ::testing::TestWithParam<PressCase> {};

TEST_P(HandsPressedOntoTheTable, TheTorsoComesToRestBlockedWithAHandOnTheTable) {
  Icub icub("table");
  icub.run("right_arm", GetParam().arms);
  icub.run("left_arm", GetParam().arms);
  const auto [press, depth] = icub.run("torso", GetParam().torso);
  EXPECT_EQ(press.end, ActionEnd::kBlocked) << "it rests on the table, short of its attractor";
  EXPECT_LT(press.duration_s, icub.controller->config().action_timeout_s - 1.0);
  EXPECT_LT(depth, 0.001) << "a body went into another by " << depth * 1000 << " mm";
  const auto& model = icub.controller->geometric_model();
  double hand_to_table = 1.0;
  for (const auto& contact : model.field_contacts()) {
    const std::string pair = model.body_name(contact.body1) + "|" + model.body_name(contact.body2);
    if (pair.find("hand") != std::string::npos && pair.find("table") != std::string::npos) {
      hand_to_table = std::min(hand_to_table, contact.distance_m);
    }
  }
  EXPECT_LT(hand_to_table, 0.02) << "a hand rests within 2 cm of the table top";
}

INSTANTIATE_TEST_SUITE_P(LeaningTorso, HandsPressedOntoTheTable,
                         ::testing::Values(PressCase{{-42.8, 40.2, 21.5, 37.8, 0, 0, 0},
                                                     {60, 0, 0}},
                                           PressCase{{-30, 30, 40, 80, 0, -40, 0}, {50, -20, 40}},
                                           PressCase{{-30, 30, 40, 80, 0, -40, 0}, {70, -30, 30}},
                                           PressCase{{-70, 20, 0, 20, 0, 0, 0}, {50, -20, 40}}));

// Check-safety's table seed 18, attractor 3958: with the left palm 6 mm from the table,
// under its front edge, MuJoCo's box-box collider listed no contact for the pair at all
// (the pose below), and at the tick before one 0.52 m deep 30 cm off the palm. The field
// let go for those ticks and the palm went 1.46 mm in. The pair's distance is now
// computed from the boxes (robot/box_contact.h).
TEST(IcubFields, ThePalmNearTheTablesEdgeIsSeenWhereMujocoListedNothing) {
  const experiments::WorldSpec world = testing_support::shipped("table").world;
  experiments::Rig rig = experiments::make_rig(world, 1);
  std::vector<std::string> names;
  for (const auto& joint : rig.robot->joints()) names.push_back(joint.name);
  GeometricModel model(experiments::world_model(world), names, 0.02, 0.05);
  const std::vector<double> q = {53.31405856772632,   -18.492100131091995, 6.9565212269747425,
                                 -81.483507055440597, 7.5342337710911433,  31.560994106826136,
                                 39.435191799317316,  2.8807535468761118,  -72.570781012178728,
                                 -15.786562340218705, -22.515034494649321, 4.9011845183208544,
                                 64.999400869231465,  26.034986719782374,  52.64807937652526,
                                 -70.78869642108657,  -13.220241804547531};
  ASSERT_EQ(names.size(), q.size());
  ASSERT_EQ(names[15], "l_wrist_pitch");
  model.set_positions(q);
  double palm_to_table = 1.0;
  for (const auto& contact : model.field_contacts()) {
    if (model.body_name(contact.body1) + "|" + model.body_name(contact.body2) == "l_hand|table" ||
        model.body_name(contact.body2) + "|" + model.body_name(contact.body1) == "l_hand|table") {
      palm_to_table = contact.distance_m;
    }
  }
  EXPECT_NEAR(palm_to_table, 0.006, 0.001) << "the palm is 5-7 mm from the table";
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
