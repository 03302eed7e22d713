// The single-arm exploration end to end on the simulated iCub, briefly: what a run
// directory holds, that a run is reproducible from its seed, and that an output
// directory is never overwritten silently.
#include "experiments/exploration.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

#include "agent/model_io.h"

namespace curious::experiments {
namespace {
namespace fs = std::filesystem;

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
  Rig rig = make_icub_rig({.scene = Scene::kAlone, .seed = seed});
  ExplorationOptions options;
  options.experiment = "single-arm";
  options.explorer = explorer;
  options.transitions = transitions;
  options.seed = seed;
  options.out_dir = dir.string();
  options.overwrite = overwrite;
  return run_exploration(rig, {single_arm_agent()}, options);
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
  EXPECT_EQ(summary["settled"].get<int>() + summary["timeouts"].get<int>(), 40);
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

TEST(Exploration, MissingParentAndUnknownExplorerAreRefusedBeforeAnythingIsWritten) {
  const fs::path dir = fresh_dir("no_such_parent") / "run";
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
  Rig rig = make_icub_rig({.scene = Scene::kAlone});
  std::atomic<bool> stop{true};
  ExplorationOptions options;
  options.experiment = "single-arm";
  options.transitions = 100;
  options.out_dir = dir.string();
  options.stop = &stop;
  const auto result = run_exploration(rig, {single_arm_agent()}, options);
  EXPECT_TRUE(result.interrupted);
  const auto summary = nlohmann::json::parse(read_all((dir / "summary.json").string()));
  EXPECT_TRUE(summary["interrupted"].get<bool>());
  EXPECT_EQ(summary["transitions"], 0);
  EXPECT_TRUE(fs::exists(dir / "model.json"));
}

}  // namespace
}  // namespace curious::experiments

namespace curious::experiments {
namespace {

TEST(IcubRig, TheTableSceneStartsAtRestClearOfTheTable) {
  // The reactive layer must not begin a table run by fighting an envelope.
  Rig rig = make_icub_rig({.scene = Scene::kTable});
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
  Rig rig = make_icub_rig({.scene = Scene::kAlone});
  AgentSpec arm = single_arm_agent();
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
