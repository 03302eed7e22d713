// Random draws that give the same numbers with every standard library: rng() % n rather
// than std's distributions, whose algorithms the standard leaves to the implementation,
// so that a seed reproduces a run (or a graph) on any platform. Internal to the agent
// layer. The modulo bias is below 2^-50 for the small n used here.
#pragma once

#include <cstdint>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace curious::agent {

// Uniform in [0, n), n >= 1.
inline int uniform_index(std::mt19937_64& rng, int n) {
  return static_cast<int>(rng() % static_cast<std::uint64_t>(n));
}

// Fisher-Yates with uniform_index.
inline void shuffle(std::vector<int>& values, std::mt19937_64& rng) {
  for (size_t i = values.size(); i > 1; --i) {
    std::swap(values[i - 1], values[uniform_index(rng, static_cast<int>(i))]);
  }
}

// A generator's whole state as text, for a checkpoint (the standard's stream format, which
// every library writes alike), and back; `what` names it in the error for other bytes.
inline std::string save_generator(const std::mt19937_64& rng) {
  std::ostringstream out;
  out << rng;
  return out.str();
}

inline std::mt19937_64 restore_generator(const std::string& state, const std::string& what) {
  std::istringstream in(state);
  std::mt19937_64 restored;
  in >> restored;
  if (!in) throw std::invalid_argument("not the state of " + what);
  return restored;
}

}  // namespace curious::agent
