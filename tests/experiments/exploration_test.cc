// The single-arm exploration end to end on the simulated iCub, briefly: what a run
// directory holds, that a run is reproducible from its seed, and that an output
// directory is never overwritten silently.
#include "exploration/exploration.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

#include "agent/model_io.h"
#include "cli/graph_study.h"
#include "common/shipped.h"
#include "run_store/run_database.h"

namespace curious::experiments {
namespace {
namespace fs = std::filesystem;
using testing_support::shipped;
using testing_support::shipped_agent;
using testing_support::shipped_rig;

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / name;
  fs::remove_all(dir);
  return dir;
}

ExplorationResult explore(const fs::path& dir, int transitions, std::uint64_t seed,
                          const std::string& explorer = "curious", bool overwrite = false) {
  Rig rig = shipped_rig("single-arm", seed);
  ExplorationOptions options;
  options.experiment = "single-arm";
  options.explorer = agent::parse_explorer(explorer);
  options.transitions = transitions;
  options.seed = seed;
  options.out_dir = dir.string();
  options.overwrite = overwrite;
  return run_exploration(rig, {shipped_agent("single-arm", "right_arm")}, options);
}

TEST(Exploration, RunDirectoryHoldsAConsistentRun) {
  const fs::path dir = fresh_dir("run_consistent");
  const auto result = explore(dir, 40, 3);
  for (const char* file : {"summary.json", "model.json", "rewards.csv", "transitions.csv"}) {
    EXPECT_TRUE(fs::exists(dir / file)) << file;
  }
  const auto summary = nlohmann::json::parse(read_all((dir / "summary.json").string()));
  EXPECT_EQ(summary["experiment"], "single-arm");
  EXPECT_EQ(summary["explorer"], "curious");
  EXPECT_EQ(summary["transitions"], 40);
  EXPECT_EQ(summary["states_total"], 81);
  EXPECT_EQ(summary["state_actions_total"], 1296);
  EXPECT_TRUE(summary["first_full_coverage"].is_null());
  ASSERT_EQ(summary["coverage"].size(), 40u);
  EXPECT_EQ(summary["coverage"][39][0], 40);
  const auto tries = summary["tries"].get<std::vector<int>>();
  const auto visits = summary["visits"].get<std::vector<int>>();
  EXPECT_EQ(std::accumulate(tries.begin(), tries.end(), 0), 40);
  EXPECT_EQ(std::accumulate(visits.begin(), visits.end(), 0), 40);
  EXPECT_EQ(summary["settled"].get<int>() + summary["blocked"].get<int>() +
                summary["timeouts"].get<int>(),
            40);
  // The curious agent tries only new state-actions this early (the paper's Figure 4).
  EXPECT_EQ(summary["coverage"][39][2], 40);
  EXPECT_GT(summary["robot_seconds"].get<double>(), 40 * 1.0);

  const auto loaded = agent::load_model((dir / "model.json").string());
  EXPECT_EQ(loaded.agent, "right_arm");
  EXPECT_EQ(loaded.metadata["joints"][0]["name"], "r_shoulder_pitch");
  EXPECT_EQ(std::vector<int>(loaded.model.tries().begin(), loaded.model.tries().end()), tries);

  std::ifstream csv(dir / "transitions.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 40);
  std::ifstream rewards(dir / "rewards.csv");
  rows = -1;
  while (std::getline(rewards, line)) ++rows;
  EXPECT_EQ(rows, 2 * 1296) << "snapshots at 0 and at the end";
  // Its database says it ended, what a study's runner reads.
  EXPECT_EQ(RunDatabase::open_for_reading(dir.string()).find_meta(RunDatabase::kEndedKey),
            "complete");
}

TEST(Exploration, SameSeedSameRun) {
  const fs::path a = fresh_dir("run_seed_a"), b = fresh_dir("run_seed_b"),
                 c = fresh_dir("run_seed_c");
  explore(a, 25, 5, "random");
  explore(b, 25, 5, "random");
  explore(c, 25, 6, "random");
  EXPECT_EQ(read_all((a / "transitions.csv").string()), read_all((b / "transitions.csv").string()));
  EXPECT_NE(read_all((a / "transitions.csv").string()), read_all((c / "transitions.csv").string()));
}

TEST(Exploration, ExistingRunIsNotOverwrittenSilently) {
  const fs::path dir = fresh_dir("run_twice");
  explore(dir, 5, 1);
  const std::string before = read_all((dir / "summary.json").string());
  EXPECT_THROW(explore(dir, 5, 2), std::runtime_error);
  EXPECT_EQ(read_all((dir / "summary.json").string()), before);
  EXPECT_NO_THROW(explore(dir, 5, 2, "curious", /*overwrite=*/true));
  EXPECT_NE(read_all((dir / "summary.json").string()), before);
}

// Missing parents are made as mkdir -p makes them; a file where a parent should be is not.
TEST(Exploration, AFileForAParentAndUnknownExplorerAreRefusedBeforeAnythingIsWritten) {
  const fs::path parent = fresh_dir("file_for_parent");
  fs::create_directories(parent);
  std::ofstream(parent / "file") << "not a directory";
  const fs::path dir = parent / "file" / "run";
  EXPECT_THROW(explore(dir, 5, 1), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir));
  const fs::path other = fresh_dir("bad_explorer");
  EXPECT_THROW(explore(other, 5, 1, "greedy"), std::invalid_argument);
  EXPECT_FALSE(fs::exists(other));
}

}  // namespace
}  // namespace curious::experiments

namespace curious::experiments {
namespace {

TEST(Exploration, AStopRequestStillWritesTheRun) {
  const fs::path dir = fresh_dir("run_stopped");
  Rig rig = shipped_rig("single-arm");
  std::atomic<bool> stop{true};
  ExplorationOptions options;
  options.experiment = "single-arm";
  options.transitions = 100;
  options.out_dir = dir.string();
  options.stop = &stop;
  const auto result = run_exploration(rig, {shipped_agent("single-arm", "right_arm")}, options);
  EXPECT_TRUE(result.interrupted);
  const auto summary = nlohmann::json::parse(read_all((dir / "summary.json").string()));
  EXPECT_TRUE(summary["interrupted"].get<bool>());
  EXPECT_EQ(summary["transitions"], 0);
  EXPECT_TRUE(fs::exists(dir / "model.json"));
  EXPECT_EQ(RunDatabase::open_for_reading(dir.string()).find_meta(RunDatabase::kEndedKey),
            "interrupted");
  // Resumed, it is a partial run again until it ends, then complete.
  Rig again = shipped_rig("single-arm");
  options.resume = true;
  stop = false;
  options.transitions = 3;
  run_exploration(again, {shipped_agent("single-arm", "right_arm")}, options);
  EXPECT_EQ(RunDatabase::open_for_reading(dir.string()).find_meta(RunDatabase::kEndedKey),
            "complete");
}

}  // namespace
}  // namespace curious::experiments

namespace curious::experiments {
namespace {

TEST(World, TheTableSceneStartsAtRestClearOfTheTable) {
  // The reactive layer must not begin a table run by fighting an envelope.
  Rig rig = shipped_rig("table");
  double fastest = 0.0;
  for (int tick = 0; tick < 250; ++tick) {
    rig.controller->tick();
    EXPECT_TRUE(rig.controller->geometric_model().field_contacts().empty());
    for (double v : rig.controller->velocities_deg_s()) fastest = std::max(fastest, std::abs(v));
  }
  EXPECT_LT(fastest, 3.0) << "deg/s: only encoder noise should move it";
}

}  // namespace
}  // namespace curious::experiments

namespace curious::experiments {
namespace {

TEST(Exploration, AnySampleSetCanReplaceTheLattice) {
  const fs::path dir = fresh_dir("run_samples");
  const fs::path samples = fs::path(testing::TempDir()) / "samples.txt";
  {
    std::ofstream out(samples);
    out << "# 20 configurations of shoulder pitch, roll, yaw, elbow (normalised)\n";
    for (int i = 0; i < 20; ++i) {
      out << 0.2 + 0.03 * i << ' ' << 0.3 + 0.02 * (i % 7) << ' ' << 0.4 + 0.01 * (i % 5) << ' '
          << 0.5 - 0.02 * (i % 3) << '\n';
    }
  }
  Rig rig = shipped_rig("single-arm");
  AgentSpec arm = shipped_agent("single-arm", "right_arm");
  arm.samples_path = samples.string();
  ExplorationOptions options;
  options.experiment = "single-arm";
  options.transitions = 10;
  options.out_dir = dir.string();
  run_exploration(rig, {arm}, options);
  const auto summary = nlohmann::json::parse(read_all((dir / "summary.json").string()));
  EXPECT_EQ(summary["states_total"], 20);
  EXPECT_EQ(summary["state_actions_total"], 20 * 16);

  // A sample file that does not fit is refused before an existing run is touched.
  std::ofstream(samples) << "0.5 0.5 0.5\n";
  const std::string before = read_all((dir / "summary.json").string());
  options.overwrite = true;
  EXPECT_THROW(run_exploration(rig, {arm}, options), std::runtime_error);
  EXPECT_EQ(read_all((dir / "summary.json").string()), before);
}

}  // namespace
}  // namespace curious::experiments

namespace curious::experiments {
namespace {

// The start time of every transition of one agent, from its transitions_<agent>.csv.
std::vector<std::string> start_times(const fs::path& csv_path) {
  std::ifstream csv(csv_path);
  std::string line;
  std::getline(csv, line);  // header
  std::vector<std::string> starts;
  while (std::getline(csv, line)) {
    std::stringstream fields(line);
    std::string field;
    for (int column = 0; column <= 5; ++column) std::getline(fields, field, ',');
    starts.push_back(field);  // start_robot_s
  }
  return starts;
}

nlohmann::json explore_table(const fs::path& dir, Schedule schedule, int transitions) {
  Rig rig = shipped_rig("table", 2);
  ExplorationOptions options;
  options.experiment = "table";
  options.transitions = transitions;
  options.seed = 2;
  options.schedule = schedule;
  options.out_dir = dir.string();
  return run_exploration(rig, shipped("table").agents, options).summary;
}

TEST(Exploration, EveryAgentMakesItsOwnTransitionsInLockstep) {
  const fs::path dir = fresh_dir("table_lockstep");
  const auto summary = explore_table(dir, Schedule::kLockstep, 6);
  EXPECT_EQ(summary["transitions"], 6);
  EXPECT_EQ(summary["schedule"], "lockstep");
  EXPECT_EQ(summary["tie_rule"], "random");
  std::vector<std::vector<std::string>> starts;
  for (const char* name : {"torso", "left_arm", "right_arm"}) {
    const auto& agent = summary["agents"][name];
    EXPECT_EQ(agent["transitions"], 6) << name;
    ASSERT_TRUE(agent["finished_robot_s"].is_number()) << name;
    EXPECT_LE(agent["finished_robot_s"].get<double>(), summary["robot_seconds"].get<double>());
    starts.push_back(start_times(dir / (std::string("transitions_") + name + ".csv")));
    ASSERT_EQ(starts.back().size(), 6u) << name;
  }
  // All three start each action together, after all three have ended the previous one.
  EXPECT_EQ(starts[0], starts[1]);
  EXPECT_EQ(starts[0], starts[2]);
  // The run ends when the last agent ends its last action.
  double last = 0.0;
  for (const char* name : {"torso", "left_arm", "right_arm"}) {
    last = std::max(last, summary["agents"][name]["finished_robot_s"].get<double>());
  }
  EXPECT_NEAR(last, summary["robot_seconds"].get<double>(), 1e-6);
}

TEST(Exploration, AsyncAgentsStartWhenTheirOwnActionEnds) {
  const fs::path dir = fresh_dir("table_async");
  const auto summary = explore_table(dir, Schedule::kAsync, 6);
  EXPECT_EQ(summary["schedule"], "async");
  const auto torso = start_times(dir / "transitions_torso.csv");
  const auto arm = start_times(dir / "transitions_right_arm.csv");
  ASSERT_EQ(torso.size(), 6u);
  ASSERT_EQ(arm.size(), 6u);
  EXPECT_EQ(torso[0], arm[0]);  // all start at the beginning
  EXPECT_NE(torso, arm);        // then each goes at its own pace
}

TEST(Exploration, ArmsWithTheSameSamplesShareOneGraphAndItIsRecorded) {
  const fs::path dir = fresh_dir("table_graphs");
  const auto summary = explore_table(dir, Schedule::kLockstep, 2);
  const auto left = agent::load_model((dir / "model_left_arm.json").string());
  const auto right = agent::load_model((dir / "model_right_arm.json").string());
  const auto torso = agent::load_model((dir / "model_torso.json").string());
  EXPECT_EQ(left.space().tie_rule(), agent::TieRule::kRandom);
  EXPECT_EQ(left.space().tie_seed(), tie_seed_for_run(2));
  EXPECT_EQ(torso.space().tie_seed(), tie_seed_for_run(2));
  for (int s = 0; s < 81; ++s) {
    for (int a = 0; a < 16; ++a) ASSERT_EQ(left.space().goal(s, a), right.space().goal(s, a));
  }
  const auto& graph = summary["agents"]["right_arm"]["graph"];
  const agent::GraphShape shape = right.space().graph_shape();
  EXPECT_EQ(graph["in_degree_min"], shape.in_degree_min);
  EXPECT_EQ(graph["in_degree_max"], shape.in_degree_max);
  EXPECT_EQ(graph["without_reverse"], shape.without_reverse);
  // Random ties leave no state as starved as the index rule's least-reached (4 incoming
  // actions); the most-reached still collect about 40, as the lattice's geometry implies.
  EXPECT_GT(shape.in_degree_min, 4);
}

TEST(Exploration, TheIndexRuleGivesTheEarlierGraph) {
  const fs::path dir = fresh_dir("run_index_ties");
  Rig rig = shipped_rig("single-arm");
  ExplorationOptions options;
  options.experiment = "single-arm";
  options.transitions = 3;
  options.out_dir = dir.string();
  AgentSpec arm = shipped_agent("single-arm", "right_arm");
  arm.ties = agent::TieRule::kIndex;
  const auto summary = run_exploration(rig, {arm}, options).summary;
  EXPECT_EQ(summary["tie_rule"], "index");
  EXPECT_EQ(summary["graph"]["in_degree_min"], 4);
  EXPECT_EQ(summary["graph"]["in_degree_max"], 39);
  const auto loaded = agent::load_model((dir / "model.json").string());
  const auto reference =
      agent::StateSpace::lattice(4, {0.25, 0.5, 0.75}, {-1, agent::TieRule::kIndex, 0});
  for (int s = 0; s < 81; ++s) {
    for (int a = 0; a < 16; ++a) ASSERT_EQ(loaded.space().goal(s, a), reference.goal(s, a));
  }
}

}  // namespace
}  // namespace curious::experiments

namespace curious::experiments {
namespace {

TEST(GraphStudy, TheIndexRulesGraphAloneMakesLeastTriedSlow) {
  // The review's finding, without the robot: on the index rule's lopsided graph
  // least-tried needs about ten times curious's transitions (on the robot: 0.105), on
  // random ties about twice (0.56). So that ratio measures the graph, not the robot.
  GraphStudyOptions options;
  options.seeds = {1, 2};
  for (agent::TieRule rule : {agent::TieRule::kIndex, agent::TieRule::kRandom}) {
    options.ties = rule;
    for (const GraphStudyRun& run : run_graph_study(options)) {
      ASSERT_GT(run.curious_coverage, 0);
      ASSERT_GT(run.least_tried_coverage, 0);
      const double ratio = static_cast<double>(run.curious_coverage) / run.least_tried_coverage;
      if (rule == agent::TieRule::kIndex) {
        EXPECT_LT(ratio, 0.2) << "seed " << run.seed;
        EXPECT_EQ(run.shape.in_degree_min, 4);
      } else {
        EXPECT_GT(ratio, 0.4) << "seed " << run.seed;
        EXPECT_GT(run.shape.in_degree_min, 4);
      }
    }
  }
  const auto json = graph_study_to_json(options, run_graph_study(options));
  EXPECT_EQ(json["tie_rule"], "random");
  EXPECT_EQ(json["runs"].size(), 2u);
  options.seeds.clear();
  EXPECT_THROW(run_graph_study(options), std::invalid_argument);
}

}  // namespace
}  // namespace curious::experiments

namespace curious::experiments {
namespace {

// A sample file of `count` samples in `dims` dimensions on a diagonal band of [0.3, 0.7].
fs::path band_samples(const std::string& name, int dims, int count) {
  const fs::path path = fs::path(testing::TempDir()) / name;
  std::ofstream out(path);
  for (int i = 0; i < count; ++i) {
    for (int d = 0; d < dims; ++d) out << 0.3 + 0.4 * ((i * (d + 3)) % count) / count << ' ';
    out << '\n';
  }
  return path;
}

TEST(Exploration, UntilCoveredStopsEachAgentAndAFinishedAgentHoldsStill) {
  // The torso (9 samples, 72 state-actions) covers long before the arm (17 samples, 272);
  // it then holds still while the arm goes on.
  const fs::path dir = fresh_dir("until_covered_each");
  AgentSpec torso = shipped_agent("table", "torso");
  torso.samples_path = band_samples("torso9.txt", 3, 9).string();
  AgentSpec arm = shipped_agent("single-arm", "right_arm");
  arm.samples_path = band_samples("arm17.txt", 4, 17).string();
  Rig rig = shipped_rig("single-arm", 4);
  ExplorationOptions options;
  options.experiment = "test";
  options.transitions = 2000;
  options.seed = 4;
  options.until_covered = true;
  options.out_dir = dir.string();
  const auto summary = run_exploration(rig, {torso, arm}, options).summary;
  const auto& t = summary["agents"]["torso"];
  const auto& a = summary["agents"]["right_arm"];
  ASSERT_TRUE(t["first_full_coverage"].is_number());
  ASSERT_TRUE(a["first_full_coverage"].is_number());
  EXPECT_EQ(t["transitions"], t["first_full_coverage"]);
  EXPECT_EQ(a["transitions"], a["first_full_coverage"]);
  const double torso_done = t["finished_robot_s"].get<double>();
  const double arm_done = a["finished_robot_s"].get<double>();
  ASSERT_LT(torso_done + 20.0, arm_done) << "the test needs the torso to finish well first";

  // The trajectory: every joint in the robot's order; the torso's joints stay where they
  // were held.
  std::vector<int> torso_columns;
  const auto& joints = rig.robot->joints();
  for (size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].name.rfind("torso_", 0) == 0) torso_columns.push_back(static_cast<int>(j));
  }
  ASSERT_EQ(torso_columns.size(), 3u);
  const std::vector<PoseRow> trajectory = RunDatabase::open_for_reading(dir.string()).trajectory();
  // At the spec's 10 Hz: consecutive samples a tenth of a second of robot time apart.
  ASSERT_GT(trajectory.size(), 100u);
  EXPECT_NEAR(trajectory[1].robot_s - trajectory[0].robot_s, 0.1, 0.021);
  // A fresh rig's robot time starts at 0, so the trajectory's robot_s and finished_robot_s
  // agree.
  std::vector<double> lowest(3, 1e9), highest(3, -1e9);
  int rows_after = 0;
  for (const PoseRow& row : trajectory) {
    ASSERT_EQ(row.q_deg.size(), joints.size());
    // Two seconds after it finished, the last action's settling is over.
    if (row.robot_s < torso_done + 2.0) continue;
    for (int i = 0; i < 3; ++i) {
      lowest[i] = std::min(lowest[i], row.q_deg[static_cast<size_t>(torso_columns[i])]);
      highest[i] = std::max(highest[i], row.q_deg[static_cast<size_t>(torso_columns[i])]);
    }
    ++rows_after;
  }
  // No end-pose file any more: the trajectory lives in the database only.
  EXPECT_FALSE(fs::exists(dir / "poses.csv"));
  EXPECT_GT(rows_after, 10);
  // Encoder noise is 0.1 deg; the arm's motion nudges the torso through the fields and
  // its servos by a few tenths of a degree at most.
  for (int i = 0; i < 3; ++i) EXPECT_LT(highest[i] - lowest[i], 1.5) << "torso joint " << i;
}

}  // namespace
}  // namespace curious::experiments

namespace curious::experiments {
namespace {

// A robot that cannot give its state, as real hardware: every call goes to a simulated
// one, but save_state says no.
class HardwareLike final : public robot::Robot {
 public:
  explicit HardwareLike(robot::Robot& inner) : inner_(inner) {}
  const std::vector<robot::JointSpec>& joints() const override { return inner_.joints(); }
  void read_encoders(std::span<double> out) override { inner_.read_encoders(out); }
  robot::CommandStatus command_velocity(int j, double v) override {
    return inner_.command_velocity(j, v);
  }
  robot::CommandStatus command_position(int j, double q) override {
    return inner_.command_position(j, q);
  }
  void advance(double seconds) override { inner_.advance(seconds); }
  double time_s() const override { return inner_.time_s(); }
  double time_step_s() const override { return inner_.time_step_s(); }
  std::vector<robot::Contact> contacts() const override { return inner_.contacts(); }

 private:
  robot::Robot& inner_;
};

// The single-arm world with the reactive layer driving the hardware-like robot.
struct HardwareRig {
  Rig rig;
  std::unique_ptr<HardwareLike> hardware;
  explicit HardwareRig(std::uint64_t seed) : rig(shipped_rig("single-arm", seed)) {
    hardware = std::make_unique<HardwareLike>(*rig.robot);
    reactive::ReactiveConfig config = rig.controller->config();
    rig.controller = std::make_unique<reactive::ReactiveController>(*hardware, config);
  }
};

TEST(Exploration, ARobotWithoutCheckpointsResumesFromTheLog) {
  // Without the robot's state a resumed run cannot be the uninterrupted one; it keeps
  // every committed transition, rebuilds the model from them and goes on from wherever
  // the robot is.
  const fs::path dir = fresh_dir("run_hardware_resume");
  ExplorationOptions options;
  options.experiment = "single-arm";
  options.transitions = 8;
  options.seed = 5;
  options.out_dir = dir.string();
  const AgentSpec arm = shipped_agent("single-arm", "right_arm");
  {
    HardwareRig first(5);
    run_exploration(first.rig, {arm}, options);
  }
  const std::string first_rows = read_all((dir / "transitions.csv").string());
  options.resume = true;
  options.transitions = 16;
  HardwareRig second(5);
  const auto result = run_exploration(second.rig, {arm}, options);
  EXPECT_EQ(result.resumed_from, 8);
  EXPECT_EQ(result.summary["transitions"], 16);
  const std::string rows = read_all((dir / "transitions.csv").string());
  EXPECT_EQ(rows.substr(0, first_rows.size()), first_rows) << "the committed rows stay";
  const auto model = agent::load_model((dir / "model.json").string()).model;
  int tries = 0;
  for (int t : model.tries()) tries += t;
  EXPECT_EQ(tries, 16) << "the model holds the replayed and the new transitions";
}

}  // namespace
}  // namespace curious::experiments

namespace curious::experiments {
namespace {

TEST(Hierarchy, AParentTakesATurnAfterEachRoundOfItsChildrenAndCountsApart) {
  const fs::path dir = fresh_dir("table_parent");
  Rig rig = testing_support::shipped_rig("table", 3);
  ExplorationOptions options;
  options.experiment = "table-hierarchy";
  options.transitions = 9;
  options.seed = 3;
  options.out_dir = dir.string();
  HierarchySpec spec;
  spec.children = {"torso", "right_arm"};
  spec.start_after = 4;
  options.hierarchy = spec;
  const auto summary =
      run_exploration(rig, testing_support::shipped("table").agents, options).summary;
  for (const char* name : {"torso", "left_arm", "right_arm"}) {
    EXPECT_EQ(summary["agents"][name]["transitions"], 9) << name;
  }
  const auto& parent = summary["parent"];
  EXPECT_EQ(parent["began_after"], (std::vector<int>{4, 4}));
  EXPECT_EQ(parent["transitions"], 5);  // after rounds 4..8: the run ends with round 9
  // In commit order: 4 rounds of the three children, then a parent row after each round.
  const std::vector<TransitionRow> rows = RunDatabase::open_for_reading(dir.string()).transitions();
  ASSERT_EQ(rows.size(), 27u + 5u);
  for (size_t i = 0; i < 12; ++i) EXPECT_NE(rows[i].agent, kParentAgent) << i;
  for (int round = 0; round < 5; ++round) {
    const size_t at = 12 + round * 4;
    EXPECT_EQ(rows[at].agent, kParentAgent) << round;
    for (size_t j = 1; j <= 3 && at + j < rows.size(); ++j) {
      EXPECT_NE(rows[at + j].agent, kParentAgent) << round;
    }
    // The parent moves one child; the product state it starts from is the children's.
    EXPECT_EQ(rows[at].n, round + 1);
  }
  EXPECT_TRUE(fs::exists(dir / "transitions_parent.csv"));
}

TEST(Hierarchy, AChildWithoutAnInterestingStateActionIsRefusedInOneLine) {
  Rig rig = testing_support::shipped_rig("table", 1);
  const auto agents = testing_support::shipped("table").agents;
  std::vector<std::unique_ptr<AgentStepper>> steppers;
  for (int i : {0, 2}) {
    const agent::StateSpace space = state_space_for(agents[i], 1);
    steppers.push_back(std::make_unique<AgentStepper>(
        agents[i], *rig.controller, agent::make_explorer(agent::ExplorerKind::kCurious, space, 1)));
  }
  HierarchySpec spec;
  spec.children = {"torso", "right_arm"};
  ParentRun parent(spec, {0, 2}, 1, {});
  const std::vector<const AgentStepper*> children = {steppers[0].get(), steppers[1].get()};
  EXPECT_FALSE(parent.ready(children));  // no child has tried everything
  try {
    parent.begin(children);  // nothing tried: every state-action's tries are equal
    ADD_FAILURE() << "began";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("agent 'torso' has no interesting state-action"), std::string::npos)
        << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
  }
  EXPECT_FALSE(parent.began());
}

}  // namespace
}  // namespace curious::experiments
