#include "planning/rrt_connect_planner.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "common/seed_streams.h"
#include "planning/ompl_box.h"

namespace curious::planning {
namespace {

using detail::Clock;
using detail::OmplBox;
using detail::seconds_since;
namespace ob = ompl::base;
namespace og = ompl::geometric;

// Query i's seed for OMPL, never 0 (which OMPL refuses).
std::uint32_t query_seed(std::uint32_t seed, int query) {
  const std::uint64_t mixed =
      common::seed_stream(seed, "rrt-connect query", static_cast<std::uint64_t>(query));
  return static_cast<std::uint32_t>(mixed % 0xFFFFFFFFull) + 1;
}

}  // namespace

struct RrtConnectPlanner::Impl {
  RrtConnectOptions options;
  std::unique_ptr<OmplBox> box;
  int queries = 0;

  // RRTConnect's answer, shortened; empty when it found none before `out_of_time`.
  std::vector<std::vector<double>> solve(const ob::ScopedState<ob::RealVectorStateSpace>& start,
                                         const ob::ScopedState<ob::RealVectorStateSpace>& goal,
                                         const ob::PlannerTerminationCondition& out_of_time);
};

std::vector<std::vector<double>> RrtConnectPlanner::Impl::solve(
    const ob::ScopedState<ob::RealVectorStateSpace>& start,
    const ob::ScopedState<ob::RealVectorStateSpace>& goal,
    const ob::PlannerTerminationCondition& out_of_time) {
  auto problem = std::make_shared<ob::ProblemDefinition>(box->si());
  problem->setStartAndGoalStates(start, goal);
  auto rrt = std::make_shared<og::RRTConnect>(box->si());
  if (options.range_deg > 0.0) rrt->setRange(options.range_deg);
  rrt->setProblemDefinition(problem);
  rrt->setup();
  // An approximate solution (the trees' closest ends) is not a path to the goal.
  if (rrt->solve(out_of_time) != ob::PlannerStatus::EXACT_SOLUTION) return {};
  og::PathGeometric path(*problem->getSolutionPath()->as<og::PathGeometric>());
  if (options.simplify) {
    og::PathSimplifier simplifier(box->si());
    simplifier.reduceVertices(path);
    simplifier.shortcutPath(path);
  }
  return box->waypoints(path);
}

RrtConnectPlanner::RrtConnectPlanner(std::vector<JointInterval> bounds_deg,
                                     const ConfigurationValidity& validity,
                                     RrtConnectOptions options) {
  detail::check_box("RrtConnectPlanner", bounds_deg, options.resolution_deg);
  if (options.seed == 0) throw std::invalid_argument("RrtConnectPlanner: seed must not be 0");
  if (!(options.range_deg >= 0.0) || !std::isfinite(options.range_deg)) {
    throw std::invalid_argument("RrtConnectPlanner: range_deg must be finite and >= 0");
  }
  impl_ = std::make_unique<Impl>();
  impl_->options = options;
  detail::seed_ompl(options.seed, options.quiet_ompl);
  impl_->box = std::make_unique<OmplBox>(std::move(bounds_deg), validity, options.resolution_deg);
}

RrtConnectPlanner::~RrtConnectPlanner() = default;

int RrtConnectPlanner::dims() const { return impl_->box->dims(); }

int RrtConnectPlanner::queries() const { return impl_->queries; }

std::uint64_t RrtConnectPlanner::validity_checks() const { return impl_->box->checks(); }

std::string RrtConnectPlanner::failure(const PathQueryResult& result) const {
  if (result.status != PathStatus::kTimeout) return to_string(result.status);
  std::ostringstream text;
  text << "no path in " << result.time_limit_s << " s";
  return text.str();
}

PathQueryResult RrtConnectPlanner::plan(std::span<const double> start_deg,
                                        std::span<const double> goal_deg, double time_limit_s) {
  Impl& p = *impl_;
  OmplBox& box = *p.box;
  detail::check_query("RrtConnectPlanner::plan", start_deg, goal_deg, box.dims(), time_limit_s);
  const Clock::time_point started = Clock::now();
  const std::uint64_t checks_before = box.checks();
  const int query = p.queries++;
  PathQueryResult result;
  result.time_limit_s = time_limit_s;
  auto finish = [&](PathStatus status) {
    result.status = status;
    result.wall_time_s = seconds_since(started);
    result.validity_checks = box.checks() - checks_before;
    return result;
  };
  if (!box.is_valid(start_deg)) return finish(PathStatus::kInvalidStart);
  if (!box.is_valid(goal_deg)) return finish(PathStatus::kInvalidGoal);

  // Before any of this query's OMPL objects exists, so that all of them draw from it.
  detail::seed_ompl(query_seed(p.options.seed, query), p.options.quiet_ompl);
  const ob::PlannerTerminationCondition out_of_time(
      [&] { return seconds_since(started) > time_limit_s; });
  std::vector<std::vector<double>> waypoints =
      p.solve(box.state(start_deg), box.state(goal_deg), out_of_time);
  if (waypoints.size() < 2) return finish(PathStatus::kTimeout);
  // The ends are the query's own, not OMPL's copies of them.
  waypoints.front().assign(start_deg.begin(), start_deg.end());
  waypoints.back().assign(goal_deg.begin(), goal_deg.end());
  result.length_deg = detail::path_length(waypoints);
  result.waypoints_deg = std::move(waypoints);
  return finish(PathStatus::kFound);
}

}  // namespace curious::planning
