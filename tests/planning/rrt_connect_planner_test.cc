#include "planning/rrt_connect_planner.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "box_world.h"

namespace curious::planning {
namespace {

using testing::Box;
using testing::BoxObstacle;
using testing::expect_sound_path;

// The wall world with RRTConnect's options.
struct Wall2d : testing::WallWorld {
  RrtConnectOptions options(std::uint32_t seed = 3) const {
    RrtConnectOptions o;
    o.seed = seed;
    o.resolution_deg = kResolution;
    return o;
  }
};

TEST(RrtConnectPlannerTest, FindsAPathRoundACubeThatBlocksTheStraightLine) {
  // Four joints of 90 degrees each, a 40-degree cube in the middle; opposite corners.
  const std::vector<JointInterval> bounds(4, JointInterval{0.0, 90.0});
  const double resolution = 2.0;
  const BoxObstacle validity{Box{{25.0, 25.0, 25.0, 25.0}, {65.0, 65.0, 65.0, 65.0}}, resolution};
  RrtConnectOptions o;
  o.seed = 9;
  o.resolution_deg = resolution;
  RrtConnectPlanner planner(bounds, validity, o);
  const std::vector<double> low{5.0, 5.0, 5.0, 5.0}, high{85.0, 85.0, 85.0, 85.0};
  // The straight line is invalid: its middle is the cube's centre.
  EXPECT_FALSE(validity.accepts(testing::lerp(low, high, 0.5)));
  const PathQueryResult result = planner.plan(low, high, 10.0);
  expect_sound_path(result, low, high, validity, resolution);
  EXPECT_GT(result.waypoints_deg.size(), 2u);
  EXPECT_GT(result.length_deg, testing::distance(low, high));
}

TEST(RrtConnectPlannerTest, SimplifiedPathsAreNoLongerThanRawOnes) {
  Wall2d w;
  RrtConnectOptions raw_options = w.options(5);
  raw_options.simplify = false;
  RrtConnectPlanner raw(w.bounds, w.validity, raw_options);
  RrtConnectPlanner simplified(w.bounds, w.validity, w.options(5));
  const std::vector<double> start{10.0, 10.0}, goal{90.0, 20.0};
  const PathQueryResult a = raw.plan(start, goal, 10.0);
  const PathQueryResult b = simplified.plan(start, goal, 10.0);
  expect_sound_path(a, start, goal, w.validity, Wall2d::kResolution);
  expect_sound_path(b, start, goal, w.validity, Wall2d::kResolution);
  EXPECT_LE(b.length_deg, a.length_deg + 1e-9);
  EXPECT_LE(b.waypoints_deg.size(), a.waypoints_deg.size());
}

TEST(RrtConnectPlannerTest, InvalidStartsAndGoalsAreResultsWithTheirCause) {
  Wall2d w;
  RrtConnectPlanner planner(w.bounds, w.validity, w.options());
  const std::vector<double> free_left{10.0, 10.0}, free_right{90.0, 10.0};
  const std::vector<double> inside{50.0, 40.0}, outside_box{-5.0, 10.0};
  PathQueryResult r = planner.plan(inside, free_right, 1.0);
  EXPECT_EQ(r.status, PathStatus::kInvalidStart);
  EXPECT_TRUE(r.waypoints_deg.empty());
  EXPECT_EQ(planner.failure(r), "invalid start");
  r = planner.plan(outside_box, free_right, 1.0);
  EXPECT_EQ(r.status, PathStatus::kInvalidStart);
  r = planner.plan(free_left, inside, 1.0);
  EXPECT_EQ(r.status, PathStatus::kInvalidGoal);
  EXPECT_EQ(planner.failure(r), "invalid goal");
  EXPECT_STREQ(planner.name(), "rrt-connect");
}

TEST(RrtConnectPlannerTest, ASealedGoalRunsOutOfTimeWithItsCause) {
  const std::vector<JointInterval> bounds{{0.0, 100.0}, {0.0, 100.0}};
  const BoxObstacle validity{Box{{40.0, -1.0}, {60.0, 101.0}}, 1.0};
  RrtConnectPlanner planner(bounds, validity, RrtConnectOptions{});
  const PathQueryResult r =
      planner.plan(std::vector<double>{10.0, 50.0}, std::vector<double>{90.0, 50.0}, 0.2);
  EXPECT_EQ(r.status, PathStatus::kTimeout);
  EXPECT_TRUE(r.waypoints_deg.empty());
  EXPECT_EQ(planner.failure(r), "no path in 0.2 s");
  // Same side: fine.
  EXPECT_TRUE(
      planner.plan(std::vector<double>{10.0, 10.0}, std::vector<double>{30.0, 90.0}, 10.0).found());
}

TEST(RrtConnectPlannerTest, QueriesAreAFunctionOfSeedIndexAndArguments) {
  Wall2d w;
  const std::vector<double> start{10.0, 10.0}, goal{90.0, 20.0};
  RrtConnectPlanner a(w.bounds, w.validity, w.options(17));
  RrtConnectPlanner b(w.bounds, w.validity, w.options(17));
  RrtConnectPlanner c(w.bounds, w.validity, w.options(18));
  // Their first queries differ (and a's interleaves with b's): the second still agree.
  const PathQueryResult a0 = a.plan(std::vector<double>{20.0, 90.0}, goal, 10.0);
  const PathQueryResult b0 = b.plan(start, std::vector<double>{30.0, 50.0}, 10.0);
  ASSERT_TRUE(a0.found());
  ASSERT_TRUE(b0.found());
  const PathQueryResult a1 = a.plan(start, goal, 10.0);
  const PathQueryResult c0 = c.plan(start, goal, 10.0);
  const PathQueryResult c1 = c.plan(start, goal, 10.0);
  const PathQueryResult b1 = b.plan(start, goal, 10.0);
  ASSERT_TRUE(a1.found());
  ASSERT_TRUE(c1.found());
  EXPECT_EQ(a1.waypoints_deg, b1.waypoints_deg);
  EXPECT_EQ(a1.validity_checks, b1.validity_checks);
  EXPECT_NE(a1.waypoints_deg, c1.waypoints_deg) << "another seed, other samples";
  EXPECT_TRUE(c0.found());
}

TEST(RrtConnectPlannerTest, AllChecksRunInTheCallingThread) {
  Wall2d w;
  RrtConnectPlanner planner(w.bounds, w.validity, w.options());
  planner.plan(std::vector<double>{10.0, 10.0}, std::vector<double>{90.0, 10.0}, 10.0);
  EXPECT_GT(w.validity.calls(), 0u);
  EXPECT_EQ(w.validity.other_thread_calls(), 0u);
  EXPECT_EQ(planner.validity_checks(), w.validity.calls());
}

TEST(RrtConnectPlannerTest, MalformedInputsThrow) {
  Wall2d w;
  RrtConnectPlanner planner(w.bounds, w.validity, w.options());
  const std::vector<double> ok{10.0, 10.0};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(planner.plan(std::vector<double>{10.0}, ok, 1.0), std::invalid_argument);
  EXPECT_THROW(planner.plan(ok, std::vector<double>{1.0, inf}, 1.0), std::invalid_argument);
  EXPECT_THROW(planner.plan(std::vector<double>{nan, 1.0}, ok, 1.0), std::invalid_argument);
  EXPECT_THROW(planner.plan(ok, ok, 0.0), std::invalid_argument);
  EXPECT_THROW(planner.plan(ok, ok, nan), std::invalid_argument);
  EXPECT_NO_THROW(planner.plan(ok, std::vector<double>{12.0, 12.0}, inf));

  auto make = [&](std::vector<JointInterval> bounds, RrtConnectOptions o) {
    RrtConnectPlanner p(std::move(bounds), w.validity, o);
  };
  EXPECT_THROW(make({}, w.options()), std::invalid_argument);
  EXPECT_THROW(make({{5.0, 1.0}}, w.options()), std::invalid_argument);
  RrtConnectOptions o = w.options();
  o.resolution_deg = 0.0;
  EXPECT_THROW(make(w.bounds, o), std::invalid_argument);
  o = w.options();
  o.seed = 0;
  EXPECT_THROW(make(w.bounds, o), std::invalid_argument);
  o = w.options();
  o.range_deg = -1.0;
  EXPECT_THROW(make(w.bounds, o), std::invalid_argument);
}

}  // namespace
}  // namespace curious::planning
