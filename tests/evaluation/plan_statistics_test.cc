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
  return paired_tests(
      summaries, comparison_test_pairs({"static", "wandering-x"},
                                       {Planner::kMdp, Planner::kGraph, Planner::kPrm}, {2.0}));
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

TEST(PlanStatistics, TestsOnlyThePlannersThatRanAndEachAgainstTheDirectMove) {
  const auto planners_of = [](const std::vector<TestPair>& tests) {
    std::vector<std::pair<Planner, Planner>> out;
    for (const TestPair& t : tests) out.push_back({t.first.planner, t.second.planner});
    return out;
  };
  using P = std::vector<std::pair<Planner, Planner>>;
  const std::vector<Planner> before_rrt = {Planner::kDirect, Planner::kMdp, Planner::kGraph,
                                           Planner::kPrm};
  EXPECT_EQ(planners_of(comparison_test_pairs({"static"}, before_rrt, {})),
            (P{{Planner::kMdp, Planner::kGraph},
               {Planner::kMdp, Planner::kPrm},
               {Planner::kGraph, Planner::kPrm},
               {Planner::kMdp, Planner::kDirect},
               {Planner::kGraph, Planner::kDirect},
               {Planner::kPrm, Planner::kDirect}}));
  // rrt-connect, among all: against mdp and graph as prm is, and against the direct move.
  EXPECT_EQ(planners_of(comparison_test_pairs({"static"}, all_planners(), {})),
            (P{{Planner::kMdp, Planner::kGraph},
               {Planner::kMdp, Planner::kPrm},
               {Planner::kGraph, Planner::kPrm},
               {Planner::kMdp, Planner::kRrtConnect},
               {Planner::kGraph, Planner::kRrtConnect},
               {Planner::kMdp, Planner::kDirect},
               {Planner::kGraph, Planner::kDirect},
               {Planner::kPrm, Planner::kDirect},
               {Planner::kRrtConnect, Planner::kDirect}}));
  EXPECT_EQ(
      planners_of(comparison_test_pairs({"static"}, {Planner::kGraph, Planner::kDirect}, {1.0})),
      (P{{Planner::kGraph, Planner::kDirect}}));
  EXPECT_TRUE(comparison_test_pairs({"static"}, {Planner::kDirect}, {}).empty());
}

// Trial t at query distance t % 3 (and no path for t = 7), reached unless t is odd; the
// failures by cause add up per bin.
TEST(PlanStatistics, SummariesPerQueryDistanceAddUpToTheWhole) {
  PlanTrialResult result;
  result.scenario = "static";
  result.planner = Planner::kDirect;
  for (int t = 0; t < 8; ++t) {
    TrialRun run;
    run.pair = t;
    run.start = t;
    run.goal = 100 + t;
    if (t != 7) run.distance = 1 + t % 3;
    run.reached = t % 2 == 0;
    run.reached_within_tolerance = t % 4 == 0;
    run.first_attempt = run.reached;
    run.steps = 1;
    run.off_plan_steps = run.reached ? 0 : 1;
    run.robot_seconds = 1.0 + t;
    run.cause = run.reached ? "" : (t == 1 ? "blocked" : "timeout");
    result.runs.push_back(run);
  }
  result.skipped_distances = {2, std::nullopt};
  result.goals_skipped = 2;
  summarise_trials(result, 0, 0, false);
  EXPECT_EQ(result.reached, 4);
  EXPECT_EQ(result.reached_within_tolerance, 2);
  EXPECT_DOUBLE_EQ(result.within_tolerance_rate, 0.25);
  ASSERT_EQ(result.by_distance.size(), 4u);
  const std::vector<std::optional<int>> distances = {1, 2, 3, std::nullopt};
  int trials = 0, skipped = 0;
  for (size_t b = 0; b < 4; ++b) {
    const PlanTrialResult& bin = result.by_distance[b];
    EXPECT_TRUE(bin.distance_bin);
    EXPECT_EQ(bin.distance, distances[b]);
    EXPECT_TRUE(bin.by_distance.empty());
    EXPECT_EQ(bin.planner, Planner::kDirect);
    EXPECT_EQ(bin.scenario, "static");
    int failed = 0;
    for (const auto& [cause, count] : bin.failures) failed += count;
    EXPECT_EQ(failed, bin.trials - bin.reached);
    for (const TrialRun& run : bin.runs) EXPECT_EQ(run.distance, distances[b]);
    trials += bin.trials;
    skipped += bin.goals_skipped;
  }
  EXPECT_EQ(trials, 8);
  EXPECT_EQ(skipped, 2);
  // Distance 1: trials 0, 3, 6 (0 and 6 reached, 3 timed out); 2: trials 1, 4 (1 blocked).
  EXPECT_EQ(result.by_distance[0].trials, 3);
  EXPECT_EQ(result.by_distance[0].reached, 2);
  EXPECT_EQ(result.by_distance[0].failures.at("timeout"), 1);
  EXPECT_EQ(result.by_distance[1].failures.at("blocked"), 1);
  EXPECT_EQ(result.by_distance[1].goals_skipped, 1);
  EXPECT_EQ(result.by_distance[3].trials, 1);  // trial 7, no path
  EXPECT_EQ(result.by_distance[3].goals_skipped, 1);
  // Pooled over two models, the bins hold both models' trials.
  const std::vector<PlanTrialResult> a = {result}, b = {result};
  const std::vector<PlannerSummary> pooled = pool_by_key({&a, &b});
  ASSERT_EQ(pooled.size(), 1u);
  EXPECT_EQ(pooled[0].pooled.by_distance[0].trials, 6);
  EXPECT_EQ(pooled[0].pooled.by_distance[1].goals_skipped, 2);
}

}  // namespace
}  // namespace curious::evaluation
