#include "render/geom_extent.h"

#include <cmath>

namespace curious::render {

std::array<mjtNum, 3> geom_half_extents(const mjModel* m, int g) {
  const mjtNum* size = m->geom_size + 3 * g;
  switch (m->geom_type[g]) {
    case mjGEOM_BOX:
    case mjGEOM_ELLIPSOID:
      return {size[0], size[1], size[2]};
    case mjGEOM_CAPSULE:
      return {size[0], size[0], size[1] + size[0]};
    case mjGEOM_CYLINDER:
      return {size[0], size[0], size[1]};
    default:
      return {m->geom_rbound[g], m->geom_rbound[g], m->geom_rbound[g]};
  }
}

mjtNum geom_world_reach(const mjModel* m, const mjData* d, int g, int axis) {
  const std::array<mjtNum, 3> half = geom_half_extents(m, g);
  const mjtNum* r = d->geom_xmat + 9 * g + 3 * axis;
  return std::abs(r[0]) * half[0] + std::abs(r[1]) * half[1] + std::abs(r[2]) * half[2];
}

}  // namespace curious::render
