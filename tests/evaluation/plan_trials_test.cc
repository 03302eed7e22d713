// The learned model as a motion planner on the simulated iCub: start/goal pairs from a seed,
// the mdp, graph and prm planners executed through the reactive layer, the PRM's validity
// check, the planner comparison's files, and the errors a person can run into.
//
// The model comes from a model file written here in which every state-action was tried once
// and reached its goal: what a long exploration of the unobstructed arm learns almost
// everywhere, without spending a minute exploring.
#include "evaluation/plan_trials.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <set>
#include <sstream>

#include "agent/model_io.h"
#include "cli/figure_scripts.h"
#include "common/shipped.h"
#include "evaluation/plan_report.h"
#include "evaluation/plan_validity.h"
#include "evaluation/planner_comparison.h"
#include "exploration/exploration.h"
#include "exploration/part_agent.h"
#include "exploration/world.h"
#include "planning/prm_planner.h"

namespace curious::evaluation {
namespace {
namespace fs = std::filesystem;
using namespace curious::experiments;
using testing_support::shipped;
using testing_support::shipped_agent;
using testing_support::shipped_rig;

// ctest runs each test in a process of its own, two at a time: a directory several tests
// make (the shared arm run) must be this process's alone.
fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::path(testing::TempDir()) / ("plan_trials_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The arm agent's metadata as an exploration writes it, from the robot itself.
nlohmann::json arm_metadata(const AgentSpec& spec) {
  Rig rig = shipped_rig("single-arm");
  PartAgent part(spec.name, *rig.controller, spec.part, spec.learned_joints);
  nlohmann::json metadata = part.metadata();
  metadata["experiment"] = "single-arm";
  metadata["explorer"] = "curious";
  metadata["seed"] = 1;
  metadata["scene"] = "alone";
  return metadata;
}

// Every state-action tried once, each reaching its intended goal.
agent::TransitionModel all_succeed(int dims) {
  agent::TransitionModel model(agent::StateSpace::lattice(dims));
  model.initialise_optimistic();
  const agent::StateSpace& space = model.space();
  for (int s = 0; s < space.num_states(); ++s) {
    for (int a = 0; a < space.k(); ++a) model.observe(s, a, space.goal(s, a));
  }
  return model;
}

const fs::path& arm_run() {
  static const fs::path dir = [] {
    const fs::path d = fresh_dir("arm_run");
    agent::save_model((d / "model.json").string(), "right_arm", all_succeed(4),
                      arm_metadata(shipped_agent("single-arm", "right_arm")));
    return d;
  }();
  return dir;
}

PrmTrialOptions small_prm() {
  PrmTrialOptions prm;
  prm.vertices = 300;
  prm.resolution_deg = 2.0;
  return prm;
}

PlanTrialOptions trial_options(const std::string& planner, int trials) {
  PlanTrialOptions options;
  options.run_dir = arm_run().string();
  options.planner = parse_planner(planner);
  options.trials = trials;
  options.seed = 5;
  options.prm = small_prm();
  return options;
}

std::string error_of(const PlanTrialOptions& options) {
  try {
    run_plan_trials(options);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(TrialPairs, SameSeedSamePairsAmongVisitedStates) {
  agent::TransitionModel model(agent::StateSpace::lattice(4));
  model.initialise_optimistic();
  // Only states 3, 7, 9 and 40 are ever visited.
  for (int a = 0; a < 4; ++a) model.observe(0, a, std::vector<int>{3, 7, 9, 40}[a]);
  const auto pairs = draw_trial_pairs(model, std::nullopt, 30, 11);
  EXPECT_EQ(pairs, draw_trial_pairs(model, std::nullopt, 30, 11));
  EXPECT_NE(pairs, draw_trial_pairs(model, std::nullopt, 30, 12));
  const std::set<int> visited = {3, 7, 9, 40};
  std::set<int> goals;
  for (const TrialPair& pair : pairs) {
    EXPECT_TRUE(visited.count(pair.start)) << pair.start;
    EXPECT_TRUE(visited.count(pair.goal)) << pair.goal;
    EXPECT_NE(pair.start, pair.goal);
    goals.insert(pair.goal);
  }
  EXPECT_GT(goals.size(), 2u);
  for (const TrialPair& pair : draw_trial_pairs(model, 7, 10, 1)) {
    EXPECT_EQ(pair.goal, 7);
    EXPECT_NE(pair.start, 7);
  }
  agent::TransitionModel lonely(agent::StateSpace::lattice(2));
  lonely.initialise_optimistic();
  lonely.observe(0, 0, 4);
  EXPECT_THROW(draw_trial_pairs(lonely, std::nullopt, 3, 1), std::invalid_argument);
}

TEST(PlanTrials, MdpReachesGoalsOnTheStaticArm) {
  const nlohmann::json result = to_json(run_plan_trials(trial_options("mdp", 5)));
  EXPECT_EQ(result["planner"], "mdp");
  EXPECT_EQ(result["scene"], "alone");
  EXPECT_EQ(result["disturb"], "none");
  EXPECT_EQ(result["trials"], 5);
  EXPECT_EQ(result["reached"], 5) << result["failures"].dump();
  EXPECT_TRUE(result["failures"].empty());
  EXPECT_GE(result["mean_steps"].get<double>(), 1.0);
  EXPECT_GT(result["mean_robot_seconds"].get<double>(), 0.5);
  EXPECT_TRUE(std::isfinite(result["plan_wall_ms"].get<double>()));  // a timing: present
  EXPECT_FALSE(result.contains("build"));
  ASSERT_EQ(result["runs"].size(), 5u);
  for (const auto& run : result["runs"]) {
    // Closed loop on a model where every action works: the graph distance, give or take a
    // deflection.
    EXPECT_LE(run["steps"].get<int>(), 3 * run["graph_steps"].get<int>() + 10);
    EXPECT_GE(run["steps"].get<int>(), run["graph_steps"].get<int>());
  }
  // First attempts: the reached trials with no step ending off its intended state.
  int first_attempts = 0;
  for (const auto& run : result["runs"]) {
    ASSERT_TRUE(run["off_plan_steps"].is_number_integer());
    const int off_plan = run["off_plan_steps"].get<int>();
    EXPECT_GE(off_plan, 0);
    EXPECT_LE(off_plan, run["steps"].get<int>());
    first_attempts += run["reached"].get<bool>() && off_plan == 0 ? 1 : 0;
  }
  EXPECT_DOUBLE_EQ(result["first_attempt_rate"].get<double>(), first_attempts / 5.0);
  EXPECT_GE(first_attempts, 1);

  // The pairs come from the seed, whichever planner runs them.
  const nlohmann::json graph = to_json(run_plan_trials(trial_options("graph", 5)));
  EXPECT_EQ(graph["planner"], "graph");
  for (size_t t = 0; t < 5; ++t) {
    EXPECT_EQ(graph["runs"][t]["start"], result["runs"][t]["start"]);
    EXPECT_EQ(graph["runs"][t]["goal"], result["runs"][t]["goal"]);
  }
}

TEST(PlanTrials, FixedGoal) {
  PlanTrialOptions options = trial_options("mdp", 2);
  options.goal = "40";
  const nlohmann::json result = to_json(run_plan_trials(options));
  for (const auto& run : result["runs"]) EXPECT_EQ(run["goal"], 40);
  EXPECT_EQ(result["reached"], 2);
}

// The direct move: one action to the goal's configuration on the same pairs as every other
// planner, measured with the same record, its failures by how the action ended.
TEST(PlanTrials, TheDirectMoveIsOneActionToTheGoalOnTheSamePairs) {
  const PlanTrialResult result = run_plan_trials(trial_options("direct", 4));
  const nlohmann::json j = to_json(result);
  EXPECT_EQ(j["planner"], "direct");
  EXPECT_FALSE(j.contains("off_plan_cost"));
  EXPECT_FALSE(j.contains("build"));
  EXPECT_EQ(j["belief"], "observed");
  EXPECT_EQ(j["queries"], 0);
  const agent::LoadedModel loaded = agent::load_model((arm_run() / "model.json").string());
  const std::vector<TrialPair> pairs = draw_trial_pairs(loaded.model, std::nullopt, 4, 5);
  ASSERT_EQ(result.runs.size(), 4u);
  QueryDistances distances(loaded.model);
  int within = 0;
  for (size_t t = 0; t < 4; ++t) {
    const TrialRun& run = result.runs[t];
    EXPECT_EQ(run.goal, pairs[t].goal);
    EXPECT_EQ(run.steps, 1);
    EXPECT_EQ(run.queries, 0);
    EXPECT_EQ(run.first_attempt, run.reached);
    EXPECT_EQ(run.off_plan_steps, run.reached ? 0 : 1);
    EXPECT_GT(run.robot_seconds, 0.0);
    EXPECT_EQ(run.distance, distances(run.start, run.goal));
    EXPECT_EQ(run.reached_within_tolerance, run.final_distance_deg <= 5.0);
    within += run.reached_within_tolerance ? 1 : 0;
    if (!run.reached) {
      EXPECT_TRUE(run.cause == "blocked" || run.cause == "timeout" ||
                  run.cause == "settled elsewhere")
          << run.cause;
    }
  }
  EXPECT_EQ(result.reached_within_tolerance, within);
  // In free space the attractor on the goal's sample ends there, within a few degrees.
  EXPECT_GE(result.reached, 3) << j["failures"].dump();
  int failed = 0;
  for (const auto& [cause, count] : result.failures) failed += count;
  EXPECT_EQ(failed, result.trials - result.reached);
}

// Long queries: every pair at least min_distance tried actions apart, and a distance that
// no visited pair has refused in one line before the robot exists.
TEST(PlanTrials, MinDistanceDrawsLongQueriesOrSaysHowFarTheFarthestIs) {
  PlanTrialOptions options = trial_options("direct", 3);
  options.min_distance = 3;
  const PlanTrialResult result = run_plan_trials(options);
  ASSERT_EQ(result.runs.size(), 3u);
  for (const TrialRun& run : result.runs) {
    ASSERT_TRUE(run.distance.has_value());
    EXPECT_GE(*run.distance, 3);
    EXPECT_GE(run.graph_steps, 3);  // every action was tried: the two graphs agree
  }
  EXPECT_EQ(to_json(result)["min_distance"], 3);
  int binned = 0;
  for (const PlanTrialResult& bin : result.by_distance) {
    EXPECT_GE(*bin.distance, 3);
    binned += bin.trials;
  }
  EXPECT_EQ(binned, 3);
  options.min_distance = 50;
  const std::string message = error_of(options);
  EXPECT_NE(message.find("min_distance 50"), std::string::npos) << message;
  EXPECT_NE(message.find("the farthest is"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  options.min_distance = -1;
  EXPECT_NE(error_of(options).find("min_distance must be a whole number >= 0"), std::string::npos);
  options = trial_options("direct", 1);
  options.tolerance_deg = 0.0;
  EXPECT_NE(error_of(options).find("tolerance_deg must be"), std::string::npos);
}

// What the planner believes: with the observed belief a state-action never tried is no
// part of any plan, so a goal only untried actions lead to has no way to it; the
// explorer's belief takes those actions at their optimistic start-up estimate.
TEST(PlanTrials, TheObservedBeliefLeavesUntriedActionsOutOfPlans) {
  const int goal = 40;  // the middle of the 3^4 lattice
  agent::TransitionModel model(agent::StateSpace::lattice(4));
  model.initialise_optimistic();
  const agent::StateSpace& space = model.space();
  for (int s = 0; s < space.num_states(); ++s) {
    for (int a = 0; a < space.k(); ++a) {
      if (space.goal(s, a) != goal) model.observe(s, a, space.goal(s, a));
    }
  }
  const fs::path run = fresh_dir("untried_run");
  agent::save_model((run / "model.json").string(), "right_arm", model,
                    arm_metadata(shipped_agent("single-arm", "right_arm")));
  for (const char* planner : {"graph", "mdp"}) {
    PlanTrialOptions options = trial_options(planner, 1);
    options.run_dir = run.string();
    options.goal = std::to_string(goal);
    const PlanTrialResult observed = run_plan_trials(options);
    ASSERT_EQ(observed.runs.size(), 1u);
    EXPECT_EQ(observed.runs[0].steps, 0) << planner;
    EXPECT_EQ(observed.runs[0].cause, "no action from here") << planner;
    EXPECT_FALSE(observed.runs[0].distance.has_value()) << planner;
    EXPECT_EQ(to_json(observed)["belief"], "observed");
    options.belief = Belief::kExplorer;
    const PlanTrialResult explorer = run_plan_trials(options);
    EXPECT_GE(explorer.runs[0].steps, 1) << planner;
    EXPECT_NE(explorer.runs[0].cause, "no action from here") << planner;
    EXPECT_EQ(to_json(explorer)["belief"], "explorer");
  }
}

// In the shelf scene with a model that believes every step arrives, the shelf blocks some
// of them. A step that ended off plan is set aside for the rest of its trial: no trial
// takes a state-action again from the state where it failed, every off-plan step is one
// set aside, and each run's path holds every step. Before the set-aside, the closed loop
// repeated a blocked step until the step limit.
TEST(PlanTrials, AStepThatFailedIsNotRetriedInItsTrial) {
  const AgentSpec arm = shipped_agent("shelf", "right_arm");
  Rig rig = shipped_rig("shelf");
  PartAgent part(arm.name, *rig.controller, arm.part, arm.learned_joints);
  nlohmann::json metadata = part.metadata();
  metadata["experiment"] = "shelf";
  metadata["explorer"] = "curious";
  metadata["seed"] = 1;
  metadata["scene"] = "shelf";
  const fs::path run = fresh_dir("shelf_believer");
  agent::save_model((run / "model.json").string(), "right_arm", all_succeed(4), metadata);
  int off_plan = 0;
  for (const char* planner : {"graph", "mdp"}) {
    PlanTrialOptions options = trial_options(planner, 6);
    options.run_dir = run.string();
    options.min_distance = 3;
    const PlanTrialResult result = run_plan_trials(options);
    for (const TrialRun& trial : result.runs) {
      ASSERT_EQ(trial.path.size(), static_cast<size_t>(trial.steps)) << planner;
      EXPECT_EQ(trial.set_aside, trial.off_plan_steps) << planner << " pair " << trial.pair;
      std::set<std::pair<int, int>> failed;
      int state = trial.start;
      for (const TrialStep& step : trial.path) {
        EXPECT_FALSE(failed.count({state, step.aimed}))
            << planner << " pair " << trial.pair << " retried " << state << " -> " << step.aimed;
        if (step.state != step.aimed) failed.insert({state, step.aimed});
        EXPECT_EQ(step.deg.size(), 4u);
        state = step.state;
      }
      off_plan += trial.off_plan_steps;
    }
  }
  // The shelf did block steps the model believed in, or the test shows nothing.
  EXPECT_GT(off_plan, 0);
}

TEST(PlanTrials, PrmBuildsOnceAndExecutesItsPaths) {
  const nlohmann::json result = to_json(run_plan_trials(trial_options("prm", 4)));
  EXPECT_EQ(result["planner"], "prm");
  ASSERT_TRUE(result.contains("build"));
  EXPECT_GE(result["build"]["vertices"].get<int>(), 300);
  EXPECT_GT(result["build"]["edges"].get<int>(), 300);
  EXPECT_GT(result["build"]["validity_checks"].get<std::uint64_t>(), 1000u);
  EXPECT_TRUE(std::isfinite(result["build"]["wall_s"].get<double>()));  // a timing: present
  EXPECT_GT(result["query_validity_checks"].get<double>(), 0.0);
  EXPECT_GE(result["reached"].get<int>(), 2) << result["failures"].dump();
  // Its steps aim at waypoints: off plan when one ends elsewhere than the waypoint's state,
  // and then it plans again from where the arm is.
  int first_attempts = 0;
  for (const auto& run : result["runs"]) {
    const int off_plan = run["off_plan_steps"].get<int>();
    EXPECT_LE(off_plan, run["steps"].get<int>());
    if (run["reached"]) {
      EXPECT_GE(run["steps"].get<int>(), 1);
      // Each off-plan step that was not the last one asked for a new path.
      EXPECT_LE(run["replans"].get<int>(), off_plan);
    }
    EXPECT_EQ(run["first_attempt"].get<bool>(), run["reached"].get<bool>() && off_plan == 0);
    first_attempts += run["first_attempt"].get<bool>() ? 1 : 0;
  }
  EXPECT_EQ(result["first_attempt_success"].get<int>(), first_attempts);
  // Failures by cause add up to the trials that did not reach.
  int failed = 0;
  for (const auto& [cause, count] : result["failures"].items()) failed += count.get<int>();
  EXPECT_EQ(failed, result["trials"].get<int>() - result["reached"].get<int>());
}

// A record without its wall-clock timings, which no seed repeats.
nlohmann::json without_timings(nlohmann::json j) {
  if (j.is_object()) {
    j.erase("plan_wall_ms");
    for (auto& [key, value] : j.items()) value = without_timings(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = without_timings(value);
  }
  return j;
}

// RRTConnect: the PRM's seam (validity check, world as measured, execution, record), no
// roadmap; the same seed gives the same trials.
TEST(PlanTrials, RrtConnectExecutesItsPathsAndRepeatsWithTheSeed) {
  const nlohmann::json result = to_json(run_plan_trials(trial_options("rrt-connect", 4)));
  EXPECT_EQ(result["planner"], "rrt-connect");
  EXPECT_FALSE(result.contains("build"));
  EXPECT_GT(result["query_validity_checks"].get<double>(), 0.0);
  EXPECT_GE(result["reached"].get<int>(), 2) << result["failures"].dump();
  int failed = 0;
  for (const auto& [cause, count] : result["failures"].items()) failed += count.get<int>();
  EXPECT_EQ(failed, result["trials"].get<int>() - result["reached"].get<int>());
  for (const auto& run : result["runs"]) {
    EXPECT_GE(run["queries"].get<int>(), 1);
    EXPECT_GT(run["validity_checks"].get<std::uint64_t>(), 0u);
    EXPECT_EQ(run["first_attempt"].get<bool>(),
              run["reached"].get<bool>() && run["off_plan_steps"].get<int>() == 0);
  }
  const nlohmann::json again = to_json(run_plan_trials(trial_options("rrt-connect", 4)));
  EXPECT_EQ(without_timings(again), without_timings(result));

  // A query that cannot finish in its time fails with its cause, counted like PRM's.
  PlanTrialOptions hurried = trial_options("rrt-connect", 2);
  hurried.rrt.time_limit_s = 1e-9;
  const PlanTrialResult rushed = run_plan_trials(hurried);
  EXPECT_EQ(rushed.reached, 0);
  ASSERT_EQ(rushed.failures.size(), 1u);
  EXPECT_EQ(rushed.failures.begin()->first, "rrt-connect: no path in 1e-09 s");
  EXPECT_EQ(rushed.failures.begin()->second, 2);
  hurried.rrt.time_limit_s = 0.0;
  EXPECT_NE(error_of(hurried).find("rrt.time_limit_s"), std::string::npos) << error_of(hurried);
}

TEST(PlanTrials, TorsoDisturbsTheTable) {
  PlanTrialOptions options = trial_options("mdp", 2);
  options.disturb_part = "torso";
  const nlohmann::json result = to_json(run_plan_trials(options));
  EXPECT_EQ(result["scene"], "table");
  EXPECT_EQ(result["disturb"], "torso");
  EXPECT_EQ(result["trials"], 2);
  EXPECT_GT(result["disturb_moves"].get<int>(), 0) << "the torso must actually have moved";
  // Alone, there is no torso agent to disturb anything.
  options.scene = "alone";
  EXPECT_NE(error_of(options).find("has no such agent"), std::string::npos);
}

// PRM plans from where the arm rests, in the world as measured then. At the table a hand
// resting on the top pushes the torso back by up to 4 degrees from where the roadmap's
// snapshot holds it; checked in the snapshot, such a start was refused as the hand inside
// the table ("prm: invalid start (contact r_hand|table)").
TEST(PlanTrials, PrmAcceptsTheStartsTheArmRestsInAtTheTable) {
  PlanTrialOptions options = trial_options("prm", 20);
  options.disturb_part = "torso";
  options.seed = 1;
  const PlanTrialResult result = run_plan_trials(options);
  for (const auto& [cause, count] : result.failures) {
    EXPECT_EQ(cause.rfind("prm: invalid start", 0), std::string::npos) << cause << ": " << count;
  }
}

// A run of a robot none of whose shipped worlds has the disturbing agent: refused in one
// line that says to choose the world, never another robot's world.
TEST(PlanTrials, ADisturbingAgentNoWorldOfTheRobotHasIsRefused) {
  const fs::path run = fresh_dir("humanoid_run");
  fs::copy_file(spec::shipped_spec_path("humanoid-arm"), run / "spec.yaml");
  fs::copy_file(arm_run() / "model.json", run / "model.json");
  PlanTrialOptions options = trial_options("mdp", 1);
  options.run_dir = run.string();
  options.disturb_part = "torso";
  const std::string message = error_of(options);
  EXPECT_NE(message.find("disturb_part 'torso'"), std::string::npos) << message;
  EXPECT_NE(message.find("robot 'mujoco-humanoid'"), std::string::npos) << message;
  EXPECT_NE(message.find("name the world by its scene"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(PlanTrials, TheKnobIsMdpsAndHoldingNeedsSomethingToHold) {
  PlanTrialOptions options = trial_options("graph", 1);
  options.off_plan_cost = 0.5;
  EXPECT_NE(error_of(options).find("off_plan_cost applies to the mdp planner only"),
            std::string::npos);
  options = trial_options("mdp", 1);
  options.obstacles_move = false;  // the single arm's world has no moving bodies
  EXPECT_NE(error_of(options).find("has no moving bodies"), std::string::npos);
}

TEST(PlanTrials, ClearErrors) {
  auto expect_error = [](const PlanTrialOptions& options, const std::string& fragment) {
    const std::string message = error_of(options);
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  };

  PlanTrialOptions options = trial_options("mdp", 1);
  options.goal = "81";
  expect_error(options, "state 81 does not exist");
  options.goal = "north";
  expect_error(options, "goal must be a state index or 'random'");
  // The run's first agent is the planned one when none is named: it cannot also disturb.
  options = trial_options("mdp", 1);
  options.disturb_part = "right_arm";
  expect_error(options, "disturb_part 'right_arm' is the planned agent");
  options = trial_options("mdp", 1);
  const fs::path empty = fresh_dir("empty");
  options.run_dir = empty.string();
  expect_error(options, "holds no spec.yaml, summary.json or model");
  options.run_dir = (empty / "missing").string();
  expect_error(options, "not a run directory");

  // A model of the torso where the right arm's is asked for.
  const fs::path torso = fresh_dir("torso");
  agent::save_model((torso / "model_torso.json").string(), "torso", all_succeed(3),
                    arm_metadata(shipped_agent("table", "torso")));
  options.run_dir = torso.string();
  expect_error(options, "holds no model for agent 'right_arm'");
  fs::rename(torso / "model_torso.json", torso / "model.json");
  expect_error(options, "a model of agent 'torso', not 'right_arm'");

  // A right-arm model whose joints are the left arm's, and one from another robot.
  const fs::path left = fresh_dir("left");
  nlohmann::json metadata = arm_metadata(shipped_agent("table", "left_arm"));
  agent::save_model((left / "model_right_arm.json").string(), "right_arm", all_succeed(4),
                    metadata);
  options.run_dir = left.string();
  expect_error(options, "'l_shoulder_pitch' is not a joint of part 'right_arm'");
  metadata = arm_metadata(shipped_agent("single-arm", "right_arm"));
  metadata["joints"][0]["name"] = "r_hip_pitch";
  agent::save_model((left / "model_right_arm.json").string(), "right_arm", all_succeed(4),
                    metadata);
  expect_error(options, "'r_hip_pitch' is not a joint of this robot");
  metadata = arm_metadata(shipped_agent("single-arm", "right_arm"));
  metadata["joints"][3]["upper_deg"] = 160.0;
  agent::save_model((left / "model_right_arm.json").string(), "right_arm", all_succeed(4),
                    metadata);
  expect_error(options, "'r_elbow' has range");

  // A file of a version this build does not read: the message names the file.
  const fs::path future = fresh_dir("future");
  {
    std::ifstream in(arm_run() / "model.json");
    nlohmann::json j = nlohmann::json::parse(in);
    j["version"] = 4;  // 3 is a grown space's (issue 16)
    std::ofstream((future / "model.json").string()) << j.dump(1);
  }
  options.run_dir = future.string();
  expect_error(options, (future / "model.json").string());
  expect_error(options, "version 4");
}

struct ArmValidity {
  Rig rig;
  std::vector<int> joints;
  std::unique_ptr<PartValidity> validity;
};

ArmValidity arm_validity(const std::string& experiment) {
  const WorldSpec world = shipped(experiment).world;
  ArmValidity v{make_rig(world, 1), {}, {}};
  const auto& controller = *v.rig.controller;
  for (const auto& name : shipped_agent("single-arm", "right_arm").learned_joints) {
    v.joints.push_back(v.rig.robot->joint_index(name));
  }
  const std::vector<double> held(controller.positions_deg().begin(),
                                 controller.positions_deg().end());
  v.validity = std::make_unique<PartValidity>(world_model(world), controller,
                                              controller.part_index("right_arm"), v.joints, held);
  return v;
}

// The arm's pose at the start (alone: pitch 0, roll 0, yaw 0, elbow 15, hanging by the
// body; at the table: raised forward). Clamped, as encoder noise may put a joint that
// starts at its limit just outside.
std::vector<double> rest_pose(const ArmValidity& v) {
  std::vector<double> q;
  for (int joint : v.joints) {
    const auto& s = v.rig.robot->joints()[joint];
    q.push_back(std::clamp(v.rig.controller->positions_deg()[joint], s.lower_deg, s.upper_deg));
  }
  return q;
}

TEST(PartValidity, RejectsRulesRangesAndContacts) {
  const ArmValidity alone = arm_validity("single-arm");
  EXPECT_EQ(alone.validity->why_invalid(rest_pose(alone)), "");
  // Pitch up with the arm rolled far out pulls the shoulder cables too far (rule 1).
  EXPECT_EQ(alone.validity->why_invalid(std::vector<double>{-95.0, 120.0, 80.0, 50.0}),
            "rule r_cable_1");
  EXPECT_EQ(alone.validity->why_invalid(std::vector<double>{0.0, 170.0, 0.0, 50.0}),
            "range r_shoulder_roll");

  // At the table an arm hanging straight down (the zero pose) has its hand at the table's
  // edge; the table scene's start pose, forearms raised, is clear of it.
  const ArmValidity table = arm_validity("table");
  const std::vector<double> hanging = {0.0, 0.0, 0.0, 15.0};
  EXPECT_EQ(table.validity->why_invalid(hanging).rfind("contact", 0), 0u)
      << table.validity->why_invalid(hanging);
  EXPECT_EQ(table.validity->why_invalid(rest_pose(table)), "");

  // Uniform samples of the box: some hit the table or the body, some break a rule.
  std::mt19937_64 rng(3);
  int contacts = 0, rules = 0, valid = 0;
  for (int i = 0; i < 2000; ++i) {
    std::vector<double> sample;
    for (int joint : table.joints) {
      const auto& s = table.rig.robot->joints()[joint];
      sample.push_back(std::uniform_real_distribution<double>(s.lower_deg, s.upper_deg)(rng));
    }
    const std::string why = table.validity->why_invalid(sample);
    EXPECT_EQ(table.validity->is_valid(sample), why.empty());
    if (why.rfind("contact", 0) == 0) ++contacts;
    if (why.rfind("rule", 0) == 0) ++rules;
    if (why.empty()) ++valid;
  }
  EXPECT_GT(contacts, 0);
  EXPECT_GT(rules, 0);
  EXPECT_GT(valid, 1000);
}

// The torso a resting hand has pushed (the shelf's model 0, pair 10: pitch 10, roll -12,
// yaw -1 degrees when its trial's first query came) must not make the goal chosen before the
// push invalid: as measured alone it was, and the trial failed "invalid goal" before its
// first step. Away from the goal the world as measured still decides.
TEST(PartValidity, AGoalChosenAtRestStaysValidWhenAPushHasLeanedTheTorso) {
  ArmValidity shelf = arm_validity("shelf");
  PartValidity& validity = *shelf.validity;
  const std::vector<double> rest(validity.rest().begin(), validity.rest().end());
  std::vector<double> leaned = rest;
  leaned[shelf.rig.robot->joint_index("torso_pitch")] += 10.0;
  leaned[shelf.rig.robot->joint_index("torso_roll")] -= 12.0;
  leaned[shelf.rig.robot->joint_index("torso_yaw")] -= 1.0;

  // Configurations of the arm valid in one world and not the other, both kinds.
  std::mt19937_64 rng(5);
  std::vector<std::vector<double>> rest_only, leaned_only;
  for (int i = 0; i < 4000 && (rest_only.size() < 20 || leaned_only.empty()); ++i) {
    std::vector<double> q;
    for (int joint : shelf.joints) {
      const auto& s = shelf.rig.robot->joints()[joint];
      q.push_back(std::uniform_real_distribution<double>(s.lower_deg, s.upper_deg)(rng));
    }
    const bool at_rest = validity.why_invalid_held(q, rest).empty();
    const bool when_leaned = validity.why_invalid_held(q, leaned).empty();
    if (at_rest && !when_leaned) rest_only.push_back(q);
    if (!at_rest && when_leaned) leaned_only.push_back(q);
  }
  ASSERT_GE(rest_only.size(), 2u);
  ASSERT_FALSE(leaned_only.empty());
  const std::vector<double>& goal = rest_only[0];
  EXPECT_TRUE(validity.is_valid(goal));  // no query yet: the rest world alone

  // The goal's region, here the configurations within 5 degrees of it (a trial's is its
  // goal state's).
  const PartValidity::GoalRegion region = [&goal](std::span<const double> q) {
    return agent::distance(q, goal) <= 5.0;
  };
  validity.set_measured(leaned, region);
  EXPECT_EQ(validity.why_invalid(goal), "");
  EXPECT_TRUE(validity.is_valid(goal));
  // In the goal's region the rest world holds too.
  std::vector<double> near_goal = goal;
  near_goal[0] += 3.0;
  if (validity.why_invalid_held(near_goal, rest).empty()) {
    EXPECT_TRUE(validity.is_valid(near_goal));
  }
  // Elsewhere the world as measured: where the leaning torso lets the arm is valid (the
  // start of a hand resting against the shelf), where it does not is refused with its reason.
  EXPECT_TRUE(validity.is_valid(leaned_only[0]));
  int refused = 0;
  for (size_t i = 1; i < rest_only.size(); ++i) {
    if (region(rest_only[i])) continue;
    ++refused;
    EXPECT_FALSE(validity.is_valid(rest_only[i]));
    EXPECT_EQ(validity.why_invalid(rest_only[i]), validity.why_invalid_held(rest_only[i], leaned));
  }
  EXPECT_GT(refused, 0);
  // As measured alone, as the check was: the push makes the goal invalid.
  validity.set_measured(leaned, {});
  EXPECT_FALSE(validity.is_valid(goal));
  EXPECT_EQ(validity.why_invalid(goal).rfind("contact", 0), 0u) << validity.why_invalid(goal);

  EXPECT_THROW(validity.set_measured(std::vector<double>{0.0}, region), std::invalid_argument);
}

// Valid where the first joint is at least `from_deg`: a wall in joint space.
class ValidFrom final : public planning::ConfigurationValidity {
 public:
  explicit ValidFrom(double from_deg) : from_deg_(from_deg) {}
  bool is_valid(std::span<const double> q_deg) const override { return q_deg[0] >= from_deg_; }

 private:
  double from_deg_;
};

TEST(FairGoals, TheSearchFindsTheNearestValidPointInsideTheRegion) {
  const agent::StateSpace space = agent::StateSpace::lattice(2);  // samples 0.25/0.5/0.75
  const std::vector<planning::JointInterval> bounds = {{0.0, 100.0}, {-50.0, 50.0}};
  // State 0's sample is at 25 deg; valid from 30 deg: 0.05 away along the first joint,
  // inside its region (the boundary is at 37.5 deg).
  const ValidFrom wall(30.0);
  const auto found = nearest_valid_in_region(space, 0, bounds, wall);
  ASSERT_TRUE(found.has_value());
  EXPECT_TRUE(found->projected);
  EXPECT_TRUE(wall.is_valid(found->q_deg));
  EXPECT_GE(found->distance, 0.05);
  EXPECT_LE(found->distance, 0.05 + 0.005);  // within one shell of the true nearest
  std::vector<double> x = {found->q_deg[0] / 100.0, (found->q_deg[1] + 50.0) / 100.0};
  EXPECT_EQ(space.nearest_state(x), 0);
  // A valid sample is its own answer.
  const auto itself = nearest_valid_in_region(space, 8, bounds, wall);
  ASSERT_TRUE(itself.has_value());
  EXPECT_FALSE(itself->projected);
  EXPECT_DOUBLE_EQ(itself->q_deg[0], 75.0);
  // Valid only beyond the region's boundary: nothing in the region passes.
  EXPECT_FALSE(nearest_valid_in_region(space, 0, bounds, ValidFrom(40.0)).has_value());
  EXPECT_THROW(nearest_valid_in_region(space, 0, {bounds[0]}, wall), std::invalid_argument);
  EXPECT_THROW(nearest_valid_in_region(space, 9, bounds, wall), std::invalid_argument);
}

// On the iCub the states whose samples break the cable rule (24-26 of the 4-D lattice,
// docs/results.md) get a valid configuration of their own region.
TEST(FairGoals, TheCableRulesStatesGetAValidConfigurationOfTheirOwn) {
  const ArmValidity alone = arm_validity("single-arm");
  const agent::StateSpace space = agent::StateSpace::lattice(4);
  std::vector<planning::JointInterval> bounds;
  for (int joint : alone.joints) {
    const auto& s = alone.rig.robot->joints()[joint];
    bounds.push_back({s.lower_deg, s.upper_deg});
  }
  int projected = 0;
  for (int state = 0; state < space.num_states(); ++state) {
    const auto found = nearest_valid_in_region(space, state, bounds, *alone.validity);
    ASSERT_TRUE(found.has_value()) << "state " << state;
    EXPECT_EQ(alone.validity->why_invalid(found->q_deg), "") << "state " << state;
    projected += found->projected ? 1 : 0;
    if (state >= 24 && state <= 26) {
      EXPECT_TRUE(found->projected) << "state " << state;
    }
  }
  EXPECT_GE(projected, 3);
  EXPECT_LE(projected, 10);
}

TEST(PlannerComparison, WritesTableJsonAndFigure) {
  const fs::path out = fresh_dir("comparison");
  fs::remove_all(out);
  ComparisonOptions options;
  options.run_dirs = {arm_run().string()};
  options.trials = 2;
  options.seed = 2;
  options.prm = small_prm();
  options.planners = {Planner::kMdp, Planner::kGraph, Planner::kPrm};
  const PlannerComparison result = run_planner_comparison(options, out.string());
  // The comparison writes its tables; the figures are the caller's, from the JSON it wrote.
  EXPECT_EQ(result.files.json, (out / "planners.json").string());
  EXPECT_EQ(result.files.markdown, (out / "planners.md").string());
  EXPECT_FALSE(fs::exists(out / "planners.png"));
  ASSERT_EQ(
      run_figure_script("plot_planners.py", {result.files.json, (out / "planners.png").string(),
                                             (out / "planner_tradeoff.png").string()}),
      0);
  const nlohmann::json comparison = to_json(result);
  // A model learned alone: only the static scenario applies, and the others say why not.
  ASSERT_EQ(comparison["runs"].size(), 3u);
  ASSERT_EQ(result.skipped.size(), 2u);
  EXPECT_NE(result.skipped[0].find("wandering"), std::string::npos);
  EXPECT_NE(result.skipped[1].find("moving-obstacles"), std::string::npos);
  const auto& model = comparison["models"][0];
  const auto pairs = model["pairs"];
  for (const auto& run : model["runs"]) {
    ASSERT_EQ(run["runs"].size(), 2u);
    EXPECT_EQ(run["scenario"], "static");
    for (size_t t = 0; t < 2; ++t) {
      // Starts can be redrawn only when unreachable; none is here.
      EXPECT_EQ(run["runs"][t]["start"], pairs[t][0]);
      EXPECT_EQ(run["runs"][t]["goal"], pairs[t][1]);
    }
  }
  for (const auto& run : comparison["runs"]) {
    for (const char* key : {"planner", "scenario", "trials", "reached", "first_attempt_success",
                            "off_plan_step_share", "goals_projected", "failures"}) {
      EXPECT_TRUE(run.contains(key)) << key;
    }
    EXPECT_FALSE(run["failures"].contains("total"));
  }
  ASSERT_EQ(comparison["tests"].size(), 3u);
  EXPECT_EQ(comparison["tests"][0]["first"], "mdp");
  EXPECT_EQ(comparison["tests"][0]["second"], "graph");
  EXPECT_EQ(comparison["tests"][0]["pairs"], 2);
  for (const char* file :
       {"planners.md", "planners.json", "planners.png", "planner_tradeoff.png"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  std::ifstream md(out / "planners.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("## static"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("| mdp | "), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("McNemar"), std::string::npos);
  EXPECT_NE(text.str().find("validity checks"), std::string::npos);
}

// The default comparison: the direct move first, every record with both levels of reach,
// the belief and the summaries per query distance, and each planner tested against direct.
TEST(PlannerComparison, TheDirectMoveBesideThePlannersOnLongQueries) {
  ComparisonOptions options;
  options.run_dirs = {arm_run().string()};
  options.trials = 2;
  options.seed = 2;
  options.min_distance = 3;
  options.belief = Belief::kExplorer;
  EXPECT_EQ(options.planners, all_planners());
  options.planners = {Planner::kDirect, Planner::kGraph};
  const fs::path out = fresh_dir("direct_comparison");
  const PlannerComparison result = run_planner_comparison(options, out.string());
  const nlohmann::json j = to_json(result);
  ASSERT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["runs"][0]["planner"], "direct");
  EXPECT_EQ(j["runs"][1]["planner"], "graph");
  for (const auto& record : j["runs"]) {
    for (const char* key : {"planner", "scenario", "trials", "reached", "reached_within_tolerance",
                            "first_attempt_rate", "belief", "by_distance"}) {
      EXPECT_TRUE(record.contains(key)) << key;
    }
    EXPECT_EQ(record["belief"], "explorer");
    int trials = 0;
    for (const auto& bin : record["by_distance"]) {
      EXPECT_GE(bin["distance"].get<int>(), 3);
      int failed = 0;
      for (const auto& [cause, count] : bin["failures"].items()) failed += count.get<int>();
      EXPECT_EQ(failed, bin["trials"].get<int>() - bin["reached"].get<int>());
      trials += bin["trials"].get<int>();
    }
    EXPECT_EQ(trials, 2);
  }
  for (const auto& model : j["models"]) {
    for (const auto& run : model["runs"]) EXPECT_EQ(run["belief"], "explorer");
  }
  ASSERT_EQ(result.tests.size(), 1u);
  EXPECT_EQ(result.tests[0].first.planner, Planner::kGraph);
  EXPECT_EQ(result.tests[0].second.planner, Planner::kDirect);
  std::ifstream md(out / "planners.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("| direct | "), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("## By query distance"), std::string::npos) << text.str();

  // What the options alone get wrong, refused before any robot moves.
  const auto error_of_comparison = [&](const ComparisonOptions& bad) {
    try {
      check_options(bad);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  ComparisonOptions bad = options;
  bad.planners = {Planner::kGraph, Planner::kGraph};
  EXPECT_EQ(error_of_comparison(bad), "planners: 'graph' given twice");
  bad.planners = {};
  EXPECT_EQ(error_of_comparison(bad), "planners: none given");
  bad.planners = {Planner::kGraph};
  bad.off_plan_costs = {1.0};
  EXPECT_NE(error_of_comparison(bad).find("off_plan_costs apply to mdp"), std::string::npos);
  bad = options;
  bad.min_distance = -2;
  EXPECT_NE(error_of_comparison(bad).find("min_distance"), std::string::npos);
  bad.min_distance = 40;
  try {
    run_planner_comparison(bad, (out / "never").string());
    ADD_FAILURE() << "a distance no pair has was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_distance 40"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out / "never"));
}

// rrt-connect in a comparison: tested against the direct move, and the same command gives
// the same planners.json (its wall-clock timings aside).
TEST(PlannerComparison, RrtConnectBesideTheDirectMoveReproducibly) {
  ComparisonOptions options;
  options.run_dirs = {arm_run().string()};
  options.trials = 2;
  options.seed = 2;
  options.planners = {Planner::kDirect, Planner::kRrtConnect};
  const fs::path first = fresh_dir("rrt_comparison_a");
  const fs::path second = fresh_dir("rrt_comparison_b");
  const PlannerComparison result = run_planner_comparison(options, first.string());
  run_planner_comparison(options, second.string());
  ASSERT_EQ(result.tests.size(), 1u);
  EXPECT_EQ(result.tests[0].first.planner, Planner::kRrtConnect);
  EXPECT_EQ(result.tests[0].second.planner, Planner::kDirect);
  const auto read = [](const fs::path& file) {
    std::ifstream in(file);
    return nlohmann::json::parse(in);
  };
  const nlohmann::json a = read(first / "planners.json");
  const nlohmann::json b = read(second / "planners.json");
  ASSERT_EQ(a["runs"].size(), 2u);
  EXPECT_EQ(a["runs"][1]["planner"], "rrt-connect");
  EXPECT_EQ(without_timings(a), without_timings(b));
  std::ifstream md(first / "planners.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("| rrt-connect | "), std::string::npos) << text.str();
}

// A model of the table's world: the wandering scenario applies, and the torso does wander.
TEST(PlannerComparison, TheTorsoWandersInTheTablesWanderingScenario) {
  const fs::path run = fresh_dir("table_run");
  nlohmann::json metadata = arm_metadata(shipped_agent("single-arm", "right_arm"));
  metadata["experiment"] = "table";
  metadata["scene"] = "table";
  agent::save_model((run / "model_right_arm.json").string(), "right_arm", all_succeed(4), metadata);
  ComparisonOptions options;
  options.run_dirs = {run.string()};
  options.agent = "right_arm";
  options.trials = 2;
  options.seed = 4;
  options.prm = small_prm();
  options.planners = {Planner::kMdp, Planner::kGraph, Planner::kPrm};
  const PlannerComparison result = run_planner_comparison(options, fresh_dir("table_cmp").string());
  ASSERT_EQ(result.summaries.size(), 6u);
  EXPECT_EQ(result.summaries[3].key.scenario, "wandering-torso");
  ASSERT_EQ(result.models[0].runs.size(), 6u);
  for (size_t r = 3; r < 6; ++r) {
    ASSERT_TRUE(result.models[0].runs[r].disturb_moves.has_value());
    EXPECT_GT(*result.models[0].runs[r].disturb_moves, 0) << "the torso must have moved";
  }
  EXPECT_FALSE(result.models[0].runs[0].disturb_moves.has_value());
}

// A model of the moving box's world: the static scenario holds the box still, the
// moving-obstacles one lets it move, and mdp runs again at each extra off-plan cost.
TEST(PlannerComparison, TheMovingBoxScenarioAndTheKnob) {
  const fs::path run = fresh_dir("box_run");
  nlohmann::json metadata = arm_metadata(shipped_agent("single-arm", "right_arm"));
  metadata["experiment"] = "moving-box";
  metadata["scene"] = "moving-box";
  agent::save_model((run / "model.json").string(), "right_arm", all_succeed(4), metadata);
  // The same model in a second directory: two models' pairs, pooled.
  const fs::path twin = fresh_dir("box_run_twin");
  fs::copy_file(run / "model.json", twin / "model.json");
  const fs::path out = fresh_dir("box_comparison");
  ComparisonOptions options;
  options.run_dirs = {run.string(), twin.string()};
  options.trials = 2;
  options.seed = 3;
  options.off_plan_costs = {0.5};
  options.prm = small_prm();
  options.planners = {Planner::kMdp, Planner::kGraph, Planner::kPrm};
  const PlannerComparison result = run_planner_comparison(options, out.string());
  ASSERT_EQ(result.summaries.size(), 8u);  // mdp, graph, prm, mdp at 0.5; two scenarios
  EXPECT_EQ(result.summaries[0].key.scenario, "static");
  EXPECT_EQ(result.summaries[4].key.scenario, "moving-obstacles");
  EXPECT_EQ(result.summaries[7].key.planner, Planner::kMdp);
  EXPECT_DOUBLE_EQ(result.summaries[7].key.off_plan_cost, 0.5);
  EXPECT_EQ(result.summaries[0].pooled.trials, 4);  // two models' pairs
  EXPECT_EQ(result.summaries[0].reach_rate.size(), 2u);
  // Each model its own seed, so its own pairs: the same file twice is two replicates.
  EXPECT_EQ(result.models[0].seed, 3u);
  EXPECT_EQ(result.models[1].seed, 4u);
  EXPECT_NE(result.models[0].pairs, result.models[1].pairs);
  ASSERT_EQ(result.skipped.size(), 1u);  // no disturbance agent
  ASSERT_EQ(result.tests.size(), 8u);    // per scenario: the three, and mdp at 0.5 vs graph
  EXPECT_DOUBLE_EQ(result.tests[3].first.off_plan_cost, 0.5);
  EXPECT_EQ(result.tests[3].second.planner, Planner::kGraph);
  for (const PlannerSummary& summary : result.summaries) {
    int failed = 0;
    for (const auto& [cause, count] : summary.pooled.failures) failed += count;
    EXPECT_EQ(failed, summary.pooled.trials - summary.pooled.reached);
  }
  // The same directory twice would count its pairs twice.
  options.run_dirs = {run.string(), run.string() + "/"};
  try {
    run_planner_comparison(options, out.string());
    ADD_FAILURE() << "a model given twice was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("given twice"), std::string::npos) << e.what();
  }
  // Models of different experiments are not pooled.
  options.run_dirs = {run.string(), arm_run().string()};
  try {
    run_planner_comparison(options, out.string());
    ADD_FAILURE() << "models of two experiments were compared";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("compare models of one experiment"), std::string::npos);
  }
}

}  // namespace
}  // namespace curious::evaluation
