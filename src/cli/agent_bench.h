// `curious bench-agent`: the cost of one curious decision (observe, value update, choose)
// against the size of the state-action space, on synthetic models, without a robot.
//
// How N state-actions become states x k: N = 279 936 is the iCub arm's 3^7 lattice with the
// paper's k = 2^7 = 128; any other N is m = round(N / k) random samples in [0,1]^d with
// k = 128, d = 7 (the whole arm's) for N >= 32 768, else k = 16, d = 4 (the paper's arm's).
// So 10^3 -> 63 x 16, 10^4 -> 625 x 16, 10^5 -> 781 x 128, 10^6 -> 7 813 x 128.
//
// The decisions are the curious explorer's from the optimistic start, and the world answers
// with a fixed mix (seeded): 80 % of actions reach their goal (boring), 10 % stay where
// they started (blocked), 10 % end in one of the goal's own goals (deflected past it).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>

#include "agent/value_iteration.h"

namespace curious::experiments {

struct AgentBenchOptions {
  long long state_actions = 279936;
  int decisions = 1000;  // timed, after the explorer is made
  agent::Solver solver = agent::Solver::kIncremental;
  std::uint64_t seed = 1;
};

// state_actions, states, k, dims, solver, decisions, decision_ms_median, decision_ms_p90,
// decision_ms_mean, decision_ms_max,
// setup_ms (making the explorer, with its first full solve), full_solve_ms (a solve from
// zero of the model the decisions made), bytes_per_state_action (heap in use by the
// state space, the model, the values and the solver's queues: glibc's mallinfo2 before
// and after), rss_bytes_per_state_action (the growth of resident memory, the same span).
// Throws std::invalid_argument for N out of [272, 10^7] or decisions < 1.
nlohmann::json run_agent_bench(const AgentBenchOptions& options);

}  // namespace curious::experiments
