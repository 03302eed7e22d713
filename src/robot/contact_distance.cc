#include "robot/contact_distance.h"

#include <cmath>

namespace curious::robot {
namespace {

// max over the box of n.x: its centre's projection plus its half-extents' projections.
double box_support(const mjModel* model, const mjData* data, int geom, const mjtNum n[3],
                   double sign) {
  const mjtNum* centre = data->geom_xpos + 3 * geom;
  const mjtNum* rotation = data->geom_xmat + 9 * geom;  // row-major; column i is local axis i
  const mjtNum* size = model->geom_size + 3 * geom;
  double support = sign * (centre[0] * n[0] + centre[1] * n[1] + centre[2] * n[2]);
  for (int i = 0; i < 3; ++i) {
    const double along = rotation[i] * n[0] + rotation[3 + i] * n[1] + rotation[6 + i] * n[2];
    support += size[i] * std::abs(along);
  }
  return support;
}

}  // namespace

double contact_distance(const mjModel* model, const mjData* data, const mjContact& contact) {
  const int g1 = contact.geom1, g2 = contact.geom2;
  if (model->geom_type[g1] != mjGEOM_BOX || model->geom_type[g2] != mjGEOM_BOX) return contact.dist;
  // The normal points from geom1 toward geom2: the gap is geom2's lowest point along it
  // less geom1's highest.
  const mjtNum* n = contact.frame;
  const double geom2_lowest = -box_support(model, data, g2, n, -1.0);
  const double geom1_highest = box_support(model, data, g1, n, 1.0);
  return geom2_lowest - geom1_highest;
}

}  // namespace curious::robot
