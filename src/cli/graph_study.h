// The state graph alone, without the robot: its shape under a tie rule, and how long the
// curious and least-tried explorers take to try every state-action on it when every
// action reaches its goal (an idealised replay of Algorithms 1-3). What a graph does to
// coverage can then be told apart from what the robot does.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agent/state_space.h"

namespace curious::experiments {

struct GraphStudyOptions {
  // A sample file (agent::StateSpace::from_file); empty for the 25/50/75 % lattice of
  // `dims` dimensions (4: the arm's 81 states).
  std::string samples_path;
  int dims = 4;
  agent::TieRule ties = agent::TieRule::kRandom;
  std::vector<std::uint64_t> seeds = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  // Transitions after which an explorer that has not tried everything counts as not
  // covering (coverage then -1).
  int limit = 200000;
};

struct GraphStudyRun {
  std::uint64_t seed = 0;
  agent::GraphShape shape;
  // Transitions until every state-action was tried, from state 0, or -1.
  int curious_coverage = -1;
  int least_tried_coverage = -1;
};

// One run per seed; the graph of seed S is the one `curious explore --seed S` uses
// (tie_seed_for_run), and so are the explorers' seeds. Throws std::invalid_argument or
// std::runtime_error (sample file) with one line.
std::vector<GraphStudyRun> run_graph_study(const GraphStudyOptions& options);

nlohmann::json graph_study_to_json(const GraphStudyOptions& options,
                                   const std::vector<GraphStudyRun>& runs);

}  // namespace curious::experiments
