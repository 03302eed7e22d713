#include "exploration/part_agent.h"

#include <algorithm>
#include <stdexcept>

namespace curious::experiments {

PartAgent::PartAgent(std::string name, const reactive::ReactiveController& controller,
                     const std::string& part, const std::vector<std::string>& learned_joints)
    : name_(std::move(name)), joint_names_(learned_joints) {
  part_ = controller.part_index(part);
  const auto& part_joints = controller.part_joints(part_);
  part_joints_.assign(part_joints.begin(), part_joints.end());
  const auto& robot = controller.robot();
  const auto& specs = robot.joints();
  const auto q = controller.positions_deg();
  for (int joint : part_joints) held_deg_.push_back(q[joint]);
  for (const auto& joint_name : learned_joints) {
    const int robot_index = robot.joint_index(joint_name);
    const auto it = std::find(part_joints.begin(), part_joints.end(), robot_index);
    if (it == part_joints.end()) {
      throw std::invalid_argument("agent '" + name_ + "': joint '" + joint_name +
                                  "' is not a joint of part '" + part + "'");
    }
    index_in_part_.push_back(static_cast<int>(it - part_joints.begin()));
    index_in_robot_.push_back(robot_index);
    lower_deg_.push_back(specs[robot_index].lower_deg);
    upper_deg_.push_back(specs[robot_index].upper_deg);
  }
}

std::vector<double> PartAgent::normalised(std::span<const double> q_deg,
                                          const std::vector<int>& index) const {
  std::vector<double> point(joint_names_.size());
  for (size_t i = 0; i < point.size(); ++i) {
    const double x = (q_deg[index[i]] - lower_deg_[i]) / (upper_deg_[i] - lower_deg_[i]);
    point[i] = std::clamp(x, 0.0, 1.0);
  }
  return point;
}

void PartAgent::check_space(const agent::StateSpace& space) const {
  if (space.dims() != dims()) {
    throw std::invalid_argument("agent '" + name_ + "': " + std::to_string(dims()) +
                                " learned joints but a " + std::to_string(space.dims()) +
                                "-dimensional state space");
  }
}

std::vector<double> PartAgent::normalised_part(std::span<const double> part_q_deg) const {
  return normalised(part_q_deg, index_in_part_);
}

std::vector<double> PartAgent::learned_deg_of(std::span<const double> point) const {
  std::vector<double> q;
  for (size_t i = 0; i < joint_names_.size(); ++i) {
    q.push_back(lower_deg_[i] + point[i] * (upper_deg_[i] - lower_deg_[i]));
  }
  return q;
}

int PartAgent::state_of_part(const agent::StateSpace& space,
                             std::span<const double> part_q_deg) const {
  return space.nearest_state(normalised(part_q_deg, index_in_part_));
}

int PartAgent::state_of_robot(const agent::StateSpace& space,
                              std::span<const double> robot_q_deg) const {
  return space.nearest_state(normalised(robot_q_deg, index_in_robot_));
}

std::vector<double> PartAgent::learned_deg(std::span<const double> robot_q_deg) const {
  std::vector<double> q;
  for (int index : index_in_robot_) q.push_back(robot_q_deg[index]);
  return q;
}

std::vector<double> PartAgent::attractor_for(const agent::StateSpace& space, int state) const {
  return attractor_at(learned_deg_of(space.sample(state)));
}

std::vector<double> PartAgent::attractor_at(std::span<const double> learned_deg) const {
  std::vector<double> attractor = held_deg_;
  for (size_t i = 0; i < joint_names_.size(); ++i) attractor[index_in_part_[i]] = learned_deg[i];
  return attractor;
}

std::vector<double> PartAgent::held_configuration(const agent::StateSpace& space,
                                                  std::span<const double> robot_q_deg) const {
  std::vector<double> q(robot_q_deg.begin(), robot_q_deg.end());
  const std::vector<double> attractor = attractor_for(space, 0);
  for (size_t i = 0; i < part_joints_.size(); ++i) q[part_joints_[i]] = attractor[i];
  return q;
}

nlohmann::json PartAgent::metadata() const {
  nlohmann::json joints = nlohmann::json::array();
  for (size_t i = 0; i < joint_names_.size(); ++i) {
    joints.push_back(
        {{"name", joint_names_[i]}, {"lower_deg", lower_deg_[i]}, {"upper_deg", upper_deg_[i]}});
  }
  return {{"joints", joints}};
}

}  // namespace curious::experiments
