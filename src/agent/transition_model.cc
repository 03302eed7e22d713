#include "agent/transition_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace curious::agent {

double kl_divergence(std::span<const double> p_counts, std::span<const double> t_counts) {
  if (p_counts.size() != t_counts.size()) {
    throw std::invalid_argument("kl_divergence: P has " + std::to_string(p_counts.size()) +
                                " components, T has " + std::to_string(t_counts.size()));
  }
  if (p_counts.empty()) throw std::invalid_argument("kl_divergence: empty distributions");
  double p_total = 0.0;
  double t_total = 0.0;
  for (size_t j = 0; j < p_counts.size(); ++j) {
    if (!(p_counts[j] > 0.0) || !(t_counts[j] > 0.0) || !std::isfinite(p_counts[j]) ||
        !std::isfinite(t_counts[j])) {
      throw std::invalid_argument("kl_divergence: component " + std::to_string(j) +
                                  " is not a positive finite count");
    }
    p_total += p_counts[j];
    t_total += t_counts[j];
  }
  double sum = 0.0;
  for (size_t j = 0; j < p_counts.size(); ++j) {
    const double p = p_counts[j] / p_total;
    const double t = t_counts[j] / t_total;
    sum += p * std::log(p / t);
  }
  return sum;
}

TransitionModel::TransitionModel(StateSpace space)
    : space_(std::move(space)),
      outcomes_(space_.num_state_actions()),
      totals_(space_.num_state_actions(), 0),
      rewards_(space_.num_state_actions(), 0.0),
      tries_(space_.num_state_actions(), 0),
      visits_(space_.num_states(), 0) {}

TransitionModel::TransitionModel(StateSpace space, std::vector<std::vector<Bin>> outcomes,
                                 std::vector<int> tries, std::vector<double> rewards,
                                 std::vector<int> visits)
    : space_(std::move(space)),
      outcomes_(std::move(outcomes)),
      totals_(space_.num_state_actions(), 0),
      rewards_(std::move(rewards)),
      tries_(std::move(tries)),
      visits_(std::move(visits)) {
  const size_t n = space_.num_state_actions();
  const auto size_error = [](const char* what, size_t got, size_t want) {
    return std::invalid_argument("TransitionModel: " + std::string(what) + " has " +
                                 std::to_string(got) + " entries, expected " +
                                 std::to_string(want));
  };
  if (outcomes_.size() != n) throw size_error("outcomes", outcomes_.size(), n);
  if (tries_.size() != n) throw size_error("tries", tries_.size(), n);
  if (rewards_.size() != n) throw size_error("rewards", rewards_.size(), n);
  if (visits_.size() != static_cast<size_t>(space_.num_states())) {
    throw size_error("visits", visits_.size(), space_.num_states());
  }
  for (size_t sa = 0; sa < n; ++sa) {
    // Made only for a message: a product model of 52 488 state-actions is restored at every
    // parent decision (agent/parent_model.h).
    const auto where = [sa] {
      return "TransitionModel: state-action " + std::to_string(sa) + ": ";
    };
    for (size_t i = 0; i < outcomes_[sa].size(); ++i) {
      const Bin& bin = outcomes_[sa][i];
      if (bin.state < 0 || bin.state >= space_.num_states()) {
        throw std::invalid_argument(where() + "outcome state " + std::to_string(bin.state) +
                                    " out of range");
      }
      // Bounded so that a state-action's total stays far inside int (a hand-made file
      // could otherwise overflow it).
      if (bin.count < 1 || bin.count > 100'000'000) {
        throw std::invalid_argument(where() + "bin count " + std::to_string(bin.count) +
                                    " must be within 1..100000000");
      }
      for (size_t j = 0; j < i; ++j) {
        if (outcomes_[sa][j].state == bin.state) {
          throw std::invalid_argument(where() + "outcome state " + std::to_string(bin.state) +
                                      " has two bins");
        }
      }
      totals_[sa] += bin.count;
    }
    if (tries_[sa] < 0) throw std::invalid_argument(where() + "negative tries");
    if (!std::isfinite(rewards_[sa])) throw std::invalid_argument(where() + "reward not finite");
  }
  for (int v : visits_) {
    if (v < 0) throw std::invalid_argument("TransitionModel: negative visits");
  }
}

void TransitionModel::initialise_optimistic() {
  for (int s = 0; s < space_.num_states(); ++s) {
    for (int a = 0; a < space_.num_actions(s); ++a) initialise_optimistic(s, a);
  }
}

void TransitionModel::initialise_optimistic(int s, int a) {
  const int sa = space_.state_action_index(s, a);
  update_distribution(sa, s);
  update_distribution(sa, space_.goal(s, a));
}

TransitionModel TransitionModel::grown_to(StateSpace grown) const {
  const int m = space_.num_states();
  bool extends =
      grown.dims() == space_.dims() && grown.num_states() >= m && grown.k() == space_.k();
  for (int s = 0; extends && s < m; ++s) {
    extends = grown.num_actions(s) >= space_.num_actions(s) &&
              std::equal(space_.sample(s).begin(), space_.sample(s).end(), grown.sample(s).begin());
    for (int a = 0; extends && a < space_.num_actions(s); ++a) {
      extends = grown.goal(s, a) == space_.goal(s, a);
    }
  }
  if (!extends) {
    throw std::invalid_argument("TransitionModel::grown_to: not a space grown from this one's");
  }
  TransitionModel model(std::move(grown));
  const StateSpace& space = model.space_;
  for (int s = 0; s < space.num_states(); ++s) {
    for (int a = 0; a < space.num_actions(s); ++a) {
      if (s >= m || a >= space_.num_actions(s)) {
        model.initialise_optimistic(s, a);
        continue;
      }
      const int from = space_.state_action_index(s, a);
      const int to = space.state_action_index(s, a);
      model.outcomes_[to] = outcomes_[from];
      model.totals_[to] = totals_[from];
      model.rewards_[to] = rewards_[from];
      model.tries_[to] = tries_[from];
    }
  }
  std::copy(visits_.begin(), visits_.end(), model.visits_.begin());
  return model;
}

void TransitionModel::recount(int s, int a, std::span<const int> outcomes, StartUp start) {
  const int sa = space_.state_action_index(s, a);
  for (int s_next : outcomes) check_state(s_next);
  outcomes_[sa].clear();
  totals_[sa] = 0;
  rewards_[sa] = 0.0;
  if (start == StartUp::kStayedThenGoal) {
    initialise_optimistic(s, a);
  } else {
    update_distribution(sa, s);
  }
  for (int s_next : outcomes) update_distribution(sa, s_next);
  tries_[sa] = static_cast<int>(outcomes.size());
}

void TransitionModel::move_visit(int from, int to) {
  check_state(from);
  check_state(to);
  if (visits_[from] < 1) {
    throw std::invalid_argument("TransitionModel::move_visit: state " + std::to_string(from) +
                                " has no visit to move");
  }
  --visits_[from];
  ++visits_[to];
}

double TransitionModel::observe(int s, int a, int s_next) {
  const int sa = space_.state_action_index(s, a);
  check_state(s_next);
  ++tries_[sa];
  ++visits_[s_next];
  return update_distribution(sa, s_next);
}

double TransitionModel::update_distribution(int state_action, int s_next) {
  std::vector<Bin>& bins = outcomes_[state_action];
  Bin* bin = nullptr;
  for (Bin& b : bins) {
    if (b.state == s_next) bin = &b;
  }
  if (bin == nullptr) {
    bins.push_back({s_next, 1});
    ++totals_[state_action];
    bin = &bins.back();
  }
  // P differs from T only in the observed bin, so D_KL(P||T) has a closed form:
  // with N = T's total and c the observed bin's count, every other component shrinks by
  // the same ratio N / (N + 1). That keeps an observation O(bins) without copying P.
  const double n = totals_[state_action];
  const double c = bin->count;
  const double others = (n - c) / (n + 1.0);
  const double observed = (c + 1.0) / (n + 1.0);
  double reward = observed * std::log(observed / (c / n));
  if (others > 0.0) reward += others * std::log(n / (n + 1.0));
  ++bin->count;
  ++totals_[state_action];
  rewards_[state_action] = reward;
  return reward;
}

void TransitionModel::check_state(int s) const { space_.num_actions(s); }

double TransitionModel::probability(int s, int a, int s_next) const {
  const int sa = space_.state_action_index(s, a);
  check_state(s_next);
  for (const Bin& bin : outcomes_[sa]) {
    if (bin.state == s_next) return static_cast<double>(bin.count) / totals_[sa];
  }
  return 0.0;
}

std::span<const Bin> TransitionModel::outcomes(int s, int a) const {
  return outcomes_[space_.state_action_index(s, a)];
}

double TransitionModel::reward(int s, int a) const {
  return rewards_[space_.state_action_index(s, a)];
}

int TransitionModel::tries(int s, int a) const { return tries_[space_.state_action_index(s, a)]; }

int TransitionModel::visits(int s) const {
  check_state(s);
  return visits_[s];
}

}  // namespace curious::agent
