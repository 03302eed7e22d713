#include "evaluation/plan_validity.h"

#include <cmath>
#include <stdexcept>

namespace curious::evaluation {

PartValidity::PartValidity(const robot::MjcfSource& model,
                           const reactive::ReactiveController& controller, int part,
                           std::vector<int> learned_joints, std::span<const double> held_deg,
                           double clearance_m)
    : controller_(controller), learned_(std::move(learned_joints)), clearance_m_(clearance_m) {
  const auto& specs = controller_.robot().joints();
  const double envelope = controller_.config().envelope_margin_m;
  if (!(clearance_m_ >= 0.0 && clearance_m_ < envelope)) {
    throw std::invalid_argument("PRM clearance must be in [0, " + std::to_string(envelope) +
                                ") m (the envelope margin), not " + std::to_string(clearance_m_));
  }
  if (learned_.empty()) throw std::invalid_argument("PartValidity: no learned joints");
  for (int joint : learned_) {
    if (joint < 0 || joint >= static_cast<int>(specs.size())) {
      throw std::invalid_argument("PartValidity: joint index " + std::to_string(joint) +
                                  " out of range");
    }
  }
  std::vector<std::string> names;
  for (const auto& spec : specs) names.push_back(spec.name);
  geometry_ = std::make_unique<reactive::GeometricModel>(model, names, envelope);
  set_held(held_deg);

  // A body moves with the part when a joint of the part lies on its chain to the root;
  // MuJoCo numbers bodies so that a parent comes before its children.
  const mjModel* m = geometry_->model();
  part_body_.assign(static_cast<size_t>(m->nbody), 0);
  for (int joint : controller_.part_joints(part)) {
    const int id = mj_name2id(m, mjOBJ_JOINT, specs[joint].name.c_str());
    part_body_[static_cast<size_t>(m->jnt_bodyid[id])] = 1;
  }
  for (int b = 1; b < m->nbody; ++b) {
    if (part_body_[static_cast<size_t>(m->body_parentid[b])]) part_body_[b] = 1;
  }
}

PartValidity::~PartValidity() = default;

void PartValidity::set_held(std::span<const double> held_deg) {
  if (held_deg.size() != controller_.robot().joints().size()) {
    throw std::invalid_argument("PartValidity: held configuration needs " +
                                std::to_string(controller_.robot().joints().size()) +
                                " angles, got " + std::to_string(held_deg.size()));
  }
  held_deg_.assign(held_deg.begin(), held_deg.end());
  q_ = held_deg_;
}

void PartValidity::fill(std::span<const double> q_deg) const {
  if (q_deg.size() != learned_.size()) {
    throw std::invalid_argument("PartValidity: expected " + std::to_string(learned_.size()) +
                                " angles, got " + std::to_string(q_deg.size()));
  }
  q_ = held_deg_;
  for (size_t i = 0; i < learned_.size(); ++i) q_[static_cast<size_t>(learned_[i])] = q_deg[i];
}

bool PartValidity::is_valid(std::span<const double> q_deg) const {
  return why_invalid(q_deg).empty();
}

std::string PartValidity::why_invalid(std::span<const double> q_deg) const {
  fill(q_deg);
  const auto& specs = controller_.robot().joints();
  // Only the learned joints: a held joint may sit a noisy encoder reading past its limit
  // (the left elbow starts at 15 degrees, its lower limit), and no plan can move it.
  for (int j : learned_) {
    const double q = q_[static_cast<size_t>(j)];
    if (!(q >= specs[j].lower_deg && q <= specs[j].upper_deg)) return "range " + specs[j].name;
  }
  const auto margins = controller_.constraint_margins(q_);
  for (size_t r = 0; r < margins.size(); ++r) {
    if (margins[r] < 0.0) return "rule " + controller_.constraint_names()[r];
  }
  geometry_->set_positions(q_);
  for (const reactive::FieldContact& c : geometry_->field_contacts()) {
    if (!part_body_[static_cast<size_t>(c.body1)] && !part_body_[static_cast<size_t>(c.body2)]) {
      continue;
    }
    if (c.distance_m < clearance_m_) {
      return "contact " + geometry_->body_name(c.body1) + "|" + geometry_->body_name(c.body2);
    }
  }
  return "";
}

}  // namespace curious::evaluation
