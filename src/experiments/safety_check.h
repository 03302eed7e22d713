// The reactive layer's safety check: fire random attractors, in and far beyond the joint
// ranges and through infeasible regions, at single parts and at several at once, and
// measure whether the robot ever left its ranges, broke an enforced rule, or touched
// anything. The measure is taken on the simulator's true state, not on the encoders.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>

#include "experiments/icub_rig.h"

namespace curious::experiments {

struct SafetyCheckOptions {
  int attractors = 100;
  std::uint64_t seed = 1;
  // Attractors are drawn uniformly from each joint's range widened by this fraction of
  // the range on either side.
  double beyond_range_fraction = 0.5;
  double joint_limit_tolerance_deg = 0.5;
  double constraint_tolerance_deg = 1.0;
};

// Prints nothing; returns the JSON object `curious check-safety` prints: attractors,
// settled, timeouts, joint_limit_violations, constraint_violations, max_penetration_mm,
// wall_seconds, and details of the worst cases.
nlohmann::json run_safety_check(Rig& rig, const SafetyCheckOptions& options);

}  // namespace curious::experiments
