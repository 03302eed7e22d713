#include "planning/prm_planner.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "box_world.h"

namespace curious::planning {
namespace {

using namespace curious::planning::testing;

// The wall world with the PRM's options.
struct Wall2d : WallWorld {
  PrmOptions options(int vertices, std::uint32_t seed = 3) const {
    PrmOptions o;
    o.seed = seed;
    o.build_vertices = vertices;
    o.resolution_deg = kResolution;
    return o;
  }
};

TEST(PrmPlannerTest, OneBuildServesManyQueries) {
  Wall2d w;
  PrmPlanner planner(w.bounds, w.validity, w.options(600));
  EXPECT_EQ(planner.build_cost().validity_checks, 0u);
  planner.build();
  const PrmBuildCost cost = planner.build_cost();
  EXPECT_GE(cost.vertices, 600);
  EXPECT_GT(cost.edges, cost.vertices);
  EXPECT_GE(cost.components, 1);
  EXPECT_GT(cost.wall_time_s, 0.0);
  // At least one check per vertex and per point along each edge.
  EXPECT_GT(cost.validity_checks, static_cast<std::uint64_t>(cost.vertices + cost.edges));
  EXPECT_EQ(cost.validity_checks, w.validity.calls());
  EXPECT_EQ(planner.roadmap_vertices(), cost.vertices);
  EXPECT_EQ(planner.roadmap_edges(), cost.edges);

  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(0.0, 100.0);
  auto random_valid = [&] {
    std::vector<double> q(2);
    do {
      for (double& x : q) x = angle(rng);
    } while (!w.validity.accepts(q));
    return q;
  };
  std::uint64_t query_checks = 0;
  int found = 0;
  for (int query = 0; query < 20; ++query) {
    const std::vector<double> start = random_valid(), goal = random_valid();
    const PathQueryResult result = planner.plan(start, goal, 5.0);
    query_checks += result.validity_checks;
    found += result.found();
    // A query checks start and goal, and at most 2k + 1 edges of at most the box's diagonal.
    const double diagonal = std::sqrt(2.0) * 100.0;
    EXPECT_LE(result.validity_checks, 2 + (2 * 10 + 1) * (diagonal / Wall2d::kResolution + 2));
    EXPECT_GT(result.wall_time_s, 0.0);
  }
  EXPECT_EQ(found, 20);
  // The roadmap did not change and construction did not run again: every check since the
  // build belongs to a query.
  EXPECT_EQ(planner.roadmap_vertices(), cost.vertices);
  EXPECT_EQ(planner.roadmap_edges(), cost.edges);
  EXPECT_EQ(planner.build_cost().validity_checks, cost.validity_checks);
  EXPECT_EQ(planner.build_cost().vertices, cost.vertices);
  EXPECT_EQ(planner.validity_checks(), cost.validity_checks + query_checks);
  EXPECT_EQ(w.validity.calls(), planner.validity_checks());
  EXPECT_LT(query_checks, cost.validity_checks);
  EXPECT_THROW(planner.build(), std::logic_error);
}

TEST(PrmPlannerTest, InvalidStartsAndGoalsAreResultsNotErrors) {
  Wall2d w;
  PrmPlanner planner(w.bounds, w.validity, w.options(300));
  planner.build();
  const std::vector<double> free_left{10.0, 10.0}, free_right{90.0, 10.0};
  const std::vector<double> inside{50.0, 40.0}, outside_box{-5.0, 10.0};

  PathQueryResult r = planner.plan(free_left, inside, 1.0);
  EXPECT_EQ(r.status, PathStatus::kInvalidGoal);
  EXPECT_TRUE(r.waypoints_deg.empty());
  EXPECT_FALSE(r.found());
  r = planner.plan(inside, free_right, 1.0);
  EXPECT_EQ(r.status, PathStatus::kInvalidStart);
  EXPECT_TRUE(r.waypoints_deg.empty());
  r = planner.plan(outside_box, free_right, 1.0);
  EXPECT_EQ(r.status, PathStatus::kInvalidStart);
  r = planner.plan(free_left, outside_box, 1.0);
  EXPECT_EQ(r.status, PathStatus::kInvalidGoal);
  EXPECT_STREQ(to_string(PathStatus::kInvalidGoal), "invalid goal");

  r = planner.plan(free_left, free_right, 1.0);
  expect_sound_path(r, free_left, free_right, w.validity, Wall2d::kResolution);
}

TEST(PrmPlannerTest, MalformedInputsThrow) {
  Wall2d w;
  PrmPlanner planner(w.bounds, w.validity, w.options(100));
  const std::vector<double> ok{10.0, 10.0};
  EXPECT_THROW(planner.plan(ok, ok, 1.0), std::logic_error) << "before build()";
  planner.build();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(planner.plan(std::vector<double>{10.0}, ok, 1.0), std::invalid_argument);
  EXPECT_THROW(planner.plan(ok, std::vector<double>{1, 2, 3}, 1.0), std::invalid_argument);
  EXPECT_THROW(planner.plan(std::vector<double>{nan, 1.0}, ok, 1.0), std::invalid_argument);
  EXPECT_THROW(planner.plan(ok, std::vector<double>{1.0, inf}, 1.0), std::invalid_argument);
  EXPECT_THROW(planner.plan(ok, ok, 0.0), std::invalid_argument);
  EXPECT_THROW(planner.plan(ok, ok, nan), std::invalid_argument);
  EXPECT_NO_THROW(planner.plan(ok, ok, inf));

  auto make = [&](std::vector<JointInterval> bounds, PrmOptions o) {
    PrmPlanner p(std::move(bounds), w.validity, o);
  };
  EXPECT_THROW(make({}, w.options(10)), std::invalid_argument);
  EXPECT_THROW(make({{0.0, 0.0}}, w.options(10)), std::invalid_argument);
  EXPECT_THROW(make({{5.0, 1.0}}, w.options(10)), std::invalid_argument);
  EXPECT_THROW(make({{0.0, inf}}, w.options(10)), std::invalid_argument);
  PrmOptions o = w.options(10);
  o.resolution_deg = 0.0;
  EXPECT_THROW(make(w.bounds, o), std::invalid_argument);
  o.resolution_deg = 200.0;  // beyond the 141-degree diagonal
  EXPECT_THROW(make(w.bounds, o), std::invalid_argument);
  o = w.options(0);
  EXPECT_THROW(make(w.bounds, o), std::invalid_argument) << "no budget";
  o.seed = 0;
  o.build_vertices = 10;
  EXPECT_THROW(make(w.bounds, o), std::invalid_argument);
}

TEST(PrmPlannerTest, ASealedGoalHasNoPath) {
  // The wall spans the whole height: left and right do not connect.
  const std::vector<JointInterval> bounds{{0.0, 100.0}, {0.0, 100.0}};
  const BoxObstacle validity{Box{{40.0, -1.0}, {60.0, 101.0}}, 1.0};
  PrmOptions o;
  o.build_vertices = 300;
  PrmPlanner planner(bounds, validity, o);
  planner.build();
  EXPECT_GE(planner.build_cost().components, 2);
  const PathQueryResult r =
      planner.plan(std::vector<double>{10.0, 50.0}, std::vector<double>{90.0, 50.0}, 2.0);
  EXPECT_EQ(r.status, PathStatus::kNoPath);
  EXPECT_TRUE(r.waypoints_deg.empty());
  // Same side: fine.
  const PathQueryResult same =
      planner.plan(std::vector<double>{10.0, 10.0}, std::vector<double>{30.0, 90.0}, 2.0);
  EXPECT_TRUE(same.found());
}

TEST(PrmPlannerTest, VertexBudgetBuildsAreReproducible) {
  Wall2d w;
  const std::vector<double> start{10.0, 10.0}, goal{90.0, 20.0};
  PrmPlanner a(w.bounds, w.validity, w.options(300, 17));
  a.build();
  const PathQueryResult path_a = a.plan(start, goal, 5.0);
  PrmPlanner b(w.bounds, w.validity, w.options(300, 17));
  b.build();
  const PathQueryResult path_b = b.plan(start, goal, 5.0);
  PrmPlanner c(w.bounds, w.validity, w.options(300, 18));
  c.build();
  const PathQueryResult path_c = c.plan(start, goal, 5.0);

  EXPECT_EQ(a.build_cost().vertices, b.build_cost().vertices);
  EXPECT_EQ(a.build_cost().edges, b.build_cost().edges);
  EXPECT_EQ(a.build_cost().validity_checks, b.build_cost().validity_checks);
  ASSERT_TRUE(path_a.found());
  ASSERT_TRUE(path_c.found());
  EXPECT_EQ(path_a.waypoints_deg, path_b.waypoints_deg);
  EXPECT_EQ(path_a.validity_checks, path_b.validity_checks);
  EXPECT_NE(path_a.waypoints_deg, path_c.waypoints_deg) << "another seed, another roadmap";
  // And a query is a function of the roadmap: asking again gives the same answer.
  EXPECT_EQ(a.plan(start, goal, 5.0).waypoints_deg, path_a.waypoints_deg);
}

TEST(PrmPlannerTest, AllChecksRunInTheCallingThread) {
  Wall2d w;
  PrmPlanner planner(w.bounds, w.validity, w.options(300));
  planner.build();
  planner.plan(std::vector<double>{10.0, 10.0}, std::vector<double>{90.0, 10.0}, 2.0);
  EXPECT_GT(w.validity.calls(), 0u);
  EXPECT_EQ(w.validity.other_thread_calls(), 0u);
}

TEST(PrmPlannerTest, TimeBudgetBuildAndQueryTimeLimit) {
  Wall2d w;
  PrmOptions o = w.options(0);
  o.build_time_s = 0.05;
  PrmPlanner planner(w.bounds, w.validity, o);
  planner.build();
  // A time budget builds a roadmap and records its cost (how long it took is not asserted:
  // timings belong in benchmarks).
  EXPECT_GT(planner.build_cost().vertices, 0);
  EXPECT_GT(planner.build_cost().validity_checks, 0u);
  const PathQueryResult r =
      planner.plan(std::vector<double>{10.0, 10.0}, std::vector<double>{90.0, 10.0}, 1e-12);
  EXPECT_EQ(r.status, PathStatus::kTimeout);
  EXPECT_TRUE(r.waypoints_deg.empty());
}

TEST(PrmPlannerTest, FourDimensionalBoxWithABoxObstacle) {
  // Four joints of 90 degrees each, a 40-degree cube in the middle; resolution 2 degrees.
  const std::vector<JointInterval> bounds(4, JointInterval{0.0, 90.0});
  const double resolution = 2.0;
  const BoxObstacle validity{Box{{25.0, 25.0, 25.0, 25.0}, {65.0, 65.0, 65.0, 65.0}}, resolution};
  PrmOptions o;
  o.seed = 9;
  o.build_vertices = 1500;
  o.resolution_deg = resolution;
  PrmPlanner planner(bounds, validity, o);
  planner.build();
  EXPECT_EQ(planner.build_cost().components, 1);

  // Opposite corners: the straight line runs through the cube.
  const std::vector<double> low_corner{5.0, 5.0, 5.0, 5.0}, high_corner{85.0, 85.0, 85.0, 85.0};
  expect_sound_path(planner.plan(low_corner, high_corner, 5.0), low_corner, high_corner, validity,
                    resolution);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> angle(0.0, 90.0);
  int found = 0;
  for (int query = 0; query < 20; ++query) {
    std::vector<double> start(4), goal(4);
    do {
      for (double& q : start) q = angle(rng);
    } while (!validity.accepts(start));
    do {
      for (double& q : goal) q = angle(rng);
    } while (!validity.accepts(goal));
    const PathQueryResult r = planner.plan(start, goal, 5.0);
    if (!r.found()) continue;
    ++found;
    expect_sound_path(r, start, goal, validity, resolution);
  }
  EXPECT_GE(found, 18);
  const std::vector<double> centre{45.0, 45.0, 45.0, 45.0};
  EXPECT_EQ(planner.plan(low_corner, centre, 5.0).status, PathStatus::kInvalidGoal);
}

}  // namespace
}  // namespace curious::planning
