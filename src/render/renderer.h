// Offscreen pictures of an MJCF model (the iCub, alone or at the table) in a given joint
// pose, rendered in software with Mesa's OSMesa: no display and no GPU needed.
//
// Units and frames: joint angles in degrees (hinge joints only), lengths in metres,
// camera angles in degrees, all in the model's world frame (z up; for the iCub models x
// points backwards, so the robot faces -x).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "render/image.h"
#include "render/stand.h"
#include "robot/mjcf.h"

namespace curious::render {

// Joint name and angle in degrees. Joints not named keep their reference angle (qpos0).
using JointPose = std::vector<std::pair<std::string, double>>;

// A free camera orbiting `lookat`. MuJoCo's convention: it looks along
// (cos(el) cos(az), cos(el) sin(az), sin(el)), so azimuth 0 looks along +x, that is, at
// the front of a robot facing -x, and a negative elevation looks down.
//
// The default stands in front of the robot and to its right (+y), a little above the
// head, so the right arm is on the viewer's left; both arms over their whole range, their
// reach over the table and the table top are all in the picture.
struct Camera {
  std::array<double, 3> lookat_m = {-0.18, 0.0, 0.08};
  double distance_m = 1.4;
  double azimuth_deg = -40.0;
  double elevation_deg = -22.0;
  double fovy_deg = 45.0;
};

// An axis-aligned box in the world frame, metres.
struct Bounds {
  std::array<double, 3> lower = {0, 0, 0}, upper = {0, 0, 0};
  // The corners of every geom's box in every pose the bounds were taken over: a camera is
  // fitted to these, much tighter than to the one box around them all.
  std::vector<std::array<double, 3>> corners;
};

// How pictures look beyond the model itself.
struct RenderStyle {
  // A floor just under the lowest thing in the workspace (Renderer::workspace), lit by a
  // light from above that casts soft shadows (several shadow lights a little apart).
  bool floor = false;
  // The background left transparent (Image::alpha); no floor then.
  bool transparent = false;
  int shadow_lights = 4;  // 1..8; more give softer shadow edges and cost a pass each
  // A pedestal under a legless robot and legs under floating tables, down to one floor
  // (stand.h): drawn only, never in the model. Off keeps the floor under the lowest thing.
  bool stand = false;
};

// A picture of a pose together with which of its pixels show the robot, for compositing.
// All three are width x height, top row first.
struct Frame {
  Image image;
  // Fraction of each pixel covered by geoms that joints move (the robot), in [0, 1].
  std::vector<float> robot_coverage;
  // Mean colour of the robot's part of each pixel; black where robot_coverage is 0.
  Image robot_rgb;
};

// Names of the hinge joints of the MJCF model at `model_path`, in model order: what a
// pose may set. Loads the model without setting up OpenGL, so it is cheap. Throws
// std::runtime_error (one line) for a missing or malformed model.
std::vector<std::string> hinge_joint_names(const robot::MjcfSource& model);

// Owns the model, its data, the OSMesa context and MuJoCo's render context. Not copyable;
// use from one thread at a time. Several renderers may coexist: each makes its own
// context current before drawing.
//
// Pictures are drawn at `supersampling` times the size in each direction and averaged
// down: that anti-aliases edges against the plain light background (MuJoCo clears to
// black and its multisampling would blend edges with that black) and gives the robot's
// pixel coverage for compositing.
class Renderer {
 public:
  // Loads the MJCF file and sets up a width x height offscreen buffer. Throws
  // std::runtime_error (one line) for a missing or malformed model or when OpenGL cannot
  // be set up, std::invalid_argument for a size outside [1, 4096] once supersampled.
  Renderer(const robot::MjcfSource& model, int width, int height, int supersampling = 2);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  int width() const;
  int height() const;

  // Names of the hinge joints a pose may set, in model order.
  const std::vector<std::string>& joint_names() const;
  bool has_joint(const std::string& name) const;

  // The model in `pose_deg`, seen through `camera`. Throws std::invalid_argument naming
  // the joint for an unknown joint name or a non-finite angle; nothing is drawn then.
  Image render(const JointPose& pose_deg, const Camera& camera);

  // As render(), with text over the picture's top left corner in MuJoCo's overlay font, as
  // its viewer draws it: `labels` and `values` are two columns, lines apart by '\n'.
  Image render_captioned(const JointPose& pose_deg, const Camera& camera, const std::string& labels,
                         const std::string& values);

  // As render(), with the robot's coverage of each pixel.
  Frame render_frame(const JointPose& pose_deg, const Camera& camera);

  // The scene without the robot: only what joints do not move (the table, the world's
  // geoms), and so without the robot's shadow.
  Image render_without_robot(const Camera& camera);

  // A camera that frames the whole model from its front right and a little above, from
  // MuJoCo's own measure of the model's extent: for robots whose description has none.
  Camera framing() const;

  // The box that holds the robot in each of `poses_deg` (its geoms' extents) and what no
  // joint moves (a table; not planes, which are unbounded): the workspace a picture shows.
  // Throws std::invalid_argument for a bad pose, as render().
  Bounds workspace(const std::vector<JointPose>& poses_deg);
  // The camera looking from `azimuth_deg`, `elevation_deg` (Camera's convention) that
  // fits `bounds` into the picture with a small margin, centred: the robot and its
  // workspace fill the frame. The floor's height goes with the bounds (set_style).
  Camera fit(const Bounds& bounds, double azimuth_deg, double elevation_deg,
             double fovy_deg = 45.0) const;
  // Applies to every later picture; the floor stands at `bounds`' lower z, or under the
  // stand with style.stand. Returns the bounds with what the style adds (the stand's
  // pieces, down to the floor): what a camera should be fitted to.
  Bounds set_style(const RenderStyle& style, const Bounds& bounds);
  // The stand the style draws (empty without style.stand).
  const Stand& stand() const;

  // The colour of pixels where nothing is drawn.
  static constexpr std::uint8_t kBackgroundRgb[3] = {242, 242, 242};

 private:
  // Checks the pose and the camera, then puts the model in the pose; nothing changes when
  // either is bad.
  void set_pose(const JointPose& pose_deg, const Camera& camera);

  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace curious::render
