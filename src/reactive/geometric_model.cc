#include "reactive/geometric_model.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "robot/box_contact.h"
#include "robot/mjcf.h"

namespace curious::reactive {
namespace {
constexpr double kRadPerDeg = mjPI / 180.0;
}

GeometricModel::GeometricModel(const robot::MjcfSource& model,
                               const std::vector<std::string>& joint_names,
                               double envelope_margin_m, double watch_distance_m)
    : envelope_margin_m_(envelope_margin_m),
      watch_distance_m_(std::max(envelope_margin_m, watch_distance_m)) {
  const std::string& model_path = model.path;
  model_ = robot::load_mjcf(model).release();
  data_ = mj_makeData(model_);

  dof_to_joint_.assign(static_cast<size_t>(model_->nv), -1);
  for (size_t i = 0; i < joint_names.size(); ++i) {
    const int j = mj_name2id(model_, mjOBJ_JOINT, joint_names[i].c_str());
    if (j < 0 || model_->jnt_type[j] != mjJNT_HINGE) {
      mj_deleteData(data_);
      mj_deleteModel(model_);
      throw std::runtime_error("geometric model '" + model_path + "' has no hinge joint '" +
                               joint_names[i] + "'");
    }
    joint_qpos_.push_back(model_->jnt_qposadr[j]);
    dof_to_joint_[static_cast<size_t>(model_->jnt_dofadr[j])] = static_cast<int>(i);
  }
  // A body that moves with some joint carries an envelope; the rest are obstacles.
  robot_geom_.assign(static_cast<size_t>(model_->ngeom), 0);
  for (int g = 0; g < model_->ngeom; ++g) {
    const int body = model_->geom_bodyid[g];
    robot_geom_[g] = model_->body_weldid[body] != 0;
    // Contacts must be generated out to the watch distance whichever way MuJoCo combines
    // the two geoms' margins (maximum or sum); the overlap is computed here, not by MuJoCo.
    model_->geom_margin[g] = watch_distance_m_;
    model_->geom_gap[g] = watch_distance_m_;
  }
  box_pairs_ = robot::box_pairs(model_);
  for (auto& pair : box_pairs_) {
    // Keep only the pairs an envelope can reach, as for MuJoCo's contacts above.
    if (!robot_geom_[pair[0]] && !robot_geom_[pair[1]]) pair = {-1, -1};
  }
  std::erase(box_pairs_, std::array<int, 2>{-1, -1});
  jacobian1_.resize(3 * static_cast<size_t>(model_->nv));
  jacobian2_.resize(3 * static_cast<size_t>(model_->nv));
}

GeometricModel::~GeometricModel() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

int GeometricModel::moving_body(const std::string& name) const {
  const int body = mj_name2id(model_, mjOBJ_BODY, name.c_str());
  return body < 0 ? -1 : model_->body_mocapid[body];
}

void GeometricModel::set_moving_body_position(int mocap, const double position_m[3]) {
  if (mocap < 0 || mocap >= model_->nmocap) {
    throw std::invalid_argument("geometric model: no moving body " + std::to_string(mocap));
  }
  for (int c = 0; c < 3; ++c) data_->mocap_pos[3 * mocap + c] = position_m[c];
}

void GeometricModel::set_positions(std::span<const double> q_deg) {
  if (q_deg.size() != joint_qpos_.size()) {
    throw std::invalid_argument("geometric model: expected " + std::to_string(joint_qpos_.size()) +
                                " joint positions, got " + std::to_string(q_deg.size()));
  }
  for (size_t i = 0; i < joint_qpos_.size(); ++i)
    data_->qpos[joint_qpos_[i]] = q_deg[i] * kRadPerDeg;
  mj_kinematics(model_, data_);
  mj_comPos(model_, data_);  // the Jacobians read cdof and subtree_com
  mj_collision(model_, data_);

  near_.clear();
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    // An envelope reaching into another body (robot or obstacle), as in the original
    // layer: one envelope's depth, not two envelopes meeting.
    if (!robot_geom_[c.geom1] && !robot_geom_[c.geom2]) continue;
    if (robot::is_box_box(model_, c)) continue;  // box_pairs_', below
    if (c.dist >= watch_distance_m_) continue;
    add_near(model_->geom_bodyid[c.geom1], model_->geom_bodyid[c.geom2], c.dist, c.frame, c.pos);
  }
  for (const auto& [g1, g2] : box_pairs_) {
    const auto separation = robot::box_separation(
        robot::geom_box(model_, data_, g1), robot::geom_box(model_, data_, g2), watch_distance_m_);
    if (!separation) continue;
    add_near(model_->geom_bodyid[g1], model_->geom_bodyid[g2], separation->distance_m,
             separation->normal.data(), separation->point.data());
  }
  const auto watched = std::stable_partition(
      near_.begin(), near_.end(), [](const FieldContact& c) { return c.overlap_m > 0.0; });
  in_envelope_ = static_cast<size_t>(watched - near_.begin());
}

void GeometricModel::add_near(int body1, int body2, double distance_m, const double normal[3],
                              const double point[3]) {
  FieldContact contact;
  contact.body1 = body1;
  contact.body2 = body2;
  contact.distance_m = distance_m;
  contact.overlap_m = envelope_margin_m_ - distance_m;
  for (int k = 0; k < 3; ++k) {
    contact.normal[k] = normal[k];
    contact.point[k] = point[k];
  }
  // One field per pair of bodies, at its deepest contact, as in the original layer's
  // closest points: summed over a body's geoms (or, before box pairs were computed here,
  // over MuJoCo's up to four corner contacts of a box face), the push would jump as the
  // contacts come and go, and a palm pressed onto the table oscillates
  // (docs/design-notes.md, "Contact").
  auto same_pair = [&](const FieldContact& other) {
    return (other.body1 == body1 && other.body2 == body2) ||
           (other.body1 == body2 && other.body2 == body1);
  };
  const auto known = std::find_if(near_.begin(), near_.end(), same_pair);
  if (known == near_.end()) {
    near_.push_back(contact);
  } else if (contact.overlap_m > known->overlap_m) {
    *known = contact;
  }
}

std::span<const GeometricModel::FieldSpring> GeometricModel::field_springs(double force_at_contact,
                                                                           double barrier_m,
                                                                           double damping) {
  // The springs' vectors are kept from tick to tick, so that this, which runs every
  // control tick, allocates nothing once it has seen as many contacts.
  size_t used = 0;
  const int nv = model_->nv;
  const size_t joints = joint_qpos_.size();
  for (FieldContact& c : near_) {
    const bool in_envelope = c.overlap_m > 0.0;
    c.joint_mask = 0;
    mj_jac(model_, data_, jacobian1_.data(), nullptr, c.point, c.body1);
    mj_jac(model_, data_, jacobian2_.data(), nullptr, c.point, c.body2);
    if (used == springs_.size()) springs_.emplace_back();
    FieldSpring& spring = springs_[used];
    spring.direction.assign(joints, 0.0);
    double norm_sq = 0.0;
    for (int dof = 0; dof < nv; ++dof) {
      const int joint = dof_to_joint_[dof];
      if (joint < 0) continue;
      // Body2 is pushed along +normal, body1 along -normal: (J2 - J1)^T n, the rate at
      // which this joint opens the gap (m/rad).
      double along = 0.0;
      for (int k = 0; k < 3; ++k) {
        along += (jacobian2_[k * nv + dof] - jacobian1_[k * nv + dof]) * c.normal[k];
      }
      spring.direction[static_cast<size_t>(joint)] = along;
      norm_sq += along * along;
      if (along != 0.0 && in_envelope) c.joint_mask |= std::uint64_t{1} << std::min(joint, 63);
    }
    if (norm_sq < 1e-12) continue;  // no joint of ours can change this distance
    const double norm = std::sqrt(norm_sq);
    for (double& component : spring.direction) component /= norm;
    spring.gap_m = c.distance_m;
    spring.gap_m_per_deg = norm * kRadPerDeg;
    if (!in_envelope) {
      spring.force = spring.stiffness = spring.damping = 0.0;
      ++used;
      continue;
    }
    // f(d) = F (b / e) (e - d) / (d + b) for the gap d: 0 at the envelope's edge, F
    // where the bodies touch, and steeper toward it the smaller b; b -> infinity is the
    // original layer's linear ramp F (e - d) / e. Past d = -b/2 (deep in) it stops
    // rising, so that it stays finite.
    const double e = envelope_margin_m_, b = barrier_m;
    const double d = std::max(c.distance_m, -0.5 * b);
    spring.force = force_at_contact * (b / e) * (e - d) / (d + b);
    // -df/dd, and one degree along u opens the gap by norm * pi / 180 metres. Zero where
    // the force stops rising.
    spring.stiffness = c.distance_m < -0.5 * b ? 0.0
                                               : force_at_contact * (b / e) * (e + b) /
                                                     ((d + b) * (d + b)) * norm * kRadPerDeg;
    // Shared among the fields, so that several along one direction damp it no more than
    // one does. The implicit step would carry more, but measured on the table scene the
    // undivided damping let bodies in deeper (0.51 and 0.61 mm against 0.30 and 0.40 on
    // check-safety's seeds 1 and 2), within the noise of a maximum but not better.
    spring.damping = damping / static_cast<double>(in_envelope_);
    ++used;
  }
  return {springs_.data(), used};
}

std::string GeometricModel::body_name(int body) const {
  const char* name = mj_id2name(model_, mjOBJ_BODY, body);
  return name ? name : "body" + std::to_string(body);
}

int GeometricModel::body_id(const std::string& name) const {
  return mj_name2id(model_, mjOBJ_BODY, name.c_str());
}

void GeometricModel::site_position(const std::string& site, double out[3]) const {
  const int id = mj_name2id(model_, mjOBJ_SITE, site.c_str());
  if (id < 0) throw std::invalid_argument("geometric model has no site '" + site + "'");
  for (int k = 0; k < 3; ++k) out[k] = data_->site_xpos[3 * id + k];
}

}  // namespace curious::reactive
