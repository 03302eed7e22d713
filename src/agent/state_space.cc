#include "agent/state_space.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace curious::agent {
namespace {

double squared_distance(std::span<const double> a, std::span<const double> b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double d = a[i] - b[i];
    sum += d * d;
  }
  return sum;
}

// 2^dims, or an error when that many neighbours cannot be asked for.
int default_k(int dims) {
  if (dims >= 31) {
    throw std::invalid_argument("StateSpace: default k = 2^" + std::to_string(dims) +
                                " does not fit; pass k explicitly");
  }
  return 1 << dims;
}

// A sample's own problems, without the context (index or file line) the caller adds.
// Returns an empty string when the sample is fine.
std::string sample_problem(const std::vector<double>& sample, size_t dims) {
  if (sample.size() != dims) {
    return "has " + std::to_string(sample.size()) + " coordinates, expected " +
           std::to_string(dims);
  }
  for (size_t i = 0; i < sample.size(); ++i) {
    if (!std::isfinite(sample[i]) || sample[i] < 0.0 || sample[i] > 1.0) {
      std::ostringstream out;
      out << "coordinate " << i << " is " << sample[i] << ", outside [0,1]";
      return out.str();
    }
  }
  return {};
}

}  // namespace

StateSpace StateSpace::lattice(int dims, const std::vector<double>& fractions, int k) {
  if (dims < 1) {
    throw std::invalid_argument("StateSpace::lattice: dims must be >= 1, got " +
                                std::to_string(dims));
  }
  if (fractions.empty()) {
    throw std::invalid_argument("StateSpace::lattice: fractions must not be empty");
  }
  const double count = std::pow(static_cast<double>(fractions.size()), dims);
  if (count > 1e7) {
    throw std::invalid_argument("StateSpace::lattice: " + std::to_string(fractions.size()) + "^" +
                                std::to_string(dims) + " samples is too many");
  }
  const int m = static_cast<int>(count);
  std::vector<std::vector<double>> samples(m, std::vector<double>(dims));
  for (int j = 0; j < m; ++j) {
    int rest = j;
    for (int d = dims - 1; d >= 0; --d) {
      samples[j][d] = fractions[rest % fractions.size()];
      rest /= static_cast<int>(fractions.size());
    }
  }
  return from_samples(samples, k);
}

StateSpace StateSpace::from_samples(const std::vector<std::vector<double>>& samples, int k) {
  if (samples.empty()) {
    throw std::invalid_argument("StateSpace: no samples");
  }
  const size_t dims = samples[0].size();
  if (dims == 0) {
    throw std::invalid_argument("StateSpace: samples have no coordinates");
  }
  for (size_t j = 0; j < samples.size(); ++j) {
    if (std::string problem = sample_problem(samples[j], dims); !problem.empty()) {
      throw std::invalid_argument("StateSpace: sample " + std::to_string(j) + " " + problem);
    }
  }
  const int m = static_cast<int>(samples.size());
  if (k == -1) k = default_k(static_cast<int>(dims));
  if (k < 1 || k >= m) {
    throw std::invalid_argument("StateSpace: k = " + std::to_string(k) +
                                " must be in [1, m-1] with m = " + std::to_string(m) + " samples");
  }

  StateSpace space;
  space.dims_ = static_cast<int>(dims);
  space.num_states_ = m;
  space.k_ = k;
  space.samples_.reserve(m * dims);
  for (const auto& sample : samples) {
    space.samples_.insert(space.samples_.end(), sample.begin(), sample.end());
  }

  // Exact duplicates would make two states share one region, leaving one unreachable.
  for (int i = 0; i < m; ++i) {
    for (int j = i + 1; j < m; ++j) {
      if (samples[i] == samples[j]) {
        throw std::invalid_argument("StateSpace: sample " + std::to_string(j) +
                                    " duplicates sample " + std::to_string(i));
      }
    }
  }

  space.goals_.resize(static_cast<size_t>(m) * k);
  std::vector<int> order(m - 1);
  std::vector<double> distance(m);
  for (int s = 0; s < m; ++s) {
    for (int j = 0; j < m; ++j) distance[j] = squared_distance(space.sample(s), space.sample(j));
    int n = 0;
    for (int j = 0; j < m; ++j) {
      if (j != s) order[n++] = j;
    }
    // Sorting by (distance, index) makes equidistant neighbours, as on a lattice,
    // resolve the same way on every platform.
    std::partial_sort(order.begin(), order.begin() + k, order.end(), [&](int a, int b) {
      return distance[a] != distance[b] ? distance[a] < distance[b] : a < b;
    });
    std::copy(order.begin(), order.begin() + k, space.goals_.begin() + static_cast<size_t>(s) * k);
  }
  return space;
}

StateSpace StateSpace::from_file(const std::string& path, int k) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<std::vector<double>> samples;
  std::vector<int> sample_lines;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string where = path + ":" + std::to_string(line_number) + ": ";
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream fields(line);
    std::vector<double> sample;
    std::string field;
    while (fields >> field) {
      size_t used = 0;
      double value = 0.0;
      try {
        value = std::stod(field, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != field.size()) {
        throw std::runtime_error(where + "'" + field + "' is not a number");
      }
      sample.push_back(value);
    }
    if (sample.empty()) continue;
    const size_t dims = samples.empty() ? sample.size() : samples[0].size();
    if (std::string problem = sample_problem(sample, dims); !problem.empty()) {
      throw std::runtime_error(where + "sample " + problem +
                               (samples.empty() ? ""
                                                : " (line " + std::to_string(sample_lines[0]) +
                                                      " sets the dimensionality)"));
    }
    for (size_t j = 0; j < samples.size(); ++j) {
      if (samples[j] == sample) {
        throw std::runtime_error(where + "duplicates the sample on line " +
                                 std::to_string(sample_lines[j]));
      }
    }
    samples.push_back(std::move(sample));
    sample_lines.push_back(line_number);
  }
  if (in.bad()) throw std::runtime_error(path + ": read error");
  if (samples.empty()) throw std::runtime_error(path + ": no samples");
  const int m = static_cast<int>(samples.size());
  int effective_k = k;
  if (effective_k == -1) {
    try {
      effective_k = default_k(static_cast<int>(samples[0].size()));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(path + ": " + e.what());
    }
  }
  if (effective_k < 1 || effective_k >= m) {
    throw std::runtime_error(path + ": k = " + std::to_string(effective_k) +
                             " needs more than k samples, the file has " + std::to_string(m));
  }
  return from_samples(samples, effective_k);
}

int StateSpace::num_actions(int s) const {
  if (s < 0 || s >= num_states_) {
    throw std::invalid_argument("StateSpace: state " + std::to_string(s) + " out of range [0, " +
                                std::to_string(num_states_) + ")");
  }
  return k_;
}

std::span<const double> StateSpace::sample(int s) const {
  num_actions(s);  // validates s
  return {samples_.data() + static_cast<size_t>(s) * dims_, static_cast<size_t>(dims_)};
}

int StateSpace::goal(int s, int a) const { return goals_[state_action_index(s, a)]; }

int StateSpace::state_action_index(int s, int a) const {
  num_actions(s);  // validates s
  if (a < 0 || a >= k_) {
    throw std::invalid_argument("StateSpace: action " + std::to_string(a) + " out of range [0, " +
                                std::to_string(k_) + ")");
  }
  return s * k_ + a;
}

int StateSpace::nearest_state(std::span<const double> point) const {
  if (static_cast<int>(point.size()) != dims_) {
    throw std::invalid_argument("StateSpace::nearest_state: point has " +
                                std::to_string(point.size()) + " coordinates, expected " +
                                std::to_string(dims_));
  }
  for (double x : point) {
    if (!std::isfinite(x)) {
      throw std::invalid_argument("StateSpace::nearest_state: point is not finite");
    }
  }
  int best = 0;
  double best_distance = squared_distance(point, sample(0));
  for (int s = 1; s < num_states_; ++s) {
    const double d = squared_distance(point, sample(s));
    if (d < best_distance) {
      best = s;
      best_distance = d;
    }
  }
  return best;
}

}  // namespace curious::agent
