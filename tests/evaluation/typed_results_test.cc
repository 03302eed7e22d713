// The evaluation layer's typed edges, without a robot: planner names, and the JSON the
// results become (the keys `curious plan`, `check-safety` and planners.json have always had).
#include <gtest/gtest.h>

#include <array>
#include <set>
#include <stdexcept>
#include <string>

#include "evaluation/plan_report.h"
#include "evaluation/plan_trials.h"
#include "evaluation/safety_check.h"

namespace curious::evaluation {
namespace {

std::set<std::string> keys_of(const nlohmann::json& object) {
  std::set<std::string> keys;
  for (const auto& [key, value] : object.items()) keys.insert(key);
  return keys;
}

std::string error_of_parse(const std::string& name) {
  try {
    parse_planner(name);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Planner, NamesRoundTripAndUnknownNamesAreRefused) {
  for (Planner planner :
       {Planner::kMdp, Planner::kGraph, Planner::kPrm, Planner::kDirect, Planner::kRrtConnect}) {
    EXPECT_EQ(parse_planner(planner_name(planner)), planner);
  }
  EXPECT_STREQ(planner_name(Planner::kMdp), "mdp");
  EXPECT_STREQ(planner_name(Planner::kGraph), "graph");
  EXPECT_STREQ(planner_name(Planner::kPrm), "prm");
  EXPECT_STREQ(planner_name(Planner::kDirect), "direct");
  EXPECT_STREQ(planner_name(Planner::kRrtConnect), "rrt-connect");
  const std::string known = " (known: direct, mdp, graph, prm, rrt-connect)";
  EXPECT_EQ(error_of_parse("astar"), "unknown planner 'astar'" + known);
  EXPECT_EQ(error_of_parse(""), "unknown planner ''" + known);
  EXPECT_EQ(error_of_parse("MDP"), "unknown planner 'MDP'" + known);
  EXPECT_EQ(error_of_parse("rrt"), "unknown planner 'rrt'" + known);
  EXPECT_EQ(all_planners(), (std::vector<Planner>{Planner::kDirect, Planner::kMdp, Planner::kGraph,
                                                  Planner::kPrm, Planner::kRrtConnect}));
  EXPECT_TRUE(is_geometric(Planner::kPrm));
  EXPECT_TRUE(is_geometric(Planner::kRrtConnect));
  EXPECT_FALSE(is_geometric(Planner::kGraph));
  EXPECT_FALSE(is_geometric(Planner::kDirect));
}

TEST(Belief, NamesRoundTripAndUnknownNamesAreRefused) {
  for (Belief belief : {Belief::kObserved, Belief::kExplorer}) {
    EXPECT_EQ(parse_belief(belief_name(belief)), belief);
  }
  EXPECT_STREQ(belief_name(Belief::kObserved), "observed");
  EXPECT_EQ(PlanTrialOptions().belief, Belief::kObserved);
  try {
    parse_belief("hopeful");
    ADD_FAILURE() << "an unknown belief was parsed";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown belief 'hopeful' (known: observed, explorer)");
  }
}

PlanTrialResult two_trials() {
  PlanTrialResult result;
  result.planner = Planner::kGraph;
  result.agent = "right_arm";
  result.model = "run/model.json";
  result.scene = "alone";
  result.scenario = "static";
  result.seed = 7;
  result.trials = 2;
  result.reached = 1;
  result.reach_rate = 0.5;
  result.first_attempt_success = 0;
  result.first_attempt_rate = 0.0;
  result.off_plan_step_share = 10.0 / 19.0;
  result.mean_steps = 3.0;
  result.mean_robot_seconds = 4.25;
  result.robot_seconds_quartiles = std::array<double, 3>{4.25, 4.25, 4.25};
  result.contacts = 2;
  result.trials_with_contact = 1;
  result.plan_wall_ms = 0.125;
  result.start_redraws = 1;
  result.goals_projected = 1;
  TrialRun reached;
  reached.start = 10;
  reached.goal = 20;
  reached.reached = true;
  reached.steps = 3;
  reached.off_plan_steps = 1;
  reached.graph_steps = 2;
  reached.robot_seconds = 4.25;
  reached.plan_wall_ms = 0.1;
  TrialRun failed = reached;
  failed.pair = 1;
  failed.start = 11;
  failed.goal = 21;
  failed.reached = false;
  failed.steps = 16;
  failed.off_plan_steps = 9;
  failed.contacts = 2;
  failed.goal_projected = true;
  failed.robot_seconds = 30.5;
  failed.cause = "step limit";
  failed.set_aside = 9;
  failed.path = {{22, 11, "blocked", {1.5, 2.0, -3.0, 40.0}}};
  result.runs = {reached, failed};
  result.failed_trials = {{1, 11, 21, 12, 16, "step limit"}};
  result.failures = {{"step limit", 1}};
  return result;
}

TEST(PlanTrialResultJson, HasExactlyTheDocumentedKeysAndValues) {
  const nlohmann::json j = to_json(two_trials());
  EXPECT_EQ(keys_of(j), (std::set<std::string>{"agent",
                                               "belief",
                                               "by_distance",
                                               "contacts",
                                               "disturb",
                                               "failed_trials",
                                               "failures",
                                               "first_attempt_rate",
                                               "first_attempt_success",
                                               "goals_projected",
                                               "goals_skipped",
                                               "mean_robot_seconds",
                                               "mean_steps",
                                               "min_distance",
                                               "model",
                                               "off_plan_step_share",
                                               "plan_wall_ms",
                                               "planner",
                                               "queries",
                                               "reach_rate",
                                               "reached",
                                               "reached_within_tolerance",
                                               "replans",
                                               "robot_seconds_quartiles",
                                               "runs",
                                               "scenario",
                                               "scene",
                                               "seed",
                                               "start_redraws",
                                               "timeouts",
                                               "tolerance_deg",
                                               "trials",
                                               "trials_with_contact",
                                               "within_tolerance_rate"}));
  EXPECT_EQ(j["belief"], "observed");
  EXPECT_EQ(j["planner"], "graph");
  EXPECT_EQ(j["scenario"], "static");
  EXPECT_EQ(j["disturb"], "none");
  EXPECT_EQ(j["seed"], 7);
  EXPECT_EQ(j["reach_rate"], 0.5);
  EXPECT_EQ(j["mean_steps"], 3.0);
  EXPECT_EQ(j["start_redraws"], 1);
  EXPECT_EQ(j["goals_projected"], 1);
  EXPECT_EQ(j["failures"], nlohmann::json::parse(R"({"step limit": 1})"));
  EXPECT_EQ(j["robot_seconds_quartiles"], nlohmann::json::parse("[4.25, 4.25, 4.25]"));
  ASSERT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(keys_of(j["runs"][1]),
            (std::set<std::string>{
                "cause",          "contacts",      "distance",       "final_distance_deg",
                "first_attempt",  "goal",          "goal_projected", "graph_steps",
                "off_plan_steps", "pair",          "path",           "set_aside",
                "plan_wall_ms",   "queries",       "reached",        "reached_within_tolerance",
                "replans",        "robot_seconds", "start",          "start_redraws",
                "steps",          "timeouts",      "validity_checks"}));
  EXPECT_TRUE(j["runs"][1]["distance"].is_null());  // no path recorded
  EXPECT_EQ(j["runs"][1]["off_plan_steps"], 9);
  EXPECT_EQ(j["first_attempt_rate"], 0.0);
  EXPECT_EQ(j["runs"][1]["start"], 11);
  EXPECT_EQ(j["runs"][1]["reached"], false);
  EXPECT_EQ(j["runs"][1]["cause"], "step limit");
  EXPECT_EQ(j["runs"][1]["robot_seconds"], 30.5);
  EXPECT_EQ(j["runs"][1]["set_aside"], 9);
  EXPECT_EQ(j["runs"][1]["path"], nlohmann::json::parse(
                                      R"([{"aimed": 22, "state": 11, "end": "blocked",
                                           "deg": [1.5, 2.0, -3.0, 40.0]}])"));
  ASSERT_EQ(j["failed_trials"].size(), 1u);
  EXPECT_EQ(keys_of(j["failed_trials"][0]),
            (std::set<std::string>{"cause", "final_state", "goal", "start", "steps", "trial"}));
  EXPECT_EQ(j["failed_trials"][0]["final_state"], 12);
  // mdp carries its knob.
  PlanTrialResult mdp = two_trials();
  mdp.planner = Planner::kMdp;
  mdp.off_plan_cost = 0.3;
  EXPECT_EQ(to_json(mdp)["off_plan_cost"], 0.3);
}

TEST(PlanTrialResultJson, EachDistanceBinHasTheOverallKeysAndItsDistance) {
  PlanTrialResult result = two_trials();
  result.belief = Belief::kExplorer;
  result.runs[0].distance = 3;
  summarise_trials(result, 0, 0, false);
  const nlohmann::json j = to_json(result);
  EXPECT_EQ(j["belief"], "explorer");
  EXPECT_FALSE(j.contains("distance"));
  ASSERT_EQ(j["by_distance"].size(), 2u);
  std::set<std::string> expected = keys_of(j);
  for (const char* key : {"runs", "failed_trials", "by_distance"}) expected.erase(key);
  expected.insert("distance");
  for (const auto& bin : j["by_distance"]) EXPECT_EQ(keys_of(bin), expected);
  EXPECT_EQ(j["by_distance"][0]["distance"], 3);
  EXPECT_EQ(j["by_distance"][0]["reached"], 1);
  EXPECT_EQ(j["by_distance"][0]["belief"], "explorer");
  EXPECT_TRUE(j["by_distance"][1]["distance"].is_null());
  EXPECT_EQ(j["by_distance"][1]["failures"], nlohmann::json::parse(R"({"step limit": 1})"));
}

TEST(PlanTrialResultJson, OptionalPartsAppearOnlyWhenSet) {
  PlanTrialResult result = two_trials();
  result.reached = 0;
  result.mean_steps.reset();
  result.mean_robot_seconds.reset();
  nlohmann::json j = to_json(result);
  EXPECT_TRUE(j["mean_steps"].is_null());
  EXPECT_TRUE(j["mean_robot_seconds"].is_null());
  EXPECT_FALSE(j.contains("build"));
  EXPECT_FALSE(j.contains("query_validity_checks"));
  EXPECT_FALSE(j.contains("disturb_moves"));

  result.planner = Planner::kPrm;
  result.scene = "table";
  result.disturb_part = "torso";
  result.disturb_moves = 9;
  result.query_validity_checks = 396.5;
  result.build = planning::PrmBuildCost{259241, 1.5, 1003, 7631, 1};
  j = to_json(result);
  EXPECT_EQ(j["planner"], "prm");
  EXPECT_EQ(j["disturb"], "torso");
  EXPECT_EQ(j["disturb_moves"], 9);
  EXPECT_FALSE(j.contains("torso_moves"));  // named for its role, not a robot's part
  EXPECT_EQ(j["query_validity_checks"], 396.5);
  EXPECT_EQ(keys_of(j["build"]), (std::set<std::string>{"components", "edges", "validity_checks",
                                                        "vertices", "wall_s"}));
  EXPECT_EQ(j["build"]["validity_checks"], 259241);
  EXPECT_EQ(j["build"]["edges"], 7631);
  EXPECT_EQ(j["build"]["wall_s"], 1.5);
}

TEST(PlannerComparisonJson, HoldsEachModelsPairsThePooledRunsAndTheTests) {
  PlannerComparison comparison;
  comparison.agent = "right_arm";
  comparison.trials = 2;
  comparison.seed = 3;
  comparison.models = {{"run", "run/model.json", 3, {{10, 20}, {11, 21}}, {two_trials()}}};
  PlannerSummary summary;
  summary.key.planner = Planner::kGraph;
  summary.key.scenario = "static";
  summary.pooled = two_trials();
  summary.reach_rate = {0.5};
  summary.first_attempt_rate = {0.0};
  summary.off_plan_step_share = {std::nullopt};
  summary.mean_robot_seconds = {4.25};
  comparison.summaries = {summary};
  PairedComparison test;
  test.first.scenario = test.second.scenario = "static";
  test.second.planner = Planner::kGraph;
  test.pairs = 2;
  test.first_attempt = {1, 0, 1.0};
  comparison.tests = {test};
  comparison.skipped = {"moving-obstacles: no moving bodies"};
  const nlohmann::json j = to_json(comparison);
  EXPECT_EQ(keys_of(j), (std::set<std::string>{"agent", "models", "runs", "seed", "skipped",
                                               "tests", "trials"}));
  EXPECT_EQ(j["models"][0]["pairs"], nlohmann::json::parse("[[10, 20], [11, 21]]"));
  EXPECT_EQ(j["models"][0]["seed"], 3);
  EXPECT_EQ(j["models"][0]["runs"][0]["runs"].size(), 2u);
  ASSERT_EQ(j["runs"].size(), 1u);
  EXPECT_EQ(j["runs"][0]["planner"], "graph");
  EXPECT_FALSE(j["runs"][0].contains("runs"));  // the trials are the models'
  EXPECT_TRUE(j["runs"][0]["per_model"]["off_plan_step_share"][0].is_null());
  EXPECT_EQ(j["tests"][0]["mcnemar"]["only_first"], 1);
  EXPECT_EQ(j["tests"][0]["first"], "mdp");
  EXPECT_EQ(j["skipped"].size(), 1u);
}

TEST(SafetyCheckResultJson, HasExactlyTheDocumentedKeys) {
  SafetyCheckResult result;
  result.attractors = 30;
  result.settled = 28;
  result.timeouts = 2;
  result.joint_limit_violations = 0;
  result.constraint_violations = 1;
  result.max_penetration_mm = 0.25;
  result.wall_seconds = 1.5;
  result.robot_seconds = 120.0;
  result.worst = {"r_elbow", 0.1, "r_cable_1", 1.25, "r_hand|table", {12, 14}};
  const nlohmann::json j = to_json(result);
  EXPECT_EQ(keys_of(j),
            (std::set<std::string>{"attractors", "blocked", "constraint_violations",
                                   "joint_limit_violations", "max_penetration_mm", "robot_seconds",
                                   "settled", "timeouts", "wall_seconds", "worst"}));
  EXPECT_EQ(keys_of(j["worst"]),
            (std::set<std::string>{"constraint", "constraint_excess_deg", "joint",
                                   "joint_excess_deg", "penetration_pair", "penetration_actions"}));
  EXPECT_EQ(j["attractors"], 30);
  EXPECT_EQ(j["constraint_violations"], 1);
  EXPECT_EQ(j["worst"]["penetration_pair"], "r_hand|table");
  EXPECT_EQ(j["worst"]["penetration_actions"], nlohmann::json::array({12, 14}));
  EXPECT_EQ(j["worst"]["constraint_excess_deg"], 1.25);
}

}  // namespace
}  // namespace curious::evaluation
