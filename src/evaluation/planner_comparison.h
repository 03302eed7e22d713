// Every planner on the same start/goal pairs (plan_trials.h): direct, mdp, graph, prm and
// rrt-connect (or those chosen), and mdp at extra off-plan costs, on one or more models of one
// experiment, in every scenario that applies to its world, pooled per (scenario, planner,
// cost) with paired tests (plan_statistics.h), the results written as planners.json and
// planners.md (plan_report.h). Drawing the figures is the caller's: the files are named in the
// result.
//
// Units as in plan_trials.h. Invalid options throw std::invalid_argument naming the option
// (ComparisonOptions' field), before any file is written or any robot moves.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "evaluation/plan_statistics.h"
#include "evaluation/plan_trials.h"

namespace curious::evaluation {

struct ComparisonOptions {
  // Run directories, one model each (the same agent in each). Model i (from 0) has its own
  // pairs and world from seed + i, so the models are replicates; the paired tests pool
  // the pairs of all of them.
  std::vector<std::string> run_dirs;
  std::string agent;  // empty: the first run's first agent
  int trials = 50;    // pairs per model, >= 1
  std::uint64_t seed = 1;
  // The planners to run, in this order, each once; mdp at the extra costs after them.
  std::vector<Planner> planners = all_planners();
  // mdp with these off-plan costs besides 0, for the trade-off figure (each in (0, 100]);
  // only with mdp among the planners.
  std::vector<double> off_plan_costs;
  // As PlanTrialOptions' fields of the same names, for every planner alike.
  Belief belief = Belief::kObserved;
  int min_distance = 0;
  double tolerance_deg = 5.0;
  PrmTrialOptions prm;
  RrtTrialOptions rrt;
  std::string robots_dir;
  std::string reactive_config_path;
  // Trials (pair indices, each < trials) recorded as motion for every planner and model:
  // their TrialRun::trajectory, for the caller to write (PlanTrialOptions::record_trials).
  std::vector<int> record_trials;
};

// Refuses what the options alone get wrong (no run directory, trials, no planner or one twice,
// a cost out of range or without mdp, min_distance, tolerance_deg)
// with std::invalid_argument naming the option. run_planner_comparison calls it first.
void check_options(const ComparisonOptions& options);

// One model's share of a comparison.
struct ModelComparison {
  std::string run_dir;
  std::string model;                  // the model file's path
  std::uint64_t seed = 0;             // of its pairs and its trials' world
  std::vector<TrialPair> pairs;       // JSON: [[start, goal], ...], drawn min_distance apart
  std::vector<PlanTrialResult> runs;  // every planner in every scenario that applies
};

// The files a comparison wrote.
struct ComparisonFiles {
  std::string json;      // planners.json: to_json of the comparison
  std::string markdown;  // planners.md: its tables
};

struct PlannerComparison {
  std::string agent;
  int trials = 0;  // pairs per model
  std::uint64_t seed = 0;
  std::vector<ModelComparison> models;
  // JSON "runs": one per key, in the order the first model ran them.
  std::vector<PlannerSummary> summaries;
  std::vector<PairedComparison> tests;  // comparison_test_pairs' tests, in their order
  // Scenarios that did not apply, each with why (printed by the CLI).
  std::vector<std::string> skipped;
  ComparisonFiles files;  // not part of its JSON
};

// Runs the planners (and mdp at each extra off-plan cost) on the same start/goal pairs
// of each model, in each scenario that applies to the runs' world, and writes
// out_dir/planners.json and out_dir/planners.md (files). Creates out_dir and its missing
// parents (as mkdir -p); an out_dir that cannot be made is refused before any trial.
PlannerComparison run_planner_comparison(const ComparisonOptions& options,
                                         const std::string& out_dir);

}  // namespace curious::evaluation
