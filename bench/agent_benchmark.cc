// The agent layer's hot paths: a 4000-transition curious run solves value iteration after
// every transition, on the 81-state arm lattice (1296 state-actions).
#include <benchmark/benchmark.h>

#include "agent/explorer.h"
#include "agent/value_iteration.h"
#include "explored_model.h"

namespace {

using namespace curious::agent;

using curious::bench::explored_arm_model;

void BM_ValueIterationArmLattice(benchmark::State& state) {
  const TransitionModel model = explored_arm_model();
  ValueIterationResult result;
  for (auto _ : state) {
    value_iteration(model, model.rewards(), {}, result);
    benchmark::DoNotOptimize(result.state_values.data());
  }
  state.counters["sweeps"] = result.sweeps;
  state.counters["state_actions"] = model.space().num_state_actions();
}
BENCHMARK(BM_ValueIterationArmLattice)->Unit(benchmark::kMicrosecond);

// One step of Algorithm 2's loop: choose greedily, observe (which re-solves).
void BM_CuriousStepArmLattice(benchmark::State& state) {
  const StateSpace space = StateSpace::lattice(4);
  CuriousExplorer explorer(space, 1);
  int s = 0;
  for (auto _ : state) {
    const int a = explorer.choose_action(s);
    const int s_next = space.goal(s, a);
    explorer.observe(s, a, s_next);
    s = s_next;
  }
}
BENCHMARK(BM_CuriousStepArmLattice)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
