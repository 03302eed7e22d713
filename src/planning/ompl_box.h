// Private to the planning library (it includes OMPL, which the public headers keep out):
// the one wiring of an OMPL planning problem over a box of joint angles that PRM
// (prm_planner.cc) and RRTConnect (rrt_connect_planner.cc) share, so that the two differ
// only in the OMPL planner they construct.
//
// Units: joint angles in degrees; distances Euclidean in degrees.
// Contract:
//   - check_box and check_query throw std::invalid_argument naming the planner (`who`) and
//     what is wrong.
//   - seed_ompl reseeds OMPL's process-wide seed generator. OMPL hands seeds to its random
//     generators in the order they are created, so everything created after the call, in
//     this thread, draws from `seed`, as long as no other thread creates OMPL objects
//     meanwhile. Reseeding after OMPL has handed out seeds makes OMPL log an error, which is
//     silenced here: the seeds handed out from then on still follow from `seed`, which is
//     all a planner needs.
//   - OmplBox holds the state space (the box), the space information with the counted
//     validity check and OMPL's discrete motion validator at resolution_deg, and converts
//     between OMPL's states and paths and degrees. Create it after seed_ompl.
#pragma once

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "planning/geometric_planner.h"

namespace curious::planning::detail {

namespace ob = ompl::base;
namespace og = ompl::geometric;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start);
// Euclidean distance of two configurations of `dims` angles.
double distance(const double* a, const double* b, int dims);
// The summed segment lengths of a path.
double path_length(const std::vector<std::vector<double>>& waypoints);

// Bounds finite with low < high in every dimension (at least one); resolution_deg in
// (0, the box's diagonal).
void check_box(const char* who, const std::vector<JointInterval>& bounds, double resolution_deg);
// Start and goal of `dims` finite angles each; time_limit_s > 0 (infinity allowed).
void check_query(const char* who, std::span<const double> start, std::span<const double> goal,
                 int dims, double time_limit_s);

// Lowers OMPL's console output to warnings and errors when `quiet`, then reseeds it.
// seed != 0 (OMPL refuses 0).
void seed_ompl(std::uint32_t seed, bool quiet);

class OmplBox {
 public:
  // `validity` must outlive the box. Arguments as check_box accepts them.
  OmplBox(std::vector<JointInterval> bounds, const ConfigurationValidity& validity,
          double resolution_deg);

  int dims() const { return static_cast<int>(bounds_.size()); }
  const ob::SpaceInformationPtr& si() const { return si_; }
  const std::shared_ptr<ob::RealVectorStateSpace>& space() const { return space_; }

  // Inside the box and accepted by the validity check; counted as OMPL's checks are.
  bool is_valid(std::span<const double> q);
  // Validity checks made so far, by OMPL or is_valid.
  std::uint64_t checks() const { return checks_.load(); }

  ob::ScopedState<ob::RealVectorStateSpace> state(std::span<const double> q) const;
  // A path's states in degrees, in order.
  std::vector<std::vector<double>> waypoints(const og::PathGeometric& path) const;

 private:
  bool in_box(std::span<const double> q) const;

  std::vector<JointInterval> bounds_;
  const ConfigurationValidity& validity_;
  std::atomic<std::uint64_t> checks_{0};
  std::shared_ptr<ob::RealVectorStateSpace> space_;
  ob::SpaceInformationPtr si_;
};

}  // namespace curious::planning::detail
