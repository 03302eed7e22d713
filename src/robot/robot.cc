#include "robot/robot.h"

namespace curious::robot {

int Robot::joint_index(std::string_view name) const {
  const auto& specs = joints();
  for (size_t i = 0; i < specs.size(); ++i) {
    if (specs[i].name == name) return static_cast<int>(i);
  }
  throw RobotError("unknown joint '" + std::string(name) + "'");
}

}  // namespace curious::robot
