// Test helpers of the geometric planners (prm_planner_test.cc, rrt_connect_planner_test.cc,
// geometric_planner_test.cc): box obstacles in a box of joint angles, the wall world they
// share, and a check that a found path is sound.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <span>
#include <thread>
#include <vector>

#include "planning/geometric_planner.h"

namespace curious::planning::testing {

struct Box {
  std::vector<double> low, high;

  bool contains(std::span<const double> q, double margin = 0.0) const {
    for (size_t i = 0; i < q.size(); ++i) {
      if (q[i] < low[i] - margin || q[i] > high[i] + margin) return false;
    }
    return true;
  }
};

// Valid = outside the obstacle grown by half the checking resolution. Points checked along an
// edge are at most one resolution apart, so every point of an edge lies within half a
// resolution of a checked one: an edge whose checked points are all valid cannot touch the
// obstacle itself. That lets a test assert "never through the obstacle" exactly.
class BoxObstacle final : public ConfigurationValidity {
 public:
  BoxObstacle(Box obstacle, double resolution_deg)
      : obstacle_(std::move(obstacle)), margin_(0.5 * resolution_deg + 1e-9) {}

  bool is_valid(std::span<const double> q) const override {
    calls_.fetch_add(1);
    if (std::this_thread::get_id() != owner_) other_thread_calls_.fetch_add(1);
    return accepts(q);
  }
  // The same answer, not counted: for the test's own sampling.
  bool accepts(std::span<const double> q) const { return !obstacle_.contains(q, margin_); }

  const Box& obstacle() const { return obstacle_; }
  std::uint64_t calls() const { return calls_.load(); }
  std::uint64_t other_thread_calls() const { return other_thread_calls_.load(); }

 private:
  Box obstacle_;
  double margin_;
  std::thread::id owner_ = std::this_thread::get_id();
  mutable std::atomic<std::uint64_t> calls_{0};
  mutable std::atomic<std::uint64_t> other_thread_calls_{0};
};

// A 2-D box of 100 x 100 degrees with a wall x in [40, 60], y in [0, 80]: the way from the
// left to the right goes over the wall's top. Checked at kResolution degrees.
struct WallWorld {
  static constexpr double kResolution = 1.0;
  std::vector<JointInterval> bounds{{0.0, 100.0}, {0.0, 100.0}};
  BoxObstacle validity{Box{{40.0, 0.0}, {60.0, 80.0}}, kResolution};
};

inline std::vector<double> lerp(const std::vector<double>& a, const std::vector<double>& b,
                                double t) {
  std::vector<double> q(a.size());
  for (size_t i = 0; i < a.size(); ++i) q[i] = a[i] + t * (b[i] - a[i]);
  return q;
}

inline double distance(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(sum);
}

// Checks a found path: ends where asked, every waypoint valid, every segment valid at the
// points the planner's resolution checks, and no point of any segment inside the obstacle.
inline void expect_sound_path(const PathQueryResult& result, const std::vector<double>& start,
                              const std::vector<double>& goal, const BoxObstacle& validity,
                              double resolution_deg) {
  ASSERT_TRUE(result.found()) << to_string(result.status);
  const auto& path = result.waypoints_deg;
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front(), start);
  EXPECT_EQ(path.back(), goal);
  double length = 0.0;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const double d = distance(path[i], path[i + 1]);
    length += d;
    const int checked = std::max(1, static_cast<int>(std::ceil(d / resolution_deg)));
    for (int j = 0; j <= checked; ++j) {
      ASSERT_TRUE(validity.is_valid(lerp(path[i], path[i + 1], double(j) / checked)))
          << "segment " << i << " point " << j << "/" << checked;
    }
    const int fine = std::max(1, static_cast<int>(std::ceil(d / (0.05 * resolution_deg))));
    for (int j = 0; j <= fine; ++j) {
      ASSERT_FALSE(validity.obstacle().contains(lerp(path[i], path[i + 1], double(j) / fine)))
          << "segment " << i << " enters the obstacle";
    }
  }
  EXPECT_NEAR(result.length_deg, length, 1e-6 * (1.0 + length));
}

}  // namespace curious::planning::testing
