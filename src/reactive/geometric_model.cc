#include "reactive/geometric_model.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "robot/contact_distance.h"
#include "robot/mjcf.h"

namespace curious::reactive {
namespace {
constexpr double kRadPerDeg = mjPI / 180.0;
}

GeometricModel::GeometricModel(const robot::MjcfSource& model,
                               const std::vector<std::string>& joint_names,
                               double envelope_margin_m)
    : envelope_margin_m_(envelope_margin_m) {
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
    // Contacts must be generated out to the envelope whichever way MuJoCo combines the
    // two geoms' margins (maximum or sum); the overlap is computed here, not by MuJoCo.
    model_->geom_margin[g] = envelope_margin_m;
    model_->geom_gap[g] = envelope_margin_m;
  }
  jacobian1_.resize(3 * static_cast<size_t>(model_->nv));
  jacobian2_.resize(3 * static_cast<size_t>(model_->nv));
}

GeometricModel::~GeometricModel() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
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

  contacts_.clear();
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    // An envelope reaching into another body (robot or obstacle), as in the original
    // layer: one envelope's depth, not two envelopes meeting.
    if (!robot_geom_[c.geom1] && !robot_geom_[c.geom2]) continue;
    const double distance = robot::contact_distance(model_, data_, c);
    const double overlap = envelope_margin_m_ - distance;
    if (overlap <= 0.0) continue;
    FieldContact contact;
    contact.body1 = model_->geom_bodyid[c.geom1];
    contact.body2 = model_->geom_bodyid[c.geom2];
    contact.distance_m = distance;
    contact.overlap_m = overlap;
    for (int k = 0; k < 3; ++k) {
      contact.normal[k] = c.frame[k];
      contact.point[k] = c.pos[k];
    }
    contacts_.push_back(contact);
  }
}

double GeometricModel::add_field_forces(double force_at_contact, std::span<double> out,
                                        std::span<const double> velocity_deg_s, double damping) {
  if (out.size() != joint_qpos_.size()) {
    throw std::invalid_argument("geometric model: field forces need one entry per joint");
  }
  double largest = 0.0;
  const int nv = model_->nv;
  direction_.resize(out.size());
  for (FieldContact& c : contacts_) {
    c.joint_mask = 0;
    mj_jac(model_, data_, jacobian1_.data(), nullptr, c.point, c.body1);
    mj_jac(model_, data_, jacobian2_.data(), nullptr, c.point, c.body2);
    std::fill(direction_.begin(), direction_.end(), 0.0);
    double norm_sq = 0.0;
    for (int dof = 0; dof < nv; ++dof) {
      const int joint = dof_to_joint_[dof];
      if (joint < 0) continue;
      // Body2 is pushed along +normal, body1 along -normal: (J2 - J1)^T n.
      double along = 0.0;
      for (int k = 0; k < 3; ++k) {
        along += (jacobian2_[k * nv + dof] - jacobian1_[k * nv + dof]) * c.normal[k];
      }
      direction_[joint] = along;
      norm_sq += along * along;
      if (along != 0.0) c.joint_mask |= std::uint64_t{1} << std::min(joint, 63);
    }
    if (norm_sq < 1e-12) continue;  // no joint of ours can change this distance
    const double magnitude = force_at_contact * c.overlap_m / envelope_margin_m_;
    largest = std::max(largest, magnitude);
    const double norm = std::sqrt(norm_sq);
    double approach_deg_s = 0.0;  // velocity along the unit direction
    if (velocity_deg_s.size() == out.size()) {
      for (size_t joint = 0; joint < out.size(); ++joint) {
        approach_deg_s += direction_[joint] / norm * velocity_deg_s[joint];
      }
    }
    // Shared among the contacts, so that many contacts along one direction do not add up
    // to a damping the explicit integration cannot carry.
    const double share = damping / static_cast<double>(contacts_.size());
    const double scale = (magnitude - share * approach_deg_s) / norm;
    for (size_t joint = 0; joint < out.size(); ++joint) out[joint] += direction_[joint] * scale;
  }
  return largest;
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
