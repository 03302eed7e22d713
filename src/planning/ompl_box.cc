#include "planning/ompl_box.h"

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace curious::planning {

const char* to_string(PathStatus status) {
  switch (status) {
    case PathStatus::kFound:
      return "found";
    case PathStatus::kInvalidStart:
      return "invalid start";
    case PathStatus::kInvalidGoal:
      return "invalid goal";
    case PathStatus::kNoPath:
      return "no path";
    case PathStatus::kTimeout:
      return "timeout";
  }
  return "unknown";
}

namespace detail {
namespace {

// The caller's check, counted. OMPL asks it about every sample and every point along an edge.
class CountingValidityChecker final : public ob::StateValidityChecker {
 public:
  CountingValidityChecker(const ob::SpaceInformationPtr& si, const ConfigurationValidity& validity,
                          int dims, std::atomic<std::uint64_t>& checks)
      : ob::StateValidityChecker(si), validity_(validity), dims_(dims), checks_(checks) {}

  bool isValid(const ob::State* state) const override {
    const double* q = state->as<ob::RealVectorStateSpace::StateType>()->values;
    checks_.fetch_add(1, std::memory_order_relaxed);
    return validity_.is_valid(std::span<const double>(q, static_cast<size_t>(dims_)));
  }

 private:
  const ConfigurationValidity& validity_;
  int dims_;
  std::atomic<std::uint64_t>& checks_;
};

void check_configuration(const char* who, const char* what, std::span<const double> q, int dims) {
  if (q.size() != static_cast<size_t>(dims)) {
    throw std::invalid_argument(std::string(who) + ": " + what + " has " +
                                std::to_string(q.size()) + " angles, expected " +
                                std::to_string(dims));
  }
  for (size_t i = 0; i < q.size(); ++i) {
    if (!std::isfinite(q[i])) {
      throw std::invalid_argument(std::string(who) + ": " + what + " angle " + std::to_string(i) +
                                  " is not finite");
    }
  }
}

}  // namespace

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double distance(const double* a, const double* b, int dims) {
  double sum = 0.0;
  for (int i = 0; i < dims; ++i) {
    const double d = a[i] - b[i];
    sum += d * d;
  }
  return std::sqrt(sum);
}

double path_length(const std::vector<std::vector<double>>& waypoints) {
  double length = 0.0;
  for (size_t i = 0; i + 1 < waypoints.size(); ++i) {
    length += distance(waypoints[i].data(), waypoints[i + 1].data(),
                       static_cast<int>(waypoints[i].size()));
  }
  return length;
}

void check_box(const char* who, const std::vector<JointInterval>& bounds, double resolution_deg) {
  if (bounds.empty())
    throw std::invalid_argument(std::string(who) + ": no dimensions (empty bounds)");
  double diagonal_squared = 0.0;
  for (size_t i = 0; i < bounds.size(); ++i) {
    const JointInterval& b = bounds[i];
    if (!std::isfinite(b.low_deg) || !std::isfinite(b.high_deg) || !(b.low_deg < b.high_deg)) {
      throw std::invalid_argument(std::string(who) + ": bounds of dimension " + std::to_string(i) +
                                  " must be finite with low < high");
    }
    diagonal_squared += (b.high_deg - b.low_deg) * (b.high_deg - b.low_deg);
  }
  if (!(resolution_deg > 0.0) || !std::isfinite(resolution_deg) ||
      !(resolution_deg < std::sqrt(diagonal_squared))) {
    throw std::invalid_argument(std::string(who) +
                                ": resolution_deg must be > 0 and below the box's diagonal");
  }
}

void check_query(const char* who, std::span<const double> start, std::span<const double> goal,
                 int dims, double time_limit_s) {
  check_configuration(who, "start", start, dims);
  check_configuration(who, "goal", goal, dims);
  if (!(time_limit_s > 0.0)) {
    throw std::invalid_argument(std::string(who) + ": time_limit_s must be > 0");
  }
}

void seed_ompl(std::uint32_t seed, bool quiet) {
  if (quiet) ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(seed);
  ompl::msg::setLogLevel(level);
}

OmplBox::OmplBox(std::vector<JointInterval> bounds, const ConfigurationValidity& validity,
                 double resolution_deg)
    : bounds_(std::move(bounds)), validity_(validity) {
  const int n = dims();
  space_ = std::make_shared<ob::RealVectorStateSpace>(n);
  ob::RealVectorBounds box(n);
  for (int i = 0; i < n; ++i) {
    box.setLow(i, bounds_[i].low_deg);
    box.setHigh(i, bounds_[i].high_deg);
  }
  space_->setBounds(box);

  si_ = std::make_shared<ob::SpaceInformation>(space_);
  si_->setStateValidityChecker(
      std::make_shared<CountingValidityChecker>(si_, validity_, n, checks_));
  si_->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(si_));
  // OMPL takes the step along an edge as a fraction of the space's maximum extent, which for
  // a box is its diagonal; edge lengths are measured the same (Euclidean) way, so this makes
  // the step resolution_deg.
  si_->setStateValidityCheckingResolution(resolution_deg / space_->getMaximumExtent());
  si_->setup();
}

bool OmplBox::in_box(std::span<const double> q) const {
  for (size_t i = 0; i < q.size(); ++i) {
    if (q[i] < bounds_[i].low_deg || q[i] > bounds_[i].high_deg) return false;
  }
  return true;
}

bool OmplBox::is_valid(std::span<const double> q) {
  if (!in_box(q)) return false;
  checks_.fetch_add(1, std::memory_order_relaxed);
  return validity_.is_valid(q);
}

ob::ScopedState<ob::RealVectorStateSpace> OmplBox::state(std::span<const double> q) const {
  ob::ScopedState<ob::RealVectorStateSpace> s(space_);
  for (int i = 0; i < dims(); ++i) s[i] = q[i];
  return s;
}

std::vector<std::vector<double>> OmplBox::waypoints(const og::PathGeometric& path) const {
  std::vector<std::vector<double>> out;
  out.reserve(path.getStateCount());
  for (std::size_t i = 0; i < path.getStateCount(); ++i) {
    const double* q =
        path.getState(static_cast<unsigned>(i))->as<ob::RealVectorStateSpace::StateType>()->values;
    out.emplace_back(q, q + dims());
  }
  return out;
}

}  // namespace detail
}  // namespace curious::planning
