// Issue 16's hand-built case: a 2-joint arm, in its joint space, with a wall that
// deflects one action. The lattice is blind there (the blocked arm rests in the goal's
// region, on the wrong side of the wall); growth adds a state at the wall, and the grown
// model then plans to a target behind the wall, where the fixed one fails.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "agent/explorer.h"
#include "agent/state_growth.h"
#include "planning/target_plan.h"

namespace curious::planning {
namespace {

using agent::distance;
using agent::StateSpace;

// Joint space [0,1]^2 (normalised). The wall is the segment x = 0.66, y in [0.35, 1]; a
// straight move toward the attractor that meets it stops 0.005 short of it, on its own
// side, where the reactive layer's field would hold it. Every other move reaches the
// attractor.
constexpr double kWallX = 0.66, kWallBottom = 0.35, kStandOff = 0.005;

std::vector<double> move(std::span<const double> from, std::span<const double> to) {
  std::vector<double> end(to.begin(), to.end());
  const double dx = to[0] - from[0];
  if ((from[0] - kWallX) * (to[0] - kWallX) < 0.0) {
    const double t = (kWallX - from[0]) / dx;
    const double y = from[1] + t * (to[1] - from[1]);
    if (y >= kWallBottom) end = {kWallX - (dx > 0 ? kStandOff : -kStandOff), y};
  }
  return end;
}

struct Learned {
  std::unique_ptr<agent::Explorer> explorer;
  int added = 0;
  std::vector<std::vector<double>> added_samples;
};

// A curious agent explores the wall world on the 3x3 lattice, growing or not.
Learned explore(bool grow, int transitions) {
  const StateSpace space = StateSpace::lattice(2, {0.25, 0.5, 0.75}, agent::Connectivity{});
  Learned learned;
  learned.explorer = agent::make_explorer(agent::ExplorerKind::kCurious, space, 1);
  agent::StateGrowth growth(space, {});
  std::vector<double> q = {0.25, 0.5};
  int s = space.nearest_state(q);
  for (int t = 0; t < transitions; ++t) {
    agent::Explorer& explorer = *learned.explorer;
    const int a = explorer.choose_action(s);
    const auto goal = explorer.space().sample(explorer.space().goal(s, a));
    const std::vector<double> end = move(q, goal);
    const int s_next = explorer.space().nearest_state(end);
    if (grow) {
      if (const auto event = agent::observe_and_grow(explorer, growth, s, a, s_next, q, end)) {
        ++learned.added;
        learned.added_samples.push_back(event->sample);
      }
    } else {
      explorer.observe(s, a, s_next);
    }
    q = end;
    s = explorer.space().nearest_state(q);
  }
  return learned;
}

// From `start`, plans to the state containing `target`, runs the plan in the wall world,
// then sets the attractor on the target: the final distance to it.
double reach(const agent::TransitionModel& model, const std::vector<double>& start,
             const std::vector<double>& target) {
  std::vector<double> q = start;
  const auto act = [&](int s, int a) {
    q = move(q, model.space().sample(model.space().goal(s, a)));
    return model.space().nearest_state(q);
  };
  const TargetPlan plan = plan_to_target(model, target, model.space().nearest_state(q), act, 20);
  q = move(q, target);
  return distance(q, target) + (plan.execution.reached_goal ? 0.0 : 1.0);
}

TEST(GrowWallTest, TheFixedLatticeIsBlindAtTheWall) {
  // The action from (0.5, 0.5) to (0.75, 0.5) rests at the wall, in (0.75, 0.5)'s region.
  const StateSpace space = StateSpace::lattice(2);
  const std::vector<double> rest =
      move(std::vector<double>{0.5, 0.5}, std::vector<double>{0.75, 0.5});
  EXPECT_NEAR(rest[0], kWallX - kStandOff, 1e-12);
  EXPECT_EQ(space.nearest_state(rest), space.nearest_state(std::vector<double>{0.75, 0.5}));
}

TEST(GrowWallTest, GrowthAddsAStateAtTheWallAndReachesTheTargetBehindIt) {
  const Learned fixed = explore(false, 400);
  const Learned grown = explore(true, 400);
  EXPECT_EQ(fixed.explorer->space().num_states(), 9);
  ASSERT_GT(grown.added, 0);
  // A new state at the wall, on the near side, about the height of the deflected action
  // (its starts spread over the start state's region, so its rests spread along the wall).
  bool at_wall = false;
  for (const auto& sample : grown.added_samples) {
    at_wall = at_wall || (std::abs(sample[0] - (kWallX - kStandOff)) < 1e-9 &&
                          std::abs(sample[1] - 0.5) < 0.05);
  }
  EXPECT_TRUE(at_wall) << ::testing::PrintToString(grown.added_samples);

  // Behind the wall, in (0.75, 0.5)'s region in both spaces.
  const std::vector<double> target = {0.72, 0.55};
  const std::vector<double> start = {0.25, 0.5};
  const double tolerance = 0.02;
  const double fixed_distance = reach(fixed.explorer->model(), start, target);
  const double grown_distance = reach(grown.explorer->model(), start, target);
  EXPECT_GT(fixed_distance, tolerance) << "the fixed model should stop at the wall";
  EXPECT_LT(grown_distance, tolerance) << "the grown model should go around the wall";
}

}  // namespace
}  // namespace curious::planning
