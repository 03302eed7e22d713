// Box-box contacts computed here, not by MuJoCo 2.2.2's box-box collider, for the reactive
// layer's geometric model and for the simulator's contact report (its physics keeps
// MuJoCo's collider). That collider cannot be trusted for distances:
//  - it lists a vertex-face contact's distance as half the true one, inside the margin and
//    in penetration alike (a palm corner 18 mm above the table is listed at 9 mm);
//  - near an edge it may list no contact at all for a palm 6.4 mm from the table, or one
//    0.52 m "deep" at a point 30 cm off the palm, for a tick or two (check-safety's table
//    seed 18, attractor 3958: docs/design-notes.md, "The pair that vanished").
// tests/robot/box_contact_test.cc measures each.
//
// Units: metres, world frame.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <optional>
#include <vector>

namespace curious::robot {

struct Box {
  std::array<double, 3> centre{};
  std::array<double, 9> rotation{};  // row-major; column i is the box's local axis i
  std::array<double, 3> half_size{};
};

struct BoxSeparation {
  // Signed: the distance between the surfaces when apart (exact, between the closest
  // features), minus the penetration depth when they intersect (the least overlap over the
  // 15 separating axes, also exact). Continuous in the boxes' poses.
  double distance_m = 0.0;
  std::array<double, 3> normal{};  // unit, from box a toward box b
  // On the smaller box, where it faces the other: its vertices averaged with weights that
  // fall by e per millimetre they lie back along the normal, so that the point moves
  // smoothly from a corner to a face's centre as a face tilts flat, instead of jumping.
  std::array<double, 3> point{};
};

// The separation of boxes a and b, or nullopt when they are `cutoff_m` or more apart
// (decided on a lower bound first, so mostly without the cost of the closest features).
std::optional<BoxSeparation> box_separation(const Box& a, const Box& b, double cutoff_m);

// A box geom's pose and size; needs mj_kinematics.
Box geom_box(const mjModel* model, const mjData* data, int geom);

// The pairs of box geoms that MuJoCo's collision filter lets meet: the model's explicit
// <pair>s, and the pairs of geoms on bodies not welded together (nor parent and child,
// unless the model disables that filter) whose contype and conaffinity match, less
// <exclude>d body pairs. geom1 < geom2 for the filtered ones. A model whose
// option/collision is "predefined" or "dynamic" gets the pairs of "all" (none shipped sets
// either).
std::vector<std::array<int, 2>> box_pairs(const mjModel* model);

// Whether MuJoCo's contact is a box-box one (which the users above replace by box_pairs').
bool is_box_box(const mjModel* model, const mjContact& contact);

}  // namespace curious::robot
