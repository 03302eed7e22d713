#include "exploration/body_events.h"

#include <algorithm>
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

TransitionEvents BodyEventObserver::on_transition(int agent, int agent_transitions, int /*total*/) {
  TransitionEvents happened;
  for (size_t i = 0; i < events_.size(); ++i) {
    if (agent_[i] != agent) continue;
    happened.emplace_back(events_[i].name, near_now_[i]);
    if (near_now_[i]) ++counts_[i];
    near_now_[i] = false;
    curves_[i].push_back({agent_transitions, counts_[i]});
  }
  return happened;
}

void BodyEventObserver::replay_transition(int agent, int agent_transitions,
                                          const TransitionEvents& events) {
  for (size_t i = 0; i < events_.size(); ++i) {
    if (agent_[i] != agent) continue;
    const auto recorded = std::find_if(events.begin(), events.end(),
                                       [&](const auto& e) { return e.first == events_[i].name; });
    if (recorded == events.end()) {
      throw std::runtime_error("a committed transition of agent " + std::to_string(agent) +
                               " does not record event '" + events_[i].name + "'");
    }
    if (recorded->second) ++counts_[i];
    curves_[i].push_back({agent_transitions, counts_[i]});
  }
}

void BodyEventObserver::save_state(common::StateWriter& out) const {
  out.tag("body_events");
  out.put<std::uint64_t>(near_now_.size());
  for (bool near : near_now_) out.put<int>(near ? 1 : 0);
}

void BodyEventObserver::restore_state(common::StateReader& in) {
  in.expect("body_events");
  if (in.get<std::uint64_t>() != near_now_.size()) {
    throw common::StateError("checkpoint of another set of events");
  }
  for (size_t i = 0; i < near_now_.size(); ++i) near_now_[i] = in.get<int>() == 1;
}

void BodyEventObserver::add_to_summary(int agent, nlohmann::json& section) const {
  for (size_t i = 0; i < events_.size(); ++i) {
    if (agent_[i] != agent) continue;
    section[events_[i].name] = counts_[i];
    section[events_[i].name + "_curve"] = curves_[i];
  }
}

}  // namespace curious::experiments
