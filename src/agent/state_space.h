// The discrete state-action space of the paper's section 2.2: m samples, each state the
// Voronoi region of its sample, each state connected by k actions to its k nearest other
// samples.
//
// Conventions:
//   - Coordinates are normalised per dimension: 0 is the lower limit, 1 the upper limit.
//     The agent layer never sees joint units; the caller maps to and from them.
//   - Distances are Euclidean in normalised coordinates.
//   - States are indexed 0..m-1 in sample order; actions of a state 0..k-1 in order of
//     increasing distance to their goal (ties: lower goal index first).
//   - State-actions have a dense index s * k + a (state_action_index), the index every
//     per-state-action vector in this layer uses.
// Invalid arguments throw std::invalid_argument with a one-line message.
#pragma once

#include <span>
#include <string>
#include <vector>

namespace curious::agent {

class StateSpace {
 public:
  // A lattice over [0,1]^dims: every combination of `fractions` in every dimension,
  // the last dimension varying fastest. k = -1 means 2^dims (a hypercube's vertex count).
  // dims 4 gives 81 states and 1296 state-actions; dims 3 gives 27 and 216.
  static StateSpace lattice(int dims, const std::vector<double>& fractions = {0.25, 0.5, 0.75},
                            int k = -1);

  // Any sample set: all of one dimensionality, inside [0,1], no duplicates, 1 <= k < m.
  static StateSpace from_samples(const std::vector<std::vector<double>>& samples, int k = -1);

  // A sample set from a text file: one sample per line, whitespace-separated normalised
  // coordinates; '#' starts a comment; blank lines are ignored. Problems throw
  // std::runtime_error naming the file and the line.
  static StateSpace from_file(const std::string& path, int k = -1);

  int dims() const { return dims_; }
  int num_states() const { return num_states_; }
  int num_actions(int s) const;
  int num_state_actions() const { return num_states_ * k_; }
  // Actions per state; the same for every state.
  int k() const { return k_; }

  // The sample of state s, dims() normalised coordinates.
  std::span<const double> sample(int s) const;
  // The state that action a of state s intends to reach.
  int goal(int s, int a) const;
  int state_action_index(int s, int a) const;
  // The state whose region contains `point` (nearest sample; ties: lowest index).
  // Points outside [0,1]^n are allowed: the regions cover all of R^n.
  int nearest_state(std::span<const double> point) const;

 private:
  StateSpace() = default;

  int dims_ = 0;
  int num_states_ = 0;
  int k_ = 0;
  std::vector<double> samples_;  // num_states_ x dims_, row-major
  std::vector<int> goals_;       // num_states_ x k_, row-major
};

}  // namespace curious::agent
