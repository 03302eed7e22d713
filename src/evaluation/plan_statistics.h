// Sums of plan trials and the paired tests between planners (plan_trials.h): what a result
// says over its trials, every model's results of one planner pooled, and two planners
// compared on the pairs both ran. No robot, no files: numbers in, numbers out.
//
// A comparison's results are keyed by what they measured, (scenario, planner, off-plan
// cost), and every summary and test is found by its key, never by where it stands in a
// list, so the order the planners ran in changes nothing but the order of the output.
//
// Units: robot time in seconds of simulated time, planning time in milliseconds of wall
// time. A key that names no summary, or results that cannot be paired, throw
// std::invalid_argument naming them.
#pragma once

#include <compare>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "evaluation/paired_tests.h"
#include "evaluation/plan_trials.h"

namespace curious::evaluation {

// Counts and means over result.runs, in trial order (so the sums, and the printed numbers,
// are the same as when they were summed while running): reached, first attempts, off-plan
// share, means and quartiles of the trials that reached, events, timeouts, replans,
// projected goals, failures by cause; the queries' mean wall time, and with `prm` (true for
// any geometric planner: prm, rrt-connect) the validity checks per query (`query_checks` over
// `queries`). Unless `result` is a distance bin, its by_distance too (distance_bins).
void summarise_trials(PlanTrialResult& result, std::uint64_t query_checks, int queries, bool prm);

// `result`'s trials per query distance (TrialRun::distance), in increasing distance, no path
// last: each bin a result of its trials alone, summed by summarise_trials from their runs
// (queries, validity checks, redraws), its skipped goals those of result.skipped_distances.
std::vector<PlanTrialResult> distance_bins(const PlanTrialResult& result);

// What one result measured: the key of its summary in a comparison.
struct SummaryKey {
  std::string scenario;
  Planner planner = Planner::kMdp;
  double off_plan_cost = 0.0;  // mdp's knob; 0 for the others

  auto operator<=>(const SummaryKey&) const = default;
};

SummaryKey key_of(const PlanTrialResult& result);
// "static: mdp (cost 0.5)", for messages.
std::string to_string(const SummaryKey& key);

// Every model's result of one key, pooled, and each model's beside it.
struct PlannerSummary {
  SummaryKey key;
  PlanTrialResult pooled;      // every model's trials as one result (its runs in model order)
  std::vector<int> run_model;  // the model (its index) of each of pooled.runs
  // Per model, in the models' order (JSON "per_model").
  std::vector<double> reach_rate, first_attempt_rate;
  std::vector<std::optional<double>> off_plan_step_share, mean_robot_seconds;
};

// Pools each key's results over the models (models[i]: model i's results, one per key).
// The summaries come in the order of the first model's results; every model must hold the
// same keys, each once.
std::vector<PlannerSummary> pool_by_key(
    const std::vector<const std::vector<PlanTrialResult>*>& models);

// The summary of `key`; throws std::invalid_argument when none has it.
const PlannerSummary& summary_of(const std::vector<PlannerSummary>& summaries,
                                 const SummaryKey& key);

// Two planners on the same pairs of one scenario: McNemar on first-attempt success over
// every pair, Wilcoxon on robot time over the pairs both reached. A trial counts as paired
// when both planners ran it on the same model, pair and start; a start redrawn for one
// planner and not the other (the arm could not get there) leaves the pair out.
struct PairedComparison {
  SummaryKey first, second;  // of one scenario
  int pairs = 0;
  int unpaired = 0;  // trials left out: their starts differ
  int both_reached = 0;
  McNemarResult first_attempt;
  WilcoxonResult robot_seconds;  // differences first - second, s
};

// The test of first against second, by their keys.
struct TestPair {
  SummaryKey first, second;
};

// What a comparison of `planners` tests, per scenario in the given order, of the pairs whose
// planners both ran: mdp against graph, mdp against prm, graph against prm, mdp against
// rrt-connect, graph against rrt-connect, then mdp at each of `extra_costs` against graph
// (the knob), then mdp, graph, prm and rrt-connect each against direct.
std::vector<TestPair> comparison_test_pairs(const std::vector<std::string>& scenarios,
                                            const std::vector<Planner>& planners,
                                            const std::vector<double>& extra_costs);

// The paired test of two summaries of one scenario, trial by trial. Throws
// std::invalid_argument when their scenarios differ or their trials are not on the same
// models and pairs.
PairedComparison paired_test(const PlannerSummary& first, const PlannerSummary& second);

// Each test pair's test, in order, its summaries found by their keys.
std::vector<PairedComparison> paired_tests(const std::vector<PlannerSummary>& summaries,
                                           const std::vector<TestPair>& tests);

}  // namespace curious::evaluation
