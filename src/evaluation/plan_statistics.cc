#include "evaluation/plan_statistics.h"

#include <algorithm>
#include <array>
#include <sstream>
#include <stdexcept>

namespace curious::evaluation {

namespace {

// The q-th quantile (0..1) of sorted values, linearly between order statistics.
double quantile(const std::vector<double>& sorted, double q) {
  const double at = q * static_cast<double>(sorted.size() - 1);
  const size_t low = static_cast<size_t>(at);
  const size_t high = std::min(low + 1, sorted.size() - 1);
  return sorted[low] + (at - static_cast<double>(low)) * (sorted[high] - sorted[low]);
}

// Every model's result for one key as one result: the trials in model order, counts
// summed, means over all trials.
PlannerSummary pool(const std::vector<const PlanTrialResult*>& parts) {
  PlannerSummary summary;
  const PlanTrialResult& first = *parts.front();
  summary.key = key_of(first);
  PlanTrialResult& pooled = summary.pooled;
  pooled.planner = first.planner;
  pooled.off_plan_cost = first.off_plan_cost;
  pooled.belief = first.belief;
  pooled.tolerance_deg = first.tolerance_deg;
  pooled.min_distance = first.min_distance;
  pooled.agent = first.agent;
  pooled.model = parts.size() == 1 ? first.model : "(pooled)";
  pooled.scene = first.scene;
  pooled.scenario = first.scenario;
  pooled.disturb_part = first.disturb_part;
  pooled.seed = first.seed;
  double checks = 0.0, plan_ms = 0.0;
  int queries = 0;
  for (size_t model = 0; model < parts.size(); ++model) {
    const PlanTrialResult* part = parts[model];
    for (const TrialRun& run : part->runs) {
      pooled.runs.push_back(run);
      summary.run_model.push_back(static_cast<int>(model));
    }
    for (TrialFailure failure : part->failed_trials) pooled.failed_trials.push_back(failure);
    pooled.goals_skipped += part->goals_skipped;
    pooled.skipped_distances.insert(pooled.skipped_distances.end(), part->skipped_distances.begin(),
                                    part->skipped_distances.end());
    pooled.start_redraws += part->start_redraws;
    summary.reach_rate.push_back(part->reach_rate);
    summary.first_attempt_rate.push_back(part->first_attempt_rate);
    summary.off_plan_step_share.push_back(part->off_plan_step_share);
    summary.mean_robot_seconds.push_back(part->mean_robot_seconds);
    // Means per query, weighted by each part's queries.
    plan_ms += part->plan_wall_ms * part->queries;
    if (part->query_validity_checks) checks += *part->query_validity_checks * part->queries;
    queries += part->queries;
  }
  summarise_trials(pooled, 0, 0, false);
  pooled.queries = queries;
  pooled.plan_wall_ms = queries > 0 ? plan_ms / queries : 0.0;
  if (is_geometric(first.planner) && queries > 0) {
    pooled.query_validity_checks = checks / queries;
  }
  return summary;
}

// The bins' order: increasing distance, no path last.
bool closer(const std::optional<int>& a, const std::optional<int>& b) {
  if (a && b) return *a < *b;
  return a.has_value() && !b.has_value();
}

}  // namespace

std::vector<PlanTrialResult> distance_bins(const PlanTrialResult& result) {
  std::vector<std::optional<int>> distances;
  for (const TrialRun& run : result.runs) {
    if (std::find(distances.begin(), distances.end(), run.distance) == distances.end()) {
      distances.push_back(run.distance);
    }
  }
  std::sort(distances.begin(), distances.end(), closer);
  std::vector<PlanTrialResult> bins;
  for (const std::optional<int>& distance : distances) {
    PlanTrialResult bin;
    bin.planner = result.planner;
    bin.off_plan_cost = result.off_plan_cost;
    bin.belief = result.belief;
    bin.tolerance_deg = result.tolerance_deg;
    bin.min_distance = result.min_distance;
    bin.distance_bin = true;
    bin.distance = distance;
    bin.agent = result.agent;
    bin.model = result.model;
    bin.scene = result.scene;
    bin.scenario = result.scenario;
    bin.disturb_part = result.disturb_part;
    bin.seed = result.seed;
    std::uint64_t checks = 0;
    int queries = 0;
    for (const TrialRun& run : result.runs) {
      if (run.distance != distance) continue;
      bin.runs.push_back(run);
      checks += run.validity_checks;
      queries += run.queries;
      bin.start_redraws += run.start_redraws;
    }
    bin.goals_skipped = static_cast<int>(
        std::count(result.skipped_distances.begin(), result.skipped_distances.end(), distance));
    summarise_trials(bin, checks, queries, is_geometric(result.planner));
    bins.push_back(std::move(bin));
  }
  return bins;
}

void summarise_trials(PlanTrialResult& result, std::uint64_t query_checks, int queries, bool prm) {
  const int trials = static_cast<int>(result.runs.size());
  int reached = 0, within = 0, steps = 0, off_plan = 0;
  double steps_sum = 0.0, robot_sum = 0.0, plan_ms_sum = 0.0;
  std::vector<double> robot_times;
  result.first_attempt_success = 0;
  result.contacts = result.trials_with_contact = result.timeouts = result.replans = 0;
  result.goals_projected = 0;
  result.failures.clear();
  for (const TrialRun& run : result.runs) {
    plan_ms_sum += run.plan_wall_ms;
    steps += run.steps;
    off_plan += run.off_plan_steps;
    result.first_attempt_success += run.first_attempt ? 1 : 0;
    result.contacts += run.contacts;
    result.trials_with_contact += run.contacts > 0 ? 1 : 0;
    result.timeouts += run.timeouts;
    result.replans += run.replans;
    result.goals_projected += run.goal_projected ? 1 : 0;
    within += run.reached_within_tolerance ? 1 : 0;
    if (run.reached) {
      ++reached;
      steps_sum += run.steps;
      robot_sum += run.robot_seconds;
      robot_times.push_back(run.robot_seconds);
    } else {
      ++result.failures[run.cause];
    }
  }
  result.trials = trials;
  result.reached = reached;
  result.reach_rate = trials > 0 ? static_cast<double>(reached) / trials : 0.0;
  result.reached_within_tolerance = within;
  result.within_tolerance_rate = trials > 0 ? static_cast<double>(within) / trials : 0.0;
  result.first_attempt_rate =
      trials > 0 ? static_cast<double>(result.first_attempt_success) / trials : 0.0;
  result.off_plan_step_share.reset();
  if (steps > 0) result.off_plan_step_share = static_cast<double>(off_plan) / steps;
  result.mean_steps.reset();
  result.mean_robot_seconds.reset();
  result.robot_seconds_quartiles.reset();
  if (reached > 0) {
    result.mean_steps = steps_sum / reached;
    result.mean_robot_seconds = robot_sum / reached;
    std::sort(robot_times.begin(), robot_times.end());
    result.robot_seconds_quartiles = std::array<double, 3>{
        quantile(robot_times, 0.25), quantile(robot_times, 0.5), quantile(robot_times, 0.75)};
  }
  result.queries = queries;
  result.plan_wall_ms = queries > 0 ? plan_ms_sum / queries : 0.0;
  if (prm) {
    result.query_validity_checks = queries > 0 ? static_cast<double>(query_checks) / queries : 0.0;
  }
  if (!result.distance_bin) result.by_distance = distance_bins(result);
}

SummaryKey key_of(const PlanTrialResult& result) {
  return {result.scenario, result.planner, result.off_plan_cost};
}

std::string to_string(const SummaryKey& key) {
  std::ostringstream text;
  text << key.scenario << ": " << planner_name(key.planner);
  if (key.off_plan_cost != 0.0) text << " (cost " << key.off_plan_cost << ")";
  return text.str();
}

std::vector<PlannerSummary> pool_by_key(
    const std::vector<const std::vector<PlanTrialResult>*>& models) {
  std::vector<PlannerSummary> summaries;
  if (models.empty()) return summaries;
  for (const std::vector<PlanTrialResult>* results : models) {
    if (results->size() != models.front()->size()) {
      throw std::invalid_argument("pooling: the models hold different numbers of results");
    }
  }
  for (const PlanTrialResult& first : *models.front()) {
    const SummaryKey key = key_of(first);
    std::vector<const PlanTrialResult*> parts;
    for (const std::vector<PlanTrialResult>* results : models) {
      const PlanTrialResult* found = nullptr;
      for (const PlanTrialResult& result : *results) {
        if (key_of(result) != key) continue;
        if (found) throw std::invalid_argument("pooling: " + to_string(key) + " twice in a model");
        found = &result;
      }
      if (!found) throw std::invalid_argument("pooling: a model has no " + to_string(key));
      parts.push_back(found);
    }
    summaries.push_back(pool(parts));
  }
  return summaries;
}

const PlannerSummary& summary_of(const std::vector<PlannerSummary>& summaries,
                                 const SummaryKey& key) {
  for (const PlannerSummary& summary : summaries) {
    if (summary.key == key) return summary;
  }
  throw std::invalid_argument("no summary of " + to_string(key));
}

std::vector<TestPair> comparison_test_pairs(const std::vector<std::string>& scenarios,
                                            const std::vector<Planner>& planners,
                                            const std::vector<double>& extra_costs) {
  const auto ran = [&](Planner planner) {
    return std::find(planners.begin(), planners.end(), planner) != planners.end();
  };
  std::vector<TestPair> tests;
  const auto key = [](const std::string& scenario, Planner planner, double cost) {
    SummaryKey k;
    k.scenario = scenario;
    k.planner = planner;
    k.off_plan_cost = cost;
    return k;
  };
  for (const std::string& scenario : scenarios) {
    const SummaryKey mdp = key(scenario, Planner::kMdp, 0.0);
    const SummaryKey graph = key(scenario, Planner::kGraph, 0.0);
    const SummaryKey prm = key(scenario, Planner::kPrm, 0.0);
    const SummaryKey direct = key(scenario, Planner::kDirect, 0.0);
    const SummaryKey rrt = key(scenario, Planner::kRrtConnect, 0.0);
    const auto test = [&](const SummaryKey& first, const SummaryKey& second) {
      if (ran(first.planner) && ran(second.planner)) tests.push_back(TestPair{first, second});
    };
    test(mdp, graph);
    test(mdp, prm);
    test(graph, prm);
    test(mdp, rrt);
    test(graph, rrt);
    for (double cost : extra_costs) test(key(scenario, Planner::kMdp, cost), graph);
    test(mdp, direct);
    test(graph, direct);
    test(prm, direct);
    test(rrt, direct);
  }
  return tests;
}

PairedComparison paired_test(const PlannerSummary& a, const PlannerSummary& b) {
  if (a.key.scenario != b.key.scenario) {
    throw std::invalid_argument("paired test: " + to_string(a.key) + " and " + to_string(b.key) +
                                " are of different scenarios");
  }
  PairedComparison test;
  test.first = a.key;
  test.second = b.key;
  std::vector<bool> first_ok, second_ok;
  std::vector<double> first_s, second_s;
  // Runs are in model order, each model's in pair order; a pair one planner skipped the
  // other skipped too (fair goals are decided before any trial, the same for both).
  if (a.pooled.runs.size() != b.pooled.runs.size()) {
    throw std::invalid_argument("paired test: the planners ran different numbers of trials");
  }
  const size_t n = a.pooled.runs.size();
  for (size_t i = 0; i < n; ++i) {
    const TrialRun& x = a.pooled.runs[i];
    const TrialRun& y = b.pooled.runs[i];
    if (a.run_model[i] != b.run_model[i] || x.pair != y.pair || x.goal != y.goal) {
      throw std::invalid_argument("paired test: the planners' trials are not on the same pairs");
    }
    if (x.start != y.start) {
      ++test.unpaired;
      continue;
    }
    first_ok.push_back(x.first_attempt);
    second_ok.push_back(y.first_attempt);
    if (x.reached && y.reached) {
      first_s.push_back(x.robot_seconds);
      second_s.push_back(y.robot_seconds);
    }
  }
  test.pairs = static_cast<int>(first_ok.size());
  test.both_reached = static_cast<int>(first_s.size());
  test.first_attempt = mcnemar_exact(first_ok, second_ok);
  test.robot_seconds = wilcoxon_signed_rank(first_s, second_s);
  return test;
}

std::vector<PairedComparison> paired_tests(const std::vector<PlannerSummary>& summaries,
                                           const std::vector<TestPair>& tests) {
  std::vector<PairedComparison> results;
  for (const TestPair& pair : tests) {
    results.push_back(
        paired_test(summary_of(summaries, pair.first), summary_of(summaries, pair.second)));
  }
  return results;
}

}  // namespace curious::evaluation
