// What the geometric planners (OMPL's PRM, prm_planner.h, and RRTConnect,
// rrt_connect_planner.h) share: the validity check they call, the box of joint angles they
// plan in, and the answer to one query. Both know the scene's true geometry through the
// caller's ConfigurationValidity: what the learning agent has to find out by acting, they are
// told. A caller that runs paths (evaluation/plan_trials.cc) holds either as a
// GeometricPlanner and sees them differ only in what they are called and how they fail.
//
// Units: configurations are joint angles in degrees, one per dimension of the box;
// distances and path lengths are Euclidean in degrees over all dimensions.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace curious::planning {

// The validity check the planners call; the iCub's is implemented with its collision
// geometry, joint limits and linear constraints. Must be callable from the thread that calls
// build() and plan(); the planners never call it from another thread.
class ConfigurationValidity {
 public:
  virtual ~ConfigurationValidity() = default;
  // q_deg: one angle per dimension of the planner's box, inside the box.
  virtual bool is_valid(std::span<const double> q_deg) const = 0;
};

struct JointInterval {
  double low_deg = 0.0;
  double high_deg = 0.0;
};

enum class PathStatus {
  kFound,
  kInvalidStart,  // outside the box or rejected by the validity check
  kInvalidGoal,   // likewise
  kNoPath,        // the planner proved none (PRM: start and goal in different components)
  kTimeout,       // the query's time limit ran out first
};

// "found", "invalid start", "invalid goal", "no path", "timeout".
const char* to_string(PathStatus status);

struct PathQueryResult {
  PathStatus status = PathStatus::kNoPath;
  // The start, the configurations passed through, the goal; empty unless kFound.
  std::vector<std::vector<double>> waypoints_deg;
  double length_deg = 0.0;
  double wall_time_s = 0.0;
  std::uint64_t validity_checks = 0;  // made by this query
  double time_limit_s = 0.0;          // the limit the query was given

  bool found() const { return status == PathStatus::kFound; }
};

// A planner of paths between configurations of one box, queried many times.
class GeometricPlanner {
 public:
  virtual ~GeometricPlanner() = default;
  // A path from start to goal. time_limit_s > 0 (infinity allowed) caps this query's work.
  // Malformed arguments (wrong sizes, non-finite angles, a limit <= 0) throw
  // std::invalid_argument; an invalid start or goal is a result status, not an error.
  virtual PathQueryResult plan(std::span<const double> start_deg, std::span<const double> goal_deg,
                               double time_limit_s) = 0;
  // Its name where results name planners: "prm", "rrt-connect".
  virtual const char* name() const = 0;
  // Why a query that did not find a path failed, in this planner's terms (what a trial
  // records after "<name>: ").
  virtual std::string failure(const PathQueryResult& result) const = 0;
};

}  // namespace curious::planning
