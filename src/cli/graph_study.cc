#include "cli/graph_study.h"

#include <stdexcept>

#include "agent/explorer.h"
#include "exploration/exploration.h"

namespace curious::experiments {

std::vector<GraphStudyRun> run_graph_study(const GraphStudyOptions& options) {
  if (options.seeds.empty()) throw std::invalid_argument("graph study: no seeds");
  if (options.limit < 1) throw std::invalid_argument("graph study: limit must be >= 1");
  std::vector<GraphStudyRun> runs;
  for (std::uint64_t seed : options.seeds) {
    const agent::Connectivity connectivity{-1, options.ties, tie_seed_for_run(seed)};
    const agent::StateSpace space =
        options.samples_path.empty()
            ? agent::StateSpace::lattice(options.dims, {0.25, 0.5, 0.75}, connectivity)
            : agent::StateSpace::from_file(options.samples_path, connectivity);
    const std::uint64_t explorer_seed = explorer_seed_for_run(seed, 0);
    GraphStudyRun run;
    run.seed = seed;
    run.shape = space.graph_shape();
    agent::CuriousExplorer curious(space, explorer_seed);
    run.curious_coverage = agent::transitions_to_cover_ideal(curious, options.limit);
    agent::LeastTriedExplorer least_tried(space, explorer_seed);
    run.least_tried_coverage = agent::transitions_to_cover_ideal(least_tried, options.limit);
    runs.push_back(run);
  }
  return runs;
}

nlohmann::json graph_study_to_json(const GraphStudyOptions& options,
                                   const std::vector<GraphStudyRun>& runs) {
  nlohmann::json out;
  out["samples"] = options.samples_path.empty()
                       ? "lattice " + std::to_string(options.dims) + "-D, 25/50/75 %"
                       : options.samples_path;
  out["tie_rule"] = agent::tie_rule_name(options.ties);
  out["limit"] = options.limit;
  nlohmann::json rows = nlohmann::json::array();
  for (const GraphStudyRun& run : runs) {
    const auto coverage = [](int n) { return n < 0 ? nlohmann::json() : nlohmann::json(n); };
    rows.push_back({{"seed", run.seed},
                    {"in_degree_min", run.shape.in_degree_min},
                    {"in_degree_median", run.shape.in_degree_median},
                    {"in_degree_max", run.shape.in_degree_max},
                    {"without_reverse", run.shape.without_reverse},
                    {"curious_coverage", coverage(run.curious_coverage)},
                    {"least_tried_coverage", coverage(run.least_tried_coverage)}});
  }
  out["runs"] = rows;
  return out;
}

}  // namespace curious::experiments
