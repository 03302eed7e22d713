// Figure 8 of the paper: one picture of many robot poses, later poses over earlier ones,
// each translucent, so that the cloud of poses is most opaque where the robot went most.
#pragma once

#include <vector>

#include "render/image.h"
#include "render/renderer.h"

namespace curious::render {

struct CompositeOptions {
  // Opacity of one pose. n poses over the same pixel give 1 - (1 - alpha)^n: with 0.15, one
  // pose is a faint ghost, 4 are half opaque and 15 or more nearly solid.
  double pose_alpha = 0.15;
};

// Renders each pose through `camera` and blends its robot pixels, in list order, over the
// scene drawn without the robot. Throws std::invalid_argument for an empty list, an
// alpha outside (0, 1] or a bad pose (see Renderer::render).
Image composite(Renderer& renderer, const std::vector<JointPose>& poses_deg, const Camera& camera,
                const CompositeOptions& options = {});

}  // namespace curious::render
