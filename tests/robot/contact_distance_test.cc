// robot::contact_distance: the true gap of a listed contact, where MuJoCo 2.2.2's box-box
// collider reports half of it.
#include "robot/contact_distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "robot/mjcf.h"

namespace curious::robot {
namespace {

// A table top (a box, its top at z = 0) and one geom above it on a vertical slide.
struct Scene {
  explicit Scene(const std::string& geom) {
    const std::string xml =
        "<mujoco><worldbody>"
        "<geom name='table' type='box' size='0.4 0.6 0.02' pos='0 0 -0.02' margin='0.02' "
        "gap='0.02'/>"
        "<body name='probe' pos='0 0 0.5'><joint name='z' type='slide' axis='0 0 1'/>" +
        geom + "</body></worldbody></mujoco>";
    model = load_mjcf(MjcfSource{"scene.xml", xml});
    data = mj_makeData(model.get());
  }
  ~Scene() { mj_deleteData(data); }
  // Puts the probe's lowest point `gap_m` above the table top (it lies
  // `lowest_below_origin_m` below the body's origin) and lists the contacts.
  void place(double gap_m, double lowest_below_origin_m) {
    data->qpos[0] = gap_m + lowest_below_origin_m - 0.5;
    mj_kinematics(model.get(), data);
    mj_collision(model.get(), data);
  }
  MjModelPtr model;
  mjData* data = nullptr;
};

// How far the tilted box's lowest corner lies below the probe body's origin.
double lowest_corner_below_origin(const Scene& scene) {
  scene.data->qpos[0] = 0.0;
  mj_kinematics(scene.model.get(), scene.data);
  const mjtNum* rotation = scene.data->geom_xmat + 9;  // geom 1, the probe's
  const double size[3] = {0.0325, 0.0345, 0.011};
  double lowest = scene.data->geom_xpos[3 + 2];
  for (int i = 0; i < 3; ++i) lowest -= size[i] * std::abs(rotation[6 + i]);
  return 0.5 - lowest;
}

TEST(ContactDistance, ABoxCornerOverABoxIsTheTrueGapWhereMujocoHalvesIt) {
  Scene scene(
      "<geom type='box' size='0.0325 0.0345 0.011' euler='5 3 0' margin='0.02' "
      "gap='0.02'/>");
  // Palm-sized, tilted 5 and 3 degrees so that one corner meets the table first.
  const double below = lowest_corner_below_origin(scene);
  for (const double gap : {0.018, 0.009, 0.003, -0.003}) {
    scene.place(gap, below);
    ASSERT_GT(scene.data->ncon, 0) << "gap " << gap;
    double listed = 1.0, ours = 1.0;
    for (int i = 0; i < scene.data->ncon; ++i) {
      listed = std::min(listed, scene.data->contact[i].dist);
      ours =
          std::min(ours, contact_distance(scene.model.get(), scene.data, scene.data->contact[i]));
    }
    EXPECT_NEAR(ours, gap, 1e-6);
    // The reason for the function: MuJoCo's own figure is half (if a later MuJoCo fixes
    // this, the correction is a no-op and this line says so).
    EXPECT_NEAR(listed, gap / 2, 1e-4) << "MuJoCo's box-box distance at gap " << gap;
  }
}

TEST(ContactDistance, DoesNotDependOnWhichBoxIsListedFirst) {
  Scene scene(
      "<geom type='box' size='0.0325 0.0345 0.011' euler='5 3 0' margin='0.02' "
      "gap='0.02'/>");
  scene.place(0.007, lowest_corner_below_origin(scene));
  ASSERT_GT(scene.data->ncon, 0);
  for (int i = 0; i < scene.data->ncon; ++i) {
    mjContact swapped = scene.data->contact[i];
    std::swap(swapped.geom1, swapped.geom2);
    for (int k = 0; k < 3; ++k) swapped.frame[k] = -swapped.frame[k];  // still from geom1
    EXPECT_NEAR(contact_distance(scene.model.get(), scene.data, swapped), 0.007, 1e-6);
  }
}

TEST(ContactDistance, OtherPairsKeepMujocosDistance) {
  Scene scene("<geom type='capsule' size='0.02 0.05' euler='0 90 0' margin='0.02' gap='0.02'/>");
  scene.place(0.012, 0.02);
  ASSERT_GT(scene.data->ncon, 0);
  for (int i = 0; i < scene.data->ncon; ++i) {
    const mjContact& contact = scene.data->contact[i];
    EXPECT_EQ(contact_distance(scene.model.get(), scene.data, contact), contact.dist);
    EXPECT_NEAR(contact.dist, 0.012, 1e-6);
  }
}

}  // namespace
}  // namespace curious::robot
