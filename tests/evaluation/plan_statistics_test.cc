// Summaries and paired tests of plan trials, without a robot: each summary is found by its
// key (scenario, planner, off-plan cost), so the order the planners ran in changes which
// numbers stand where in the output, never which planners a test compares.
#include "evaluation/plan_statistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace curious::evaluation {
namespace {

// `n` trials on pairs 0..n-1; trial t succeeds at first attempt when `first_attempt(t)`,
// and takes `seconds` of robot time.
template <typename Rule>
PlanTrialResult result_of(const std::string& scenario, Planner planner, double cost, int n,
                          Rule first_attempt, double seconds) {
  PlanTrialResult result;
  result.scenario = scenario;
  result.planner = planner;
  result.off_plan_cost = cost;
  for (int t = 0; t < n; ++t) {
    TrialRun run;
    run.pair = t;
    run.start = t;
    run.goal = t + 100;
    run.reached = true;
    run.first_attempt = first_attempt(t);
    run.steps = 2;
    run.off_plan_steps = run.first_attempt ? 0 : 1;
    run.robot_seconds = seconds + 0.01 * t;
    result.runs.push_back(run);
  }
  summarise_trials(result, 0, n, false);
  return result;
}

// One scenario's four results: mdp always succeeds at first attempt, graph never, prm on
// even trials, mdp at cost 2 on the first three; each planner its own robot time.
std::vector<PlanTrialResult> one_model(const std::string& scenario) {
  const int n = 8;
  return {result_of(
              scenario, Planner::kMdp, 0.0, n, [](int) { return true; }, 4.0),
          result_of(
              scenario, Planner::kGraph, 0.0, n, [](int) { return false; }, 5.0),
          result_of(
              scenario, Planner::kPrm, 0.0, n, [](int t) { return t % 2 == 0; }, 7.0),
          result_of(
              scenario, Planner::kMdp, 2.0, n, [](int t) { return t < 3; }, 6.0)};
}

// The tests of two scenarios' summaries, pooled from `models` (each a list of results).
std::vector<PairedComparison> tests_of(const std::vector<std::vector<PlanTrialResult>>& models) {
  std::vector<const std::vector<PlanTrialResult>*> pointers;
  for (const auto& model : models) pointers.push_back(&model);
  const std::vector<PlannerSummary> summaries = pool_by_key(pointers);
  return paired_tests(summaries, comparison_test_pairs({"static", "wandering-x"}, {2.0}));
}

void expect_named_pairs(const std::vector<PairedComparison>& tests) {
  ASSERT_EQ(tests.size(), 8u);
  for (size_t s = 0; s < 2; ++s) {
    const std::string scenario = s == 0 ? "static" : "wandering-x";
    const PairedComparison* t = &tests[4 * s];
    // mdp against graph: mdp alone succeeds on all eight, and is a second faster.
    EXPECT_EQ(t[0].first.planner, Planner::kMdp);
    EXPECT_EQ(t[0].second.planner, Planner::kGraph);
    EXPECT_EQ(t[0].first.scenario, scenario);
    EXPECT_EQ(t[0].first_attempt.only_first, 8);
    EXPECT_EQ(t[0].first_attempt.only_second, 0);
    EXPECT_DOUBLE_EQ(t[0].robot_seconds.median_difference, -1.0);
    // mdp against prm: prm fails the four odd trials.
    EXPECT_EQ(t[1].second.planner, Planner::kPrm);
    EXPECT_EQ(t[1].first_attempt.only_first, 4);
    EXPECT_DOUBLE_EQ(t[1].robot_seconds.median_difference, -3.0);
    // graph against prm: prm alone succeeds on the even ones.
    EXPECT_EQ(t[2].first.planner, Planner::kGraph);
    EXPECT_EQ(t[2].first_attempt.only_first, 0);
    EXPECT_EQ(t[2].first_attempt.only_second, 4);
    // The knob: mdp at cost 2 against graph.
    EXPECT_EQ(t[3].first.planner, Planner::kMdp);
    EXPECT_DOUBLE_EQ(t[3].first.off_plan_cost, 2.0);
    EXPECT_EQ(t[3].second.planner, Planner::kGraph);
    EXPECT_EQ(t[3].first_attempt.only_first, 3);
    EXPECT_DOUBLE_EQ(t[3].robot_seconds.median_difference, 1.0);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(t[i].pairs, 8);
  }
}

TEST(PlanStatistics, TestsPairTheSummariesTheirKeysName) {
  std::vector<PlanTrialResult> model = one_model("static");
  for (PlanTrialResult& r : one_model("wandering-x")) model.push_back(r);
  expect_named_pairs(tests_of({model}));
  // The planners run in another order (scenarios too): the same tests, pair for pair.
  std::vector<PlanTrialResult> shuffled = model;
  std::reverse(shuffled.begin(), shuffled.end());
  std::rotate(shuffled.begin(), shuffled.begin() + 3, shuffled.end());
  expect_named_pairs(tests_of({shuffled}));
  // And a second model that ran them in yet another order pools by key, not by place.
  std::vector<PlanTrialResult> other = model;
  std::swap(other[0], other[5]);
  std::swap(other[1], other[6]);
  const std::vector<PairedComparison> pooled = tests_of({shuffled, other});
  ASSERT_EQ(pooled.size(), 8u);
  EXPECT_EQ(pooled[0].pairs, 16);
  EXPECT_EQ(pooled[0].first_attempt.only_first, 16);
  EXPECT_EQ(pooled[2].first_attempt.only_second, 8);
}

TEST(PlanStatistics, SummariesComeInTheFirstModelsOrderEachPooledByKey) {
  const std::vector<PlanTrialResult> first = one_model("static");
  std::vector<PlanTrialResult> second = first;
  std::reverse(second.begin(), second.end());
  second[0].runs.pop_back();  // the second model's mdp at cost 2 ran one trial fewer
  summarise_trials(second[0], 0, 7, false);
  const std::vector<PlannerSummary> summaries = pool_by_key({&first, &second});
  ASSERT_EQ(summaries.size(), 4u);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(summaries[i].key, key_of(first[i]));
  const PlannerSummary& knob = summary_of(summaries, {"static", Planner::kMdp, 2.0});
  EXPECT_EQ(knob.pooled.trials, 15);
  EXPECT_EQ(knob.pooled.first_attempt_success, 6);
  EXPECT_EQ(knob.run_model, (std::vector<int>{0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1}));
  ASSERT_EQ(knob.reach_rate.size(), 2u);
  EXPECT_EQ(summary_of(summaries, {"static", Planner::kGraph, 0.0}).pooled.first_attempt_success,
            0);
  // A key nobody ran, and models that ran different things, are refused by name.
  try {
    summary_of(summaries, {"moving-obstacles", Planner::kPrm, 0.0});
    ADD_FAILURE() << "a key without a summary was found";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("moving-obstacles: prm"), std::string::npos) << e.what();
  }
  std::vector<PlanTrialResult> missing = first;
  missing.back().off_plan_cost = 3.0;
  EXPECT_THROW(pool_by_key({&first, &missing}), std::invalid_argument);
  // Summaries of two scenarios are never paired.
  const std::vector<PlanTrialResult> elsewhere = one_model("wandering-x");
  const std::vector<PlannerSummary> both = pool_by_key({&elsewhere});
  EXPECT_THROW(paired_test(summaries[0], both[1]), std::invalid_argument);
}

}  // namespace
}  // namespace curious::evaluation
