// What Figure 8 asks the eye to see, measured: how high each hand is above the table top
// in the poses a composite draws (pose_window.h), by MuJoCo's forward kinematics on the
// trajectory's recorded configurations.
//
// - A hand is the end body of a body part's chain: the deepest body whose nearest jointed
//   ancestor (itself included) carries one of the part's joints. A part whose end body
//   has bodies below it (a torso, under its arms) has no hand and is left out.
// - The hand's height is the lowest point of its geoms (their world-axis boxes, exact for
//   a box) above the table top, metres; negative when it is pressed into it. A hand with
//   no geoms is measured at its body's origin.
// - The table top is the top face of the largest free-standing top (stand.h, by area).
// The statistics over the poses (median, IQR, the share within a distance) are the
// Python statistics module's: scripts/hand_heights.py.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "render/pose_window.h"
#include "render/trajectory.h"
#include "robot/mjcf.h"

namespace curious::render {

struct BodyPartChain {
  std::string name;                 // the agent or part, as the run names it
  std::vector<std::string> joints;  // its joints, by name in the model
};

struct HandHeights {
  std::string table_geom;                     // the table top's geom (its name, or "geom N")
  double table_top_z_m = 0;                   // world z of its top face
  std::vector<std::string> parts;             // the parts with a hand, in the order given
  std::vector<std::string> hand_bodies;       // their hands' bodies
  std::vector<std::size_t> rows;              // the poses' trajectory rows
  std::vector<double> robot_s;                // and their times
  std::vector<std::vector<double>> height_m;  // [pose][part]
};

// Throws std::runtime_error with one line for a model that does not load, a joint of a
// part the model does not have, no free-standing top in the model, or no part with a
// hand; the trajectory's joints must be the model's (check_trajectory).
HandHeights measure_hand_heights(const robot::MjcfSource& model, const Trajectory& trajectory,
                                 const SelectedPoses& poses,
                                 const std::vector<BodyPartChain>& parts);

// The heights as JSON, for `curious render --heights` and the composite's sidecar:
// {"window": {from_s, to_s, cut_at_end}, "every_s", "table_geom", "table_top_z_m",
//  "parts", "hand_bodies", "poses": [{"row", "robot_s", "height_m": {PART: metres}}]}.
nlohmann::json to_json(const HandHeights& heights, const SelectedPoses& poses);

}  // namespace curious::render
