// robot/box_contact.h: box-box separations computed here, and the faults of MuJoCo 2.2.2's
// box-box collider that are the reason for them.
#include "robot/box_contact.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <utility>

#include "robot/mjcf.h"

namespace curious::robot {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A rotation about z by `yaw`, then y by `pitch`, then x by `roll` (radians), row-major.
std::array<double, 9> rotation(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch), sp = std::sin(pitch),
               cy = std::cos(yaw), sy = std::sin(yaw);
  return {cy * cp,
          cy * sp * sr - sy * cr,
          cy * sp * cr + sy * sr,
          sy * cp,
          sy * sp * sr + cy * cr,
          sy * sp * cr - cy * sr,
          -sp,
          cp * sr,
          cp * cr};
}

Box box(std::array<double, 3> centre, std::array<double, 3> half_size,
        std::array<double, 9> r = rotation(0, 0, 0)) {
  return {centre, r, half_size};
}

// The table top of the shipped scene, its top face at z = 0.
const Box kTable = box({0, 0, -0.02}, {0.4, 0.6, 0.02});

// Brute force: the least distance from points sampled densely on a's surface to box b.
double sampled_distance(const Box& a, const Box& b) {
  double best = 1e9;
  constexpr int kSteps = 40;
  for (int face = 0; face < 6; ++face) {
    const int fixed = face / 2;
    const double sign = face % 2 ? 1.0 : -1.0;
    for (int i = 0; i <= kSteps; ++i) {
      for (int j = 0; j <= kSteps; ++j) {
        double local[3];
        local[fixed] = sign * a.half_size[fixed];
        local[(fixed + 1) % 3] = (2.0 * i / kSteps - 1.0) * a.half_size[(fixed + 1) % 3];
        local[(fixed + 2) % 3] = (2.0 * j / kSteps - 1.0) * a.half_size[(fixed + 2) % 3];
        std::array<double, 3> p = a.centre;
        for (int r = 0; r < 3; ++r) {
          for (int c = 0; c < 3; ++c) p[r] += a.rotation[3 * r + c] * local[c];
        }
        // Distance from p to b: clamp in b's frame.
        double d2 = 0.0;
        for (int c = 0; c < 3; ++c) {
          double along = 0.0;
          for (int r = 0; r < 3; ++r) along += b.rotation[3 * r + c] * (p[r] - b.centre[r]);
          const double out = std::abs(along) - b.half_size[c];
          if (out > 0) d2 += out * out;
        }
        best = std::min(best, std::sqrt(d2));
      }
    }
  }
  return best;
}

TEST(BoxSeparation, ACornerOverTheTableIsItsHeight) {
  const Box palm = box({0.1, 0.2, 0.0}, {0.0325, 0.0345, 0.011}, rotation(0.09, 0.05, 0.3));
  // Its lowest corner, to place it that far above the table at each gap below.
  double lowest = 1e9;
  for (int k = 0; k < 8; ++k) {
    double z = palm.centre[2];
    for (int i = 0; i < 3; ++i) {
      z += ((k >> i & 1) ? 1 : -1) * palm.half_size[i] * palm.rotation[6 + i];
    }
    lowest = std::min(lowest, z);
  }
  for (const double gap : {0.018, 0.007, 0.0005, -0.003}) {
    Box placed = palm;
    placed.centre[2] += gap - lowest;
    const auto separation = box_separation(placed, kTable, 0.05);
    ASSERT_TRUE(separation) << gap;
    EXPECT_NEAR(separation->distance_m, gap, 1e-9);
    EXPECT_NEAR(separation->normal[2], -1.0, 1e-6) << "from the palm down to the table";
    // On the palm, at its lowest corner (within the weights' millimetre).
    EXPECT_NEAR(separation->point[2], gap, 0.002);
    const auto reversed = box_separation(kTable, placed, 0.05);
    ASSERT_TRUE(reversed);
    EXPECT_NEAR(reversed->distance_m, gap, 1e-9);
    EXPECT_NEAR(reversed->normal[2], 1.0, 1e-6);
  }
}

TEST(BoxSeparation, AgreesWithASampledDistanceInAnyPose) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-kPi, kPi), offset(-0.12, 0.12);
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Box a = box({0, 0, 0}, {0.03, 0.04, 0.01}, rotation(angle(rng), angle(rng), angle(rng)));
    const Box b = box({offset(rng), offset(rng), offset(rng)}, {0.05, 0.02, 0.03},
                      rotation(angle(rng), angle(rng), angle(rng)));
    const auto separation = box_separation(a, b, 1.0);
    ASSERT_TRUE(separation);
    if (separation->distance_m <= 0.0) continue;
    ++checked;
    // Exact: the samples' least distance is at least the true one, and within a grid cell.
    const double sampled = std::min(sampled_distance(a, b), sampled_distance(b, a));
    EXPECT_LE(separation->distance_m, sampled + 1e-9) << trial;
    EXPECT_GT(separation->distance_m, sampled - 0.0025) << trial;
  }
  EXPECT_GT(checked, 15);
}

TEST(BoxSeparation, IsContinuousAsABoxTiltsFlatAndSinksIn) {
  // The palm swings flat over the table while it sinks: no jump in distance or point.
  double last_distance = 0.0;
  std::array<double, 3> last_point{};
  for (int step = 0; step <= 400; ++step) {
    const double s = step / 400.0;
    const Box palm =
        box({0.05, 0.0, 0.015 - 0.02 * s}, {0.0325, 0.0345, 0.011}, rotation(0.2 * (1 - s), 0, 0));
    const auto separation = box_separation(palm, kTable, 0.05);
    ASSERT_TRUE(separation);
    if (step > 0) {
      EXPECT_LT(std::abs(separation->distance_m - last_distance), 0.0005) << step;
      for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(separation->point[k] - last_point[k]), 0.002);
    }
    last_distance = separation->distance_m;
    last_point = separation->point;
  }
  EXPECT_LT(last_distance, -0.004);
}

TEST(BoxSeparation, EdgesCrossingAreTheirGap) {
  // Two long bars, one along x and one along y, their edges 4 mm apart one above the other,
  // each turned 45 degrees about its own length so that an edge leads.
  const double r = 0.01 * std::sqrt(2.0);  // half-diagonal of a 2 cm square section
  const Box lower = box({0, 0, 0}, {0.1, 0.01, 0.01}, rotation(kPi / 4, 0, 0));
  const Box upper = box({0, 0, 2 * r + 0.004}, {0.01, 0.1, 0.01}, rotation(0, kPi / 4, 0));
  const auto separation = box_separation(lower, upper, 0.05);
  ASSERT_TRUE(separation);
  EXPECT_NEAR(separation->distance_m, 0.004, 1e-9);
  EXPECT_NEAR(separation->normal[2], 1.0, 1e-9);
}

TEST(BoxSeparation, FartherThanTheCutoffIsNothing) {
  const Box palm = box({0, 0, 0.06}, {0.0325, 0.0345, 0.011});
  EXPECT_FALSE(box_separation(palm, kTable, 0.04));
  EXPECT_TRUE(box_separation(palm, kTable, 0.05));
  // Corner to corner, diagonally: the separating axes' bound (2 cm / sqrt 3) is below the
  // cutoff, the true distance (2 cm) above it.
  const Box unit = box({0, 0, 0}, {0.01, 0.01, 0.01});
  const double d = 0.02 / std::sqrt(3.0);
  const Box diagonal = box({0.02 + d, 0.02 + d, 0.02 + d}, {0.01, 0.01, 0.01});
  EXPECT_FALSE(box_separation(unit, diagonal, 0.019));
  const auto separation = box_separation(unit, diagonal, 0.021);
  ASSERT_TRUE(separation);
  EXPECT_NEAR(separation->distance_m, 0.02, 1e-9);
}

// A table top (a box, its top at z = 0) and a palm-sized box above it on a vertical slide,
// to see what MuJoCo's own collider lists.
struct Scene {
  Scene() {
    const std::string xml =
        "<mujoco><worldbody>"
        "<geom name='table' type='box' size='0.4 0.6 0.02' pos='0 0 -0.02' margin='0.02' "
        "gap='0.02'/>"
        "<body name='probe' pos='0 0 0.5'><joint name='z' type='slide' axis='0 0 1'/>"
        "<geom type='box' size='0.0325 0.0345 0.011' euler='5 3 0' margin='0.02' gap='0.02'/>"
        "</body></worldbody></mujoco>";
    model = load_mjcf(MjcfSource{"scene.xml", xml});
    data = mj_makeData(model.get());
  }
  ~Scene() { mj_deleteData(data); }
  MjModelPtr model;
  mjData* data = nullptr;
};

TEST(BoxContact, MujocosOwnDistanceIsHalfTheGapThatOursMeasures) {
  Scene scene;
  const auto pairs = box_pairs(scene.model.get());
  ASSERT_EQ(pairs.size(), 1u);
  for (const double height : {0.018, 0.009, 0.003}) {
    // Slide until box_separation reads `height`, then read MuJoCo's.
    scene.data->qpos[0] = 0.0;
    mj_kinematics(scene.model.get(), scene.data);
    const auto at_zero = box_separation(geom_box(scene.model.get(), scene.data, pairs[0][0]),
                                        geom_box(scene.model.get(), scene.data, pairs[0][1]), 1.0);
    ASSERT_TRUE(at_zero);
    scene.data->qpos[0] = height - at_zero->distance_m;
    mj_kinematics(scene.model.get(), scene.data);
    mj_collision(scene.model.get(), scene.data);
    ASSERT_GT(scene.data->ncon, 0);
    double listed = 1.0;
    for (int i = 0; i < scene.data->ncon; ++i) {
      EXPECT_TRUE(is_box_box(scene.model.get(), scene.data->contact[i]));
      listed = std::min(listed, scene.data->contact[i].dist);
    }
    // The reason for box_contact.h; if a later MuJoCo fixes it, this line says so.
    EXPECT_NEAR(listed, height / 2, 1e-4) << "MuJoCo's box-box distance at " << height;
  }
}

TEST(BoxContact, PairsFollowMujocosFilter) {
  const std::string xml =
      "<mujoco><worldbody>"
      "<geom name='floor_box' type='box' size='1 1 0.1' pos='0 0 -0.1' contype='8' "
      "conaffinity='7'/>"
      "<geom name='wall' type='box' size='0.1 1 1' pos='2 0 1' contype='8' conaffinity='7'/>"
      "<body name='base'><joint type='hinge' axis='0 0 1'/>"
      "<geom name='base_a' type='box' size='0.1 0.1 0.1' contype='1' conaffinity='8'/>"
      "<geom name='base_b' type='box' size='0.1 0.1 0.1' pos='0 0 0.3' contype='1' "
      "conaffinity='8'/>"
      "<geom name='base_ball' type='sphere' size='0.1' pos='0 0 0.6'/>"
      "<body name='link' pos='0 0 1'><joint type='hinge' axis='0 1 0'/>"
      "<geom name='link_box' type='box' size='0.1 0.1 0.1' contype='2' conaffinity='9'/>"
      "<body name='tip' pos='0 0 0.5'><joint type='hinge' axis='0 1 0'/>"
      "<geom name='tip_box' type='box' size='0.1 0.1 0.1' contype='2' conaffinity='9'/>"
      "<geom name='ghost' type='box' size='0.1 0.1 0.1' contype='0' conaffinity='0'/>"
      "</body></body></body></worldbody>"
      "<contact><exclude body1='tip' body2='world'/></contact></mujoco>";
  const MjModelPtr model = load_mjcf(MjcfSource{"filter.xml", xml});
  auto id = [&](const char* name) { return mj_name2id(model.get(), mjOBJ_GEOM, name); };
  auto has = [&](const char* a, const char* b) {
    for (const auto& p : box_pairs(model.get())) {
      if ((p[0] == id(a) && p[1] == id(b)) || (p[0] == id(b) && p[1] == id(a))) return true;
    }
    return false;
  };
  EXPECT_TRUE(has("floor_box", "base_a"));
  EXPECT_TRUE(has("wall", "link_box"));
  EXPECT_TRUE(has("base_a", "tip_box")) << "a grandchild is not filtered";
  EXPECT_FALSE(has("floor_box", "wall")) << "both on the world";
  EXPECT_FALSE(has("base_a", "base_b")) << "one body";
  EXPECT_FALSE(has("base_a", "link_box")) << "parent and child";
  EXPECT_FALSE(has("link_box", "tip_box")) << "parent and child";
  EXPECT_FALSE(has("floor_box", "tip_box")) << "excluded";
  EXPECT_FALSE(has("link_box", "ghost")) << "contype and conaffinity 0";
  EXPECT_FALSE(has("base_ball", "link_box")) << "not a box";
  EXPECT_FALSE(has("base_a", "base_ball"));
}

}  // namespace
}  // namespace curious::robot
