#include "agent/parent_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace curious::agent {
namespace {

// A product bigger than this would not be explored in any run's robot time, and its
// optimistic start alone would take gigabytes: refused rather than attempted.
constexpr long kMaxProductStates = 200'000;

std::string child_name(int c) { return "child " + std::to_string(c); }

void check_children(const std::vector<StateSpace>& children) {
  if (children.empty()) throw std::invalid_argument("ParentModel: no children");
  long states = 1;
  for (size_t c = 0; c < children.size(); ++c) {
    const StateSpace& space = children[c];
    if (space.states_added() > 0 || space.max_actions() != space.k()) {
      throw std::invalid_argument("ParentModel: " + child_name(static_cast<int>(c)) +
                                  " has a grown state space (states with more than k actions)");
    }
    states *= space.num_states();
    if (states > kMaxProductStates) {
      throw std::invalid_argument("ParentModel: the children's product has more than " +
                                  std::to_string(kMaxProductStates) + " states");
    }
  }
}

std::vector<int> strides_of(const std::vector<StateSpace>& children) {
  std::vector<int> stride(children.size(), 1);
  for (int c = static_cast<int>(children.size()) - 2; c >= 0; --c) {
    stride[c] = stride[c + 1] * children[c + 1].num_states();
  }
  return stride;
}

// The product space: samples side by side, goal lists one child's move at a time.
StateSpace product_space(const std::vector<StateSpace>& children, const std::vector<int>& stride) {
  const int m = stride[0] * children[0].num_states();
  std::vector<std::vector<double>> samples(m);
  std::vector<std::vector<int>> goals(m);
  int k = 0;
  for (const StateSpace& child : children) k += child.k();
  for (int x = 0; x < m; ++x) {
    goals[x].reserve(k);
    for (size_t c = 0; c < children.size(); ++c) {
      const StateSpace& child = children[c];
      const int s = (x / stride[c]) % child.num_states();
      const std::span<const double> sample = child.sample(s);
      samples[x].insert(samples[x].end(), sample.begin(), sample.end());
      for (int a = 0; a < child.k(); ++a) {
        goals[x].push_back(x + (child.goal(s, a) - s) * stride[c]);
      }
    }
  }
  return StateSpace::from_goals(samples, goals, Connectivity{.k = k, .ties = TieRule::kIndex});
}

}  // namespace

const char* interesting_by_name(InterestingBy by) {
  return by == InterestingBy::kTries ? "tries" : "reward";
}

InterestingBy parse_interesting_by(std::string_view name) {
  if (name == "tries") return InterestingBy::kTries;
  if (name == "reward") return InterestingBy::kReward;
  throw std::invalid_argument("unknown interesting rule '" + std::string(name) +
                              "' (known: tries, reward)");
}

std::vector<int> interesting_state_actions(const TransitionModel& child,
                                           const InterestingRule& rule) {
  if (!(rule.percentile >= 0.0 && rule.percentile <= 100.0)) {
    throw std::invalid_argument("interesting: percentile " + std::to_string(rule.percentile) +
                                " is not within 0..100");
  }
  const int n = child.space().num_state_actions();
  std::vector<double> values(n);
  for (int sa = 0; sa < n; ++sa) {
    values[sa] = rule.by == InterestingBy::kTries ? child.tries()[sa] : child.rewards()[sa];
  }
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  const double position = rule.percentile / 100.0 * (n - 1);
  const int low = static_cast<int>(std::floor(position));
  const int high = std::min(low + 1, n - 1);
  const double threshold = sorted[low] + (position - low) * (sorted[high] - sorted[low]);
  std::vector<int> chosen;
  for (int sa = 0; sa < n; ++sa) {
    if (values[sa] >= threshold && values[sa] > sorted.front()) chosen.push_back(sa);
  }
  return chosen;
}

ParentModel::ParentModel(std::vector<StateSpace> children,
                         std::vector<std::vector<int>> interesting)
    : children_((check_children(children), std::move(children))),
      interesting_(std::move(interesting)),
      stride_(strides_of(children_)),
      learned_(product_space(children_, stride_)) {
  if (interesting_.size() != children_.size()) {
    throw std::invalid_argument("ParentModel: " + std::to_string(interesting_.size()) +
                                " interesting sets for " + std::to_string(children_.size()) +
                                " children");
  }
  action_start_.assign(children_.size(), 0);
  for (size_t c = 1; c < children_.size(); ++c) {
    action_start_[c] = action_start_[c - 1] + children_[c - 1].k();
  }
  for (size_t c = 0; c < children_.size(); ++c) {
    const std::vector<int>& set = interesting_[c];
    const std::string who = "ParentModel: " + child_name(static_cast<int>(c));
    if (set.empty()) throw std::invalid_argument(who + " has no interesting state-action");
    for (size_t i = 0; i < set.size(); ++i) {
      if (set[i] < 0 || set[i] >= children_[c].num_state_actions()) {
        throw std::invalid_argument(who + ": interesting state-action " + std::to_string(set[i]) +
                                    " out of range");
      }
      if (i > 0 && set[i] <= set[i - 1]) {
        throw std::invalid_argument(who +
                                    ": interesting state-actions not ascending and "
                                    "distinct");
      }
    }
  }
  learned_.initialise_optimistic();
  const StateSpace& product = learned_.space();
  is_learned_.assign(product.num_state_actions(), 0);
  for (int x = 0; x < product.num_states(); ++x) {
    for (int a = 0; a < product.num_actions(x); ++a) {
      const ChildAction ca = child_action(x, a);
      const int s = (x / stride_[ca.child]) % children_[ca.child].num_states();
      const int child_sa = children_[ca.child].state_action_index(s, ca.action);
      const std::vector<int>& set = interesting_[ca.child];
      if (std::binary_search(set.begin(), set.end(), child_sa)) {
        const int sa = product.state_action_index(x, a);
        is_learned_[sa] = 1;
        learned_list_.push_back(sa);
      }
    }
  }
}

const StateSpace& ParentModel::child_space(int c) const {
  if (c < 0 || c >= num_children()) {
    throw std::invalid_argument("ParentModel: " + child_name(c) + " out of range");
  }
  return children_[c];
}

std::span<const int> ParentModel::interesting(int c) const {
  child_space(c);
  return interesting_[c];
}

int ParentModel::product_state(std::span<const int> child_states) const {
  if (child_states.size() != children_.size()) {
    throw std::invalid_argument("ParentModel: " + std::to_string(child_states.size()) +
                                " child states for " + std::to_string(children_.size()) +
                                " children");
  }
  int x = 0;
  for (size_t c = 0; c < children_.size(); ++c) {
    if (child_states[c] < 0 || child_states[c] >= children_[c].num_states()) {
      throw std::invalid_argument("ParentModel: " + child_name(static_cast<int>(c)) + " state " +
                                  std::to_string(child_states[c]) + " out of range");
    }
    x += child_states[c] * stride_[c];
  }
  return x;
}

std::vector<int> ParentModel::child_states(int x) const {
  if (x < 0 || x >= space().num_states()) {
    throw std::invalid_argument("ParentModel: product state " + std::to_string(x) +
                                " out of range");
  }
  std::vector<int> states(children_.size());
  for (size_t c = 0; c < children_.size(); ++c) {
    states[c] = (x / stride_[c]) % children_[c].num_states();
  }
  return states;
}

ParentModel::ChildAction ParentModel::child_action(int x, int a) const {
  if (x < 0 || x >= space().num_states() || a < 0 || a >= space().num_actions(x)) {
    throw std::invalid_argument("ParentModel: no action " + std::to_string(a) +
                                " of product state " + std::to_string(x));
  }
  int c = num_children() - 1;
  while (a < action_start_[c]) --c;
  return {c, a - action_start_[c]};
}

bool ParentModel::learned(int x, int a) const {
  child_action(x, a);
  return is_learned_[space().state_action_index(x, a)] != 0;
}

double ParentModel::observe(int x, int a, int x_next) {
  if (!learned(x, a)) {
    if (x_next < 0 || x_next >= space().num_states()) {
      throw std::invalid_argument("ParentModel: product state " + std::to_string(x_next) +
                                  " out of range");
    }
    return 0.0;
  }
  return learned_.observe(x, a, x_next);
}

std::vector<double> ParentModel::rewards() const {
  const std::span<const double> own = learned_.rewards();
  std::vector<double> out(own.size(), 0.0);
  for (int sa : learned_list_) out[sa] = own[sa];
  return out;
}

TransitionModel ParentModel::product_model(std::span<const TransitionModel* const> children) const {
  if (children.size() != children_.size()) {
    throw std::invalid_argument("ParentModel: " + std::to_string(children.size()) +
                                " child models for " + std::to_string(children_.size()) +
                                " children");
  }
  for (size_t c = 0; c < children_.size(); ++c) {
    const StateSpace& space = children[c]->space();
    const StateSpace& own = children_[c];
    bool same =
        space.num_states() == own.num_states() && space.k() == own.k() && space.states_added() == 0;
    for (int s = 0; same && s < own.num_states(); ++s) {
      for (int a = 0; same && a < own.k(); ++a) same = space.goal(s, a) == own.goal(s, a);
    }
    if (!same) {
      throw std::invalid_argument("ParentModel: the model of " + child_name(static_cast<int>(c)) +
                                  " is not on its space");
    }
  }
  const StateSpace& product = space();
  const int n = product.num_state_actions();
  std::vector<std::vector<Bin>> outcomes(n);
  std::vector<int> tries(n, 0);
  std::vector<double> rewards = this->rewards();
  for (int x = 0; x < product.num_states(); ++x) {
    for (int a = 0; a < product.num_actions(x); ++a) {
      const int sa = product.state_action_index(x, a);
      if (is_learned_[sa]) {
        const std::span<const Bin> own = learned_.outcomes(sa);
        outcomes[sa].assign(own.begin(), own.end());
        tries[sa] = learned_.tries()[sa];
        continue;
      }
      const ChildAction ca = child_action(x, a);
      const int s = (x / stride_[ca.child]) % children_[ca.child].num_states();
      const TransitionModel& child = *children[ca.child];
      for (const Bin& bin : child.outcomes(s, ca.action)) {
        outcomes[sa].push_back({x + (bin.state - s) * stride_[ca.child], bin.count});
      }
      tries[sa] = child.tries(s, ca.action);
    }
  }
  const std::span<const int> visits = learned_.visits();
  return TransitionModel(product, std::move(outcomes), std::move(tries), std::move(rewards),
                         std::vector<int>(visits.begin(), visits.end()));
}

}  // namespace curious::agent
