#include "experiments/body_events.h"

#include <stdexcept>

namespace curious::experiments {

BodyEventObserver::BodyEventObserver(const reactive::ReactiveController& controller,
                                     const std::vector<EventSpec>& events,
                                     const std::vector<std::string>& agents)
    : events_(events) {
  const reactive::GeometricModel& geometry = controller.geometric_model();
  auto body = [&](const EventSpec& event, const std::string& name) {
    const int id = geometry.body_id(name);
    if (id < 0) {
      throw std::invalid_argument("event '" + event.name + "': the model has no body '" + name +
                                  "'");
    }
    return id;
  };
  for (const EventSpec& event : events) {
    int index = -1;
    for (size_t i = 0; i < agents.size(); ++i) {
      if (agents[i] == event.agent) index = static_cast<int>(i);
    }
    if (index < 0) {
      throw std::invalid_argument("event '" + event.name + "': no agent '" + event.agent + "'");
    }
    if (!(event.distance_m > 0.0) || event.distance_m > controller.config().envelope_margin_m) {
      throw std::invalid_argument("event '" + event.name +
                                  "': distance_m must be > 0 and within the collision envelope (" +
                                  std::to_string(controller.config().envelope_margin_m) + " m)");
    }
    agent_.push_back(index);
    body1_.push_back(body(event, event.body1));
    body2_.push_back(body(event, event.body2));
  }
  near_now_.assign(events.size(), false);
  counts_.assign(events.size(), 0);
  curves_.assign(events.size(), nlohmann::json::array());
}

void BodyEventObserver::on_tick(const reactive::ReactiveController& controller) {
  for (const auto& contact : controller.geometric_model().field_contacts()) {
    for (size_t i = 0; i < events_.size(); ++i) {
      if (contact.distance_m >= events_[i].distance_m) continue;
      if ((contact.body1 == body1_[i] && contact.body2 == body2_[i]) ||
          (contact.body2 == body1_[i] && contact.body1 == body2_[i])) {
        near_now_[i] = true;
      }
    }
  }
}

void BodyEventObserver::on_transition(int agent, int agent_transitions, int /*total*/) {
  for (size_t i = 0; i < events_.size(); ++i) {
    if (agent_[i] != agent) continue;
    if (near_now_[i]) ++counts_[i];
    near_now_[i] = false;
    curves_[i].push_back({agent_transitions, counts_[i]});
  }
}

void BodyEventObserver::add_to_summary(int agent, nlohmann::json& section) const {
  for (size_t i = 0; i < events_.size(); ++i) {
    if (agent_[i] != agent) continue;
    section[events_[i].name] = counts_[i];
    section[events_[i].name + "_curve"] = curves_[i];
  }
}

}  // namespace curious::experiments
