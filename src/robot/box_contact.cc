#include "robot/box_contact.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace curious::robot {
namespace {

using Vec = std::array<double, 3>;

Vec add(const Vec& a, const Vec& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec scale(const Vec& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

Vec axis(const Box& box, int i) {
  return {box.rotation[i], box.rotation[3 + i], box.rotation[6 + i]};
}

// Half the box's extent along the unit vector u.
double radius(const Box& box, const Vec& u) {
  double r = 0.0;
  for (int i = 0; i < 3; ++i) r += box.half_size[i] * std::abs(dot(axis(box, i), u));
  return r;
}

// Vertex k has local coordinate +half_size[i] where bit i of k is set, else -half_size[i].
std::array<Vec, 8> vertices(const Box& box) {
  std::array<Vec, 8> v;
  for (int k = 0; k < 8; ++k) {
    Vec p = box.centre;
    for (int i = 0; i < 3; ++i) {
      p = add(p, scale(axis(box, i), (k >> i & 1) ? box.half_size[i] : -box.half_size[i]));
    }
    v[k] = p;
  }
  return v;
}

// The point of the box nearest p (p itself when inside).
Vec nearest_in_box(const Box& box, const Vec& p) {
  const Vec d = sub(p, box.centre);
  Vec q = box.centre;
  for (int i = 0; i < 3; ++i) {
    const Vec u = axis(box, i);
    const double local = std::clamp(dot(d, u), -box.half_size[i], box.half_size[i]);
    q = add(q, scale(u, local));
  }
  return q;
}

// The nearest points of segments p0 + s u and q0 + t v, s and t in [0, 1]: the unclamped
// minimiser of |p(s) - q(t)|^2, clamped to the square one parameter at a time.
void nearest_on_segments(const Vec& p0, const Vec& u, const Vec& q0, const Vec& v, Vec& p, Vec& q) {
  const Vec r = sub(p0, q0);
  const double a = dot(u, u), e = dot(v, v), b = dot(u, v), c = dot(u, r), f = dot(v, r);
  const double denominator = a * e - b * b;  // >= 0; 0 for parallel segments
  double s =
      denominator > 1e-12 * a * e ? std::clamp((b * f - c * e) / denominator, 0.0, 1.0) : 0.0;
  double t = (b * s + f) / e;
  if (t < 0.0) {
    t = 0.0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1.0) {
    t = 1.0;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
  p = add(p0, scale(u, s));
  q = add(q0, scale(v, t));
}

// For boxes that do not intersect, their nearest points: the nearest of every vertex of
// one to the other box, and of every pair of edges. Exact, as the nearest features of two
// convex polyhedra are a vertex against a face, edge or vertex, or two edges.
double nearest_points(const Box& a, const Box& b, Vec& pa, Vec& pb) {
  const auto va = vertices(a), vb = vertices(b);
  double best = std::numeric_limits<double>::infinity();
  auto consider = [&](const Vec& p, const Vec& q) {
    const Vec d = sub(q, p);
    const double distance_sq = dot(d, d);
    if (distance_sq < best) {
      best = distance_sq;
      pa = p;
      pb = q;
    }
  };
  for (const Vec& v : va) consider(v, nearest_in_box(b, v));
  for (const Vec& v : vb) consider(nearest_in_box(a, v), v);
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 8; ++k) {
      if (k >> i & 1) continue;
      const Vec u = sub(va[k | 1 << i], va[k]);
      for (int j = 0; j < 3; ++j) {
        for (int m = 0; m < 8; ++m) {
          if (m >> j & 1) continue;
          Vec p{}, q{};
          nearest_on_segments(va[k], u, vb[m], sub(vb[m | 1 << j], vb[m]), p, q);
          consider(p, q);
        }
      }
    }
  }
  return std::sqrt(best);
}

// Where `box` faces along `toward`: its vertices weighted by exp(-(lead - along) / 1 mm),
// lead being the farthest any vertex reaches along `toward`.
Vec facing_point(const Box& box, const Vec& toward) {
  constexpr double kFalloffM = 0.001;
  const auto v = vertices(box);
  double lead = -std::numeric_limits<double>::infinity();
  for (const Vec& p : v) lead = std::max(lead, dot(p, toward));
  Vec sum{0, 0, 0};
  double weights = 0.0;
  for (const Vec& p : v) {
    const double w = std::exp(-(lead - dot(p, toward)) / kFalloffM);
    sum = add(sum, scale(p, w));
    weights += w;
  }
  return scale(sum, 1.0 / weights);
}

double volume(const Box& box) { return box.half_size[0] * box.half_size[1] * box.half_size[2]; }

}  // namespace

std::optional<BoxSeparation> box_separation(const Box& a, const Box& b, double cutoff_m) {
  // The gap along any unit axis bounds the signed distance from below; over the 15 axes
  // of the separating-axis test its maximum is the signed distance itself when the boxes
  // intersect, and a lower bound when they are apart.
  const Vec centres = sub(b.centre, a.centre);
  double best_gap = -std::numeric_limits<double>::infinity();
  Vec best_axis{0, 0, 1};
  auto try_axis = [&](Vec u) {
    double along = dot(centres, u);
    if (along < 0.0) {
      u = scale(u, -1.0);
      along = -along;
    }
    const double gap = along - radius(a, u) - radius(b, u);
    if (gap > best_gap) {
      best_gap = gap;
      best_axis = u;
    }
  };
  for (int i = 0; i < 3; ++i) {
    try_axis(axis(a, i));
    try_axis(axis(b, i));
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Vec c = cross(axis(a, i), axis(b, j));
      const double norm = std::sqrt(dot(c, c));
      // Edges nearly parallel: their cross product's direction is noise, and the face
      // axes already cover the pair.
      if (norm > 1e-6) try_axis(scale(c, 1.0 / norm));
    }
  }
  if (best_gap >= cutoff_m) return std::nullopt;

  BoxSeparation result;
  result.distance_m = best_gap;
  result.normal = best_axis;
  if (best_gap > 0.0) {
    Vec pa{}, pb{};
    const double distance = nearest_points(a, b, pa, pb);
    if (distance >= cutoff_m) return std::nullopt;
    result.distance_m = distance;
    // A gap too small to give a direction keeps the separating axis.
    if (distance > 1e-9) result.normal = scale(sub(pb, pa), 1.0 / distance);
  }
  result.point = volume(a) <= volume(b) ? facing_point(a, result.normal)
                                        : facing_point(b, scale(result.normal, -1.0));
  return result;
}

Box geom_box(const mjModel* model, const mjData* data, int geom) {
  Box box;
  for (int i = 0; i < 3; ++i) {
    box.centre[i] = data->geom_xpos[3 * geom + i];
    box.half_size[i] = model->geom_size[3 * geom + i];
  }
  for (int i = 0; i < 9; ++i) box.rotation[i] = data->geom_xmat[9 * geom + i];
  return box;
}

std::vector<std::array<int, 2>> box_pairs(const mjModel* model) {
  std::vector<std::array<int, 2>> pairs;
  if (model->opt.disableflags & mjDSBL_CONTACT) return pairs;
  auto is_box = [&](int geom) { return model->geom_type[geom] == mjGEOM_BOX; };
  auto listed = [&](int g1, int g2) {
    for (const auto& p : pairs) {
      if ((p[0] == g1 && p[1] == g2) || (p[0] == g2 && p[1] == g1)) return true;
    }
    return false;
  };
  for (int i = 0; i < model->npair; ++i) {
    const int g1 = model->pair_geom1[i], g2 = model->pair_geom2[i];
    if (is_box(g1) && is_box(g2) && !listed(g1, g2)) pairs.push_back({g1, g2});
  }
  const bool filter_parent = !(model->opt.disableflags & mjDSBL_FILTERPARENT);
  // MuJoCo 2.2.2 signs an excluded pair ((low + 1) << 16) + high + 1, low and high the
  // bodies' ids (measured: world and body 3 give 65540).
  auto excluded = [&](int body1, int body2) {
    const int low = std::min(body1, body2) + 1, high = std::max(body1, body2) + 1;
    for (int i = 0; i < model->nexclude; ++i) {
      const int signature = model->exclude_signature[i];
      if (signature == (low << 16) + high || signature == (high << 16) + low) return true;
    }
    return false;
  };
  for (int g1 = 0; g1 < model->ngeom; ++g1) {
    if (!is_box(g1)) continue;
    for (int g2 = g1 + 1; g2 < model->ngeom; ++g2) {
      if (!is_box(g2) || listed(g1, g2)) continue;
      const int body1 = model->geom_bodyid[g1], body2 = model->geom_bodyid[g2];
      const int weld1 = model->body_weldid[body1], weld2 = model->body_weldid[body2];
      if (weld1 == weld2) continue;
      const int weld_parent1 = model->body_weldid[model->body_parentid[weld1]];
      const int weld_parent2 = model->body_weldid[model->body_parentid[weld2]];
      if (filter_parent && weld1 != 0 && weld2 != 0 &&
          (weld1 == weld_parent2 || weld2 == weld_parent1)) {
        continue;
      }
      const bool compatible = (model->geom_contype[g1] & model->geom_conaffinity[g2]) ||
                              (model->geom_contype[g2] & model->geom_conaffinity[g1]);
      if (!compatible || excluded(body1, body2)) continue;
      pairs.push_back({g1, g2});
    }
  }
  return pairs;
}

bool is_box_box(const mjModel* model, const mjContact& contact) {
  return model->geom_type[contact.geom1] == mjGEOM_BOX &&
         model->geom_type[contact.geom2] == mjGEOM_BOX;
}

}  // namespace curious::robot
