#include "agent/explorer.h"

#include <algorithm>
#include <cmath>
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

std::string Explorer::save_state() const { return save_generator(rng_); }

void Explorer::restore_state(const std::string& state) {
  rng_ = restore_generator(state, "an explorer's generator");
}

CuriousExplorer::CuriousExplorer(const StateSpace& space, uint64_t seed,
                                 ValueIterationOptions options)
    : Explorer(space, seed), options_(options) {
  // Exploration maximises intrinsic reward; a goal would turn it into planning.
  if (options_.goal_state || !options_.goal_states.empty()) {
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

PigExplorer::PigExplorer(const StateSpace& space, uint64_t seed, PigOptions options)
    : Explorer(space, seed), options_(options) {
  gains_ = predicted_information_gains(model_, options_.alpha);  // checks alpha
  solve();
}

int PigExplorer::choose_action(int state) {
  if (!options_.planned) return greedy_action(space(), gains_, state, rng_);
  return greedy_action(space(), values_, state, rng_);
}

void PigExplorer::observe(int s, int a, int s_next) {
  model_.observe(s, a, s_next);
  // The other state-actions' counts, and so their PIG, did not change.
  gains_[space().state_action_index(s, a)] =
      predicted_information_gain(model_, s, a, options_.alpha);
  solve();
}

void PigExplorer::grow_to(TransitionModel grown) {
  Explorer::grow_to(std::move(grown));
  // The prior spreads over every state, so a new state changes every PIG.
  gains_ = predicted_information_gains(model_, options_.alpha);
  solve();
}

void PigExplorer::solve() {
  if (!options_.planned) return;
  estimated_value_iteration(model_, gains_,
                            {.alpha = options_.alpha,
                             .gamma = options_.gamma,
                             .delta = options_.delta,
                             .max_sweeps = options_.max_sweeps},
                            values_);
}

CountBonusExplorer::CountBonusExplorer(const StateSpace& space, uint64_t seed,
                                       CountBonusOptions options)
    : Explorer(space, seed), options_(options) {
  if (!(options_.beta > 0.0) || !std::isfinite(options_.beta)) {
    throw std::invalid_argument("count-bonus: beta must be finite and > 0, got " +
                                std::to_string(options_.beta));
  }
  if (!(options_.gamma >= 0.0 && options_.gamma < 1.0)) {
    throw std::invalid_argument("count-bonus: gamma must be in [0, 1), got " +
                                std::to_string(options_.gamma));
  }
  bonuses_from_tries();
  solve();
}

int CountBonusExplorer::choose_action(int state) {
  // The first of the largest, as numpy's argmax picks in the Python example: no tolerance and
  // no draw, so the two make the same choices bit for bit.
  const int k = space().num_actions(state);
  const double* qs = values_.state_action_values.data() + space().state_action_index(state, 0);
  return static_cast<int>(std::max_element(qs, qs + k) - qs);
}

void CountBonusExplorer::observe(int s, int a, int s_next) {
  model_.observe(s, a, s_next);
  bonuses_[space().state_action_index(s, a)] = options_.beta / std::sqrt(1.0 + model_.tries(s, a));
  solve();
}

void CountBonusExplorer::grow_to(TransitionModel grown) {
  Explorer::grow_to(std::move(grown));
  bonuses_from_tries();
  solve();
}

void CountBonusExplorer::bonuses_from_tries() {
  bonuses_.resize(space().num_state_actions());
  const std::span<const int> tries = model_.tries();
  for (size_t sa = 0; sa < bonuses_.size(); ++sa) {
    bonuses_[sa] = options_.beta / std::sqrt(1.0 + tries[sa]);
  }
}

void CountBonusExplorer::solve() {
  ValueIterationOptions options;
  options.gamma = options_.gamma;
  value_iteration(model_, bonuses_, options, values_);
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
    case ExplorerKind::kPig:
      return "pig";
    case ExplorerKind::kPigGreedy:
      return "pig-greedy";
    case ExplorerKind::kCountBonus:
      return "count-bonus";
    case ExplorerKind::kCurious:
      break;
  }
  return "curious";
}

ExplorerKind parse_explorer(std::string_view name) {
  std::string valid;
  for (ExplorerKind kind : kExplorerKinds) {
    if (name == explorer_name(kind)) return kind;
    valid += (valid.empty() ? "" : ", ") + std::string(explorer_name(kind));
  }
  throw std::invalid_argument("unknown explorer '" + std::string(name) +
                              "'; valid names: " + valid);
}

std::unique_ptr<Explorer> make_explorer(ExplorerKind kind, const StateSpace& space, uint64_t seed,
                                        const ValueIterationOptions& value_iteration) {
  switch (kind) {
    case ExplorerKind::kRandom:
      return std::make_unique<RandomExplorer>(space, seed);
    case ExplorerKind::kLeastTried:
      return std::make_unique<LeastTriedExplorer>(space, seed);
    case ExplorerKind::kPig:
      return std::make_unique<PigExplorer>(space, seed);
    case ExplorerKind::kPigGreedy:
      return std::make_unique<PigExplorer>(space, seed, PigOptions{.planned = false});
    case ExplorerKind::kCountBonus:
      return std::make_unique<CountBonusExplorer>(space, seed);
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
