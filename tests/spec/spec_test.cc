// Specs as data: the shipped specs read into the experiments' typed structs, a filled spec
// reads back as itself, --set overrides any key, and every kind of mistake is one line
// naming the file, the key and what was expected.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "spec/experiment_spec.h"
#include "spec/robot_description.h"
#include "spec/spec_keys.h"
#include "spec/spec_run.h"

namespace curious::spec {
namespace {
namespace fs = std::filesystem;

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

fs::path write_spec(const std::string& name, const std::string& text) {
  const fs::path path = fs::path(testing::TempDir()) / name;
  std::ofstream(path) << text;
  return path;
}

std::string shipped_text(const std::string& file) {
  return read_all(default_experiments_dir() + "/" + file);
}

// The shipped single-arm spec with `from` replaced by `to` (once), written elsewhere:
// relative paths then no longer resolve, so the robot is named by its folder.
fs::path edited(const std::string& name, const std::string& from, const std::string& to,
                const std::string& file = "icub-single-arm.yaml") {
  std::string text = shipped_text(file);
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const std::string scenes = "../scenes/";
  if (const auto s = text.find(scenes); s != std::string::npos) {
    text.replace(s, scenes.size(), std::string(CURIOUS_SOURCE_DIR) + "/scenes/");
  }
  return write_spec(name, text);
}

// Reading `path` fails with one line that mentions every one of `words`.
void expect_refused(const fs::path& path, const std::vector<std::string>& words,
                    const SpecOverrides& overrides = {}) {
  try {
    load_experiment_spec(path.string(), overrides);
    ADD_FAILURE() << path << " was accepted";
  } catch (const SpecError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_NE(message.find(path.filename().string()), std::string::npos) << message;
    for (const auto& word : words) EXPECT_NE(message.find(word), std::string::npos) << message;
  }
}

TEST(Spec, TheShippedSingleArmSpecIsThePapersFirstExperiment) {
  const ExperimentSpec spec = load_experiment_spec(shipped_spec_path("single-arm"));
  EXPECT_EQ(spec.name, "single-arm");
  EXPECT_EQ(spec.explorer, agent::ExplorerKind::kCurious);
  EXPECT_EQ(spec.transitions, 4000);
  EXPECT_EQ(spec.seed, 1u);
  EXPECT_EQ(spec.world.robot.name, "icub");
  EXPECT_EQ(spec.world.scene.name, "alone");
  ASSERT_EQ(spec.agents.size(), 1u);
  EXPECT_EQ(spec.agents[0].part, "right_arm");
  EXPECT_EQ(spec.agents[0].learned_joints.size(), 4u);
  EXPECT_EQ(spec.agents[0].k, -1);
  EXPECT_EQ(spec.world.reactive.parts.size(), 3u);         // the robot's joint groups
  EXPECT_EQ(spec.world.reactive.constraints.size(), 14u);  // cable and forearm rules, both arms
  EXPECT_TRUE(spec.events.empty());
}

TEST(Spec, TheShippedTableSpecHasThreeAgentsAndCountsHandsNearTheTable) {
  const ExperimentSpec spec = load_experiment_spec(shipped_spec_path("table"));
  ASSERT_EQ(spec.agents.size(), 3u);
  EXPECT_EQ(spec.agents[0].name, "torso");
  EXPECT_EQ(spec.world.scene.fragment_files.size(), 1u);
  ASSERT_EQ(spec.events.size(), 2u);
  EXPECT_EQ(spec.events[1].agent, "right_arm");
  EXPECT_EQ(spec.events[1].body1, "r_hand");  // the robot's name for its right hand
  EXPECT_EQ(spec.events[1].body2, "table");
  EXPECT_EQ(spec.world.initial_positions_deg.size(), 6u);
}

TEST(Spec, AFilledSpecReadsBackAsItself) {
  for (const char* name : {"single-arm", "table", "moving-box"}) {
    const ExperimentSpec spec = load_experiment_spec(shipped_spec_path(name));
    const std::string filled = spec_to_yaml(spec);
    const fs::path path = write_spec(std::string("filled-") + name + ".yaml", filled);
    EXPECT_EQ(spec_to_yaml(load_experiment_spec(path.string())), filled) << name;
    EXPECT_NE(filled.find("gamma: 0.9\n"), std::string::npos) << "shortest exact numbers";
    // Every default written out, not left to be defaulted again on reading.
    for (const char* key : {"k: ", "ties: ", "lattice: ", "strict_constraints: ", "damping: ",
                            "action_timeout_s: ", "schedule: ", "trajectory_hz: "}) {
      EXPECT_NE(filled.find(key), std::string::npos) << key;
    }
  }
}

TEST(Spec, SetOverridesAnyKeyAndIsCheckedLikeTheFile) {
  const auto spec = load_experiment_spec(shipped_spec_path("single-arm"),
                                         {.set = {{"transitions", "12"},
                                                  {"agents.right_arm.k", "8"},
                                                  {"reactive.damping", "30"},
                                                  {"explorer.kind", "least-tried"}}});
  EXPECT_EQ(spec.transitions, 12);
  EXPECT_EQ(spec.agents[0].k, 8);
  EXPECT_EQ(spec.world.reactive.damping, 30.0);
  EXPECT_EQ(spec.explorer, agent::ExplorerKind::kLeastTried);
  const fs::path single = shipped_spec_path("single-arm");
  expect_refused(single, {"dampnig", "unknown key"}, {.set = {{"reactive.dampnig", "3"}}});
  expect_refused(single, {"agents.right_arm.k", "whole number"},
                 {.set = {{"agents.right_arm.k", "many"}}});
  const fs::path table = shipped_spec_path("table");
  expect_refused(table, {"events.7", "index"}, {.set = {{"events.7.distance_m", "0.01"}}});
}

TEST(Spec, KByRuleAndForEveryAgent) {
  const auto table =
      load_experiment_spec(shipped_spec_path("table"), {.set = {{"agents.*.k", "2n"}}});
  for (const auto& agent : table.agents) {
    EXPECT_EQ(agent.k, 2 * static_cast<int>(agent.learned_joints.size())) << agent.name;
  }
  const auto paper = load_experiment_spec(
      shipped_spec_path("single-arm"),
      {.set = {{"agents.right_arm.k", "2^n"}, {"explorer.solver", "incremental"}}});
  EXPECT_EQ(paper.agents[0].k, 16);
  EXPECT_EQ(paper.value_iteration.solver, agent::Solver::kIncremental);
  // The filled spec writes the number and the solver, and reads back as itself.
  const std::string filled = spec_to_yaml(paper);
  EXPECT_NE(filled.find("k: 16"), std::string::npos);
  EXPECT_NE(filled.find("solver: incremental"), std::string::npos);
  EXPECT_EQ(spec_to_yaml(load_experiment_spec_text(filled, "filled.yaml")), filled);
  const fs::path single = shipped_spec_path("single-arm");
  expect_refused(single, {"'*' must be followed"}, {.set = {{"agents.*", "3"}}});
  expect_refused(single, {"not inside a map"}, {.set = {{"seed.*.k", "3"}}});
  expect_refused(single, {"explorer.solver", "full"}, {.set = {{"explorer.solver", "fast"}}});
  expect_refused(single, {"agents.right_arm.k", "2n or 2^n"}, {.set = {{"agents.*.k", ""}}});
  // Every shipped spec reads, the whole arm's too.
  const auto whole_arm = load_experiment_spec(shipped_spec_path("whole-arm"));
  EXPECT_EQ(whole_arm.agents[0].learned_joints.size(), 7u);
  EXPECT_EQ(whole_arm.agents[0].k, 14);
  EXPECT_EQ(whole_arm.value_iteration.solver, agent::Solver::kIncremental);
}

TEST(Spec, UnknownKeysAreRefused) {
  expect_refused(edited("unknown-top.yaml", "seed: 1", "sed: 1"), {"sed", "unknown key", "seed"});
  expect_refused(edited("unknown-nested.yaml", "ties: random", "tie: random"),
                 {"agents.right_arm.tie", "unknown key"});
}

TEST(Spec, WrongTypesAreRefused) {
  expect_refused(edited("type-transitions.yaml", "transitions: 4000", "transitions: lots"),
                 {"transitions", "whole number", "lots"});
  expect_refused(edited("type-joints.yaml", "joints: [", "joints: {a: 1}\n    old: ["),
                 {"agents.right_arm"});
  expect_refused(edited("type-gamma.yaml", "gamma: 0.9", "gamma: [0.9]"),
                 {"explorer.gamma", "number", "a list"});
}

TEST(Spec, OutOfRangeValuesAreRefused) {
  expect_refused(edited("range-gamma.yaml", "gamma: 0.9", "gamma: 1.5"), {"explorer.gamma"});
  expect_refused(edited("range-lattice.yaml", "[0.25, 0.5, 0.75]", "[0.25, 1.5]"),
                 {"agents.right_arm.lattice.1", "[0, 1]"});
  expect_refused(edited("range-k.yaml", "ties: random", "ties: random\n    k: 81"),
                 {"agents.right_arm.k", "[1, 80]"});
  expect_refused(edited("range-ties.yaml", "ties: random", "ties: lowest"),
                 {"agents.right_arm.ties", "reciprocal"});
  expect_refused(edited("range-reactive.yaml", "seed: 1", "seed: 1\nreactive: {damping: -1}"),
                 {"reactive", "damping"});
}

TEST(Spec, UnknownJointsAndBodiesAreRefused) {
  expect_refused(edited("joint.yaml", "r_shoulder_roll", "r_shoulder_rol"),
                 {"agents.right_arm.joints.1", "r_shoulder_rol", "right_arm"});
  expect_refused(edited("joint-other-part.yaml", "r_shoulder_roll", "l_shoulder_roll"),
                 {"agents.right_arm.joints.1", "not a joint of part 'right_arm'"});
  expect_refused(edited("body.yaml", "bodies: [right_hand, table]", "bodies: [right_hand, desk]",
                        "icub-table.yaml"),
                 {"events.1.bodies.1", "desk"});
  expect_refused(
      edited("event-twice.yaml", "agent: left_arm", "agent: right_arm", "icub-table.yaml"),
      {"events.1.name", "already counts an event 'near_table'"});
  expect_refused(edited("event-key.yaml", "name: near_table, agent: left_arm",
                        "name: seed, agent: left_arm", "icub-table.yaml"),
                 {"events.0.name", "'seed'", "summary.json"});
  expect_refused(
      edited("event-same.yaml", "[left_hand, table]", "[left_hand, left_hand]", "icub-table.yaml"),
      {"events.0.bodies", "never in contact"});
  expect_refused(edited("parts.yaml", "scene:\n", "parts: {a: [r_elbow], b: [r_elbow]}\nscene:\n"),
                 {"parts.b.0", "'r_elbow' is in 'a' already"});
  expect_refused(shipped_spec_path("single-arm"), {"agents.right_arm.joints", "index"},
                 {.set = {{"agents.right_arm.joints.99999999999999999999999", "x"}}});
  expect_refused(edited("initial.yaml", "r_elbow: 60", "r_elbo: 60", "icub-table.yaml"),
                 {"initial_positions_deg.r_elbo", "no joint"});
  expect_refused(edited("part.yaml", "part: right_arm", "part: right_leg"),
                 {"agents.right_arm.part", "right_leg", "torso"});
}

TEST(Spec, TheMovingBoxSpecMovesItsBoxAndEveryMistakeIsOneLine) {
  const ExperimentSpec spec = load_experiment_spec(shipped_spec_path("moving-box"));
  ASSERT_EQ(spec.world.scene.moving_bodies.size(), 1u);
  const robot::MovingBodySpec& box = spec.world.scene.moving_bodies[0];
  EXPECT_EQ(box.body, "moving_box");
  ASSERT_EQ(box.places_m.size(), 2u);
  EXPECT_EQ(box.places_m[1], (std::array<double, 3>{-0.264, 0.305, 0.232}));
  EXPECT_DOUBLE_EQ(box.mean_dwell_s, 20.0);
  EXPECT_DOUBLE_EQ(box.speed_m_s, 0.2);
  const char* file = "icub-moving-box.yaml";
  expect_refused(edited("box-unknown.yaml", "body: moving_box", "body: crate", file),
                 {"scene.moving.0.body", "no body 'crate'"});
  expect_refused(edited("box-not-mocap.yaml", "body: moving_box", "body: r_hand", file),
                 {"scene.moving.0.body", "must be a mocap body"});
  expect_refused(edited("box-one-place.yaml", "[[-0.664, 0.305, 0.232], [-0.264, 0.305, 0.232]]",
                        "[[-0.664, 0.305, 0.232]]", file),
                 {"scene.moving.0", "at least two places"});
  expect_refused(edited("box-2d.yaml", "[-0.264, 0.305, 0.232]]", "[-0.264, 0.305]]", file),
                 {"scene.moving.0.places_m.1", "[x, y, z]"});
  expect_refused(edited("box-speed.yaml", "speed_m_s: 0.2", "speed_m_s: 0", file),
                 {"scene.moving.0.speed_m_s", "[0.001, 10]"});
  expect_refused(edited("box-key.yaml", "speed_m_s: 0.2", "speed: 0.2", file),
                 {"scene.moving.0", "unknown key", "speed"});
  expect_refused(edited("box-twice.yaml", "      speed_m_s: 0.2\n",
                        "      speed_m_s: 0.2\n    - {body: moving_box, places_m: [[0, 0, 1], "
                        "[0, 0, 2]]}\n",
                        file),
                 {"scene.moving.1.body", "moves twice"});
}

TEST(Spec, TheDefaultKMustFitTheLattice) {
  // 2 levels on 4 joints: 16 states, and the default 2^4 = 16 actions would need 17.
  expect_refused(edited("default-k.yaml", "[0.25, 0.5, 0.75]", "[0.25, 0.75]"),
                 {"agents.right_arm", "2^4", "give k"});
  const fs::path given = edited("given-k.yaml", "[0.25, 0.5, 0.75]", "[0.25, 0.75]\n    k: 8");
  EXPECT_EQ(load_experiment_spec(given.string()).agents[0].k, 8);
}

TEST(Spec, AFreeRootMustBeFixed) {
  // The humanoid's description without its fixed_root: its model keeps the free joint.
  const fs::path folder = fs::path(testing::TempDir()) / "loose-humanoid";
  fs::create_directories(folder);
  std::string description = read_all(default_robots_dir() + "/mujoco-humanoid/robot.yaml");
  description.replace(description.find("fixed_root: torso"), 17, "");
  std::ofstream(folder / "robot.yaml") << description;
  std::string spec = shipped_text("mujoco-humanoid-arm.yaml");
  spec.replace(spec.find("robot: mujoco-humanoid"), 22, "robot: " + folder.string());
  expect_refused(write_spec("loose.yaml", spec), {"robot", "'root'", "not a hinge", "fixed_root"});
}

TEST(Spec, ARunMadeBeforeSpecsIsReadWithItsSummarysSettings) {
  const fs::path run = fs::path(testing::TempDir()) / "old-run";
  fs::create_directories(run);
  std::ofstream(run / "summary.json") << R"({"experiment": "table", "seed": 7,
    "explorer": "least-tried", "imperfection": 0.5, "tie_rule": "index",
    "schedule": "async", "until_covered": true})";
  const ExperimentSpec spec = load_run_spec(run.string());
  EXPECT_EQ(spec.name, "table");
  EXPECT_EQ(spec.seed, 7u);
  EXPECT_EQ(spec.explorer, agent::ExplorerKind::kLeastTried);
  EXPECT_EQ(spec.world.imperfection, 0.5);
  EXPECT_EQ(spec.schedule, experiments::Schedule::kAsync);
  EXPECT_TRUE(spec.until_covered);
  for (const auto& agent : spec.agents) EXPECT_EQ(agent.ties, agent::TieRule::kIndex);
  std::ofstream(run / "summary.json") << R"({"experiment": "maze"})";
  EXPECT_THROW(load_run_spec(run.string()), std::runtime_error);
  EXPECT_THROW(load_run_spec((run / "missing").string()), std::runtime_error);
}

using Paths = std::vector<std::string>;

// A mixed run (issue 30): each agent may name its own explorer, the run's being the default
// of the others; the filled spec says it, and reads back as itself.
TEST(Spec, AnAgentMayNameItsOwnExplorer) {
  const fs::path table = shipped_spec_path("table");
  const SpecOverrides arms_random = {.set = {{"agents.left_arm.explorer.kind", "random"},
                                             {"agents.right_arm.explorer", "{kind: random}"}}};
  const ExperimentSpec mixed = load_experiment_spec(table, arms_random);
  ASSERT_EQ(mixed.agents.size(), 3u);
  EXPECT_FALSE(mixed.agents[0].explorer.has_value());
  EXPECT_EQ(mixed.agents[1].explorer, agent::ExplorerKind::kRandom);
  EXPECT_EQ(mixed.agents[2].explorer, agent::ExplorerKind::kRandom);
  EXPECT_EQ(mixed.explorer, agent::ExplorerKind::kCurious);
  EXPECT_EQ(explorer_label(mixed), "mixed (torso curious, left_arm random, right_arm random)");
  EXPECT_EQ(agent_explorer_label(mixed, mixed.agents[0]), "curious");
  EXPECT_EQ(default_explorer_label(mixed), "curious");
  const std::string filled = spec_to_yaml(mixed);
  EXPECT_NE(filled.find("explorer:\n      kind: random"), std::string::npos) << filled;
  EXPECT_EQ(spec_to_yaml(load_experiment_spec_text(filled, "mixed.yaml")), filled);
  EXPECT_EQ(differing_keys(mixed, load_experiment_spec_text(filled, "mixed.yaml")), Paths{});

  // The run's explorer (what --explorer sets) is the default only: the arms keep theirs.
  auto default_changed = arms_random;
  default_changed.set.emplace_back("explorer.kind", "least-tried");
  const ExperimentSpec least = load_experiment_spec(table, default_changed);
  EXPECT_EQ(least.explorer, agent::ExplorerKind::kLeastTried);
  EXPECT_EQ(least.agents[1].explorer, agent::ExplorerKind::kRandom);
  EXPECT_EQ(explorer_label(least), "mixed (torso least-tried, left_arm random, right_arm random)");

  // Agents that all name one explorer make a run of that explorer, whatever the default.
  const ExperimentSpec all_random =
      load_experiment_spec(table, {.set = {{"agents.*.explorer.kind", "random"}}});
  EXPECT_EQ(explorer_label(all_random), "random");

  // A spec that names none writes what it always did: one explorer section, the run's.
  const std::string plain = spec_to_yaml(load_experiment_spec(table));
  EXPECT_EQ(plain.find("explorer:"), plain.rfind("explorer:"));
  const ExperimentSpec torso_random =
      load_experiment_spec(table, {.set = {{"agents.torso.explorer.kind", "random"}}});
  const ExperimentSpec torso_least =
      load_experiment_spec(table, {.set = {{"agents.torso.explorer.kind", "least-tried"}}});
  EXPECT_EQ(differing_keys(torso_random, torso_least), Paths{"agents.torso.explorer.kind"});
  EXPECT_EQ(differing_keys(load_experiment_spec(table), torso_random).size(), 1u);
}

TEST(Spec, AnAgentsExplorerMistakesAreOneLine) {
  const fs::path table = shipped_spec_path("table");
  expect_refused(table, {"agents.torso.explorer.kind", "least-tried", "greedy"},
                 {.set = {{"agents.torso.explorer.kind", "greedy"}}});
  expect_refused(table, {"agents.torso.explorer.kind", "external", "explorer.kind"},
                 {.set = {{"agents.torso.explorer.kind", "external"}}});
  expect_refused(table, {"agents.torso.explorer", "map", "kind"},
                 {.set = {{"agents.torso.explorer", "random"}}});
  expect_refused(table, {"agents.torso.explorer", "kind"},
                 {.set = {{"agents.torso.explorer", "{gamma: 0.5}"}}});
  expect_refused(table, {"agents.torso.explorer", "expected kind"},
                 {.set = {{"agents.torso.explorer", "{}"}}});
  expect_refused(table, {"agents.head", "no agent 'head'", "torso, left_arm, right_arm"},
                 {.set = {{"agents.head.explorer.kind", "random"}}});
}

TEST(Spec, AHierarchyNamesItsChildrenAndReadsBackAsItself) {
  const ExperimentSpec spec = load_experiment_spec(shipped_spec_path("table-hierarchy"));
  ASSERT_TRUE(spec.hierarchy.has_value());
  EXPECT_EQ(spec.hierarchy->children, (std::vector<std::string>{"torso", "right_arm"}));
  EXPECT_EQ(spec.hierarchy->interesting.by, agent::InterestingBy::kTries);
  EXPECT_EQ(spec.hierarchy->interesting.percentile, 95.0);
  EXPECT_EQ(spec.hierarchy->explorer, agent::ParentExplorerKind::kCurious);
  EXPECT_FALSE(spec.hierarchy->start_after.has_value());
  const ExperimentSpec set = load_experiment_spec(shipped_spec_path("table-hierarchy"),
                                                  {.set = {{"hierarchy.start_after", "300"},
                                                           {"hierarchy.interesting.by", "reward"},
                                                           {"hierarchy.explorer", "random"},
                                                           {"hierarchy.children", "[left_arm]"}}});
  EXPECT_EQ(set.hierarchy->start_after, 300);
  EXPECT_EQ(set.hierarchy->interesting.by, agent::InterestingBy::kReward);
  EXPECT_EQ(set.hierarchy->explorer, agent::ParentExplorerKind::kRandom);
  EXPECT_EQ(set.hierarchy->children, std::vector<std::string>{"left_arm"});
  // The filled spec says it again; a spec without one writes none.
  const std::string yaml = spec_to_yaml(set);
  const ExperimentSpec again = load_experiment_spec_text(yaml, "filled.yaml");
  EXPECT_EQ(spec_to_yaml(again), yaml);
  EXPECT_EQ(differing_keys(spec, set).size(), 4u);
  EXPECT_EQ(spec_to_yaml(load_experiment_spec(shipped_spec_path("table"))).find("hierarchy"),
            std::string::npos);
}

TEST(Spec, HierarchyMistakesAreOneLine) {
  const fs::path spec = shipped_spec_path("table-hierarchy");
  expect_refused(spec, {"hierarchy.children", "no agent 'head'"},
                 {.set = {{"hierarchy.children", "[torso, head]"}}});
  expect_refused(spec, {"hierarchy.children", "'torso' twice"},
                 {.set = {{"hierarchy.children", "[torso, torso]"}}});
  expect_refused(spec, {"hierarchy", "children"}, {.set = {{"hierarchy", "{explorer: random}"}}});
  expect_refused(spec, {"hierarchy.interesting.percentile", "100"},
                 {.set = {{"hierarchy.interesting.percentile", "101"}}});
  expect_refused(spec, {"hierarchy.interesting.by", "tries", "reward"},
                 {.set = {{"hierarchy.interesting.by", "most"}}});
  expect_refused(spec, {"hierarchy.explorer", "curious", "random"},
                 {.set = {{"hierarchy.explorer", "pig"}}});
  expect_refused(spec, {"hierarchy.start_after"}, {.set = {{"hierarchy.start_after", "0"}}});
  expect_refused(spec, {"hierarchy", "lockstep"}, {.set = {{"schedule", "async"}}});
  expect_refused(spec, {"hierarchy", "grows"}, {.set = {{"agents.torso.grow", "true"}}});
}

TEST(Spec, BrokenFilesAreRefused) {
  expect_refused(write_spec("syntax.yaml", "name: x\nagents: [\n"), {"not valid YAML", "line"});
  expect_refused(write_spec("list.yaml", "- a\n- b\n"), {"expected a map"});
  expect_refused(edited("robot.yaml", "robot: icub", "robot: marsupial"),
                 {"robot", "marsupial", "does not exist"});
  try {
    load_experiment_spec("/nowhere/spec.yaml");
    ADD_FAILURE();
  } catch (const SpecError& e) {
    EXPECT_NE(std::string(e.what()).find("/nowhere/spec.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace curious::spec
