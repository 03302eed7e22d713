#include "evaluation/safety_check.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

namespace curious::evaluation {

nlohmann::json to_json(const SafetyCheckResult& result) {
  const SafetyWorst& worst = result.worst;
  return {
      {"attractors", result.attractors},
      {"settled", result.settled},
      {"timeouts", result.timeouts},
      {"joint_limit_violations", result.joint_limit_violations},
      {"constraint_violations", result.constraint_violations},
      {"max_penetration_mm", result.max_penetration_mm},
      {"wall_seconds", result.wall_seconds},
      {"robot_seconds", result.robot_seconds},
      {"worst",
       {{"joint", worst.joint},
        {"joint_excess_deg", worst.joint_excess_deg},
        {"constraint", worst.constraint},
        {"constraint_excess_deg", worst.constraint_excess_deg},
        {"penetration_pair", worst.penetration_pair}}},
  };
}

SafetyCheckResult run_safety_check(experiments::Rig& rig, const SafetyCheckOptions& options) {
  if (options.attractors <= 0) throw std::invalid_argument("--attractors must be positive");
  reactive::ReactiveController& controller = *rig.controller;
  robot::SimRobot& robot = *rig.robot;
  const auto& specs = robot.joints();
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int parts = controller.part_count();

  int fired = 0, settled = 0, timeouts = 0;
  long joint_violations = 0, constraint_violations = 0;
  double worst_joint_excess_deg = 0.0, worst_constraint_excess_deg = 0.0, deepest_m = 0.0;
  std::string worst_joint, worst_constraint, deepest_pair;
  std::vector<double> q(specs.size());
  const auto wall_start = std::chrono::steady_clock::now();

  while (fired < options.attractors) {
    // A single part half of the time, else a random set of two or more.
    std::vector<int> chosen;
    if (unit(rng) < 0.5) {
      chosen.push_back(static_cast<int>(unit(rng) * parts) % parts);
    } else {
      for (int p = 0; p < parts; ++p) {
        if (unit(rng) < 0.6) chosen.push_back(p);
      }
      if (chosen.size() < 2) chosen = {0, parts - 1};
    }
    for (int part : chosen) {
      if (fired == options.attractors) break;
      std::vector<double> attractor;
      for (int joint : controller.part_joints(part)) {
        const double range = specs[joint].upper_deg - specs[joint].lower_deg;
        const double low = specs[joint].lower_deg - options.beyond_range_fraction * range;
        attractor.push_back(low + unit(rng) * range * (1.0 + 2.0 * options.beyond_range_fraction));
      }
      controller.start_action(part, attractor);
      ++fired;
    }
    bool any_running = true;
    while (any_running) {
      for (const auto& outcome : controller.tick()) {
        outcome.end == reactive::ActionEnd::kSettled ? ++settled : ++timeouts;
      }
      robot.true_positions(q);
      for (size_t j = 0; j < specs.size(); ++j) {
        const double excess = std::max(specs[j].lower_deg - q[j], q[j] - specs[j].upper_deg);
        if (excess > options.joint_limit_tolerance_deg) ++joint_violations;
        if (excess > worst_joint_excess_deg) {
          worst_joint_excess_deg = excess;
          worst_joint = specs[j].name;
        }
      }
      const auto margins = controller.constraint_margins(q);
      for (size_t r = 0; r < margins.size(); ++r) {
        const double excess = -margins[r];
        if (excess > options.constraint_tolerance_deg) ++constraint_violations;
        if (excess > worst_constraint_excess_deg) {
          worst_constraint_excess_deg = excess;
          worst_constraint = controller.constraint_names()[r];
        }
      }
      for (const auto& contact : robot.contacts()) {
        if (contact.depth_m > deepest_m) {
          deepest_m = contact.depth_m;
          deepest_pair = contact.body1 + "|" + contact.body2;
        }
      }
      any_running = false;
      for (int p = 0; p < parts; ++p) any_running = any_running || controller.action_running(p);
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return {fired,
          settled,
          timeouts,
          joint_violations,
          constraint_violations,
          deepest_m * 1000.0,
          wall_s,
          robot.time_s(),
          {worst_joint, worst_joint_excess_deg, worst_constraint, worst_constraint_excess_deg,
           deepest_pair}};
}

}  // namespace curious::evaluation
