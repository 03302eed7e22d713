// How the parent agent chooses its next action (docs/design-notes.md "Hierarchy"): curious,
// greedy on value iteration over the product model with the parent's intrinsic rewards on
// its learned state-actions and 0 on the others (the boring moves are how it gets to the
// interesting ones), or random, uniform over the product state's actions: the null.
//
// The model is made afresh from the children's current models at every choice
// (ParentModel::product_model), so nothing here is kept in step with them. All randomness
// comes from the seed: the same seed, models and observations give the same choices.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <string_view>

#include "agent/parent_model.h"
#include "agent/value_iteration.h"

namespace curious::agent {

enum class ParentExplorerKind { kCurious, kRandom };
// "curious" or "random"; parse_parent_explorer throws std::invalid_argument for others.
const char* parent_explorer_name(ParentExplorerKind kind);
ParentExplorerKind parse_parent_explorer(std::string_view name);

class ParentExplorer {
 public:
  // options: value iteration's, without a goal (std::invalid_argument otherwise).
  ParentExplorer(ParentExplorerKind kind, std::uint64_t seed, ValueIterationOptions options = {});

  ParentExplorerKind kind() const { return kind_; }
  // The parent action to try from product state x, in [0, parent.space().num_actions(x)).
  // children: the children's current models, in the parent's order.
  int choose_action(const ParentModel& parent, std::span<const TransitionModel* const> children,
                    int x);

  // The generator's state, for a checkpoint; the values are a function of the models.
  std::string save_state() const;
  // Throws std::invalid_argument for bytes that are not such a state.
  void restore_state(const std::string& state);

 private:
  ParentExplorerKind kind_;
  ValueIterationOptions options_;
  std::mt19937_64 rng_;
  ValueIterationResult values_;  // reused between choices
};

}  // namespace curious::agent
