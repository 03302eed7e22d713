// Events an experiment counts: per agent, the transitions during which two named bodies
// came within a distance of each other; "the hand near the table" of the paper's section
// 3.2 is one (EventSpec{"near_table", "right_arm", "r_hand", "table", 0.02}).
// Distances come from the reactive layer's geometric model (which sees the encoders),
// through its envelope contacts, so the distance may not exceed the envelope margin.
#pragma once

#include <string>
#include <vector>

#include "exploration/exploration.h"

namespace curious::experiments {

struct EventSpec {
  std::string name;   // the key in the agent's section of summary.json
  std::string agent;  // whose transitions are counted
  std::string body1;  // bodies of the world's model
  std::string body2;
  double distance_m = 0.02;  // closer than this, surface to surface
};

class BodyEventObserver : public RunObserver {
 public:
  // `agents` are the run's agents in their order. Throws std::invalid_argument for an
  // unknown agent or body, or a distance beyond the envelope.
  BodyEventObserver(const reactive::ReactiveController& controller,
                    const std::vector<EventSpec>& events, const std::vector<std::string>& agents);

  void on_tick(const reactive::ReactiveController& controller) override;
  // The agent's events and whether each happened in the transition that ended.
  TransitionEvents on_transition(int agent, int agent_transitions, int total_transitions) override;
  void replay_transition(int agent, int agent_transitions, const TransitionEvents& events) override;
  // Adds `name` (the count) and `name`_curve ([transition, count] after each transition).
  void add_to_summary(int agent, nlohmann::json& section) const override;
  // Which events have happened in the transitions under way.
  void save_state(common::StateWriter& out) const override;
  void restore_state(common::StateReader& in) override;

  // The count of event `event` so far.
  int count(int event) const { return counts_.at(static_cast<size_t>(event)); }

 private:
  std::vector<EventSpec> events_;
  std::vector<int> agent_;          // the agent index of each event
  std::vector<int> body1_, body2_;  // geometric-model body ids
  std::vector<bool> near_now_;      // during the agent's transition under way
  std::vector<int> counts_;
  std::vector<nlohmann::json> curves_;
};

}  // namespace curious::experiments
