// What a picture adds so that a robot with no legs and a table with no legs stand on one
// floor, as in the paper's photograph: a pedestal under the robot's root and legs under
// every fixed, flat box that floats. Drawn only: the pieces go into MuJoCo's scene
// (mjvScene) at render time, never into the model, so no contact and no run sees them.
//
// Everything is derived from the model's geometry, never from names:
// - a *root* is a child of the world whose subtree holds bodies that joints move (the
//   robot); it gets a pedestal when nothing of its subtree reaches below the root within
//   the pedestal's footprint (a robot that has legs stands on them) and it floats;
// - a *free-standing top* is a fixed (welded to the world), visible box, flatter than it is
//   wide and deep, with nothing fixed under its footprint (a shelf board above another
//   gets none); it gets four legs when its bottom floats above the floor.
//
// Units: metres, the model's world frame (z up).
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <vector>

namespace curious::render {

// A piece to draw: a box or an upright cylinder (half sizes as MuJoCo's: a cylinder's
// radius, radius, half height), axis-aligned.
struct StandPiece {
  enum class Shape { kBox, kCylinder } shape = Shape::kBox;
  std::array<double, 3> center_m = {0, 0, 0};
  std::array<double, 3> half_m = {0, 0, 0};
  std::array<float, 4> rgba = {0.3f, 0.3f, 0.3f, 1.0f};
};

// A free-standing top (see above) and its world box.
struct FreeTop {
  int geom = -1;
  std::array<double, 3> lower_m = {0, 0, 0}, upper_m = {0, 0, 0};
  double area_m2() const { return (upper_m[0] - lower_m[0]) * (upper_m[1] - lower_m[1]); }
};

struct Stand {
  double floor_z_m = 0.0;
  std::vector<int> pedestal_bodies;  // the roots given a pedestal
  std::vector<int> legged_geoms;     // the tops given legs
  std::vector<StandPiece> pieces;
};

// The free-standing tops of `model` with `data`'s kinematics (mj_kinematics done), in
// geom order.
std::vector<FreeTop> free_standing_tops(const mjModel* model, const mjData* data);

// The stand for `model` in its reference pose (`data` after mj_resetData and
// mj_kinematics), where `lowest_z_m` is the lowest point of what the picture shows (the
// robot over its poses, the fixed geoms: Bounds::lower[2]). The floor is there when no
// root gets a pedestal; with one, it is lower by the robot's own height at its reference
// pose, so that the robot stands about as high as a legged one of its size would, and
// every other floating top gets legs down to it. Reads the model only.
Stand derive_stand(const mjModel* model, const mjData* data, double lowest_z_m);

}  // namespace curious::render
