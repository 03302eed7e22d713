#include "planning/prm_planner.h"

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

namespace curious::planning {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

using Clock = std::chrono::steady_clock;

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

void check_configuration(const char* what, std::span<const double> q, int dims) {
  if (q.size() != static_cast<size_t>(dims)) {
    throw std::invalid_argument(std::string("PrmPlanner::plan: ") + what + " has " +
                                std::to_string(q.size()) + " angles, expected " +
                                std::to_string(dims));
  }
  for (size_t i = 0; i < q.size(); ++i) {
    if (!std::isfinite(q[i])) {
      throw std::invalid_argument(std::string("PrmPlanner::plan: ") + what + " angle " +
                                  std::to_string(i) + " is not finite");
    }
  }
}

}  // namespace

const char* to_string(PrmStatus status) {
  switch (status) {
    case PrmStatus::kFound:
      return "found";
    case PrmStatus::kInvalidStart:
      return "invalid start";
    case PrmStatus::kInvalidGoal:
      return "invalid goal";
    case PrmStatus::kNoPath:
      return "no path";
    case PrmStatus::kTimeout:
      return "timeout";
  }
  return "unknown";
}

struct PrmPlanner::Impl {
  Impl(std::vector<JointInterval> bounds, const ConfigurationValidity& validity, PrmOptions options)
      : bounds_deg(std::move(bounds)), validity(validity), options(options) {}

  bool in_box(std::span<const double> q) const {
    for (size_t i = 0; i < q.size(); ++i) {
      if (q[i] < bounds_deg[i].low_deg || q[i] > bounds_deg[i].high_deg) return false;
    }
    return true;
  }

  // What OMPL's checker would say, counted the same way.
  bool is_valid(std::span<const double> q) {
    if (!in_box(q)) return false;
    checks.fetch_add(1, std::memory_order_relaxed);
    return validity.is_valid(q);
  }

  void create_ompl_objects();
  void grow(Clock::time_point build_start);
  void take_snapshot();

  std::vector<JointInterval> bounds_deg;
  const ConfigurationValidity& validity;
  PrmOptions options;
  int dims = 0;
  std::atomic<std::uint64_t> checks{0};

  std::shared_ptr<ob::RealVectorStateSpace> space;
  ob::SpaceInformationPtr si;
  ob::ProblemDefinitionPtr problem;
  std::shared_ptr<og::PRM> prm;
  bool built = false;
  PrmBuildCost cost;

  // The roadmap as queries read it, copied once from OMPL's graph after build(). Vertex v's
  // angles are vertex_deg[v*dims ..]; its edges edge_target/edge_length[edge_begin[v] ..
  // edge_begin[v+1]), each undirected edge listed from both ends.
  std::vector<double> vertex_deg;
  std::vector<const ob::State*> vertex_state;  // owned by prm
  std::vector<int> edge_begin;
  std::vector<int> edge_target;
  std::vector<double> edge_length;
};

void PrmPlanner::Impl::create_ompl_objects() {
  if (options.quiet_ompl) ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  // Reseeding after OMPL has handed out seeds (an earlier planner in this process) logs an
  // error, but the seeds handed out from here on still follow from `seed`, which is all this
  // planner needs: every random generator it uses is created below or during growth.
  const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(options.seed);
  ompl::msg::setLogLevel(level);

  space = std::make_shared<ob::RealVectorStateSpace>(dims);
  ob::RealVectorBounds bounds(dims);
  for (int i = 0; i < dims; ++i) {
    bounds.setLow(i, bounds_deg[i].low_deg);
    bounds.setHigh(i, bounds_deg[i].high_deg);
  }
  space->setBounds(bounds);

  si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(
      std::make_shared<CountingValidityChecker>(si, validity, dims, checks));
  si->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(si));
  // OMPL takes the step along an edge as a fraction of the space's maximum extent, which for
  // a box is its diagonal; edge lengths are measured the same (Euclidean) way, so this makes
  // the step resolution_deg.
  si->setStateValidityCheckingResolution(options.resolution_deg / space->getMaximumExtent());
  si->setup();

  // PRM's setup picks its cost (path length) from a problem definition; it needs no start or
  // goal for building.
  problem = std::make_shared<ob::ProblemDefinition>(si);
  prm = std::make_shared<og::PRM>(si);
  prm->setProblemDefinition(problem);
  prm->setMaxNearestNeighbors(static_cast<unsigned>(options.max_neighbours));
  prm->setup();
}

void PrmPlanner::Impl::grow(Clock::time_point build_start) {
  const double time_cap =
      options.build_time_s > 0.0 ? options.build_time_s : std::numeric_limits<double>::infinity();
  auto out_of_time = [&] { return seconds_since(build_start) >= time_cap; };

  if (options.build_vertices <= 0) {
    // OMPL's own schedule: growing and expanding alternate in 0.4 s and 0.2 s slices.
    prm->constructRoadmap(ob::PlannerTerminationCondition(out_of_time));
    return;
  }

  // A vertex budget stops at a count, not a clock, so the build does not depend on speed.
  // OMPL keeps a 2:1 ratio of growing to expanding by time; here the same ratio by vertices,
  // growing first so that expansion has connection statistics to aim at.
  auto vertices_reach = [&](unsigned long target) {
    return ob::PlannerTerminationCondition(
        [this, target, &out_of_time] { return prm->milestoneCount() >= target || out_of_time(); });
  };
  const auto target = static_cast<unsigned long>(options.build_vertices);
  prm->growRoadmap(vertices_reach((2 * target + 2) / 3));

  // Expansion samples vertices by their share of failed connections; with none failed (or a
  // single vertex) there is nothing for it to aim at, and its weights would be 0 or 0/0.
  const og::PRM::Graph& graph = prm->getRoadmap();
  const auto attempts = boost::get(og::PRM::vertex_total_connection_attempts_t(), graph);
  const auto successes = boost::get(og::PRM::vertex_successful_connection_attempts_t(), graph);
  bool any_failed = false;
  bool any_unattempted = false;
  for (const og::PRM::Vertex v : boost::make_iterator_range(boost::vertices(graph))) {
    any_failed = any_failed || attempts[v] > successes[v];
    any_unattempted = any_unattempted || attempts[v] == 0;
  }
  if (any_failed && !any_unattempted) prm->expandRoadmap(vertices_reach(target));
  prm->growRoadmap(vertices_reach(target));
}

void PrmPlanner::Impl::take_snapshot() {
  const og::PRM::Graph& graph = prm->getRoadmap();
  const auto states = boost::get(og::PRM::vertex_state_t(), graph);
  const int vertices = static_cast<int>(boost::num_vertices(graph));
  vertex_deg.resize(static_cast<size_t>(vertices) * dims);
  vertex_state.resize(vertices);
  for (int v = 0; v < vertices; ++v) {
    vertex_state[v] = states[v];
    const double* q = states[v]->as<ob::RealVectorStateSpace::StateType>()->values;
    std::copy(q, q + dims, vertex_deg.begin() + static_cast<ptrdiff_t>(v) * dims);
  }

  std::vector<std::pair<int, int>> ends;
  ends.reserve(boost::num_edges(graph));
  for (const og::PRM::Edge e : boost::make_iterator_range(boost::edges(graph))) {
    ends.emplace_back(static_cast<int>(boost::source(e, graph)),
                      static_cast<int>(boost::target(e, graph)));
  }
  edge_begin.assign(vertices + 1, 0);
  for (const auto& [a, b] : ends) {
    ++edge_begin[a + 1];
    ++edge_begin[b + 1];
  }
  for (int v = 0; v < vertices; ++v) edge_begin[v + 1] += edge_begin[v];
  edge_target.resize(edge_begin[vertices]);
  edge_length.resize(edge_begin[vertices]);
  std::vector<int> fill(edge_begin.begin(), edge_begin.end() - 1);
  for (const auto& [a, b] : ends) {
    // The length from the coordinates, the cost PRM's default objective (path length) gives.
    const double length = distance(&vertex_deg[static_cast<size_t>(a) * dims],
                                   &vertex_deg[static_cast<size_t>(b) * dims], dims);
    edge_target[fill[a]] = b;
    edge_length[fill[a]++] = length;
    edge_target[fill[b]] = a;
    edge_length[fill[b]++] = length;
  }

  // Components by union-find over the edges; PRM keeps its own, but not publicly.
  std::vector<int> parent(vertices);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  int components = vertices;
  for (const auto& [a, b] : ends) {
    const int ra = root(a);
    const int rb = root(b);
    if (ra != rb) {
      parent[ra] = rb;
      --components;
    }
  }
  cost.vertices = vertices;
  cost.edges = static_cast<int>(ends.size());
  cost.components = components;
}

PrmPlanner::PrmPlanner(std::vector<JointInterval> bounds_deg, const ConfigurationValidity& validity,
                       PrmOptions options) {
  if (bounds_deg.empty()) throw std::invalid_argument("PrmPlanner: no dimensions (empty bounds)");
  double diagonal_squared = 0.0;
  for (size_t i = 0; i < bounds_deg.size(); ++i) {
    const JointInterval& b = bounds_deg[i];
    if (!std::isfinite(b.low_deg) || !std::isfinite(b.high_deg) || !(b.low_deg < b.high_deg)) {
      throw std::invalid_argument("PrmPlanner: bounds of dimension " + std::to_string(i) +
                                  " must be finite with low < high");
    }
    diagonal_squared += (b.high_deg - b.low_deg) * (b.high_deg - b.low_deg);
  }
  if (!(options.resolution_deg > 0.0) || !std::isfinite(options.resolution_deg) ||
      !(options.resolution_deg < std::sqrt(diagonal_squared))) {
    throw std::invalid_argument(
        "PrmPlanner: resolution_deg must be > 0 and below the box's diagonal");
  }
  if (options.build_vertices < 0) {
    throw std::invalid_argument("PrmPlanner: build_vertices must be >= 0");
  }
  if (!(options.build_time_s >= 0.0) || !std::isfinite(options.build_time_s)) {
    throw std::invalid_argument("PrmPlanner: build_time_s must be finite and >= 0");
  }
  if (options.build_vertices == 0 && options.build_time_s == 0.0) {
    throw std::invalid_argument("PrmPlanner: no build budget; set build_vertices or build_time_s");
  }
  if (options.max_neighbours < 1) {
    throw std::invalid_argument("PrmPlanner: max_neighbours must be >= 1");
  }
  if (options.seed == 0) throw std::invalid_argument("PrmPlanner: seed must not be 0");
  const int dims = static_cast<int>(bounds_deg.size());
  impl_ = std::make_unique<Impl>(std::move(bounds_deg), validity, options);
  impl_->dims = dims;
}

PrmPlanner::~PrmPlanner() = default;

void PrmPlanner::build() {
  Impl& p = *impl_;
  if (p.built) throw std::logic_error("PrmPlanner::build: the roadmap is already built");
  p.create_ompl_objects();
  const std::uint64_t checks_before = p.checks.load();
  const Clock::time_point start = Clock::now();
  p.grow(start);
  p.cost.wall_time_s = seconds_since(start);
  p.cost.validity_checks = p.checks.load() - checks_before;
  p.take_snapshot();
  p.built = true;
}

bool PrmPlanner::built() const { return impl_->built; }

const PrmBuildCost& PrmPlanner::build_cost() const { return impl_->cost; }

int PrmPlanner::dims() const { return impl_->dims; }

int PrmPlanner::roadmap_vertices() const {
  return impl_->prm ? static_cast<int>(impl_->prm->milestoneCount()) : 0;
}

int PrmPlanner::roadmap_edges() const {
  return impl_->prm ? static_cast<int>(impl_->prm->edgeCount()) : 0;
}

std::uint64_t PrmPlanner::validity_checks() const { return impl_->checks.load(); }

PrmQueryResult PrmPlanner::plan(std::span<const double> start_deg, std::span<const double> goal_deg,
                                double time_limit_s) {
  Impl& p = *impl_;
  const int dims = p.dims;
  check_configuration("start", start_deg, dims);
  check_configuration("goal", goal_deg, dims);
  if (!(time_limit_s > 0.0)) {
    throw std::invalid_argument("PrmPlanner::plan: time_limit_s must be > 0");
  }
  if (!p.built) throw std::logic_error("PrmPlanner::plan: no roadmap; call build() first");

  const Clock::time_point started = Clock::now();
  const std::uint64_t checks_before = p.checks.load();
  PrmQueryResult result;
  auto finish = [&](PrmStatus status) {
    result.status = status;
    if (status != PrmStatus::kFound) {
      result.waypoints_deg.clear();
      result.length_deg = 0.0;
    }
    result.wall_time_s = seconds_since(started);
    result.validity_checks = p.checks.load() - checks_before;
    return result;
  };
  auto out_of_time = [&] { return seconds_since(started) > time_limit_s; };

  if (!p.is_valid(start_deg)) return finish(PrmStatus::kInvalidStart);
  if (!p.is_valid(goal_deg)) return finish(PrmStatus::kInvalidGoal);

  ob::ScopedState<ob::RealVectorStateSpace> start_state(p.space);
  ob::ScopedState<ob::RealVectorStateSpace> goal_state(p.space);
  for (int i = 0; i < dims; ++i) {
    start_state[i] = start_deg[i];
    goal_state[i] = goal_deg[i];
  }

  const int vertices = static_cast<int>(p.vertex_state.size());
  const double* coordinates = p.vertex_deg.data();
  auto vertex = [&](int v) { return coordinates + static_cast<size_t>(v) * dims; };

  // The k nearest roadmap vertices of q, nearest first (ties: lower index), with distances.
  // A linear scan: cheap next to the motion checks that follow, and exact.
  const int k = std::min(p.options.max_neighbours, vertices);
  auto nearest = [&](const double* q) {
    std::vector<std::pair<double, int>> all(vertices);
    for (int v = 0; v < vertices; ++v) all[v] = {distance(q, vertex(v), dims), v};
    std::partial_sort(all.begin(), all.begin() + k, all.end());
    all.resize(k);
    return all;
  };
  const std::vector<std::pair<double, int>> start_near = nearest(start_deg.data());
  const std::vector<std::pair<double, int>> goal_near = nearest(goal_deg.data());

  const double direct_length = distance(start_deg.data(), goal_deg.data(), dims);
  auto set_path = [&](const std::vector<int>& through, double length) {
    result.waypoints_deg.clear();
    result.waypoints_deg.emplace_back(start_deg.begin(), start_deg.end());
    for (const int v : through) result.waypoints_deg.emplace_back(vertex(v), vertex(v) + dims);
    result.waypoints_deg.emplace_back(goal_deg.begin(), goal_deg.end());
    result.length_deg = length;
  };

  // PRM would try the goal as one of the start's neighbours once both are milestones: do the
  // same when the goal is at least as close as the start's k-th nearest vertex. A straight
  // edge is the shortest path there is, so if it is valid it is the answer.
  if (k < p.options.max_neighbours || direct_length <= start_near.back().first) {
    if (out_of_time()) return finish(PrmStatus::kTimeout);
    if (p.si->checkMotion(start_state.get(), goal_state.get())) {
      set_path({}, direct_length);
      return finish(PrmStatus::kFound);
    }
  }

  // Connect start and goal to their neighbours as PRM connects a new milestone. OMPL's
  // validator checks the second state's validity, then the points in between.
  constexpr double kNone = std::numeric_limits<double>::infinity();
  std::vector<std::pair<int, double>> start_links;  // (vertex, edge length)
  for (const auto& [length, v] : start_near) {
    if (out_of_time()) return finish(PrmStatus::kTimeout);
    if (p.si->checkMotion(p.vertex_state[v], start_state.get()))
      start_links.emplace_back(v, length);
  }
  if (start_links.empty()) return finish(PrmStatus::kNoPath);
  std::vector<double> goal_link_length(vertices, kNone);
  bool any_goal_link = false;
  for (const auto& [length, v] : goal_near) {
    if (out_of_time()) return finish(PrmStatus::kTimeout);
    if (p.si->checkMotion(p.vertex_state[v], goal_state.get())) {
      goal_link_length[v] = length;
      any_goal_link = true;
    }
  }
  if (!any_goal_link) return finish(PrmStatus::kNoPath);

  // A* from the start's links to the goal's. The straight-line distance to the goal never
  // overestimates (edge costs are straight-line lengths), so the first time the best way to
  // the goal is no longer than every open estimate, it is the shortest.
  constexpr int kFromStart = -2;
  std::vector<double> cost_to(vertices, kNone);
  std::vector<int> came_from(vertices, -1);
  // (cost so far + estimate to go, cost so far, vertex)
  using Entry = std::tuple<double, double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  auto estimate = [&](int v) { return distance(vertex(v), goal_deg.data(), dims); };
  for (const auto& [v, length] : start_links) {
    if (length < cost_to[v]) {
      cost_to[v] = length;
      came_from[v] = kFromStart;
      open.emplace(length + estimate(v), length, v);
    }
  }
  double best_length = kNone;
  int last_vertex = -1;
  for (int popped = 0; !open.empty(); ++popped) {
    const auto [bound, cost_so_far, v] = open.top();
    if (bound >= best_length) break;
    open.pop();
    if (cost_so_far > cost_to[v]) continue;  // v was reached more cheaply since
    if ((popped & 255) == 255 && out_of_time()) return finish(PrmStatus::kTimeout);
    if (goal_link_length[v] < kNone && cost_to[v] + goal_link_length[v] < best_length) {
      best_length = cost_to[v] + goal_link_length[v];
      last_vertex = v;
    }
    for (int e = p.edge_begin[v]; e < p.edge_begin[v + 1]; ++e) {
      const int w = p.edge_target[e];
      const double through_v = cost_to[v] + p.edge_length[e];
      if (through_v < cost_to[w]) {
        cost_to[w] = through_v;
        came_from[w] = v;
        open.emplace(through_v + estimate(w), through_v, w);
      }
    }
  }
  if (last_vertex < 0) return finish(PrmStatus::kNoPath);

  std::vector<int> through;
  for (int v = last_vertex; v != kFromStart; v = came_from[v]) through.push_back(v);
  std::reverse(through.begin(), through.end());
  set_path(through, best_length);
  return finish(PrmStatus::kFound);
}

}  // namespace curious::planning
