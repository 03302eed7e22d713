// Offscreen renders of the iCub: that the robot shows, that a pose moves the expected part
// of the picture, that several renderers coexist, the Figure 8 composite, and PNG files.
// Small pictures keep these fast: OSMesa renders in software.
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "common/error_of.h"
#include "render/composite.h"
#include "render/png.h"

namespace curious::render {
namespace {
namespace fs = std::filesystem;

constexpr int kWidth = 160;
constexpr int kHeight = 120;

const std::string kRobot = std::string(CURIOUS_SOURCE_DIR) + "/robots/icub/icub_upper_body.xml";
const robot::MjcfSource kAlone{kRobot, ""};
const robot::MjcfSource kTable = robot::compose_mjcf(
    kRobot, {.fragment_files = {std::string(CURIOUS_SOURCE_DIR) + "/scenes/table.xml"}});

// Arms hanging in front of the body, elbows bent: inside every joint range.
const JointPose kArmsDown = {
    {"r_shoulder_roll", 15}, {"r_elbow", 30}, {"l_shoulder_roll", 15}, {"l_elbow", 30}};
// The same with the right arm abducted to the side, horizontal.
const JointPose kRightArmOut = {
    {"r_shoulder_roll", 90}, {"r_elbow", 15}, {"l_shoulder_roll", 15}, {"l_elbow", 30}};

struct PixelCounts {
  int left = 0;  // in the left half of the picture
  int right = 0;
  int total() const { return left + right; }
};

PixelCounts differing_pixels(const Image& a, const Image& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  PixelCounts counts;
  for (int row = 0; row < a.height; ++row) {
    for (int col = 0; col < a.width; ++col) {
      const std::size_t p = 3 * (static_cast<std::size_t>(row) * a.width + col);
      int difference = 0;
      for (int c = 0; c < 3; ++c) difference += std::abs(a.rgb[p + c] - b.rgb[p + c]);
      if (difference > 12) (col < a.width / 2 ? counts.left : counts.right) += 1;
    }
  }
  return counts;
}

std::array<int, 3> pixel(const Image& image, int row, int col) {
  const std::size_t p = 3 * (static_cast<std::size_t>(row) * image.width + col);
  return {image.rgb[p], image.rgb[p + 1], image.rgb[p + 2]};
}

bool is_background(const std::array<int, 3>& rgb) {
  for (int c = 0; c < 3; ++c) {
    if (rgb[c] != Renderer::kBackgroundRgb[c]) return false;
  }
  return true;
}

// One renderer of the table scene for the tests that need no other: setting up OpenGL is
// the slow part, and renders do not depend on what was drawn before (checked below).
Renderer& table_renderer() {
  static Renderer renderer(kTable, kWidth, kHeight);
  return renderer;
}

using testing_support::error_of;

TEST(Renderer, RobotShowsAgainstTheSceneWithoutIt) {
  Renderer& renderer = table_renderer();
  const Image with_robot = renderer.render(kArmsDown, Camera{});
  ASSERT_EQ(with_robot.width, kWidth);
  ASSERT_EQ(with_robot.height, kHeight);
  ASSERT_EQ(with_robot.rgb.size(), 3u * kWidth * kHeight);
  const Image without_robot = renderer.render_without_robot(Camera{});
  // The robot (and its shadow) fills a good part of the default view, but not all of it.
  const int changed = differing_pixels(with_robot, without_robot).total();
  EXPECT_GT(changed, kWidth * kHeight / 20);
  EXPECT_LT(changed, kWidth * kHeight / 2);
}

TEST(Renderer, RowsRunTopDown) {
  Renderer& renderer = table_renderer();
  const Image table = renderer.render_without_robot(Camera{});
  // The camera looks down at the table: it fills the bottom of the picture, the empty
  // background the top.
  EXPECT_TRUE(is_background(pixel(table, 0, kWidth / 2)));
  EXPECT_FALSE(is_background(pixel(table, kHeight - 1, kWidth / 2)));
}

TEST(Renderer, RobotAloneStandsOnThePlainBackground) {
  Renderer renderer(kAlone, kWidth, kHeight);
  const Image image = renderer.render(kArmsDown, Camera{});
  int robot_pixels = 0;
  for (int row = 0; row < kHeight; ++row) {
    for (int col = 0; col < kWidth; ++col)
      robot_pixels += is_background(pixel(image, row, col)) ? 0 : 1;
  }
  EXPECT_GT(robot_pixels, kWidth * kHeight / 20);
  EXPECT_TRUE(is_background(pixel(image, 0, 0)));
  EXPECT_TRUE(is_background(pixel(image, kHeight - 1, kWidth - 1)));
}

TEST(Renderer, SamePoseGivesTheSamePicture) {
  Renderer& renderer = table_renderer();
  const Image first = renderer.render(kArmsDown, Camera{});
  renderer.render(kRightArmOut, Camera{});
  EXPECT_EQ(renderer.render(kArmsDown, Camera{}).rgb, first.rgb);
}

TEST(Renderer, RaisingTheRightArmChangesTheViewersLeft) {
  Renderer& renderer = table_renderer();
  const PixelCounts changed = differing_pixels(renderer.render(kArmsDown, Camera{}),
                                               renderer.render(kRightArmOut, Camera{}));
  // The default camera stands at the robot's front right, so its right arm (+y) is on
  // the viewer's left.
  EXPECT_GT(changed.total(), 100);
  EXPECT_GT(changed.left, 3 * changed.right);
}

TEST(Renderer, CameraChangesTheView) {
  Renderer& renderer = table_renderer();
  Camera other;
  other.azimuth_deg += 60;
  EXPECT_GT(
      differing_pixels(renderer.render(kArmsDown, Camera{}), renderer.render(kArmsDown, other))
          .total(),
      kWidth * kHeight / 10);
}

TEST(Renderer, SeveralRenderersCoexist) {
  Renderer table(kTable, kWidth, kHeight);
  const Image table_alone = table.render(kArmsDown, Camera{});
  Renderer robot(kAlone, kWidth / 2, kHeight / 2);
  const Image robot_image = robot.render(kArmsDown, Camera{});
  EXPECT_EQ(robot_image.width, kWidth / 2);
  // Drawing with one must not disturb the other's context.
  EXPECT_EQ(table.render(kArmsDown, Camera{}).rgb, table_alone.rgb);
  EXPECT_EQ(robot.render(kArmsDown, Camera{}).rgb, robot_image.rgb);
}

TEST(Renderer, RejectsUnknownJointsAndNonFiniteAngles) {
  Renderer& renderer = table_renderer();
  const std::string unknown = error_of<std::invalid_argument>([&] {
    renderer.render({{"r_elbow", 30}, {"r_knee", 10}}, Camera{});
  });
  EXPECT_NE(unknown.find("'r_knee'"), std::string::npos) << unknown;
  const std::string nan = error_of<std::invalid_argument>([&] {
    renderer.render({{"r_elbow", std::numeric_limits<double>::quiet_NaN()}}, Camera{});
  });
  EXPECT_NE(nan.find("'r_elbow'"), std::string::npos) << nan;
  EXPECT_THROW(renderer.render({{"l_elbow", std::numeric_limits<double>::infinity()}}, Camera{}),
               std::invalid_argument);
  Camera bad;
  bad.distance_m = 0.0;
  EXPECT_THROW(renderer.render(kArmsDown, bad), std::invalid_argument);
  EXPECT_EQ(hinge_joint_names(kTable), renderer.joint_names());
  EXPECT_THROW(hinge_joint_names(robot::MjcfSource{"/nonexistent/model.xml", ""}),
               std::runtime_error);
  EXPECT_TRUE(renderer.has_joint("torso_yaw"));
  EXPECT_FALSE(renderer.has_joint("r_knee"));
  EXPECT_EQ(renderer.joint_names().size(), 17u);
}

TEST(Renderer, MissingOrMalformedModelIsAOneLineError) {
  const std::string missing = error_of<std::runtime_error>([] {
    Renderer renderer(robot::MjcfSource{"/nonexistent/model.xml", ""}, kWidth, kHeight);
  });
  EXPECT_NE(missing.find("/nonexistent/model.xml"), std::string::npos) << missing;

  const fs::path bad = fs::path(testing::TempDir()) / "render_bad_model.xml";
  std::ofstream(bad) << "<mujoco>\n  <worldbody>\n    <geom type=\"nonsense\"/>\n</mujoco>\n";
  const std::string malformed = error_of<std::runtime_error>([&] {
    Renderer renderer(robot::MjcfSource{bad.string(), ""}, kWidth, kHeight);
  });
  EXPECT_NE(malformed.find(bad.string()), std::string::npos) << malformed;
  EXPECT_EQ(malformed.find('\n'), std::string::npos) << malformed;
  EXPECT_THROW(Renderer(kTable, 0, kHeight), std::invalid_argument);
}

TEST(Composite, MorePosesCoverMorePixels) {
  Renderer& renderer = table_renderer();
  const Image background = renderer.render_without_robot(Camera{});
  const Image one = composite(renderer, {kArmsDown}, Camera{});
  const JointPose reaching = {{"torso_pitch", 30},
                              {"r_shoulder_pitch", -60},
                              {"r_elbow", 60},
                              {"l_shoulder_pitch", -20},
                              {"l_shoulder_roll", 60}};
  const Image several = composite(renderer, {kArmsDown, kRightArmOut, reaching}, Camera{});
  const int covered_by_one = differing_pixels(one, background).total();
  EXPECT_GT(covered_by_one, 0);
  EXPECT_GT(differing_pixels(several, background).total(), covered_by_one + 200);
}

TEST(Composite, RepeatedPosesTurnOpaque) {
  Renderer& renderer = table_renderer();
  const Frame frame = renderer.render_frame(kArmsDown, Camera{});
  const Image faint = composite(renderer, {kArmsDown}, Camera{});
  const Image dense = composite(renderer, std::vector<JointPose>(25, kArmsDown), Camera{});
  // Over the pixels wholly on the robot, one pose is a ghost far from the robot's colour;
  // 25 of them (1 - 0.85^25 = 98 % opaque) look like the robot itself.
  double faint_error = 0.0;
  double dense_error = 0.0;
  int robot_pixels = 0;
  for (std::size_t p = 0; p < frame.robot_coverage.size(); ++p) {
    if (frame.robot_coverage[p] < 1.0f) continue;
    ++robot_pixels;
    for (std::size_t c = 3 * p; c < 3 * p + 3; ++c) {
      faint_error += std::abs(faint.rgb[c] - frame.image.rgb[c]);
      dense_error += std::abs(dense.rgb[c] - frame.image.rgb[c]);
    }
  }
  ASSERT_GT(robot_pixels, kWidth * kHeight / 40);
  faint_error /= 3.0 * robot_pixels;
  dense_error /= 3.0 * robot_pixels;
  EXPECT_LT(dense_error, 3.0);
  EXPECT_GT(faint_error, 10.0 * dense_error + 10.0);
}

TEST(Composite, RejectsNoPosesAndBadAlpha) {
  Renderer& renderer = table_renderer();
  EXPECT_THROW(composite(renderer, {}, Camera{}), std::invalid_argument);
  EXPECT_THROW(composite(renderer, {kArmsDown}, Camera{}, CompositeOptions{0.0}),
               std::invalid_argument);
}

TEST(Png, RoundTripKeepsSizeAndPixels) {
  Image image;
  image.width = 7;
  image.height = 3;
  for (int i = 0; i < 3 * 7 * 3; ++i) image.rgb.push_back(static_cast<std::uint8_t>(i * 11));
  const std::string path = (fs::path(testing::TempDir()) / "render_round_trip.png").string();
  write_png(image, path);

  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> header(26);
  in.read(reinterpret_cast<char*>(header.data()), static_cast<std::streamsize>(header.size()));
  ASSERT_TRUE(in);
  const std::vector<unsigned char> signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_TRUE(std::equal(signature.begin(), signature.end(), header.begin()));
  EXPECT_EQ(std::string(header.begin() + 12, header.begin() + 16), "IHDR");
  auto big_endian = [&](int at) {
    return (header[at] << 24) | (header[at + 1] << 16) | (header[at + 2] << 8) | header[at + 3];
  };
  EXPECT_EQ(big_endian(16), 7);
  EXPECT_EQ(big_endian(20), 3);
  EXPECT_EQ(header[24], 8);  // bits per channel
  EXPECT_EQ(header[25], 2);  // colour type: RGB

  const Image back = read_png(path);
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.rgb, image.rgb);
}

TEST(Png, UnwritablePathIsAOneLineError) {
  Image image;
  image.width = 1;
  image.height = 1;
  image.rgb = {1, 2, 3};
  const std::string message =
      error_of<std::runtime_error>([&] { write_png(image, "/nonexistent/dir/x.png"); });
  EXPECT_NE(message.find("/nonexistent/dir/x.png"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  image.rgb.pop_back();
  EXPECT_THROW(write_png(image, (fs::path(testing::TempDir()) / "render_bad.png").string()),
               std::runtime_error);
  EXPECT_THROW(read_png("/nonexistent/x.png"), std::runtime_error);
}

}  // namespace
}  // namespace curious::render
