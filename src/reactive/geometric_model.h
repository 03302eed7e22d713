// The reactive layer's own kinematic and geometric model of the robot and its known
// surroundings (the paper's Figure 2, top). It is driven by the encoder stream, never by
// a simulator's internal state: a second MuJoCo model on the same MJCF, used for forward
// kinematics, Jacobians and collision detection only, and never stepped.
//
// Every robot geom carries an envelope (a "field") `envelope_margin_m` thick. Where an
// envelope reaches into a body it may collide with (another robot body, or an obstacle),
// the model reports how deep and turns that into joint forces through the Jacobian
// transpose. Pairs that may collide are MuJoCo's: contype/conaffinity and <exclude>.
//
// Units: joint positions in degrees in, metres for lengths, the robot's root frame.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "robot/mjcf.h"

namespace curious::reactive {

struct FieldContact {
  int body1 = -1;  // body ids in the geometric model
  int body2 = -1;
  double distance_m = 0.0;       // between the bodies' surfaces; negative when they intersect
  double overlap_m = 0.0;        // how deep the envelope reaches into the other body, > 0
  double normal[3] = {0, 0, 0};  // from body1 toward body2
  double point[3] = {0, 0, 0};   // where, root frame
  // Bit j set: this contact's field pushes joint j (the constructor's order; joints past
  // 63 share bit 63). Set by add_field_forces.
  std::uint64_t joint_mask = 0;
};

class GeometricModel {
 public:
  // `joint_names` are the robot interface's joints in its order; each must exist in the
  // model as a hinge. Throws std::runtime_error with one line naming what is wrong.
  GeometricModel(const robot::MjcfSource& model, const std::vector<std::string>& joint_names,
                 double envelope_margin_m);
  ~GeometricModel();
  GeometricModel(const GeometricModel&) = delete;
  GeometricModel& operator=(const GeometricModel&) = delete;

  // Sets the configuration (degrees, one per joint in the constructor's order) and
  // updates kinematics and the envelope contacts.
  void set_positions(std::span<const double> q_deg);

  // The envelope overlaps at the current configuration.
  const std::vector<FieldContact>& field_contacts() const { return contacts_; }

  // Joint forces (per joint, the constructor's order) of the collision fields: each
  // overlap o pushes the two bodies apart along the direction (J2 - J1)^T n in joint
  // space (J in m/rad, n the contact normal), with magnitude force_at_contact * o / e
  // (e the envelope: force_at_contact where the bodies touch). Adds into `out`; returns
  // the largest magnitude applied.
  // With `velocity_deg_s` given, each contact also damps the motion along its direction
  // by `damping` (force per deg/s), so a body does not bounce on an envelope.
  double add_field_forces(double force_at_contact, std::span<double> out,
                          std::span<const double> velocity_deg_s = {}, double damping = 0.0);

  std::string body_name(int body) const;
  // The id of a named body (as in FieldContact), -1 when the model has none.
  int body_id(const std::string& name) const;
  // Position of a named site, root frame, metres; throws for an unknown site.
  void site_position(const std::string& site, double out[3]) const;
  const mjModel* model() const { return model_; }

 private:
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  double envelope_margin_m_;
  std::vector<int> joint_qpos_;    // qpos address of each robot joint
  std::vector<int> dof_to_joint_;  // robot joint index of each model dof, -1 if none
  std::vector<char> robot_geom_;   // whether a geom belongs to a body that moves
  std::vector<FieldContact> contacts_;
  std::vector<double> jacobian1_, jacobian2_, direction_;
};

}  // namespace curious::reactive
