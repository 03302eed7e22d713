#include "render/stand.h"

#include <algorithm>
#include <cmath>

#include "render/geom_extent.h"

namespace curious::render {
namespace {

// Below this, two surfaces touch: a board resting on another, a top on the floor.
constexpr double kTouching_m = 1e-3;

struct Box {
  std::array<double, 3> lower, upper;
};

// The world-axis box around geom `g` in `data`'s pose.
Box geom_box(const mjModel* m, const mjData* d, int g) {
  const mjtNum* center = d->geom_xpos + 3 * g;
  Box box;
  for (int k = 0; k < 3; ++k) {
    const double reach = geom_world_reach(m, d, g, k);
    box.lower[k] = center[k] - reach;
    box.upper[k] = center[k] + reach;
  }
  return box;
}

bool drawn(const mjModel* m, int g) {
  return m->geom_type[g] != mjGEOM_PLANE && m->geom_rgba[4 * g + 3] > 0.0f;
}

bool fixed(const mjModel* m, int g) { return m->body_weldid[m->geom_bodyid[g]] == 0; }

bool overlap_xy(const Box& a, const std::array<double, 3>& lower,
                const std::array<double, 3>& upper) {
  for (int k = 0; k < 2; ++k) {
    if (a.upper[k] <= lower[k] + kTouching_m || a.lower[k] >= upper[k] - kTouching_m) return false;
  }
  return true;
}

bool in_subtree(const mjModel* m, int body, int root) {
  for (int b = body; b > 0; b = m->body_parentid[b]) {
    if (b == root) return true;
  }
  return false;
}

// The children of the world whose subtrees joints move: the robot (or robots).
std::vector<int> roots(const mjModel* m) {
  std::vector<int> found;
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_parentid[b] != 0) continue;
    for (int c = b; c < m->nbody; ++c) {
      if (m->body_weldid[c] != 0 && in_subtree(m, c, b)) {
        found.push_back(b);
        break;
      }
    }
  }
  return found;
}

}  // namespace

std::vector<FreeTop> free_standing_tops(const mjModel* m, const mjData* d) {
  std::vector<FreeTop> tops;
  for (int g = 0; g < m->ngeom; ++g) {
    if (!fixed(m, g) || !drawn(m, g) || m->geom_type[g] != mjGEOM_BOX) continue;
    const Box box = geom_box(m, d, g);
    const double hx = 0.5 * (box.upper[0] - box.lower[0]);
    const double hy = 0.5 * (box.upper[1] - box.lower[1]);
    const double hz = 0.5 * (box.upper[2] - box.lower[2]);
    if (!(hz < hx && hz < hy)) continue;  // a wall or a block, not a top
    bool covered = false;
    for (int other = 0; other < m->ngeom && !covered; ++other) {
      if (other == g || !fixed(m, other) || !drawn(m, other)) continue;
      const Box under = geom_box(m, d, other);
      covered =
          under.upper[2] <= box.lower[2] + kTouching_m && overlap_xy(under, box.lower, box.upper);
    }
    if (!covered) tops.push_back({g, box.lower, box.upper});
  }
  return tops;
}

Stand derive_stand(const mjModel* m, const mjData* d, double lowest_z_m) {
  Stand stand;
  stand.floor_z_m = lowest_z_m;
  struct Candidate {
    int body;
    double radius, top_z, height;
  };
  std::vector<Candidate> pedestals;
  for (const int root : roots(m)) {
    const mjtNum* at = d->xpos + 3 * root;
    // The pedestal is as wide as the root's own geoms and ends under the lowest of them.
    double radius = 0.0, top_z = at[2];
    double robot_lower = at[2], robot_upper = at[2];
    for (int g = 0; g < m->ngeom; ++g) {
      const int body = m->geom_bodyid[g];
      if (!drawn(m, g) || !in_subtree(m, body, root)) continue;
      const Box box = geom_box(m, d, g);
      robot_lower = std::min(robot_lower, box.lower[2]);
      robot_upper = std::max(robot_upper, box.upper[2]);
      if (body != root) continue;
      radius = std::max({radius, at[0] - box.lower[0], box.upper[0] - at[0], at[1] - box.lower[1],
                         box.upper[1] - at[1]});
      top_z = std::min(top_z, box.lower[2]);
    }
    radius = std::clamp(radius, 0.03, 0.15);
    const std::array<double, 3> lower = {at[0] - radius, at[1] - radius, 0.0};
    const std::array<double, 3> upper = {at[0] + radius, at[1] + radius, 0.0};
    bool has_legs = false;
    for (int g = 0; g < m->ngeom && !has_legs; ++g) {
      const int body = m->geom_bodyid[g];
      if (body == root || !drawn(m, g) || !in_subtree(m, body, root)) continue;
      const Box box = geom_box(m, d, g);
      has_legs = box.lower[2] < top_z - kTouching_m && overlap_xy(box, lower, upper);
    }
    if (!has_legs) pedestals.push_back({root, radius, top_z, robot_upper - robot_lower});
  }
  for (const Candidate& p : pedestals) {
    stand.floor_z_m = std::min(stand.floor_z_m, p.top_z - p.height);
  }
  for (const Candidate& p : pedestals) {
    if (!(p.top_z > stand.floor_z_m + kTouching_m)) continue;
    stand.pedestal_bodies.push_back(p.body);
    StandPiece piece;
    piece.shape = StandPiece::Shape::kCylinder;
    const mjtNum* at = d->xpos + 3 * p.body;
    piece.center_m = {at[0], at[1], 0.5 * (p.top_z + stand.floor_z_m)};
    piece.half_m = {p.radius, p.radius, 0.5 * (p.top_z - stand.floor_z_m)};
    piece.rgba = {0.32f, 0.32f, 0.34f, 1.0f};
    stand.pieces.push_back(piece);
  }
  for (const FreeTop& top : free_standing_tops(m, d)) {
    if (!(top.lower_m[2] > stand.floor_z_m + kTouching_m)) continue;
    stand.legged_geoms.push_back(top.geom);
    const double hx = 0.5 * (top.upper_m[0] - top.lower_m[0]);
    const double hy = 0.5 * (top.upper_m[1] - top.lower_m[1]);
    // Legs a table's proportions: thin against the top, never thicker than 3 cm.
    const double w = std::clamp(0.06 * std::min(hx, hy), 0.005, 0.03);
    const float* rgba = m->geom_rgba + 4 * top.geom;
    for (const double sx : {-1.0, 1.0}) {
      for (const double sy : {-1.0, 1.0}) {
        StandPiece leg;
        leg.center_m = {0.5 * (top.lower_m[0] + top.upper_m[0]) + sx * (hx - w),
                        0.5 * (top.lower_m[1] + top.upper_m[1]) + sy * (hy - w),
                        0.5 * (top.lower_m[2] + stand.floor_z_m)};
        leg.half_m = {w, w, 0.5 * (top.lower_m[2] - stand.floor_z_m)};
        // A shade darker than the top, so that its edge reads against them.
        leg.rgba = {0.8f * rgba[0], 0.8f * rgba[1], 0.8f * rgba[2], rgba[3]};
        stand.pieces.push_back(leg);
      }
    }
  }
  return stand;
}

}  // namespace curious::render
