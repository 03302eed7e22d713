// Near-table events for the table experiment (paper, section 3.2): per arm agent, the
// number of its transitions during which its hand came within `threshold_m` of the table.
// Distances come from the reactive layer's geometric model (which sees the encoders),
// through its envelope contacts, so the threshold may not exceed the envelope margin.
#pragma once

#include <string>
#include <vector>

#include "experiments/exploration.h"

namespace curious::experiments {

class NearTableObserver : public RunObserver {
 public:
  // `hand_bodies[i]` is agent i's hand body ("r_hand"), empty for agents without one
  // (the torso). Throws std::invalid_argument for an unknown body or a threshold beyond
  // the envelope.
  NearTableObserver(const reactive::ReactiveController& controller,
                    const std::vector<std::string>& hand_bodies,
                    const std::string& table_body = "table", double threshold_m = 0.02);

  void on_tick(const reactive::ReactiveController& controller) override;
  void on_transition(int agent, int agent_transitions, int total_transitions) override;
  void add_to_summary(int agent, nlohmann::json& section) const override;

  int near_table(int agent) const { return counts_.at(static_cast<size_t>(agent)); }

 private:
  std::vector<int> hand_body_;  // geometric-model body id, -1 for none
  int table_body_ = -1;
  double threshold_m_;
  std::vector<bool> near_now_;  // during the agent's transition under way
  std::vector<int> counts_;
  std::vector<nlohmann::json> curves_;
};

}  // namespace curious::experiments
