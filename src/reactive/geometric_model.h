// The reactive layer's own kinematic and geometric model of the robot and its known
// surroundings (the paper's Figure 2, top). It is driven by the encoder stream, never by
// a simulator's internal state: a second MuJoCo model on the same MJCF, used for forward
// kinematics, Jacobians and collision detection only, and never stepped.
//
// Every robot geom carries an envelope (a "field") `envelope_margin_m` thick. Where an
// envelope reaches into a body it may collide with (another robot body, or an obstacle),
// the model reports how deep and turns that into joint forces through the Jacobian
// transpose. Pairs that may collide are MuJoCo's: contype/conaffinity and <exclude>;
// box-box distances are computed here (robot/box_contact.h).
// Pairs nearer than `watch_distance_m` (at least the envelope) are reported as well,
// without force, so that the controller can bound how fast they close before their
// envelopes meet.
//
// Units: joint positions in degrees in, metres for lengths, the robot's root frame.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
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
  // 63 share bit 63). Set by field_springs.
  std::uint64_t joint_mask = 0;
};

class GeometricModel {
 public:
  // `joint_names` are the robot interface's joints in its order; each must exist in the
  // model as a hinge. Throws std::runtime_error with one line naming what is wrong.
  GeometricModel(const robot::MjcfSource& model, const std::vector<std::string>& joint_names,
                 double envelope_margin_m, double watch_distance_m = 0.0);
  ~GeometricModel();
  GeometricModel(const GeometricModel&) = delete;
  GeometricModel& operator=(const GeometricModel&) = delete;

  // Sets the configuration (degrees, one per joint in the constructor's order) and
  // updates kinematics and the envelope contacts.
  void set_positions(std::span<const double> q_deg);

  // The envelope overlaps at the current configuration; valid until the next
  // set_positions.
  std::span<const FieldContact> field_contacts() const { return {near_.data(), in_envelope_}; }

  // The collision fields at the current configuration, one spring per pair of bodies
  // nearer than the watch distance, those of field_contacts() first in its order and then
  // the pairs beyond the envelope, which have no force, stiffness or damping. A spring
  // pushes the two bodies apart along the unit joint-space
  // direction u of (J2 - J1)^T n (J in m/rad, n the contact normal) with force
  //     f(d) = force_at_contact * (b / e) * (e - d) / (d + b)
  // for the gap d (e the envelope, b = barrier_m): 0 at the envelope's edge,
  // force_at_contact where the bodies touch, held constant past d = -b/2. `stiffness` is
  // -df/dd per degree moved along u, and `damping` (force per deg/s along u) is
  // `damping` shared among the fields. The controller applies them
  // (ReactiveController::tick); sets each contact's joint_mask.
  struct FieldSpring {
    std::vector<double> direction;  // unit, one entry per joint
    double force = 0.0;             // along direction, joint-space force units
    double stiffness = 0.0;         // force per degree against u, >= 0
    double damping = 0.0;           // force per deg/s, >= 0
    double gap_m = 0.0;             // the bodies' distance d, negative when they intersect
    double gap_m_per_deg = 0.0;     // how much one degree along direction opens the gap, > 0
  };
  // Valid until the next call.
  std::span<const FieldSpring> field_springs(double force_at_contact, double barrier_m,
                                             double damping);

  std::string body_name(int body) const;
  // The id of a named body (as in FieldContact), -1 when the model has none.
  int body_id(const std::string& name) const;
  // The mocap index of a body that moves on its own (an obstacle the robot's perception
  // reports, robot::Robot::moving_obstacles), -1 when `name` is no such body.
  int moving_body(const std::string& name) const;
  // Where that body is now, root frame, metres; takes effect at the next set_positions.
  void set_moving_body_position(int mocap, const double position_m[3]);
  // Position of a named site, root frame, metres; throws for an unknown site.
  void site_position(const std::string& site, double out[3]) const;
  const mjModel* model() const { return model_; }

 private:
  // Counts a pair nearer than the watch distance, keeping the deepest contact per pair of
  // bodies.
  void add_near(int body1, int body2, double distance_m, const double normal[3],
                const double point[3]);

  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  double envelope_margin_m_;
  double watch_distance_m_;
  std::vector<int> joint_qpos_;    // qpos address of each robot joint
  std::vector<int> dof_to_joint_;  // robot joint index of each model dof, -1 if none
  std::vector<char> robot_geom_;   // whether a geom belongs to a body that moves
  // Every pair nearer than the watch distance, at its deepest contact: the first
  // in_envelope_ are those within the envelope (field_contacts()), then the rest, each
  // group in the order first found: MuJoCo's contacts, then box_pairs_'.
  std::vector<FieldContact> near_;
  size_t in_envelope_ = 0;
  // The box-box pairs an envelope can reach, whose distances are computed here
  // (robot/box_contact.h says why MuJoCo's are not used).
  std::vector<std::array<int, 2>> box_pairs_;
  std::vector<FieldSpring> springs_;
  std::vector<double> jacobian1_, jacobian2_;
};

}  // namespace curious::reactive
