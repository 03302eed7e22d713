#include "evaluation/planner_comparison.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "common/directories.h"
#include "common/seed_streams.h"
#include "evaluation/plan_report.h"
#include "evaluation/run_model.h"
#include "spec/experiment_spec.h"

namespace curious::evaluation {

namespace fs = std::filesystem;

void check_options(const ComparisonOptions& options) {
  if (options.run_dirs.empty()) throw std::invalid_argument("run_dirs: no run directory given");
  if (options.trials < 1) throw std::invalid_argument("trials must be a whole number >= 1");
  for (double cost : options.off_plan_costs) {
    if (!(cost > 0.0 && cost <= 100.0)) {
      throw std::invalid_argument("off_plan_costs: each cost must be in (0, 100]");
    }
  }
  if (options.planners.empty()) throw std::invalid_argument("planners: none given");
  for (size_t i = 0; i < options.planners.size(); ++i) {
    if (std::count(options.planners.begin(), options.planners.begin() + i, options.planners[i])) {
      throw std::invalid_argument(std::string("planners: '") + planner_name(options.planners[i]) +
                                  "' given twice");
    }
  }
  if (!options.off_plan_costs.empty() && std::find(options.planners.begin(), options.planners.end(),
                                                   Planner::kMdp) == options.planners.end()) {
    throw std::invalid_argument("off_plan_costs apply to mdp, not among the planners given");
  }
  PlanTrialOptions trial;
  trial.min_distance = options.min_distance;
  trial.tolerance_deg = options.tolerance_deg;
  trial.rrt = options.rrt;
  trial.trials = options.trials;
  trial.record_trials = options.record_trials;
  evaluation::check_options(trial);
}

namespace {

// One scenario of a comparison: how its trials run.
struct Scenario {
  std::string disturb;          // the wandering agent, or empty
  bool obstacles_move = false;  // the scene's moving bodies move
};

// The scenarios that apply to a run's world, and why the others do not.
std::vector<Scenario> scenarios_of(const spec::ExperimentSpec& run_spec, const std::string& agent,
                                   std::vector<std::string>& skipped) {
  std::vector<Scenario> scenarios = {{"", false}};
  if (!run_spec.disturbance.empty() && run_spec.disturbance != agent) {
    scenarios.push_back({run_spec.disturbance, false});
  } else {
    skipped.push_back("wandering: the run's experiment '" + run_spec.name +
                      "' names no disturbance agent besides '" + agent + "'");
  }
  if (!run_spec.world.scene.moving_bodies.empty()) {
    scenarios.push_back({"", true});
  } else {
    skipped.push_back("moving-obstacles: the run's scene '" + run_spec.world.scene.name +
                      "' has no moving bodies");
  }
  return scenarios;
}

// What a comparison settles before any trial: the scenarios of the runs' world and the
// planners to run, mdp at each extra cost after the three.
struct ComparisonSetup {
  std::vector<Scenario> scenarios;
  bool moving_bodies = false;  // the world has some to hold still in the static scenario
  std::vector<std::pair<Planner, double>> planners;  // planner, off-plan cost
};

// Stage 1, after check_options: everything that can be refused is refused before anything
// runs: every model, and the scenarios, which must be the same for all (one experiment's
// seeds). Fills the comparison's agent, models (with their pairs) and skipped scenarios.
ComparisonSetup resolve_comparison(const ComparisonOptions& options,
                                   PlannerComparison& comparison) {
  ComparisonSetup setup;
  for (Planner planner : options.planners) setup.planners.push_back({planner, 0.0});
  for (double cost : options.off_plan_costs) setup.planners.push_back({Planner::kMdp, cost});
  comparison.trials = options.trials;
  comparison.seed = options.seed;
  std::string experiment;
  std::vector<fs::path> seen;
  for (const std::string& run_dir : options.run_dirs) {
    std::error_code error;
    const fs::path canonical = fs::weakly_canonical(run_dir, error);
    if (std::find(seen.begin(), seen.end(), canonical) != seen.end()) {
      throw std::invalid_argument("run directory '" + run_dir +
                                  "' given twice; its pairs would count twice in the tests");
    }
    seen.push_back(canonical);
    const spec::ExperimentSpec run_spec = read_run_spec(run_dir, options.robots_dir);
    if (comparison.agent.empty()) {
      comparison.agent = options.agent.empty() ? run_spec.agents.at(0).name : options.agent;
      experiment = run_spec.name;
      setup.scenarios = scenarios_of(run_spec, comparison.agent, comparison.skipped);
      setup.moving_bodies = !run_spec.world.scene.moving_bodies.empty();
    } else if (run_spec.name != experiment) {
      throw std::invalid_argument("run directory '" + run_dir + "' is a run of experiment '" +
                                  run_spec.name + "', the first is of '" + experiment +
                                  "'; compare models of one experiment");
    }
    ModelComparison model;
    model.run_dir = run_dir;
    model.model = find_model_file(run_dir, comparison.agent);
    const agent::LoadedModel loaded = load_model_file(model.model);
    // Each model its own pairs and world seed: the models are replicates, and a planner
    // that ignores the model (prm, rrt-connect) must not see the same trials once per model.
    model.seed = common::legacy::comparison_model(options.seed, comparison.models.size());
    try {
      model.pairs = draw_trial_pairs(loaded.model, std::nullopt, options.trials, model.seed,
                                     options.min_distance);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("run directory '" + run_dir + "': " + e.what());
    }
    comparison.models.push_back(std::move(model));
  }
  return setup;
}

// Stage 2: every planner in every scenario on each model's pairs.
void run_comparison_trials(const ComparisonOptions& options, const ComparisonSetup& setup,
                           PlannerComparison& comparison) {
  for (ModelComparison& model : comparison.models) {
    for (const Scenario& scenario : setup.scenarios) {
      for (const auto& [planner, cost] : setup.planners) {
        PlanTrialOptions trial;
        trial.run_dir = model.run_dir;
        trial.agent = comparison.agent;
        trial.seed = model.seed;
        trial.planner = planner;
        trial.off_plan_cost = cost;
        trial.belief = options.belief;
        trial.min_distance = options.min_distance;
        trial.tolerance_deg = options.tolerance_deg;
        trial.disturb_part = scenario.disturb;
        // Only a world with moving bodies has any to hold still.
        trial.obstacles_move = scenario.obstacles_move || !setup.moving_bodies;
        trial.pairs = model.pairs;
        trial.prm = options.prm;
        trial.rrt = options.rrt;
        trial.record_trials = options.record_trials;
        trial.robots_dir = options.robots_dir;
        trial.reactive_config_path = options.reactive_config_path;
        model.runs.push_back(run_plan_trials(trial));
      }
    }
  }
}

// Stage 3: pooled per key, in the order the first model ran them; then the paired tests,
// each pair of summaries found by its keys.
void summarise_comparison(const ComparisonOptions& options, PlannerComparison& comparison) {
  std::vector<const std::vector<PlanTrialResult>*> models;
  for (const ModelComparison& model : comparison.models) models.push_back(&model.runs);
  comparison.summaries = pool_by_key(models);
  std::vector<std::string> scenarios;
  for (const PlannerSummary& summary : comparison.summaries) {
    if (std::find(scenarios.begin(), scenarios.end(), summary.key.scenario) == scenarios.end()) {
      scenarios.push_back(summary.key.scenario);
    }
  }
  comparison.tests =
      paired_tests(comparison.summaries,
                   comparison_test_pairs(scenarios, options.planners, options.off_plan_costs));
}

}  // namespace

PlannerComparison run_planner_comparison(const ComparisonOptions& options,
                                         const std::string& out_dir) {
  check_options(options);
  if (out_dir.empty()) throw std::invalid_argument("output directory: none given");
  PlannerComparison comparison;
  const ComparisonSetup setup = resolve_comparison(options, comparison);
  common::make_directories(out_dir, "output directory '" + out_dir + "'");
  run_comparison_trials(options, setup, comparison);
  summarise_comparison(options, comparison);
  comparison.files = write_comparison_files(comparison, out_dir);
  return comparison;
}

}  // namespace curious::evaluation
