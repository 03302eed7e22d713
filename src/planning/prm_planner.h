// A probabilistic roadmap (OMPL 1.5's ompl::geometric::PRM) over an n-D box of joint angles,
// built once and then queried many times: the "plan first, act later" baseline the paper's
// section 2 compares its embodied planner with.
//
// Units and conventions:
//   - Configurations are joint angles in degrees, one per dimension of the box.
//   - Distances are Euclidean in degrees over all dimensions; path length likewise.
//   - Validity is the caller's ConfigurationValidity (geometric_planner.h) (collision geometry,
//   joint limits,
//     linear constraints, ...). A configuration outside the box is invalid without asking it.
//   - An edge is valid when every configuration checked along it is: OMPL's discrete motion
//     validator checks points spaced at most resolution_deg apart (Euclidean, degrees), so
//     an obstacle thinner than that can be stepped over.
//   - Malformed arguments (wrong sizes, non-finite numbers, empty or inverted bounds) throw
//     std::invalid_argument; an invalid start or goal is a result status, not an error.
//
// Cost accounting: every call of ConfigurationValidity::is_valid made on the planner's behalf
// is counted, during build() and per query, so the price of preemptively verifying a roadmap
// can be compared with the embodied planner's.
//
// Build and query, and what is reproducible:
//   - build() grows the roadmap in the calling thread with PRM::growRoadmap and
//     PRM::expandRoadmap. It never calls PRM::solve, which in OMPL 1.5 grows the roadmap in
//     the calling thread while a second thread looks for a solution about once a millisecond,
//     so how much it adds depends on thread timing (checked: 170 to 440 vertices per solve()
//     in an empty 2-D box, even though every query there connects at once). All validity
//     checks run in the thread that calls build() or plan().
//   - With a vertex budget (build_vertices > 0) the roadmap is a function of the seed, the
//     box, the validity check and the options: the same inputs give the same roadmap, in the
//     same or another process. build() reseeds OMPL's process-wide seed generator
//     (ompl::RNG::setSeed) immediately before it creates any OMPL object, and OMPL hands
//     seeds to its random generators in the order they are created, so this holds as long as
//     no other thread creates OMPL objects while build() runs.
//   - With a time budget (build_time_s) the roadmap's size depends on the machine's speed and
//     load, and so does everything after the first vertices: not reproducible.
//   - plan() never changes the roadmap. It connects the start and the goal to their nearest
//     roadmap vertices (as PRM connects a new milestone) and searches the roadmap (A*, edge
//     cost = length). It uses no randomness: the same query on the same roadmap gives the same
//     path. OMPL's own query (solve() after clearQuery()) is not used because it grows the
//     roadmap as above and leaves each query's start and goal in it.
//   - OMPL's console output is lowered to warnings and errors (ompl::msg::setLogLevel, also
//     process-wide) unless PrmOptions::quiet_ompl is false.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "planning/geometric_planner.h"

namespace curious::planning {

struct PrmOptions {
  // OMPL's seed generator refuses 0.
  std::uint32_t seed = 1;
  // The build budget: with build_vertices > 0 the roadmap grows until it has at least that
  // many vertices (reproducible); otherwise it grows for build_time_s seconds (not). With
  // both, build_time_s caps the vertex budget as a safeguard: build_cost().vertices below
  // build_vertices says the cap stopped it, and then the build is not reproducible. A vertex
  // budget without a cap never ends if valid configurations are too rare to find.
  int build_vertices = 0;
  double build_time_s = 0.0;
  // The largest distance between two configurations checked in a row along an edge.
  double resolution_deg = 1.0;
  // Roadmap vertices a new vertex, a start or a goal tries to connect to (OMPL's default).
  int max_neighbours = 10;
  bool quiet_ompl = true;
};

// What build() cost and made: the one record of it, which the evaluations report as it is.
struct PrmBuildCost {
  std::uint64_t validity_checks = 0;  // configurations checked
  double wall_time_s = 0.0;           // wall time of the build, s
  int vertices = 0;                   // roadmap vertices
  int edges = 0;                      // roadmap edges
  int components = 0;  // connected components of the roadmap, isolated vertices included
};

class PrmPlanner final : public GeometricPlanner {
 public:
  // `validity` must outlive the planner. Checks the arguments; builds nothing yet.
  PrmPlanner(std::vector<JointInterval> bounds_deg, const ConfigurationValidity& validity,
             PrmOptions options);
  ~PrmPlanner() override;
  PrmPlanner(const PrmPlanner&) = delete;
  PrmPlanner& operator=(const PrmPlanner&) = delete;

  // Constructs the roadmap and records its cost. Once only: a second call throws
  // std::logic_error (one roadmap serves all queries).
  void build();
  bool built() const;
  // The cost of build(); all zero before it.
  const PrmBuildCost& build_cost() const;

  // A path from start to goal through the roadmap. time_limit_s > 0 (infinity allowed) caps
  // this query's work. Throws std::logic_error before build().
  PathQueryResult plan(std::span<const double> start_deg, std::span<const double> goal_deg,
                       double time_limit_s) override;
  const char* name() const override { return "prm"; }
  // The status's name: "no path", "timeout", "invalid start", "invalid goal".
  std::string failure(const PathQueryResult& result) const override;

  int dims() const;
  // Vertices and edges of OMPL's roadmap now; equal to the build cost's, as queries add none.
  int roadmap_vertices() const;
  int roadmap_edges() const;
  // Validity checks since construction: build and all queries.
  std::uint64_t validity_checks() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace curious::planning
