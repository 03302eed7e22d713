#include "render/composite.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace curious::render {

// How the composite is made, and why this way:
// - The background is the scene with the robot left out (the table alone), not the first
//   pose drawn solid: every pose then has the same weight, so a pixel's opacity says how
//   many poses covered it and nothing else.
// - A pose's robot pixels are those where its depth is nearer than that of the scene
//   without the robot (Renderer::render_frame's robot_coverage). The static geometry is
//   drawn identically in both, so the test is exact, needs no second (segmentation)
//   render per pose, and leaves out the robot's shadow on the table, which would otherwise
//   add dark ghosts where the robot never was.
// - Those pixels are alpha-blended ("over") onto the running picture in time order, so
//   later poses lie over earlier ones, and k overlapping poses give opacity
//   1 - (1 - alpha)^k: sparse regions stay see-through, dense ones (the always-present
//   torso, arms that keep returning to the table) turn solid, which is the density the
//   figure is meant to show. Averaging all poses instead would wash a region visited
//   by a tenth of the poses out to a tenth of an opacity.
Image composite(Renderer& renderer, const std::vector<JointPose>& poses_deg, const Camera& camera,
                const CompositeOptions& options) {
  if (poses_deg.empty()) throw std::invalid_argument("composite of no poses");
  const double alpha = options.pose_alpha;
  if (!(alpha > 0.0 && alpha <= 1.0)) {
    throw std::invalid_argument("pose_alpha must be within (0, 1]");
  }
  const Image background = renderer.render_without_robot(camera);
  const std::size_t pixels = background.pixel_count();
  std::vector<float> picture(background.rgb.begin(), background.rgb.end());
  // With a transparent background, the robot's own opacity over it, accumulated as the
  // colour is, to give the picture's alpha.
  const bool transparent = !background.alpha.empty();
  std::vector<float> robot_alpha(transparent ? pixels : 0, 0.0f);

  for (const JointPose& pose : poses_deg) {
    const Frame frame = renderer.render_frame(pose, camera);
    for (std::size_t p = 0; p < pixels; ++p) {
      // A pixel the robot covers only in part (an edge) gets that part of the opacity.
      const float weight = static_cast<float>(alpha) * frame.robot_coverage[p];
      if (weight == 0.0f) continue;
      for (std::size_t c = 3 * p; c < 3 * p + 3; ++c) {
        picture[c] += weight * (frame.robot_rgb.rgb[c] - picture[c]);
      }
      if (transparent) robot_alpha[p] += weight * (1.0f - robot_alpha[p]);
    }
  }

  Image result;
  result.width = background.width;
  result.height = background.height;
  result.rgb.resize(3 * pixels);
  for (std::size_t c = 0; c < picture.size(); ++c) {
    result.rgb[c] = static_cast<std::uint8_t>(std::lround(std::clamp(picture[c], 0.0f, 255.0f)));
  }
  if (transparent) {
    result.alpha.resize(pixels);
    for (std::size_t p = 0; p < pixels; ++p) {
      const float scene = background.alpha[p] / 255.0f;
      const float robot = robot_alpha[p];
      const float total = scene + (1.0f - scene) * robot;
      result.alpha[p] = static_cast<std::uint8_t>(std::lround(255.0f * total));
      if (scene == 0.0f && robot > 0.0f) {
        // Over nothing, the colour is the robot's alone: the blend started from the
        // background colour, which the transparent picture must not keep.
        for (std::size_t c = 3 * p; c < 3 * p + 3; ++c) {
          const float bg = static_cast<float>(background.rgb[c]);
          result.rgb[c] = static_cast<std::uint8_t>(
              std::lround(std::clamp((picture[c] - (1.0f - robot) * bg) / robot, 0.0f, 255.0f)));
        }
      }
    }
  }
  return result;
}

}  // namespace curious::render
