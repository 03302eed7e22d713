// How far a MuJoCo geom reaches from its centre along its own axes, metres: what framing a
// picture, standing a table on legs and measuring a hand's height all need, written once.
#pragma once

#include <mujoco/mujoco.h>

#include <array>

namespace curious::render {

// Half extents of geom `g` of `m` in its own frame: a box's or an ellipsoid's sizes, a
// capsule's radius across and half length plus radius along, a cylinder's radius and half
// length; spheres and meshes (anything else) their bounding sphere's radius on every axis.
std::array<mjtNum, 3> geom_half_extents(const mjModel* m, int g);

// How far geom `g` reaches from its centre along world axis `axis` (0, 1, 2) in the pose
// `d` holds: its half extents projected through its rotation.
mjtNum geom_world_reach(const mjModel* m, const mjData* d, int g, int axis);

}  // namespace curious::render
