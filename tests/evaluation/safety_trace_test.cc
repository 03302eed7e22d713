// The safety check's trace on the iCub: beside the velocity the reactive layer commands, it
// records the joint's true velocity and its motor's effort, which is how a motor's lag or
// saturation is told apart from the controller's own oscillation (docs/design-notes.md,
// "Contact").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "common/shipped.h"
#include "evaluation/safety_check.h"

namespace curious::evaluation {
namespace {

ActionTrace first_action_trace() {
  experiments::Rig rig = testing_support::shipped_rig("single-arm");
  SafetyCheckOptions options;
  options.attractors = 1;
  options.seed = 3;
  options.trace = TraceSelection::kAction;
  options.trace_action = 1;
  return run_safety_check(rig, options).trace;
}

double correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const auto n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (size_t i = 0; i < x.size(); ++i) mx += x[i] / n, my += y[i] / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

TEST(SafetyTrace, MeasuredVelocityFollowsTheCommandOfTheSameJoint) {
  const ActionTrace trace = first_action_trace();
  ASSERT_GT(trace.rows.size(), 10u);
  const size_t joints = trace.joints.size();
  for (const ActionTraceRow& row : trace.rows) {
    ASSERT_EQ(row.v_measured_deg_s.size(), joints);
    ASSERT_EQ(row.effort.size(), joints);
    for (size_t j = 0; j < joints; ++j) {
      EXPECT_TRUE(std::isfinite(row.v_measured_deg_s[j]));
      EXPECT_TRUE(std::isfinite(row.effort[j]));
    }
  }
  // The joint that moved most: its servo tracks the command closely, so a column of another
  // joint, of zeros or in radians would not correlate or would be 57 times too small.
  size_t moved = 0;
  double widest = -1.0;
  for (size_t j = 0; j < joints; ++j) {
    double peak = 0.0;
    for (const auto& row : trace.rows) peak = std::max(peak, std::abs(row.v_deg_s[j]));
    if (peak > widest) widest = peak, moved = j;
  }
  ASSERT_GT(widest, 5.0) << "the action did not move";
  std::vector<double> commanded, measured;
  for (const auto& row : trace.rows) {
    commanded.push_back(row.v_deg_s[moved]);
    measured.push_back(row.v_measured_deg_s[moved]);
  }
  EXPECT_GT(correlation(commanded, measured), 0.9) << trace.joints[moved];
  double measured_peak = 0.0;
  for (double v : measured) measured_peak = std::max(measured_peak, std::abs(v));
  EXPECT_GT(measured_peak, 0.5 * widest);
  EXPECT_LT(measured_peak, 2.0 * widest);
}

TEST(SafetyTrace, EffortIsTheMotorsShareOfItsLimit) {
  const ActionTrace trace = first_action_trace();
  // The arm is held against gravity, so some motor works on every tick; the iCub's gains
  // keep each one inside its torque limit on a free move.
  double largest = 0.0;
  for (const auto& row : trace.rows) {
    double tick_largest = 0.0;
    for (double effort : row.effort) tick_largest = std::max(tick_largest, std::abs(effort));
    EXPECT_GT(tick_largest, 0.0);
    largest = std::max(largest, tick_largest);
  }
  EXPECT_LE(largest, 1.0);
}

TEST(SafetyTrace, CsvHasTheMeasuredVelocityAndEffortOfEveryJoint) {
  const ActionTrace trace = first_action_trace();
  const std::string csv = to_csv(trace);
  std::istringstream lines(csv);
  std::string header, first;
  std::getline(lines, header);
  std::getline(lines, first);
  for (const auto& joint : trace.joints) {
    EXPECT_NE(header.find("," + joint + ".v_measured_deg_s,"), std::string::npos) << joint;
    EXPECT_NE(header.find("," + joint + ".effort"), std::string::npos) << joint;
  }
  // The pairs column is empty or space-separated, so commas count the columns.
  EXPECT_EQ(std::count(header.begin(), header.end(), ','),
            std::count(first.begin(), first.end(), ','));
  EXPECT_EQ(std::count(header.begin(), header.end(), ','),
            static_cast<long>(3 + 10 * trace.joints.size()));
}

}  // namespace
}  // namespace curious::evaluation
