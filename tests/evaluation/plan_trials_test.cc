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
#include "common/shipped.h"
#include "evaluation/plan_validity.h"
#include "experiments/exploration.h"
#include "experiments/part_agent.h"
#include "experiments/world.h"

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
  PartAgent part(spec.name, *rig.controller, spec.part, spec.learned_joints,
                 agent::StateSpace::lattice(static_cast<int>(spec.learned_joints.size())));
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
  // Its steps aim at configurations, not states: no off-plan count.
  EXPECT_TRUE(result["first_attempt_rate"].is_null());
  for (const auto& run : result["runs"]) {
    EXPECT_TRUE(run["off_plan_steps"].is_null());
    if (run["reached"]) {
      EXPECT_GE(run["steps"].get<int>(), 1);
    }
  }
}

TEST(PlanTrials, TorsoDisturbsTheTable) {
  PlanTrialOptions options = trial_options("mdp", 2);
  options.disturb_part = "torso";
  const nlohmann::json result = to_json(run_plan_trials(options));
  EXPECT_EQ(result["scene"], "table");
  EXPECT_EQ(result["disturb"], "torso");
  EXPECT_EQ(result["trials"], 2);
  EXPECT_GT(result["torso_moves"].get<int>(), 0) << "the torso must actually have moved";
  // Alone, there is no torso agent to disturb anything.
  options.scene = "alone";
  EXPECT_NE(error_of(options).find("has no such agent"), std::string::npos);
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
  expect_error(options, "--goal");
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

TEST(PlannerComparison, WritesTableJsonAndFigure) {
  const fs::path out = fresh_dir("comparison");
  fs::remove_all(out);
  ComparisonOptions options;
  options.run_dir = arm_run().string();
  options.trials = 2;
  options.seed = 2;
  options.prm = small_prm();
  const nlohmann::json comparison = to_json(run_planner_comparison(options, out.string()));
  ASSERT_EQ(comparison["runs"].size(), 6u);
  const auto pairs = comparison["pairs"];
  for (const auto& run : comparison["runs"]) {
    ASSERT_EQ(run["runs"].size(), 2u);
    for (size_t t = 0; t < 2; ++t) {
      // Starts can be redrawn only when unreachable; none is here.
      EXPECT_EQ(run["runs"][t]["start"], pairs[t][0]);
      EXPECT_EQ(run["runs"][t]["goal"], pairs[t][1]);
    }
  }
  EXPECT_EQ(comparison["runs"][0]["disturb"], "none");
  EXPECT_EQ(comparison["runs"][3]["disturb"], "torso");
  EXPECT_EQ(comparison["runs"][3]["scene"], "table");
  for (const char* file : {"planners.md", "planners.json", "planners.png"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  std::ifstream md(out / "planners.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("| mdp | alone (static) |"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("| prm | table + moving torso |"), std::string::npos);
  EXPECT_NE(text.str().find("validity checks"), std::string::npos);
}

}  // namespace
}  // namespace curious::evaluation
