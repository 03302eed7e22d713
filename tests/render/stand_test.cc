// The pedestal and the legs a picture adds (stand.h), derived from geometry: which roots
// get a pedestal and which boxes get legs, the floor under both, and nothing added to the
// model; and the hands' heights above the table (hand_heights.h) in known poses.
#include "render/stand.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "render/hand_heights.h"
#include "render/pose_window.h"
#include "render/renderer.h"
#include "robot/mjcf.h"

namespace curious::render {
namespace {
namespace fs = std::filesystem;

// A legless robot (a trunk on a hinge, an arm out sideways with a hand at its end) and,
// fixed to the world: a floating table top, a board over another, a wall, and a slab
// lying at the lowest level.
const char* kWorld = R"(<mujoco>
  <worldbody>
    <body name="trunk" pos="0 0 0">
      <joint name="j0" type="hinge" axis="0 0 1"/>
      <geom name="trunk_geom" type="box" size="0.05 0.05 0.05" pos="0 0 0.05"/>
      <body name="arm" pos="0 0.3 0">
        <joint name="j1" type="hinge" axis="1 0 0"/>
        <geom name="arm_geom" type="capsule" fromto="0 0 0 0 0.3 0" size="0.02"/>
        <body name="hand" pos="0 0.4 0">
          <joint name="j2" type="hinge" axis="1 0 0"/>
          <geom name="hand_geom" type="box" size="0.02 0.02 0.02"/>
        </body>
      </body>
    </body>
    <body name="furniture" pos="0 0 0">
      <geom name="table_top" type="box" pos="-0.5 0 -0.32" size="0.3 0.3 0.02"/>
      <geom name="lower_board" type="box" pos="1 1 -0.1" size="0.1 0.1 0.01"/>
      <geom name="upper_board" type="box" pos="1 1 0.1" size="0.1 0.1 0.01"/>
      <geom name="wall" type="box" pos="1 -1 0" size="0.01 0.2 0.2"/>
      <geom name="slab" type="box" pos="2 0 -0.99" size="0.1 0.1 0.01"/>
    </body>
  </worldbody>
</mujoco>)";

// The same robot with a leg under its trunk: it stands on it, no pedestal.
const char* kLegged = R"(<mujoco>
  <worldbody>
    <body name="trunk" pos="0 0 0">
      <joint name="j0" type="hinge" axis="0 0 1"/>
      <geom type="box" size="0.05 0.05 0.05" pos="0 0 0.05"/>
      <body name="leg" pos="0 0 -0.1">
        <joint name="j3" type="hinge" axis="1 0 0"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.5" size="0.03"/>
      </body>
    </body>
  </worldbody>
</mujoco>)";

class StandTest : public testing::Test {
 protected:
  std::string write(const std::string& name, const char* text) {
    const fs::path path = fs::path(testing::TempDir()) / name;
    std::ofstream(path) << text;
    return path.string();
  }
  void load(const char* text) {
    model_ = robot::load_mjcf(write("stand_test.xml", text));
    data_ = mj_makeData(model_.get());
    mj_kinematics(model_.get(), data_);
  }
  void TearDown() override {
    if (data_ != nullptr) mj_deleteData(data_);
  }
  int geom(const char* name) const { return mj_name2id(model_.get(), mjOBJ_GEOM, name); }

  robot::MjModelPtr model_;
  mjData* data_ = nullptr;
};

TEST_F(StandTest, TablesThatFloatGetLegsAndTheRobotAPedestal) {
  load(kWorld);
  const int bodies = model_->nbody, geoms = model_->ngeom;
  const Stand stand = derive_stand(model_.get(), data_, -1.0);
  // The pedestal lies under the trunk's box (bottom at 0), as deep as the robot is tall
  // at rest (the trunk's top at 0.1 to the arm's bottom at -0.02): the floor at -1.0 (the
  // lowest thing) is lower still.
  ASSERT_EQ(stand.pedestal_bodies.size(), 1u);
  EXPECT_EQ(stand.pedestal_bodies[0], mj_name2id(model_.get(), mjOBJ_BODY, "trunk"));
  EXPECT_DOUBLE_EQ(stand.floor_z_m, -1.0);
  // Legs under the table top and the lower board; not under the board over another, the
  // wall, or the slab on the floor.
  EXPECT_EQ(stand.legged_geoms, (std::vector<int>{geom("table_top"), geom("lower_board")}));
  ASSERT_EQ(stand.pieces.size(), 1u + 4u * 2u);
  const StandPiece& pedestal = stand.pieces[0];
  EXPECT_EQ(pedestal.shape, StandPiece::Shape::kCylinder);
  EXPECT_NEAR(pedestal.center_m[2] + pedestal.half_m[2], 0.0, 1e-9);   // under the trunk
  EXPECT_NEAR(pedestal.center_m[2] - pedestal.half_m[2], -1.0, 1e-9);  // on the floor
  EXPECT_NEAR(pedestal.half_m[0], 0.05, 1e-9);                         // as wide as the trunk
  for (std::size_t i = 1; i < 5; ++i) {  // the table's legs: from its bottom to the floor
    const StandPiece& leg = stand.pieces[i];
    EXPECT_EQ(leg.shape, StandPiece::Shape::kBox);
    EXPECT_NEAR(leg.center_m[2] + leg.half_m[2], -0.34, 1e-9);
    EXPECT_NEAR(leg.center_m[2] - leg.half_m[2], -1.0, 1e-9);
    EXPECT_NEAR(std::abs(leg.center_m[0] + 0.5) + leg.half_m[0], 0.3, 1e-9);  // at a corner
  }
  // Nothing was added to the model.
  EXPECT_EQ(model_->nbody, bodies);
  EXPECT_EQ(model_->ngeom, geoms);
}

TEST_F(StandTest, WithoutALowerThingThePedestalSetsTheFloor) {
  load(kWorld);
  // The lowest thing at -0.34 (the table's bottom): the floor is the robot's height
  // (0.12 m) under the pedestal's top (0), higher; it stays at -0.34 and the table, whose
  // bottom is there, gets no legs.
  const Stand stand = derive_stand(model_.get(), data_, -0.34);
  EXPECT_DOUBLE_EQ(stand.floor_z_m, -0.34);
  EXPECT_EQ(stand.legged_geoms, (std::vector<int>{geom("lower_board")}));
  // With the lowest thing above the robot's height, the pedestal sets the floor.
  const Stand high = derive_stand(model_.get(), data_, 0.0);
  EXPECT_NEAR(high.floor_z_m, -0.12, 1e-9);
}

TEST_F(StandTest, ARobotWithLegsGetsNoPedestal) {
  load(kLegged);
  const Stand stand = derive_stand(model_.get(), data_, -0.7);
  EXPECT_TRUE(stand.pedestal_bodies.empty());
  EXPECT_TRUE(stand.pieces.empty());
  EXPECT_DOUBLE_EQ(stand.floor_z_m, -0.7);
}

TEST_F(StandTest, TheStandIsDrawnAndChangesThePicture) {
  const std::string path = write("stand_render.xml", kWorld);
  Renderer renderer(robot::MjcfSource{path, ""}, 80, 60, 1);
  const JointPose rest = {};
  const Bounds bounds = renderer.workspace({rest});
  renderer.set_style({.floor = true}, bounds);
  EXPECT_TRUE(renderer.stand().pieces.empty());
  const Camera camera = renderer.fit(bounds, -40, -22);
  const Image plain = renderer.render_without_robot(camera);
  const Bounds framed = renderer.set_style({.floor = true, .stand = true}, bounds);
  EXPECT_EQ(renderer.stand().pieces.size(), 1u + 4u * 2u);
  EXPECT_LT(framed.lower[2], bounds.lower[2] + 1e-12);  // the floor under the stand
  const Image stood = renderer.render_without_robot(camera);
  EXPECT_NE(plain.rgb, stood.rgb);
}

TEST(HandHeights, KnownPosesGiveKnownHeights) {
  const fs::path path = fs::path(testing::TempDir()) / "hand_heights.xml";
  std::ofstream(path) << kWorld;
  Trajectory t;
  t.joint_names = {"j0", "j1", "j2"};
  // j1 about x turns the arm (along +y) down: its hand, 0.4 m along it, at height
  // 0.4 sin(j1).
  t.robot_s = {0.0, 10.0, 20.0};
  t.q_deg = {{0, 0, 0}, {0, -30, 0}, {0, -90, 0}};
  const SelectedPoses poses = select_poses(t, {.every_s = 10.0});
  const HandHeights heights = measure_hand_heights(robot::MjcfSource{path.string(), ""}, t, poses,
                                                   {{"trunk", {"j0"}}, {"arm", {"j1", "j2"}}});
  // The trunk's end body has the arm below it: no hand. The table is the largest top.
  ASSERT_EQ(heights.parts, (std::vector<std::string>{"arm"}));
  EXPECT_EQ(heights.hand_bodies, (std::vector<std::string>{"hand"}));
  EXPECT_EQ(heights.table_geom, "table_top");
  EXPECT_DOUBLE_EQ(heights.table_top_z_m, -0.30);
  ASSERT_EQ(heights.height_m.size(), 3u);
  // Level: the hand's box bottom at -0.02, 0.28 above the top. At -30 degrees about x the
  // hand's centre is 0.4 sin 30 = 0.2 lower, its box tilted: its lowest point a further
  // 0.02 (cos 30 + sin 30) down. Straight down: 0.4 + 0.02 below, pressed 0.12 into it.
  EXPECT_NEAR(heights.height_m[0][0], 0.28, 1e-9);
  EXPECT_NEAR(heights.height_m[1][0], 0.30 - 0.2 - 0.02 * (std::cos(mjPI / 6) + 0.5), 1e-9);
  EXPECT_NEAR(heights.height_m[2][0], -0.12, 1e-9);
  EXPECT_EQ(heights.robot_s, (std::vector<double>{0.0, 10.0, 20.0}));
  // As JSON, by part.
  const nlohmann::json json = to_json(heights, poses);
  EXPECT_NEAR(json["poses"][2]["height_m"]["arm"].get<double>(), -0.12, 1e-9);
  EXPECT_EQ(json["every_s"].get<double>(), 10.0);
}

TEST(HandHeights, AWorldWithoutATableOrAPartWithoutAHandIsAOneLineError) {
  const fs::path path = fs::path(testing::TempDir()) / "no_table.xml";
  std::ofstream(path) << kLegged;
  Trajectory t;
  t.joint_names = {"j0", "j3"};
  t.robot_s = {0.0};
  t.q_deg = {{0, 0}};
  SelectedPoses poses;
  poses.rows = {0};
  EXPECT_THROW(
      measure_hand_heights(robot::MjcfSource{path.string(), ""}, t, poses, {{"leg", {"j3"}}}),
      std::runtime_error);
  const fs::path world = fs::path(testing::TempDir()) / "table_world.xml";
  std::ofstream(world) << kWorld;
  Trajectory w;
  w.joint_names = {"j0", "j1", "j2"};
  w.robot_s = {0.0};
  w.q_deg = {{0, 0, 0}};
  try {
    measure_hand_heights(robot::MjcfSource{world.string(), ""}, w, poses, {{"trunk", {"j0"}}});
    ADD_FAILURE() << "no hand, no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "no body part of the run ends in a body with nothing below it");
  }
  EXPECT_THROW(
      measure_hand_heights(robot::MjcfSource{world.string(), ""}, w, poses, {{"arm", {"nope"}}}),
      std::runtime_error);
}

}  // namespace
}  // namespace curious::render
