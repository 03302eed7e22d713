// Which poses a composite draws for a window of robot time and a spacing (pose_window.h),
// and the one-line errors for a window outside the run or a spacing that is not positive.
#include "render/pose_window.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace curious::render {
namespace {

// One joint, a sample every 0.1 s from 0.02 s to 100.02 s, as a run's 10 Hz trajectory.
Trajectory ten_hertz() {
  Trajectory t;
  t.joint_names = {"j"};
  for (int i = 0; i <= 1000; ++i) {
    t.robot_s.push_back(0.02 + 0.1 * i);
    t.q_deg.push_back({static_cast<double>(i)});
  }
  return t;
}

std::string error_of(const Trajectory& t, const PoseSelection& s) {
  try {
    select_poses(t, s);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PoseWindow, OnePoseEveryTSecondsFromTheWindowsStart) {
  const Trajectory t = ten_hertz();
  const SelectedPoses s = select_poses(t, {.window = {0.0, 90.0}, .every_s = 30.0});
  // Moments 0, 30, 60, 90: the rows nearest them (0.02 s is the first sample).
  ASSERT_EQ(s.rows.size(), 4u);
  EXPECT_EQ(s.rows[0], 0u);
  EXPECT_NEAR(t.robot_s[s.rows[1]], 30.02, 1e-9);
  EXPECT_NEAR(t.robot_s[s.rows[2]], 60.02, 1e-9);
  EXPECT_NEAR(t.robot_s[s.rows[3]], 89.92, 1e-9);  // 90.02 is outside the window
  EXPECT_DOUBLE_EQ(s.window.from_s, 0.02);
  EXPECT_DOUBLE_EQ(s.window.to_s, 90.0);
  EXPECT_FALSE(s.window.cut_at_end);
  ASSERT_TRUE(s.every_s);
  EXPECT_EQ(*s.every_s, 30.0);
}

TEST(PoseWindow, AWindowPastTheRunsEndIsCutThere) {
  const Trajectory t = ten_hertz();
  const SelectedPoses s = select_poses(t, {.window = {0.0, 3600.0}, .every_s = 30.0});
  EXPECT_TRUE(s.window.cut_at_end);
  EXPECT_DOUBLE_EQ(s.window.to_s, 100.02);
  EXPECT_EQ(s.rows.size(), 4u);  // 0, 30, 60, 90: 120 is past the end
  EXPECT_EQ(s.last_row, 1000u);
}

TEST(PoseWindow, PosesSpreadEvenlyOverTheWindowOrTheWholeRun) {
  const Trajectory t = ten_hertz();
  // The default: the whole run, first and last included, as the composite always did.
  const SelectedPoses all = select_poses(t, {.max_poses = 5});
  EXPECT_EQ(all.rows, (std::vector<std::size_t>{0, 250, 500, 750, 1000}));
  const SelectedPoses part = select_poses(t, {.window = {10.0, 20.0}, .max_poses = 3});
  // Rows 100 (10.02 s) to 199 (19.92 s).
  EXPECT_EQ(part.rows.front(), 100u);
  EXPECT_EQ(part.rows.back(), 199u);
  EXPECT_EQ(part.rows.size(), 3u);
  EXPECT_EQ(part.first_row, 100u);
  EXPECT_EQ(part.last_row, 199u);
}

TEST(PoseWindow, WindowsOutsideTheRunAndBadSpacingsAreOneLineErrors) {
  const Trajectory t = ten_hertz();
  EXPECT_NE(error_of(t, {.window = {-1.0, {}}}).find("from_s -1 s is outside"), std::string::npos);
  EXPECT_NE(error_of(t, {.window = {{}, -5.0}}).find("to_s -5 s is outside"), std::string::npos);
  EXPECT_NE(error_of(t, {.window = {50.0, 50.0}}).find("to_s must be after from_s"),
            std::string::npos);
  EXPECT_NE(error_of(t, {.window = {60.0, 40.0}}).find("to_s must be after from_s"),
            std::string::npos);
  EXPECT_NE(error_of(t, {.window = {200.0, {}}}).find("beyond its end, 100.02 s"),
            std::string::npos);
  EXPECT_NE(error_of(t, {.window = {{}, 0.01}}).find("before its first pose"), std::string::npos);
  EXPECT_NE(error_of(t, {.every_s = 0.0}).find("every_s must be a positive"), std::string::npos);
  EXPECT_NE(error_of(t, {.every_s = -30.0}).find("every_s must be a positive"), std::string::npos);
  EXPECT_NE(error_of(t, {.every_s = 0.001}).find("at most 5000"), std::string::npos);
  EXPECT_NE(error_of(t, {.max_poses = 0}).find("max_poses"), std::string::npos);
  // A window between two samples holds no pose.
  EXPECT_NE(error_of(t, {.window = {10.03, 10.04}}).find("holds no pose"), std::string::npos);
  for (const std::string& message :
       {error_of(t, {.window = {-1.0, {}}}), error_of(t, {.every_s = 0.0})}) {
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  EXPECT_THROW(resolve_window(Trajectory{}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace curious::render
