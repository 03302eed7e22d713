// Value iteration kept up to date one observation at a time: prioritized sweeping (Moore &
// Atkeson 1993) over the same Bellman equation as value_iteration (Algorithm 3),
//
//   Q(s,a) = R(s,a) + gamma * sum_{s'} T(s,a,s') W(s'),   V(s) = max_a Q(s,a),
//
// where W(s') is the value of s' last propagated to the state-actions that can reach it.
// One observation changes one state-action's distribution and reward: its Q is recomputed,
// and a state whose V moved away from its W by `delta` or more is queued, largest first;
// taking it from the queue sets W = V and adds the change to every state-action that has
// it as an outcome. The update stops when every |V(s) - W(s)| < delta: the paper's
// stopping rule (no pending change of delta or more), applied to the changes still to
// propagate instead of to a whole sweep. An update whose changes spread over most of the
// space ends instead with synchronous sweeps from the current values, under the same rule.
//
// The bound (gamma < 1). At the stop, W is within delta of its Bellman backup everywhere,
// so ||W - V*|| <= delta / (1 - gamma) and ||Q - Q*|| <= gamma delta / (1 - gamma). The
// full solve stops when a sweep changed no Q by delta, so its Q is within the same
// gamma delta / (1 - gamma) of Q*. The two are therefore within
//
//   bound() = 2 gamma delta / (1 - gamma)     (0.018 for gamma 0.9, delta 0.001)
//
// of each other after every update. The bound is tight in practice: the full solve starts
// from zero and stops below Q*, the incremental one starts from the last values, which are
// above the new ones while rewards decay, and stops above it; gaps of 0.017 are met. Late
// in a run, when values are small, the two may then pick different actions where theirs
// are within the bound (docs/results.md).
//
// The values depend on the order of the observations, not only on the model they give,
// and are the same bit for bit for the same sequence: a resumed run replays its
// observations and gets them back (digest() checks it against the checkpoint).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "agent/value_iteration.h"

namespace curious::agent {

class IncrementalValueIteration {
 public:
  // Solves `model` with `reward` from zero (value_iteration, the reference), then makes
  // the invariant hold. options.goal_state and goal_states must be unset. Throws
  // std::invalid_argument.
  IncrementalValueIteration(const TransitionModel& model, std::span<const double> reward,
                            const ValueIterationOptions& options);

  // After one observation of `state_action` (TransitionModel::observe) and the change of
  // its reward: recomputes its Q and propagates until the stopping rule holds. `model`
  // and `reward` must be the ones the values were made from, each changed only there.
  void update(const TransitionModel& model, std::span<const double> reward, int state_action);

  // Q as state_action_values and V as state_values, for greedy_action.
  const ValueIterationResult& values() const { return values_; }
  // The guaranteed max |Q - Q_full| after every update (see the header comment).
  double bound() const;
  // States taken from the queue by the last update, and the sweeps it ended with (0 but
  // for an update whose changes reached most of the space).
  int last_propagations() const { return last_propagations_; }
  int last_sweeps() const { return last_sweeps_; }
  // False when the last update's sweeps ran out of options.max_sweeps before the
  // stopping rule held; bound() then does not hold.
  bool converged() const { return converged_; }
  // A hash of every value's bits: equal for the same observations in the same order.
  std::uint64_t digest() const;

 private:
  // Q(s,a) from W, exactly as the full solve's sweep computes it.
  double backup(const TransitionModel& model, std::span<const double> reward, int sa) const;
  // Keeps V(s) = max_a Q(s,a) after Q(s, a) changed (sa its dense index), and queues s
  // if it is due. `offsets` are the model's space's (StateSpace::action_offsets), read
  // from it rather than kept: the space is the model's to own.
  void refresh(std::span<const int> offsets, int sa);
  // argmax_a Q(s,a), the first of equals.
  int best_action(std::span<const int> offsets, int s) const;
  // Records the outcomes of sa that are not yet listed as its successors.
  void register_outcomes(const TransitionModel& model, int sa);
  void propagate(const TransitionModel& model, std::span<const double> reward);
  // Synchronous sweeps from the current values until the stopping rule holds.
  void sweep(const TransitionModel& model, std::span<const double> reward);

  ValueIterationOptions options_;
  std::vector<int> state_of_;  // per state-action: its state, the offsets' inverse
  ValueIterationResult values_;
  std::vector<double> propagated_;             // W, per state
  std::vector<int> best_;                      // argmax_a Q(s,a), per state
  std::vector<std::uint32_t> registered_;      // outcomes of each state-action listed so far
  std::vector<std::vector<int>> reached_by_;   // per state s': state-actions with s' an outcome
  std::vector<std::pair<double, int>> queue_;  // a max-heap of (|V - W|, state), lazily pruned
  int last_propagations_ = 0;
  int last_sweeps_ = 0;
  bool converged_ = true;
};

}  // namespace curious::agent
