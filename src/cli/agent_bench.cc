#include "cli/agent_bench.h"

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include "agent/explorer.h"
#include "common/seed_streams.h"

namespace curious::experiments {
namespace {

double heap_bytes() {
  const struct mallinfo2 info = mallinfo2();
  return static_cast<double>(info.uordblks + info.hblkhd);
}

double resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  long long size = 0, resident = 0;
  statm >> size >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

agent::StateSpace synthetic_space(long long n, std::uint64_t seed) {
  if (n == 279936) return agent::StateSpace::lattice(7, {0.25, 0.5, 0.75}, 128);
  const int k = n >= 32768 ? 128 : 16;
  const int dims = k == 128 ? 7 : 4;
  const int m = static_cast<int>(std::llround(static_cast<double>(n) / k));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::vector<double>> samples(m, std::vector<double>(dims));
  for (auto& sample : samples) {
    for (double& x : sample) x = unit(rng);
  }
  return agent::StateSpace::from_samples(samples, agent::Connectivity{.k = k, .tie_seed = seed});
}

double milliseconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

nlohmann::json run_agent_bench(const AgentBenchOptions& options) {
  // Below 272 the 16-action space would have no more states than actions; above 10^7
  // the model would not fit this machine's memory with room to spare (about 1.2 GB).
  if (options.state_actions < 272 || options.state_actions > 10'000'000) {
    throw std::invalid_argument("--state-actions must be in [272, 10^7]");
  }
  if (options.decisions < 1) throw std::invalid_argument("--decisions must be positive");
  // The benchmark's own record of times, made before the measurement so it is not counted.
  std::vector<double> decision_ms;
  decision_ms.reserve(options.decisions);
  const double heap_before = heap_bytes();
  const double resident_before = resident_bytes();

  auto start = std::chrono::steady_clock::now();
  const agent::StateSpace space = synthetic_space(options.state_actions, options.seed);
  agent::ValueIterationOptions value_iteration;
  value_iteration.solver = options.solver;
  agent::CuriousExplorer explorer(space, options.seed, value_iteration);
  const double setup_ms = milliseconds_since(start);

  std::mt19937_64 world(common::legacy::agent_bench_world(options.seed));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int s = 0;
  for (int i = 0; i < options.decisions; ++i) {
    start = std::chrono::steady_clock::now();
    const int a = explorer.choose_action(s);
    const int goal = space.goal(s, a);
    const double u = unit(world);
    const int next = u < 0.8   ? goal
                     : u < 0.9 ? s
                               : space.goal(goal, static_cast<int>(world() % space.k()));
    explorer.observe(s, a, next);
    decision_ms.push_back(milliseconds_since(start));
    s = next;
  }
  const double heap_after = heap_bytes();
  const double resident_after = resident_bytes();

  std::vector<double> solve_ms;
  for (int i = 0; i < 3; ++i) {
    start = std::chrono::steady_clock::now();
    const auto solved = agent::value_iteration(explorer.model(), explorer.model().rewards());
    solve_ms.push_back(milliseconds_since(start));
    if (!solved.converged) throw std::runtime_error("the reference solve did not converge");
  }
  auto percentile = [](std::vector<double> values, double p) {
    std::sort(values.begin(), values.end());
    return values[static_cast<size_t>(p * static_cast<double>(values.size() - 1))];
  };
  const double n = static_cast<double>(space.num_state_actions());
  return {{"state_actions", space.num_state_actions()},
          {"states", space.num_states()},
          {"k", space.k()},
          {"dims", space.dims()},
          {"solver", agent::solver_name(options.solver)},
          {"decisions", options.decisions},
          {"decision_ms_median", percentile(decision_ms, 0.5)},
          {"decision_ms_p90", percentile(decision_ms, 0.9)},
          {"decision_ms_mean", std::accumulate(decision_ms.begin(), decision_ms.end(), 0.0) /
                                   static_cast<double>(decision_ms.size())},
          {"decision_ms_max", percentile(decision_ms, 1.0)},
          {"setup_ms", setup_ms},
          {"full_solve_ms", percentile(solve_ms, 0.5)},
          {"bytes_per_state_action", (heap_after - heap_before) / n},
          {"rss_bytes_per_state_action", (resident_after - resident_before) / n}};
}

}  // namespace curious::experiments
