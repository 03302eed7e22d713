// What replays a run (issue 17): the trajectory between its samples, the checks of a
// trajectory and of a video's options, the caption, and pictures framed to the robot and
// its workspace: the camera fitted from the model's bounds, a floor, a transparent
// background.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error_of.h"
#include "render/renderer.h"
#include "render/trajectory.h"
#include "render/video.h"

namespace curious::render {
namespace {

const std::string kRobot = std::string(CURIOUS_SOURCE_DIR) + "/robots/icub/icub_upper_body.xml";
const robot::MjcfSource kAlone{kRobot, ""};
const robot::MjcfSource kTable = robot::compose_mjcf(
    kRobot, {.fragment_files = {std::string(CURIOUS_SOURCE_DIR) + "/scenes/table.xml"}});

Trajectory elbow_trajectory() {
  Trajectory t;
  t.joint_names = {"r_elbow", "r_shoulder_roll"};
  t.robot_s = {0.0, 0.1, 0.2};
  t.q_deg = {{10, 20}, {30, 20}, {30, 60}};
  return t;
}

double angle(const JointPose& pose, const std::string& joint) {
  for (const auto& [name, value] : pose) {
    if (name == joint) return value;
  }
  ADD_FAILURE() << joint << " not in the pose";
  return 0.0;
}

using testing_support::error_of;

TEST(Trajectory, PosesBetweenSamplesAreLinearAndOutsideThemClamped) {
  const Trajectory t = elbow_trajectory();
  EXPECT_DOUBLE_EQ(angle(t.pose_at(0.05), "r_elbow"), 20.0);
  EXPECT_DOUBLE_EQ(angle(t.pose_at(0.15), "r_shoulder_roll"), 40.0);
  EXPECT_DOUBLE_EQ(angle(t.pose_at(-1.0), "r_elbow"), 10.0);
  EXPECT_DOUBLE_EQ(angle(t.pose_at(5.0), "r_shoulder_roll"), 60.0);
  EXPECT_DOUBLE_EQ(angle(t.pose_at(0.1), "r_elbow"), 30.0);
}

TEST(Trajectory, ChecksNameWhatIsWrong) {
  const std::vector<std::string> joints = hinge_joint_names(kAlone);
  EXPECT_NO_THROW(check_trajectory(elbow_trajectory(), joints, "run"));
  Trajectory empty = elbow_trajectory();
  empty.robot_s.clear();
  empty.q_deg.clear();
  EXPECT_EQ(error_of<std::runtime_error>([&] { check_trajectory(empty, joints, "run"); }),
            "run: the run has no trajectory samples");
  Trajectory unknown = elbow_trajectory();
  unknown.joint_names[0] = "r_knee";
  EXPECT_EQ(error_of<std::runtime_error>([&] { check_trajectory(unknown, joints, "run"); }),
            "run: joint 'r_knee' is not in the run's model");
  Trajectory back = elbow_trajectory();
  back.robot_s[2] = 0.05;
  EXPECT_EQ(error_of<std::runtime_error>([&] { check_trajectory(back, joints, "run"); }),
            "run: sample 3: its time is not finite or goes back");
  Trajectory short_row = elbow_trajectory();
  short_row.q_deg[1].pop_back();
  EXPECT_EQ(error_of<std::runtime_error>([&] { check_trajectory(short_row, joints, "run"); }),
            "run: sample 2 has 1 joints, the run's robot 2");
  Trajectory nan = elbow_trajectory();
  nan.q_deg[0][1] = std::nan("");
  EXPECT_EQ(error_of<std::runtime_error>([&] { check_trajectory(nan, joints, "run"); }),
            "run: sample 1: an angle is not finite");
}

Trajectory long_trajectory(double seconds) {
  Trajectory t;
  t.joint_names = {"r_elbow"};
  for (int i = 0; i <= static_cast<int>(std::lround(seconds * 10)); ++i) {
    t.robot_s.push_back(i / 10.0);
    t.q_deg.push_back({30.0});
  }
  return t;
}

TEST(VideoPlan, TheDefaultIsAMinuteAtMostAndNeverSlowerThanRealTime) {
  const VideoPlan hour = plan_video(long_trajectory(3600.0), {});
  EXPECT_DOUBLE_EQ(hour.speed, 60.0);
  EXPECT_EQ(hour.frames, 1800);  // 60 s at 30 fps
  EXPECT_NEAR(hour.video_s(), 60.0, 1e-9);
  const VideoPlan short_run = plan_video(long_trajectory(20.0), {});
  EXPECT_DOUBLE_EQ(short_run.speed, 1.0);
  EXPECT_EQ(short_run.frames, 600);
}

TEST(VideoPlan, FromToAndSpeedAreTaken) {
  VideoOptions options;
  options.from_s = 100.0;
  options.to_s = 400.0;
  options.speed = 10.0;
  options.fps = 25.0;
  const VideoPlan plan = plan_video(long_trajectory(3600.0), options);
  EXPECT_DOUBLE_EQ(plan.from_s, 100.0);
  EXPECT_DOUBLE_EQ(plan.to_s, 400.0);
  EXPECT_EQ(plan.frames, 750);  // 30 s at 25 fps
}

TEST(VideoPlan, BadOptionsAreOneLineErrors) {
  const Trajectory t = long_trajectory(60.0);
  auto error = [&](auto change) {
    VideoOptions options;
    change(options);
    return error_of<std::invalid_argument>([&] { plan_video(t, options); });
  };
  EXPECT_EQ(error([](VideoOptions& o) { o.speed = -2.0; }), "speed must be a positive number");
  EXPECT_EQ(error([](VideoOptions& o) { o.speed = std::nan(""); }),
            "speed must be a positive number");
  EXPECT_EQ(error([](VideoOptions& o) { o.from_s = 61.0; }),
            "from_s 61.0 is outside the run's trajectory, [0.0, 60.0] s");
  EXPECT_EQ(error([](VideoOptions& o) { o.to_s = std::nan(""); }),
            "to_s nan is outside the run's trajectory, [0.0, 60.0] s");
  EXPECT_EQ(error([](VideoOptions& o) {
              o.from_s = 30.0;
              o.to_s = 30.0;
            }),
            "to_s must be after from_s (30.0 s to 30.0 s)");
  EXPECT_EQ(error([](VideoOptions& o) { o.fps = 500.0; }), "fps must be within [1, 120]");
  EXPECT_EQ(error([](VideoOptions& o) { o.width = 99; }),
            "a video's width and height must be even and within 16..4096");
  EXPECT_EQ(error([](VideoOptions& o) { o.speed = 0.01; }),
            "the clip would last 6000.0 s, more than an hour: a higher speed or a shorter "
            "from_s to to_s");
}

TEST(Captions, TellTheTransitionUnderWayAndTheLastEnding) {
  const Captions captions({
      {.agent = "arm",
       .n = 1,
       .state = 4,
       .goal = 5,
       .outcome = 5,
       .ending = "settled",
       .start_s = 0.0,
       .duration_s = 2.0,
       .state_actions_tried = 1,
       .state_actions_total = 16},
      {.agent = "arm",
       .n = 2,
       .state = 5,
       .goal = 7,
       .outcome = 6,
       .ending = "timeout",
       .start_s = 2.0,
       .duration_s = 20.0,
       .state_actions_tried = 2,
       .state_actions_total = 16},
  });
  const auto [labels, during_first] = captions.at(1.0);
  EXPECT_EQ(labels, "robot time\narm");
  EXPECT_EQ(during_first,
            "1.0 s\ntransition 1: state 4 -> goal 5, last ended -, tried 0/16 state-actions");
  // The second is under way: its ending is not known yet, the first's is.
  EXPECT_EQ(captions.at(3.0).second,
            "3.0 s\ntransition 2: state 5 -> goal 7, last ended settled, tried 1/16 "
            "state-actions");
  EXPECT_EQ(captions.at(30.0).second,
            "30.0 s\ntransition 2: state 5 -> goal 7, last ended timeout, tried 2/16 "
            "state-actions (holding)");
}

// The share of the pictures' rows and columns between the first and last that differ from
// the background in any of them: how much of the frame the drawings span together.
std::pair<double, double> span(const std::vector<Image>& images) {
  const Image& first = images.front();
  int top = first.height, bottom = -1, left = first.width, right = -1;
  for (const Image& image : images) {
    for (int row = 0; row < image.height; ++row) {
      for (int col = 0; col < image.width; ++col) {
        const std::size_t p = 3 * (static_cast<std::size_t>(row) * image.width + col);
        bool background = true;
        for (int c = 0; c < 3; ++c) background &= image.rgb[p + c] == Renderer::kBackgroundRgb[c];
        if (background) continue;
        top = std::min(top, row);
        bottom = std::max(bottom, row);
        left = std::min(left, col);
        right = std::max(right, col);
      }
    }
  }
  if (bottom < 0) return {0.0, 0.0};
  return {static_cast<double>(right - left + 1) / first.width,
          static_cast<double>(bottom - top + 1) / first.height};
}

const JointPose kArmsDown = {
    {"r_shoulder_roll", 15}, {"r_elbow", 30}, {"l_shoulder_roll", 15}, {"l_elbow", 30}};
const JointPose kRightArmUp = {{"r_shoulder_pitch", -90}, {"r_shoulder_roll", 40}};

TEST(Framing, TheFittedCameraFillsTheFrameWithTheRobotFromEveryView) {
  Renderer renderer(kAlone, 160, 120);
  const Bounds bounds = renderer.workspace({kArmsDown, kRightArmUp});
  for (const auto& [azimuth, elevation] :
       std::vector<std::pair<double, double>>{{-40, -22}, {0, -8}, {-90, -8}, {0, -89}}) {
    const Camera camera = renderer.fit(bounds, azimuth, elevation);
    const auto [wide, high] =
        span({renderer.render(kArmsDown, camera), renderer.render(kRightArmUp, camera)});
    // The robot in the poses the workspace was taken over spans most of the frame one way
    // or the other, and is not cut by its edges.
    EXPECT_GT(std::max(wide, high), 0.75) << azimuth << " " << elevation;
    EXPECT_LT(std::max(wide, high), 1.0) << "cut at the edge: " << azimuth << " " << elevation;
  }
}

TEST(Framing, TheTableIsInTheWorkspace) {
  Renderer alone(kAlone, 160, 120), table(kTable, 160, 120);
  const Bounds a = alone.workspace({kArmsDown}), t = table.workspace({kArmsDown});
  // The table reaches further than the robot's arms hanging down, in front and below.
  EXPECT_LT(t.lower[2], a.lower[2]);
  EXPECT_GT(t.upper[1] - t.lower[1], a.upper[1] - a.lower[1] + 0.5);
}

TEST(Framing, TheFloorStandsUnderTheWorkspaceAndATransparentBackgroundIsClear) {
  Renderer renderer(kAlone, 160, 120);
  const Bounds bounds = renderer.workspace({kArmsDown});
  const Camera camera = renderer.fit(bounds, 0, -8);
  const Image plain = renderer.render(kArmsDown, camera);
  renderer.set_style({.floor = true}, bounds);
  const Image floor = renderer.render(kArmsDown, camera);
  // The bottom row is floor, no longer background.
  auto bottom_background = [](const Image& image) {
    int count = 0;
    for (int col = 0; col < image.width; ++col) {
      const std::size_t p = 3 * (static_cast<std::size_t>(image.height - 1) * image.width + col);
      count += image.rgb[p] == Renderer::kBackgroundRgb[0] &&
               image.rgb[p + 1] == Renderer::kBackgroundRgb[1];
    }
    return count;
  };
  EXPECT_GT(bottom_background(plain), plain.width / 2);
  EXPECT_EQ(bottom_background(floor), 0);
  EXPECT_TRUE(floor.alpha.empty());

  renderer.set_style({.floor = true, .transparent = true}, bounds);
  const Image clear = renderer.render(kArmsDown, camera);
  ASSERT_EQ(clear.alpha.size(), clear.pixel_count());
  EXPECT_EQ(clear.alpha[0], 0) << "a corner shows nothing";
  const auto opaque = std::count(clear.alpha.begin(), clear.alpha.end(), 255);
  EXPECT_GT(opaque, static_cast<long>(clear.pixel_count() / 20)) << "the robot is opaque";
  EXPECT_LT(opaque, static_cast<long>(clear.pixel_count() / 2)) << "no floor when transparent";
}

}  // namespace
}  // namespace curious::render
