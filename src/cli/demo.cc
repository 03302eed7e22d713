#include "cli/demo.h"

#include <iomanip>
#include <optional>
#include <string>
#include <vector>

#include "common/duration_text.h"

namespace curious::experiments {
namespace {

// Without moves of its own, a robot shows each part at 30 % and 70 % of its joints' ranges,
// then back where it started.
std::vector<DemoMove> default_moves(const reactive::ReactiveController& controller) {
  std::vector<DemoMove> moves;
  const auto& joints = controller.robot().joints();
  for (int part = 0; part < controller.part_count(); ++part) {
    DemoMove low{controller.part_name(part), "to 30 % of its ranges", {}};
    DemoMove high{controller.part_name(part), "to 70 % of its ranges", {}};
    DemoMove back{controller.part_name(part), "back to the start", {}};
    for (int joint : controller.part_joints(part)) {
      const auto& spec = joints[static_cast<size_t>(joint)];
      low.attractor_deg.push_back(spec.lower_deg + 0.3 * (spec.upper_deg - spec.lower_deg));
      high.attractor_deg.push_back(spec.lower_deg + 0.7 * (spec.upper_deg - spec.lower_deg));
      back.attractor_deg.push_back(controller.positions_deg()[static_cast<size_t>(joint)]);
    }
    moves.insert(moves.end(), {low, high, back});
  }
  return moves;
}

}  // namespace

int run_demo(Rig& rig, std::ostream& out, const DemoWatcher& watch) {
  reactive::ReactiveController& controller = *rig.controller;
  const std::vector<DemoMove> moves =
      rig.world.robot.demo_moves.empty() ? default_moves(controller) : rig.world.robot.demo_moves;
  int timeouts = 0;
  out << std::fixed << std::setprecision(1);
  for (const DemoMove& move : moves) {
    const int part = controller.part_index(move.part);
    std::optional<reactive::ActionOutcome> ended;
    if (!watch) {
      ended = controller.run_action(part, move.attractor_deg);
    } else {
      // run_action's loop, with the watcher told after every tick.
      controller.start_action(part, move.attractor_deg);
      while (!ended) {
        for (reactive::ActionOutcome& outcome : controller.tick()) {
          if (outcome.part == part) ended = std::move(outcome);
        }
        if (!watch(controller, move)) {
          out << "interrupted during " << move.part << ": " << move.what << "\n";
          return timeouts;
        }
      }
    }
    const reactive::ActionOutcome& outcome = *ended;
    if (outcome.end == reactive::ActionEnd::kTimedOut) ++timeouts;
    out << move.part << ": " << move.what << " -> " << reactive::action_end_name(outcome.end)
        << " after " << common::duration_text(outcome.duration_s) << "\n  attractor";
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
  out << "robot time " << common::duration_text(rig.robot->time_s()) << ", " << timeouts
      << " timeouts\n";
  return timeouts;
}

}  // namespace curious::experiments
