// `curious render DIR`: the pictures a run directory yields, and a one-line error naming
// the file (and line) for each way the directory can be wrong.
#include "render/render_run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "exploration/world.h"
#include "render/png.h"
#include "spec/experiment_spec.h"

namespace curious::render {
namespace {
namespace fs = std::filesystem;

const std::string kHeader =
    "robot_s,torso_pitch,torso_roll,torso_yaw,r_shoulder_pitch,r_shoulder_roll,"
    "r_shoulder_yaw,r_elbow,r_wrist_prosup,r_wrist_pitch,r_wrist_yaw,l_shoulder_pitch,"
    "l_shoulder_roll,l_shoulder_yaw,l_elbow,l_wrist_prosup,l_wrist_pitch,l_wrist_yaw";
// Right arm from hanging to abducted over five seconds of robot time.
const std::string kRows =
    "0.02,0,0,0,0,10,0,30,0,0,0,0,10,0,30,0,0,0\n"
    "1.00,0,0,0,-10,30,0,40,0,0,0,0,10,0,30,0,0,0\n"
    "2.00,5,0,0,-20,50,5,50,0,0,0,0,10,0,30,0,0,0\n"
    "3.00,10,0,0,-30,70,10,60,0,0,0,0,10,0,30,0,0,0\n"
    "4.00,10,0,0,-40,90,10,70,0,0,0,0,10,0,30,0,0,0\n";

RenderRunOptions small() {
  RenderRunOptions options;
  options.width = 160;
  options.height = 120;
  options.max_composite_poses = 4;
  return options;
}

class RenderRun : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(testing::TempDir()) /
           ("render_run_" +
            std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write("summary.json", R"({"experiment": "table", "scene": "table"})");
    write("poses.csv", kHeader + "\n" + kRows);
  }
  void TearDown() override { fs::remove_all(dir_); }

  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }

  int run(const std::string& out_dir, std::ostream& out) {
    // As `curious render` does: the world from the run's spec (here, from its summary's
    // experiment, as for runs made before specs).
    const auto world = spec::load_run_spec(dir_.string()).world;
    return render_run(dir_.string(), out_dir, experiments::world_model(world), std::nullopt, out,
                      small());
  }

  // The message of the runtime_error render_run throws, checked to be one line.
  std::string error() {
    std::ostringstream out;
    try {
      run("", out);
    } catch (const std::runtime_error& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_FALSE(fs::exists(dir_ / "figures" / "composite.png"));
      return message;
    }
    return "(no error)";
  }

  fs::path dir_;
};

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_F(RenderRun, WritesSnapshotsAndCompositeAndPrintsTheirPaths) {
  std::ostringstream out;
  const fs::path figures = dir_ / "out" / "figs";
  EXPECT_EQ(run(figures.string(), out), 0);
  for (const char* name : {"snapshot.png", "snapshot_first.png", "composite.png"}) {
    const fs::path path = figures / name;
    ASSERT_TRUE(fs::exists(path)) << path;
    EXPECT_TRUE(contains(out.str(), path.string() + "\n")) << out.str();
    const Image image = read_png(path.string());
    EXPECT_EQ(image.width, 160);
    EXPECT_EQ(image.height, 120);
  }
  // The first pose hangs the right arm, the last abducts it.
  EXPECT_NE(read_png((figures / "snapshot.png").string()).rgb,
            read_png((figures / "snapshot_first.png").string()).rgb);
}

TEST_F(RenderRun, DefaultOutputIsTheRunsFiguresFolder) {
  write("summary.json", R"({"experiment": "single-arm", "scene": "alone"})");
  std::ostringstream out;
  EXPECT_EQ(run("", out), 0);
  EXPECT_TRUE(fs::exists(dir_ / "figures" / "composite.png"));
  EXPECT_TRUE(contains(out.str(), (dir_ / "figures" / "snapshot.png").string()));
}

TEST_F(RenderRun, MissingRunDirectory) {
  std::ostringstream out;
  const std::string missing = (dir_ / "nope").string();
  try {
    render_run(
        missing, "",
        robot::MjcfSource{std::string(CURIOUS_SOURCE_DIR) + "/robots/icub/icub_upper_body.xml", ""},
        std::nullopt, out, small());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), missing)) << e.what();
  }
}

TEST_F(RenderRun, MissingSummary) {
  fs::remove(dir_ / "summary.json");
  const std::string message = error();
  EXPECT_TRUE(contains(message, "summary.json")) << message;
}

TEST_F(RenderRun, MalformedSummary) {
  write("summary.json", "{\"scene\": \"table\",\n");
  const std::string message = error();
  EXPECT_TRUE(contains(message, "summary.json")) << message;
  EXPECT_TRUE(contains(message, "JSON")) << message;
}

TEST_F(RenderRun, SummaryWithoutAKnownScene) {
  write("summary.json", R"({"scene": "alone"})");
  EXPECT_TRUE(contains(error(), "summary.json"));
  write("summary.json", R"({"experiment": "kitchen"})");
  const std::string message = error();
  EXPECT_TRUE(contains(message, "summary.json")) << message;
  EXPECT_TRUE(contains(message, "kitchen")) << message;
}

TEST_F(RenderRun, MissingPoses) {
  fs::remove(dir_ / "poses.csv");
  const std::string message = error();
  EXPECT_TRUE(contains(message, "poses.csv")) << message;
}

TEST_F(RenderRun, PosesWithoutRows) {
  write("poses.csv", kHeader + "\n");
  const std::string message = error();
  EXPECT_TRUE(contains(message, "poses.csv")) << message;
  EXPECT_TRUE(contains(message, "no pose rows")) << message;
}

TEST_F(RenderRun, RowWithTheWrongNumberOfColumns) {
  write("poses.csv", kHeader + "\n" + "0,1,2\n");
  const std::string message = error();
  EXPECT_TRUE(contains(message, "poses.csv:2")) << message;
  EXPECT_TRUE(contains(message, "3 columns")) << message;
}

TEST_F(RenderRun, FieldThatIsNotANumber) {
  write("poses.csv", kHeader + "\n" + kRows + "5.00,0,0,0,0,10,0,abc,0,0,0,0,10,0,30,0,0,0\n");
  const std::string message = error();
  EXPECT_TRUE(contains(message, "poses.csv:7")) << message;
  EXPECT_TRUE(contains(message, "'abc'")) << message;
  EXPECT_TRUE(contains(message, "r_elbow")) << message;
}

TEST_F(RenderRun, FieldThatIsNotFinite) {
  write("poses.csv", kHeader + "\n" + "0,0,0,0,0,10,0,nan,0,0,0,0,10,0,30,0,0,0\n");
  const std::string message = error();
  EXPECT_TRUE(contains(message, "poses.csv:2")) << message;
  EXPECT_TRUE(contains(message, "'nan'")) << message;
}

TEST_F(RenderRun, UnknownJointColumn) {
  write("poses.csv", "robot_s,r_elbow,r_knee\n0,30,10\n");
  const std::string message = error();
  EXPECT_TRUE(contains(message, "poses.csv:1")) << message;
  EXPECT_TRUE(contains(message, "'r_knee'")) << message;
}

TEST_F(RenderRun, HeaderThatDoesNotStartWithTime) {
  write("poses.csv", "r_elbow,l_elbow\n30,30\n");
  const std::string message = error();
  EXPECT_TRUE(contains(message, "poses.csv:1")) << message;
  EXPECT_TRUE(contains(message, "robot_s")) << message;
}

TEST_F(RenderRun, OutputPathThatIsAFile) {
  write("taken", "a file");
  std::ostringstream out;
  try {
    run((dir_ / "taken").string(), out);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), (dir_ / "taken").string())) << e.what();
  }
}

}  // namespace
}  // namespace curious::render
