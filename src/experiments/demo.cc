#include "experiments/demo.h"

#include <iomanip>
#include <string>
#include <vector>

namespace curious::experiments {
namespace {

struct DemoMove {
  const char* part;
  const char* what;
  std::vector<double> attractor_deg;  // the part's joints, in order
};

}  // namespace

int run_demo(Rig& rig, std::ostream& out) {
  reactive::ReactiveController& controller = *rig.controller;
  // Arm joints: shoulder pitch, roll, yaw, elbow, wrist prosup, pitch, yaw.
  const std::vector<DemoMove> moves = {
      {"right_arm", "raise forward", {-60, 30, 20, 50, 0, 0, 0}},
      {"right_arm", "abduct and bend", {-30, 90, 10, 90, 0, 0, 0}},
      {"right_arm",
       "reach across the chest (the cable rules deflect it)",
       {-70, 150, 75, 60, 0, 0, 0}},
      {"right_arm", "back down", {0, 20, 0, 20, 0, 0, 0}},
      {"left_arm", "raise forward", {-60, 30, 20, 50, 0, 0, 0}},
      {"left_arm", "abduct and bend", {-30, 90, 10, 90, 0, 0, 0}},
      {"left_arm", "back down", {0, 20, 0, 20, 0, 0, 0}},
      {"torso", "lean forward and turn", {30, 0, 25, 0, 0, 0, 0}},
      {"torso", "upright", {0, 0, 0, 0, 0, 0, 0}},
  };
  int timeouts = 0;
  out << std::fixed << std::setprecision(1);
  for (const DemoMove& move : moves) {
    const int part = controller.part_index(move.part);
    std::vector<double> attractor(
        move.attractor_deg.begin(),
        move.attractor_deg.begin() + static_cast<long>(controller.part_joints(part).size()));
    const auto outcome = controller.run_action(part, attractor);
    if (outcome.end == reactive::ActionEnd::kTimedOut) ++timeouts;
    out << move.part << ": " << move.what << " -> "
        << (outcome.end == reactive::ActionEnd::kSettled ? "settled" : "timed out") << " after "
        << outcome.duration_s << " s\n  attractor";
    for (double a : outcome.attractor_deg) out << ' ' << a;
    out << "\n  reached  ";
    for (double q : outcome.final_deg) out << ' ' << q;
    out << '\n';
    if (!outcome.constraints.empty()) {
      out << "  constraints pushing:";
      for (const auto& name : outcome.constraints) out << ' ' << name;
      out << '\n';
    }
    if (!outcome.joint_limits.empty()) {
      out << "  joint limits pushing:";
      for (const auto& name : outcome.joint_limits) out << ' ' << name;
      out << '\n';
    }
    if (!outcome.fields.empty()) {
      out << "  collision fields:";
      for (const auto& name : outcome.fields) out << ' ' << name;
      out << '\n';
    }
  }
  out << "robot time " << rig.robot->time_s() << " s, " << timeouts << " timeouts\n";
  return timeouts;
}

}  // namespace curious::experiments
