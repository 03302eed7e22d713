// OMPL 1.5's RRTConnect (ompl::geometric::RRTConnect, MoveIt's default planner, the one a
// manipulation user picks first) over an n-D box of joint angles: every query grows two
// trees, one from the start and one from the goal, until they meet or the query's time runs
// out. Like the PRM (prm_planner.h) it knows the scene's true geometry through the caller's
// ConfigurationValidity: what the learner has to find out by acting, it is told. The two
// share their wiring (ompl_box.h: the box, the counted validity check, the motion check at
// resolution_deg) and differ only in the OMPL planner they construct.
//
// Units and conventions as in geometric_planner.h: degrees, Euclidean distances.
//   - An edge is valid when every configuration checked along it is (OMPL's discrete motion
//     validator, points at most resolution_deg apart).
//   - A found path is shortened by OMPL's PathSimplifier (reduceVertices, then shortcutPath,
//     each with its step counts from the path, not a clock), as MoveIt does, unless
//     `simplify` is false: RRTConnect's raw path zigzags through its trees' random samples.
//   - A query that finds no path in its time limit is kTimeout, which failure() words
//     "no path in T s". RRTConnect cannot prove that no path exists, so it never says
//     kNoPath for a sealed goal; it runs out of time.
//   - Malformed arguments (wrong sizes, non-finite numbers, empty or inverted bounds, seed 0,
//     a range < 0) throw std::invalid_argument; an invalid start or goal is a result status.
//
// Reproducible: query i (from 0) of a planner reseeds OMPL's process-wide seed generator
// (ompl::RNG::setSeed) from (seed, i) before it creates its RRTConnect, its samplers and its
// simplifier, so its answer depends on the seed, the query's index and arguments and the
// validity check, not on what earlier queries or other planners in the process drew, nor on
// the machine's speed, as long as it ends before its time limit (one that times out has
// drawn as many samples as the clock allowed). All validity checks run in the calling thread
// (RRTConnect's solve uses no other), which must be the only one creating OMPL objects
// meanwhile. OMPL's console output is lowered to warnings and errors unless quiet_ompl is
// false.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "planning/geometric_planner.h"

namespace curious::planning {

struct RrtConnectOptions {
  std::uint32_t seed = 1;  // OMPL's seed generator refuses 0
  // The largest distance between two configurations checked in a row along an edge.
  double resolution_deg = 1.0;
  // The longest edge a tree grows by in one step, degrees; 0: OMPL's own choice (a fifth
  // of the box's diagonal).
  double range_deg = 0.0;
  bool simplify = true;
  bool quiet_ompl = true;
};

class RrtConnectPlanner final : public GeometricPlanner {
 public:
  // `validity` must outlive the planner. Checks the arguments.
  RrtConnectPlanner(std::vector<JointInterval> bounds_deg, const ConfigurationValidity& validity,
                    RrtConnectOptions options);
  ~RrtConnectPlanner() override;
  RrtConnectPlanner(const RrtConnectPlanner&) = delete;
  RrtConnectPlanner& operator=(const RrtConnectPlanner&) = delete;

  PathQueryResult plan(std::span<const double> start_deg, std::span<const double> goal_deg,
                       double time_limit_s) override;
  const char* name() const override { return "rrt-connect"; }
  // "no path in T s" for a timeout (T the query's limit), else the status's name.
  std::string failure(const PathQueryResult& result) const override;

  int dims() const;
  int queries() const;  // queries asked so far
  // Validity checks since construction, all queries.
  std::uint64_t validity_checks() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace curious::planning
