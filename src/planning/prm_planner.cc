#include "planning/prm_planner.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/geometric/planners/prm/PRM.h>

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

#include "planning/ompl_box.h"

namespace curious::planning {
namespace {

using detail::Clock;
using detail::distance;
using detail::OmplBox;
using detail::seconds_since;
namespace ob = ompl::base;
namespace og = ompl::geometric;

}  // namespace

struct PrmPlanner::Impl {
  Impl(std::vector<JointInterval> bounds, const ConfigurationValidity& validity, PrmOptions options)
      : bounds_deg(std::move(bounds)), validity(validity), options(options) {}

  void create_ompl_objects();
  void grow(Clock::time_point build_start);
  void take_snapshot();

  std::vector<JointInterval> bounds_deg;
  const ConfigurationValidity& validity;
  PrmOptions options;
  int dims = 0;

  std::unique_ptr<OmplBox> box;  // from build() on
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
  // Every random generator this planner uses is created below or during growth.
  detail::seed_ompl(options.seed, options.quiet_ompl);
  box = std::make_unique<OmplBox>(bounds_deg, validity, options.resolution_deg);

  // PRM's setup picks its cost (path length) from a problem definition; it needs no start or
  // goal for building.
  problem = std::make_shared<ob::ProblemDefinition>(box->si());
  prm = std::make_shared<og::PRM>(box->si());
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
  detail::check_box("PrmPlanner", bounds_deg, options.resolution_deg);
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
  const std::uint64_t checks_before = p.box->checks();
  const Clock::time_point start = Clock::now();
  p.grow(start);
  p.cost.wall_time_s = seconds_since(start);
  p.cost.validity_checks = p.box->checks() - checks_before;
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

std::uint64_t PrmPlanner::validity_checks() const { return impl_->box ? impl_->box->checks() : 0; }

std::string PrmPlanner::failure(const PathQueryResult& result) const {
  return to_string(result.status);
}

PathQueryResult PrmPlanner::plan(std::span<const double> start_deg,
                                 std::span<const double> goal_deg, double time_limit_s) {
  Impl& p = *impl_;
  const int dims = p.dims;
  detail::check_query("PrmPlanner::plan", start_deg, goal_deg, dims, time_limit_s);
  if (!p.built) throw std::logic_error("PrmPlanner::plan: no roadmap; call build() first");

  const Clock::time_point started = Clock::now();
  OmplBox& box = *p.box;
  const std::uint64_t checks_before = box.checks();
  PathQueryResult result;
  result.time_limit_s = time_limit_s;
  auto finish = [&](PathStatus status) {
    result.status = status;
    if (status != PathStatus::kFound) {
      result.waypoints_deg.clear();
      result.length_deg = 0.0;
    }
    result.wall_time_s = seconds_since(started);
    result.validity_checks = box.checks() - checks_before;
    return result;
  };
  auto out_of_time = [&] { return seconds_since(started) > time_limit_s; };

  if (!box.is_valid(start_deg)) return finish(PathStatus::kInvalidStart);
  if (!box.is_valid(goal_deg)) return finish(PathStatus::kInvalidGoal);

  const ob::ScopedState<ob::RealVectorStateSpace> start_state = box.state(start_deg);
  const ob::ScopedState<ob::RealVectorStateSpace> goal_state = box.state(goal_deg);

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
    if (out_of_time()) return finish(PathStatus::kTimeout);
    if (box.si()->checkMotion(start_state.get(), goal_state.get())) {
      set_path({}, direct_length);
      return finish(PathStatus::kFound);
    }
  }

  // Connect start and goal to their neighbours as PRM connects a new milestone. OMPL's
  // validator checks the second state's validity, then the points in between.
  constexpr double kNone = std::numeric_limits<double>::infinity();
  std::vector<std::pair<int, double>> start_links;  // (vertex, edge length)
  for (const auto& [length, v] : start_near) {
    if (out_of_time()) return finish(PathStatus::kTimeout);
    if (box.si()->checkMotion(p.vertex_state[v], start_state.get()))
      start_links.emplace_back(v, length);
  }
  if (start_links.empty()) return finish(PathStatus::kNoPath);
  std::vector<double> goal_link_length(vertices, kNone);
  bool any_goal_link = false;
  for (const auto& [length, v] : goal_near) {
    if (out_of_time()) return finish(PathStatus::kTimeout);
    if (box.si()->checkMotion(p.vertex_state[v], goal_state.get())) {
      goal_link_length[v] = length;
      any_goal_link = true;
    }
  }
  if (!any_goal_link) return finish(PathStatus::kNoPath);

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
    if ((popped & 255) == 255 && out_of_time()) return finish(PathStatus::kTimeout);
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
  if (last_vertex < 0) return finish(PathStatus::kNoPath);

  std::vector<int> through;
  for (int v = last_vertex; v != kFromStart; v = came_from[v]) through.push_back(v);
  std::reverse(through.begin(), through.end());
  set_path(through, best_length);
  return finish(PathStatus::kFound);
}

}  // namespace curious::planning
