// experiments::Environment: the rig driven one action at a time from outside.
#include "exploration/environment.h"

#include <gtest/gtest.h>

#include "common/shipped.h"
#include "cli/agent_bench.h"

namespace curious::experiments {
namespace {

using testing_support::shipped;

Environment single_arm(std::uint64_t seed = 1) {
  const auto spec = shipped("single-arm");
  return Environment(spec.world, spec.agents, seed);
}

TEST(EnvironmentTest, AStepObservesTheEndedActionInTheEnvironmentsModel) {
  Environment env = single_arm();
  const AgentObservation before = env.observation(0);
  ASSERT_EQ(before.q_deg.size(), 4u);
  ASSERT_EQ(before.num_actions, 16);
  const auto steps = env.step({{0, 2}});
  ASSERT_EQ(steps.size(), 1u);
  const AgentStep& step = steps[0];
  EXPECT_EQ(step.state, before.state);
  EXPECT_EQ(step.goal, env.space(0).goal(before.state, 2));
  EXPECT_EQ(env.model(0).tries(before.state, 2), 1);
  EXPECT_DOUBLE_EQ(step.reward, env.model(0).reward(before.state, 2));
  EXPECT_EQ(env.observation(0).state, step.next_state);
  EXPECT_TRUE(env.ready(0));
  EXPECT_EQ(env.transitions(0), 1);
  EXPECT_GT(env.robot_seconds(), 0.0);
}

TEST(EnvironmentTest, RefusedStepsChangeNothing) {
  Environment env = single_arm();
  const int state = env.observation(0).state;
  EXPECT_THROW(env.step({{0, 16}}), std::invalid_argument);
  EXPECT_THROW(env.step({{0, -1}}), std::invalid_argument);
  EXPECT_THROW(env.step({{1, 0}}), std::invalid_argument);
  EXPECT_THROW(env.step({{0, 0}, {0, 1}}), std::invalid_argument);
  EXPECT_THROW(env.step({}), std::invalid_argument);
  EXPECT_EQ(env.observation(0).state, state);
  EXPECT_EQ(env.transitions(0), 0);
  EXPECT_DOUBLE_EQ(env.robot_seconds(), 0.0);
}

TEST(EnvironmentTest, ResetWithTheSameSeedRepeatsTheTransitions) {
  Environment env = single_arm(4);
  auto run = [&] {
    std::vector<int> ends;
    for (int a : {1, 7, 3}) ends.push_back(env.step({{0, a}})[0].next_state);
    return ends;
  };
  const auto first = run();
  env.reset(4);
  EXPECT_EQ(run(), first);
  EXPECT_EQ(env.transitions(0), 3);
}

TEST(EnvironmentTest, SeveralAgentsReturnAsSoonAsOneActionEnds) {
  const auto spec = shipped("table");
  Environment env(spec.world, spec.agents, 1);
  ASSERT_EQ(env.num_agents(), 3);
  const auto steps = env.step({{0, 0}, {1, 0}, {2, 0}});
  ASSERT_FALSE(steps.empty());
  int ready = 0;
  for (int i = 0; i < 3; ++i) ready += env.ready(i) ? 1 : 0;
  EXPECT_EQ(ready, static_cast<int>(steps.size()));
  // Seed 1's first actions of torso and arms do not end on the same tick.
  ASSERT_LT(ready, 3);
  for (int i = 0; i < 3; ++i) {
    if (!env.ready(i)) {
      EXPECT_THROW(env.step({{i, 0}}), std::invalid_argument);
      // Nothing given: runs on until the next action ends.
      EXPECT_FALSE(env.step({}).empty());
      break;
    }
  }
  EXPECT_THROW(env.agent_index("left_leg"), std::invalid_argument);
}

}  // namespace
}  // namespace curious::experiments

// bench-agent's measurement on a small synthetic space: what it reports and refuses.

namespace curious::experiments {
namespace {

TEST(AgentBenchTest, ReportsItsSpaceAndMeasuresMemory) {
  const nlohmann::json j = run_agent_bench({1000, 200, agent::Solver::kIncremental, 1});
  EXPECT_EQ(j["k"], 16);
  EXPECT_EQ(j["states"], 63);  // round(1000 / 16)
  EXPECT_EQ(j["state_actions"], 63 * 16);
  EXPECT_EQ(j["decisions"], 200);
  EXPECT_EQ(j["solver"], "incremental");
  // The model alone holds a goal table and two bins per state-action.
  EXPECT_GT(j["bytes_per_state_action"].get<double>(), 16.0);
  EXPECT_LE(j["decision_ms_median"].get<double>(), j["decision_ms_max"].get<double>());
  const nlohmann::json lattice = run_agent_bench({279936, 1, agent::Solver::kIncremental, 1});
  EXPECT_EQ(lattice["states"], 2187);
  EXPECT_EQ(lattice["k"], 128);
  EXPECT_THROW(run_agent_bench({271, 10, agent::Solver::kFull, 1}), std::invalid_argument);
  EXPECT_THROW(run_agent_bench({1000, 0, agent::Solver::kFull, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace curious::experiments
