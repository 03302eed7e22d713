#include "agent/explorer.h"

#include <sstream>
#include <stdexcept>
#include <vector>

#include "agent/portable_random.h"
#include "common/state_buffer.h"

namespace curious::agent {
Explorer::Explorer(const StateSpace& space, uint64_t seed) : model_(space), rng_(seed) {
  model_.initialise_optimistic();
}

void Explorer::observe(int s, int a, int s_next) { model_.observe(s, a, s_next); }

void Explorer::grow_to(TransitionModel grown) { model_ = std::move(grown); }

std::string Explorer::save_state() const {
  std::ostringstream out;
  out << rng_;
  return out.str();
}

void Explorer::restore_state(const std::string& state) {
  std::istringstream in(state);
  std::mt19937_64 restored;
  in >> restored;
  if (!in) throw std::invalid_argument("not the state of an explorer's generator");
  rng_ = restored;
}

CuriousExplorer::CuriousExplorer(const StateSpace& space, uint64_t seed,
                                 ValueIterationOptions options)
    : Explorer(space, seed), options_(options) {
  // Exploration maximises intrinsic reward; a goal would turn it into planning.
  if (options_.goal_state) {
    throw std::invalid_argument("CuriousExplorer: options must not set a goal_state");
  }
  if (options_.solver == Solver::kIncremental) {
    incremental_ = std::make_unique<IncrementalValueIteration>(model_, model_.rewards(), options_);
  } else {
    value_iteration(model_, model_.rewards(), options_, values_);
  }
}

int CuriousExplorer::choose_action(int state) {
  return greedy_action(space(), values(), state, rng_);
}

void CuriousExplorer::observe(int s, int a, int s_next) {
  model_.observe(s, a, s_next);
  if (incremental_) {
    incremental_->update(model_, model_.rewards(), space().state_action_index(s, a));
  } else {
    value_iteration(model_, model_.rewards(), options_, values_);
  }
}

void CuriousExplorer::grow_to(TransitionModel grown) {
  Explorer::grow_to(std::move(grown));
  // Solved afresh on the grown model, as at the start: the same transitions give the same
  // values, so a resumed run replays them.
  if (incremental_) {
    incremental_ = std::make_unique<IncrementalValueIteration>(model_, model_.rewards(), options_);
  } else {
    value_iteration(model_, model_.rewards(), options_, values_);
  }
}

std::string CuriousExplorer::save_state() const {
  // The full solver's values are a function of the model alone: nothing to add, and
  // checkpoints stay as they were before the incremental solver existed.
  if (!incremental_) return Explorer::save_state();
  common::StateWriter out;
  out.tag("curious-incremental");
  out.put(Explorer::save_state());
  out.put<std::uint64_t>(incremental_->digest());
  return out.data();
}

void CuriousExplorer::restore_state(const std::string& state) {
  if (!incremental_) return Explorer::restore_state(state);
  common::StateReader in(state);
  in.expect("curious-incremental");
  Explorer::restore_state(in.get_string());
  if (in.get<std::uint64_t>() != incremental_->digest()) {
    throw common::StateError(
        "the replayed incremental values differ from the checkpoint's (digest): the run was "
        "made by a build whose solver computes differently; resume it with that build");
  }
}

int RandomExplorer::choose_action(int state) {
  return uniform_index(rng_, space().num_actions(state));
}

int LeastTriedExplorer::choose_action(int state) {
  const int k = space().num_actions(state);
  int fewest = model_.tries(state, 0);
  int count = 0;
  for (int a = 0; a < k; ++a) {
    const int tries = model_.tries(state, a);
    if (tries < fewest) {
      fewest = tries;
      count = 0;
    }
    count += tries == fewest;
  }
  int pick = uniform_index(rng_, count);
  for (int a = 0; a < k; ++a) {
    if (model_.tries(state, a) == fewest && pick-- == 0) return a;
  }
  return k - 1;  // unreachable
}

int transitions_to_cover_ideal(Explorer& explorer, int limit, int start) {
  const StateSpace& space = explorer.space();
  std::vector<bool> tried(space.num_state_actions(), false);
  int untried = space.num_state_actions();
  int s = start;
  space.num_actions(s);  // validates start
  for (int t = 1; t <= limit; ++t) {
    const int a = explorer.choose_action(s);
    const int s_next = space.goal(s, a);
    explorer.observe(s, a, s_next);
    const int sa = space.state_action_index(s, a);
    if (!tried[sa]) {
      tried[sa] = true;
      if (--untried == 0) return t;
    }
    s = s_next;
  }
  return -1;
}

const char* explorer_name(ExplorerKind kind) {
  switch (kind) {
    case ExplorerKind::kRandom:
      return "random";
    case ExplorerKind::kLeastTried:
      return "least-tried";
    case ExplorerKind::kCurious:
      break;
  }
  return "curious";
}

ExplorerKind parse_explorer(std::string_view name) {
  for (ExplorerKind kind :
       {ExplorerKind::kCurious, ExplorerKind::kRandom, ExplorerKind::kLeastTried}) {
    if (name == explorer_name(kind)) return kind;
  }
  throw std::invalid_argument("unknown explorer '" + std::string(name) +
                              "'; valid names: curious, random, least-tried");
}

std::unique_ptr<Explorer> make_explorer(ExplorerKind kind, const StateSpace& space, uint64_t seed,
                                        const ValueIterationOptions& value_iteration) {
  switch (kind) {
    case ExplorerKind::kRandom:
      return std::make_unique<RandomExplorer>(space, seed);
    case ExplorerKind::kLeastTried:
      return std::make_unique<LeastTriedExplorer>(space, seed);
    case ExplorerKind::kCurious:
      break;
  }
  return std::make_unique<CuriousExplorer>(space, seed, value_iteration);
}

int RecordedExplorer::choose_action(int) {
  throw std::logic_error("explorer '" + name_ + "' is a record of a run; it cannot choose actions");
}

std::optional<GrowthEvent> observe_and_grow(Explorer& explorer, StateGrowth& growth, int s, int a,
                                            int s_next, std::span<const double> start,
                                            std::span<const double> final) {
  explorer.observe(s, a, s_next);
  std::optional<TransitionModel> grown;
  std::optional<GrowthEvent> event = growth.observe(explorer.model(), s, a, start, final, grown);
  if (grown) explorer.grow_to(std::move(*grown));
  return event;
}

std::unique_ptr<Explorer> make_explorer(std::string_view name, const StateSpace& space,
                                        uint64_t seed) {
  return make_explorer(parse_explorer(name), space, seed);
}

}  // namespace curious::agent
