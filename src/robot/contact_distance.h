// The signed distance of a contact MuJoCo listed, between the two geoms' surfaces along
// the contact's normal (metres; negative when they intersect).
//
// Why not mjContact::dist alone: MuJoCo 2.2.2's box-box collider reports a vertex-face
// contact's distance as half the true one, inside the margin and in penetration alike (a
// palm corner 18 mm above the table is listed at 9 mm, 3 mm into it at 1.5 mm;
// tests/robot/contact_distance_test.cc measures it). For box-box pairs the distance is
// therefore recomputed from the boxes' support functions along the listed normal: exact
// for vertex-face and face-face contacts, and the separation along the normal, which is
// the direction every user here pushes along, for edge-edge ones. Every other pair keeps
// MuJoCo's distance, which is exact.
#pragma once

#include <mujoco/mujoco.h>

namespace curious::robot {

// Needs the geoms' world poses (after mj_kinematics) and the contact from mj_collision.
double contact_distance(const mjModel* model, const mjData* data, const mjContact& contact);

}  // namespace curious::robot
