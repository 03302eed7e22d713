// A learning agent's body part: the map between the agent's normalised
// state space (pure computation, src/agent) and the part's joints in degrees. It holds no
// state space: whoever owns the agent's space (its explorer's model, a loaded model) passes
// it, so a space that grows has one owner.
//
// The agent learns some of the part's joints (the arm's first four, say); the others are
// held where they were when the agent was made. Normalised coordinate 0 is a joint's lower
// limit and 1 its upper limit, as the robot declares them.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "agent/state_space.h"
#include "reactive/controller.h"

namespace curious::experiments {

class PartAgent {
 public:
  // Throws std::invalid_argument when the part or a joint is unknown or a joint is not the
  // part's.
  PartAgent(std::string name, const reactive::ReactiveController& controller,
            const std::string& part, const std::vector<std::string>& learned_joints);

  const std::string& name() const { return name_; }
  int part() const { return part_; }
  const std::vector<std::string>& learned_joints() const { return joint_names_; }
  int dims() const { return static_cast<int>(joint_names_.size()); }
  // Throws std::invalid_argument naming the agent when `space` is not of dims() dimensions.
  void check_space(const agent::StateSpace& space) const;
  // The learned joints of a part's configuration (degrees, the part's joint order),
  // normalised (0 the lower limit, 1 the upper) and clamped to [0,1]: the point whose
  // nearest sample is its state.
  std::vector<double> normalised_part(std::span<const double> part_q_deg) const;
  // A normalised point of the learned joints in degrees.
  std::vector<double> learned_deg_of(std::span<const double> point) const;
  // The part's attractor with the learned joints at `learned_deg` (degrees, learned
  // order), the held values on the others (the part's joint order).
  std::vector<double> attractor_at(std::span<const double> learned_deg) const;
  // The state whose region holds the part's configuration (degrees, the part's joint
  // order, as in ActionOutcome::final_deg).
  int state_of_part(const agent::StateSpace& space, std::span<const double> part_q_deg) const;
  // The state of the robot's whole configuration (degrees, the robot's joint order).
  int state_of_robot(const agent::StateSpace& space, std::span<const double> robot_q_deg) const;
  // The learned joints of the robot's whole configuration (degrees, both).
  std::vector<double> learned_deg(std::span<const double> robot_q_deg) const;
  // The robot's whole configuration (degrees, robot order) with this part's joints at its
  // attractor's values (the held ones, the learned ones at state 0's sample): what a
  // validity check of the learned joints holds the rest of the robot at.
  std::vector<double> held_configuration(const agent::StateSpace& space,
                                         std::span<const double> robot_q_deg) const;
  // The part's attractor for an action toward `state`: its sample on the learned
  // joints, the held values on the others (degrees, the part's joint order).
  std::vector<double> attractor_for(const agent::StateSpace& space, int state) const;
  // Learned joints' names and ranges, for the model file's metadata.
  nlohmann::json metadata() const;

 private:
  // Normalises the learned joints, read from `q_deg` at `index`, clamped to [0,1].
  std::vector<double> normalised(std::span<const double> q_deg,
                                 const std::vector<int>& index) const;

  std::string name_;
  int part_ = -1;
  std::vector<std::string> joint_names_;
  std::vector<int> index_in_part_;   // learned joint -> position in the part's joints
  std::vector<int> index_in_robot_;  // learned joint -> robot joint index
  std::vector<int> part_joints_;     // the part's joints, robot indices
  std::vector<double> lower_deg_, upper_deg_;
  std::vector<double> held_deg_;  // the part's attractor template
};

}  // namespace curious::experiments
