#include "agent/incremental_value_iteration.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace curious::agent {

IncrementalValueIteration::IncrementalValueIteration(const TransitionModel& model,
                                                     std::span<const double> reward,
                                                     const ValueIterationOptions& options)
    : options_(options) {
  if (options_.goal_state || !options_.goal_states.empty()) {
    throw std::invalid_argument("IncrementalValueIteration: options must not set a goal_state");
  }
  if (!(options_.gamma < 1.0)) {
    throw std::invalid_argument("IncrementalValueIteration: gamma must be below 1 for its bound");
  }
  value_iteration(model, reward, options_, values_);
  const StateSpace& space = model.space();
  const int m = space.num_states();
  const int n = space.num_state_actions();
  const std::span<const int> offsets = space.action_offsets();
  state_of_.resize(n);
  for (int s = 0; s < m; ++s)
    std::fill(state_of_.begin() + offsets[s], state_of_.begin() + offsets[s + 1], s);
  propagated_ = values_.state_values;
  best_.assign(m, 0);
  registered_.assign(n, 0);
  reached_by_.assign(m, {});
  for (int sa = 0; sa < n; ++sa) register_outcomes(model, sa);
  // The invariant: Q is the backup of W. Then V = max Q, and whatever is still due is
  // propagated.
  for (int sa = 0; sa < n; ++sa) values_.state_action_values[sa] = backup(model, reward, sa);
  for (int s = 0; s < m; ++s) {
    best_[s] = best_action(offsets, s);
    values_.state_values[s] = values_.state_action_values[offsets[s] + best_[s]];
    const double due = std::abs(values_.state_values[s] - propagated_[s]);
    if (due >= options_.delta) queue_.emplace_back(due, s);
  }
  std::make_heap(queue_.begin(), queue_.end());
  propagate(model, reward);
}

double IncrementalValueIteration::bound() const {
  return 2.0 * options_.gamma * options_.delta / (1.0 - options_.gamma);
}

double IncrementalValueIteration::backup(const TransitionModel& model,
                                         std::span<const double> reward, int sa) const {
  double expected = 0.0;
  const int total = model.total_count(sa);
  if (total > 0) {
    double sum = 0.0;
    for (const Bin& bin : model.outcomes(sa))
      sum += bin.count * (options_.gamma * propagated_[bin.state]);
    expected = sum / total;
  }
  return reward[sa] + expected;
}

void IncrementalValueIteration::register_outcomes(const TransitionModel& model, int sa) {
  const auto bins = model.outcomes(sa);
  for (size_t i = registered_[sa]; i < bins.size(); ++i) reached_by_[bins[i].state].push_back(sa);
  registered_[sa] = static_cast<std::uint32_t>(bins.size());
}

int IncrementalValueIteration::best_action(std::span<const int> offsets, int s) const {
  const double* q = values_.state_action_values.data() + offsets[s];
  return static_cast<int>(std::max_element(q, q + (offsets[s + 1] - offsets[s])) - q);
}

void IncrementalValueIteration::refresh(std::span<const int> offsets, int sa) {
  const int s = state_of_[sa];
  const int a = sa - offsets[s];
  const double* q = values_.state_action_values.data() + offsets[s];
  double& v = values_.state_values[s];
  if (q[a] > v) {
    v = q[a];
    best_[s] = a;
  } else if (best_[s] == a && q[a] < v) {
    best_[s] = best_action(offsets, s);
    v = q[best_[s]];
  } else {
    return;
  }
  const double due = std::abs(v - propagated_[s]);
  if (due >= options_.delta) {
    queue_.emplace_back(due, s);
    std::push_heap(queue_.begin(), queue_.end());
  }
}

void IncrementalValueIteration::sweep(const TransitionModel& model,
                                      std::span<const double> reward) {
  queue_.clear();
  const int m = static_cast<int>(propagated_.size());
  const int n = static_cast<int>(values_.state_action_values.size());
  const std::span<const int> offsets = model.space().action_offsets();
  for (;;) {
    // W is the last sweep's V; the stop is the full solve's rule on this sweep's change,
    // and leaves every |V - W| below delta, as the queue's stop does.
    propagated_ = values_.state_values;
    for (int sa = 0; sa < n; ++sa) values_.state_action_values[sa] = backup(model, reward, sa);
    double change = 0.0;
    for (int s = 0; s < m; ++s) {
      best_[s] = best_action(offsets, s);
      values_.state_values[s] = values_.state_action_values[offsets[s] + best_[s]];
      change = std::max(change, std::abs(values_.state_values[s] - propagated_[s]));
    }
    ++last_sweeps_;
    // The full solve's cap too: with gamma near 1 and a tiny delta a solve can take
    // longer than anyone waits. The bound then no longer holds (converged() says so).
    if (change < options_.delta) return;
    if (last_sweeps_ >= options_.max_sweeps) {
      converged_ = false;
      return;
    }
  }
}

void IncrementalValueIteration::propagate(const TransitionModel& model,
                                          std::span<const double> reward) {
  last_propagations_ = 0;
  last_sweeps_ = 0;
  converged_ = true;
  // Small changes propagate through a few states. A change that reaches most of the space
  // (every value falling as the last untried actions are used up) would take the queue
  // many passes over each state in steps of delta; past one sweep's worth of work, sweeps
  // from the current values finish it, so an update never costs much more than a full
  // solve, and usually far less.
  const std::size_t budget = values_.state_action_values.size();
  std::size_t work = 0;
  while (!queue_.empty()) {
    if (work > budget) return sweep(model, reward);
    std::pop_heap(queue_.begin(), queue_.end());
    const int s = queue_.back().second;
    queue_.pop_back();
    const double change = values_.state_values[s] - propagated_[s];
    // A stale entry: s was propagated since, or has moved back within delta.
    if (std::abs(change) < options_.delta) continue;
    propagated_[s] = values_.state_values[s];
    ++last_propagations_;
    work += reached_by_[s].size();
    for (int sa : reached_by_[s]) {
      int count = 0;
      for (const Bin& bin : model.outcomes(sa)) {
        if (bin.state == s) count = bin.count;
      }
      values_.state_action_values[sa] += options_.gamma * change * count / model.total_count(sa);
      refresh(model.space().action_offsets(), sa);
    }
  }
}

void IncrementalValueIteration::update(const TransitionModel& model, std::span<const double> reward,
                                       int state_action) {
  if (state_action < 0 || state_action >= model.space().num_state_actions() ||
      reward.size() != values_.state_action_values.size()) {
    throw std::invalid_argument("IncrementalValueIteration: not the model it was made from");
  }
  register_outcomes(model, state_action);
  values_.state_action_values[state_action] = backup(model, reward, state_action);
  refresh(model.space().action_offsets(), state_action);
  propagate(model, reward);
}

std::uint64_t IncrementalValueIteration::digest() const {
  // FNV-1a over the bits of Q and W, which determine everything else.
  std::uint64_t h = 0xcbf29ce484222325ull;
  auto add = [&](const std::vector<double>& values) {
    for (double x : values) {
      std::uint64_t bits;
      std::memcpy(&bits, &x, sizeof bits);
      h = (h ^ bits) * 0x100000001b3ull;
    }
  };
  add(values_.state_action_values);
  add(propagated_);
  return h;
}

}  // namespace curious::agent
