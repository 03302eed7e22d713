#include "agent/parent_explorer.h"

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "agent/portable_random.h"

namespace curious::agent {

const char* parent_explorer_name(ParentExplorerKind kind) {
  return kind == ParentExplorerKind::kCurious ? "curious" : "random";
}

ParentExplorerKind parse_parent_explorer(std::string_view name) {
  if (name == "curious") return ParentExplorerKind::kCurious;
  if (name == "random") return ParentExplorerKind::kRandom;
  throw std::invalid_argument("unknown parent explorer '" + std::string(name) +
                              "' (known: curious, random)");
}

ParentExplorer::ParentExplorer(ParentExplorerKind kind, std::uint64_t seed,
                               ValueIterationOptions options)
    : kind_(kind), options_(options), rng_(seed) {
  // Exploring maximises intrinsic reward; a goal would make it planning.
  if (options_.goal_state || !options_.goal_states.empty()) {
    throw std::invalid_argument("ParentExplorer: options must not set a goal");
  }
}

int ParentExplorer::choose_action(const ParentModel& parent,
                                  std::span<const TransitionModel* const> children, int x) {
  const StateSpace& space = parent.space();
  if (x < 0 || x >= space.num_states()) {
    throw std::invalid_argument("ParentExplorer: product state " + std::to_string(x) +
                                " out of range");
  }
  if (kind_ == ParentExplorerKind::kRandom) return uniform_index(rng_, space.num_actions(x));
  const TransitionModel product = parent.product_model(children);
  const std::vector<double> rewards = parent.rewards();
  value_iteration(product, rewards, options_, values_);
  return greedy_action(space, values_, x, rng_);
}

std::string ParentExplorer::save_state() const { return save_generator(rng_); }

void ParentExplorer::restore_state(const std::string& state) {
  rng_ = restore_generator(state, "the parent explorer's generator");
}

}  // namespace curious::agent
