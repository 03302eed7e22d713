// What every GeometricPlanner must do in the wall world (box_world.h): one test, run on the
// PRM and on RRTConnect, each with the query region and time limit its own tests used.
#include "planning/geometric_planner.h"

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "box_world.h"
#include "planning/prm_planner.h"
#include "planning/rrt_connect_planner.h"

namespace curious::planning {
namespace {

using testing::expect_sound_path;
using testing::WallWorld;

struct WallCase {
  std::string name;
  // The planner on the world, ready for queries (a PRM's roadmap built).
  std::function<std::unique_ptr<GeometricPlanner>(const WallWorld&)> make;
  // Starts are drawn left of the wall, goals right of it, both with y in [0, y_high].
  double y_high = 100.0;
  double time_limit_s = 5.0;
};

// gtest names the case by it in lists and failures.
void PrintTo(const WallCase& c, std::ostream* os) { *os << c.name; }

class WallWorldTest : public ::testing::TestWithParam<WallCase> {};

TEST_P(WallWorldTest, PathsGoAroundTheWallAndAreValidAtTheResolution) {
  const WallCase& c = GetParam();
  WallWorld w;
  const std::unique_ptr<GeometricPlanner> planner = c.make(w);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> left(0.0, 35.0), right(65.0, 100.0), y(0.0, c.y_high);
  for (int query = 0; query < 20; ++query) {
    const std::vector<double> start{left(rng), y(rng)};
    const std::vector<double> goal{right(rng), y(rng)};
    const PathQueryResult result = planner->plan(start, goal, c.time_limit_s);
    expect_sound_path(result, start, goal, w.validity, WallWorld::kResolution);
    // Over the wall: a segment crosses x in [40, 60] only above it, so some waypoint is.
    bool over = false;
    for (const auto& q : result.waypoints_deg) over = over || q[1] > 80.0;
    EXPECT_TRUE(over) << "query " << query;
    EXPECT_GT(result.validity_checks, 0u);
    EXPECT_DOUBLE_EQ(result.time_limit_s, c.time_limit_s);
  }
  // RRTConnect counts its queries; the PRM does not.
  if (const auto* rrt = dynamic_cast<const RrtConnectPlanner*>(planner.get())) {
    EXPECT_EQ(rrt->queries(), 20);
  }
}

std::unique_ptr<GeometricPlanner> built_prm(const WallWorld& w) {
  PrmOptions o;
  o.seed = 3;
  o.build_vertices = 600;
  o.resolution_deg = WallWorld::kResolution;
  auto planner = std::make_unique<PrmPlanner>(w.bounds, w.validity, o);
  planner->build();
  return planner;
}

std::unique_ptr<GeometricPlanner> rrt_connect(const WallWorld& w) {
  RrtConnectOptions o;
  o.seed = 3;
  o.resolution_deg = WallWorld::kResolution;
  return std::make_unique<RrtConnectPlanner>(w.bounds, w.validity, o);
}

INSTANTIATE_TEST_SUITE_P(GeometricPlanners, WallWorldTest,
                         ::testing::Values(WallCase{"prm", built_prm, 100.0, 5.0},
                                           WallCase{"rrt_connect", rrt_connect, 70.0, 10.0}),
                         [](const ::testing::TestParamInfo<WallCase>& info) {
                           return info.param.name;
                         });

}  // namespace
}  // namespace curious::planning
