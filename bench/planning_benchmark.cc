// The planning layer's queries: re-planning for a new goal on the 81-state arm lattice (1296
// state-actions), by value iteration on a learned model and by breadth-first search on the
// graph of intended goals; and one PRM query on a roadmap built once over a 4-D box of joint
// angles with a box obstacle (validity checks here are cheap; on the robot they dominate, so
// the check counts are reported alongside the times).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "agent/explorer.h"
#include "explored_model.h"
#include "planning/planner.h"
#include "planning/prm_planner.h"

namespace {

using namespace curious;

using curious::bench::explored_arm_model;

void BM_MdpPlanArmLattice(benchmark::State& state) {
  const agent::TransitionModel model = explored_arm_model();
  planning::MdpPlanner planner(model);
  int goal = 0;
  for (auto _ : state) {
    planner.plan(goal);
    benchmark::DoNotOptimize(planner.policy().data());
    goal = (goal + 7) % model.space().num_states();
  }
  state.counters["sweeps"] = planner.solution().sweeps;
  state.counters["state_actions"] = model.space().num_state_actions();
}
BENCHMARK(BM_MdpPlanArmLattice)->Unit(benchmark::kMicrosecond);

void BM_GraphPlanArmLattice(benchmark::State& state) {
  const agent::StateSpace space = agent::StateSpace::lattice(4);
  planning::GraphPlanner planner(space);
  int goal = 0;
  for (auto _ : state) {
    planner.plan(goal);
    benchmark::DoNotOptimize(planner.policy().data());
    goal = (goal + 7) % space.num_states();
  }
  state.counters["state_actions"] = space.num_state_actions();
}
BENCHMARK(BM_GraphPlanArmLattice)->Unit(benchmark::kMicrosecond);

// Four arm joints with the iCub's ranges (shoulder pitch, roll, yaw, elbow), and a box of
// forbidden configurations in the middle standing in for the table.
class BoxObstacle4d final : public planning::ConfigurationValidity {
 public:
  bool is_valid(std::span<const double> q) const override {
    for (int i = 0; i < 4; ++i) {
      if (q[i] < low_[i] || q[i] > high_[i]) return true;
    }
    return false;
  }

 private:
  double low_[4] = {-60.0, 40.0, 0.0, 40.0};
  double high_[4] = {-20.0, 110.0, 50.0, 80.0};
};

const std::vector<planning::JointInterval> kArmBounds = {
    {-95.0, 10.0}, {0.0, 160.0}, {-37.0, 80.0}, {15.0, 106.0}};

planning::PrmOptions arm_prm_options(int vertices) {
  planning::PrmOptions options;
  options.seed = 1;
  options.build_vertices = vertices;
  options.resolution_deg = 1.0;
  return options;
}

void BM_PrmBuild4d(benchmark::State& state) {
  const BoxObstacle4d validity;
  planning::PrmBuildCost cost;
  for (auto _ : state) {
    planning::PrmPlanner planner(kArmBounds, validity,
                                 arm_prm_options(static_cast<int>(state.range(0))));
    planner.build();
    cost = planner.build_cost();
  }
  state.counters["vertices"] = cost.vertices;
  state.counters["edges"] = cost.edges;
  state.counters["components"] = cost.components;
  state.counters["validity_checks"] = static_cast<double>(cost.validity_checks);
}
BENCHMARK(BM_PrmBuild4d)->Arg(2000)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_PrmQuery4d(benchmark::State& state) {
  const BoxObstacle4d validity;
  planning::PrmPlanner planner(kArmBounds, validity, arm_prm_options(2000));
  planner.build();

  std::mt19937 rng(3);
  auto random_valid = [&] {
    std::vector<double> q(4);
    do {
      for (int i = 0; i < 4; ++i) {
        q[i] = std::uniform_real_distribution<double>(kArmBounds[i].low_deg,
                                                      kArmBounds[i].high_deg)(rng);
      }
    } while (!validity.is_valid(q));
    return q;
  };
  std::vector<std::vector<double>> starts, goals;
  for (int i = 0; i < 64; ++i) {
    starts.push_back(random_valid());
    goals.push_back(random_valid());
  }

  size_t i = 0;
  int found = 0, queries = 0;
  double checks = 0.0;
  for (auto _ : state) {
    const planning::PathQueryResult result = planner.plan(starts[i], goals[i], 1.0);
    found += result.found();
    checks += static_cast<double>(result.validity_checks);
    ++queries;
    i = (i + 1) % starts.size();
  }
  const planning::PrmBuildCost& cost = planner.build_cost();
  state.counters["found_fraction"] = double(found) / queries;
  state.counters["checks_per_query"] = checks / queries;
  state.counters["build_vertices"] = cost.vertices;
  state.counters["build_edges"] = cost.edges;
  state.counters["build_checks"] = static_cast<double>(cost.validity_checks);
  state.counters["build_ms"] = cost.wall_time_s * 1e3;
}
BENCHMARK(BM_PrmQuery4d)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
