#include "experiments/near_table.h"

#include <stdexcept>

namespace curious::experiments {

NearTableObserver::NearTableObserver(const reactive::ReactiveController& controller,
                                     const std::vector<std::string>& hand_bodies,
                                     const std::string& table_body, double threshold_m)
    : threshold_m_(threshold_m) {
  const reactive::GeometricModel& geometry = controller.geometric_model();
  table_body_ = geometry.body_id(table_body);
  if (table_body_ < 0) {
    throw std::invalid_argument("the scene has no body '" + table_body + "' (a table scene?)");
  }
  if (threshold_m > controller.config().envelope_margin_m) {
    throw std::invalid_argument("near-table threshold exceeds the collision envelope");
  }
  for (const auto& name : hand_bodies) {
    int id = -1;
    if (!name.empty()) {
      id = geometry.body_id(name);
      if (id < 0) throw std::invalid_argument("the robot has no body '" + name + "'");
    }
    hand_body_.push_back(id);
  }
  near_now_.assign(hand_bodies.size(), false);
  counts_.assign(hand_bodies.size(), 0);
  curves_.assign(hand_bodies.size(), nlohmann::json::array());
}

void NearTableObserver::on_tick(const reactive::ReactiveController& controller) {
  for (const auto& contact : controller.geometric_model().field_contacts()) {
    if (contact.distance_m >= threshold_m_) continue;
    for (size_t i = 0; i < hand_body_.size(); ++i) {
      if (hand_body_[i] < 0) continue;
      if ((contact.body1 == hand_body_[i] && contact.body2 == table_body_) ||
          (contact.body2 == hand_body_[i] && contact.body1 == table_body_)) {
        near_now_[i] = true;
      }
    }
  }
}

void NearTableObserver::on_transition(int agent, int agent_transitions, int /*total*/) {
  const auto i = static_cast<size_t>(agent);
  if (hand_body_[i] < 0) return;
  if (near_now_[i]) ++counts_[i];
  near_now_[i] = false;
  curves_[i].push_back({agent_transitions, counts_[i]});
}

void NearTableObserver::add_to_summary(int agent, nlohmann::json& section) const {
  const auto i = static_cast<size_t>(agent);
  if (hand_body_[i] < 0) return;
  section["near_table"] = counts_[i];
  section["near_table_curve"] = curves_[i];
}

}  // namespace curious::experiments
