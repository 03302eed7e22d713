// A run's trajectory as the render layer replays it: every joint's angle (degrees) at
// moments of robot time, from the run database's `trajectory` table (the caller reads it)
// or from the poses.csv of a run made before the database.
#pragma once

#include <string>
#include <vector>

#include "render/renderer.h"

namespace curious::render {

struct Trajectory {
  std::vector<std::string> joint_names;  // the columns of q_deg
  std::vector<double> robot_s;           // non-decreasing
  std::vector<std::vector<double>> q_deg;

  std::size_t size() const { return robot_s.size(); }
  // Sample `i` as a pose.
  JointPose sample(std::size_t i) const;
  // The pose at robot time `t_s`, linear between the samples around it, the first or last
  // sample outside them: a video's frames fall between samples.
  JointPose pose_at(double t_s) const;
};

// Checks a trajectory against the joints a model has: one line naming what is wrong (no
// samples, a row of the wrong length, a joint the model does not have, a non-finite or
// decreasing time, a non-finite angle), std::runtime_error prefixed by `source`.
void check_trajectory(const Trajectory& trajectory, const std::vector<std::string>& model_joints,
                      const std::string& source);

// A poses.csv (`robot_s,<joint names>`, one row a line): runs made before the run database.
// Throws std::runtime_error naming the file and line.
Trajectory read_pose_csv(const std::string& path, const std::vector<std::string>& model_joints);

// Writes `trajectory` as a poses.csv that read_pose_csv reads back (robot time to the
// microsecond, angles to 1e-6 degrees): how a plan trial's recorded motion becomes a
// directory `curious render` replays. Throws std::runtime_error naming the file when it
// cannot be written, and std::invalid_argument for rows of the wrong length.
void write_pose_csv(const std::string& path, const Trajectory& trajectory);

}  // namespace curious::render
