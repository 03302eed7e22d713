#include "agent/oracle_model.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <utility>

#include "common/json_file.h"

namespace curious::agent {

namespace {

using nlohmann::json;
using Type = json::value_t;

constexpr const char* kFormat = "curious-oracle";

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw std::runtime_error(source + ": " + what);
}

int whole(const json& object, const char* key, const std::string& source, const std::string& where,
          long long lower, long long upper) {
  const json& value = common::require(object, key, Type::number_integer, source, where);
  const long long number =
      value.is_number_unsigned() && value.get<std::uint64_t>() > static_cast<std::uint64_t>(upper)
          ? upper + 1
          : value.get<long long>();
  if (number < lower || number > upper) {
    fail(source, where + "'" + key + "' is " + value.dump() + ", outside [" +
                     std::to_string(lower) + ", " + std::to_string(upper) + "]");
  }
  return static_cast<int>(number);
}

std::vector<double> numbers(const json& array, const std::string& source,
                            const std::string& where) {
  if (!array.is_array()) fail(source, where + "must be an array of numbers");
  std::vector<double> out;
  for (const json& value : array) {
    if (!value.is_number()) fail(source, where + "must be an array of numbers");
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail(source, where + "holds a number that is not finite");
    out.push_back(x);
  }
  return out;
}

std::vector<std::vector<double>> read_samples(const json& j, const std::string& source) {
  const json& list = common::require(j, "samples", Type::array, source);
  if (list.empty()) fail(source, "'samples' is empty");
  std::vector<std::vector<double>> samples;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = "samples[" + std::to_string(i) + "] ";
    samples.push_back(numbers(list[i], source, where));
    if (samples.back().size() != samples.front().size() || samples.back().empty()) {
      fail(source, where + "has " + std::to_string(samples.back().size()) +
                       " coordinates, samples[0] " + std::to_string(samples.front().size()));
    }
    for (double x : samples.back()) {
      if (x < 0.0 || x > 1.0) fail(source, where + "is outside [0, 1]");
    }
  }
  return samples;
}

std::vector<std::vector<std::vector<double>>> read_starts(const json& j, const std::string& source,
                                                          int states, size_t joints) {
  const json& list = common::require(j, "starts", Type::array, source);
  if (static_cast<int>(list.size()) != states) {
    fail(source, "'starts' has " + std::to_string(list.size()) + " states, the samples " +
                     std::to_string(states));
  }
  std::vector<std::vector<std::vector<double>>> starts(list.size());
  for (size_t s = 0; s < list.size(); ++s) {
    if (!list[s].is_array()) fail(source, "starts[" + std::to_string(s) + "] must be an array");
    for (size_t i = 0; i < list[s].size(); ++i) {
      const std::string where = "starts[" + std::to_string(s) + "][" + std::to_string(i) + "] ";
      starts[s].push_back(numbers(list[s][i], source, where));
      if (starts[s].back().size() < joints) {
        fail(source, where + "has fewer angles than the agent's joints");
      }
    }
  }
  return starts;
}

OracleEntry read_entry(const json& e, const std::string& source, size_t index, int states,
                       int repeats) {
  const std::string where = "entries[" + std::to_string(index) + "] ";
  OracleEntry entry;
  entry.state = whole(e, "state", source, where, 0, states - 1);
  entry.goal = whole(e, "goal", source, where, 0, states - 1);
  if (entry.goal == entry.state) fail(source, where + "has its state as its goal");
  entry.tries = whole(e, "tries", source, where, 0, repeats);
  entry.start_misses = whole(e, "start_misses", source, where, 0, repeats);
  if (entry.tries + entry.start_misses != repeats) {
    fail(source, where + "has " + std::to_string(entry.tries) + " tries and " +
                     std::to_string(entry.start_misses) + " start misses, not the " +
                     std::to_string(repeats) + " repeats");
  }
  const json& outcomes = common::require(e, "outcomes", Type::array, source, where);
  int sum = 0;
  for (const json& pair : outcomes) {
    if (!pair.is_array() || pair.size() != 2 || !pair[0].is_number_integer() ||
        !pair[1].is_number_integer()) {
      fail(source, where + "'outcomes' must hold [state, count] pairs of whole numbers");
    }
    const long long state = pair[0].get<long long>();
    const long long count = pair[1].get<long long>();
    if (state < 0 || state >= states || count < 1 || count > repeats) {
      fail(source, where + "'outcomes' holds " + pair.dump() + ", out of range");
    }
    if (!entry.outcomes.empty() && state <= entry.outcomes.back().state) {
      fail(source, where + "'outcomes' are not in ascending order of state");
    }
    entry.outcomes.push_back({static_cast<int>(state), static_cast<int>(count)});
    sum += static_cast<int>(count);
  }
  if (sum != entry.tries) {
    fail(source, where + "outcome counts sum to " + std::to_string(sum) + ", not its " +
                     std::to_string(entry.tries) + " tries");
  }
  return entry;
}

}  // namespace

const OracleEntry* OracleModel::find(int state, int goal) const {
  const auto it = std::lower_bound(entries.begin(), entries.end(), std::pair{state, goal},
                                   [](const OracleEntry& e, const std::pair<int, int>& key) {
                                     return std::pair{e.state, e.goal} < key;
                                   });
  return it != entries.end() && it->state == state && it->goal == goal ? &*it : nullptr;
}

StateSpace oracle_space(const OracleModel& oracle) {
  return StateSpace::from_samples(oracle.samples, Connectivity{.k = oracle.k});
}

json oracle_to_json(const OracleModel& oracle) {
  json entries = json::array();
  for (const OracleEntry& e : oracle.entries) {
    json outcomes = json::array();
    for (const Bin& bin : e.outcomes) outcomes.push_back({bin.state, bin.count});
    entries.push_back({{"state", e.state},
                       {"goal", e.goal},
                       {"tries", e.tries},
                       {"start_misses", e.start_misses},
                       {"outcomes", outcomes}});
  }
  return {{"format", kFormat},
          {"version", kOracleFormatVersion},
          {"agent", oracle.agent},
          {"joints", oracle.joints},
          {"k", oracle.k},
          {"repeats", oracle.repeats},
          {"seed", oracle.seed},
          {"samples", oracle.samples},
          {"metadata", oracle.metadata},
          {"starts", oracle.starts},
          {"entries", entries}};
}

OracleModel oracle_from_json(const json& j, const std::string& source) {
  if (!j.is_object()) fail(source, "not an oracle (not a JSON object)");
  const json& format = common::require(j, "format", Type::string, source);
  if (format.get<std::string>() != kFormat) {
    fail(source,
         // A format of the file's own may hold line breaks; the message stays one line.
         "not an oracle (format '" + common::one_line(format.get<std::string>()) + "', not '" +
             kFormat + "')");
  }
  const json& version = common::require(j, "version", Type::number_integer, source);
  if (version != kOracleFormatVersion) {
    fail(source, "oracle format version " + version.dump() + "; this build reads version " +
                     std::to_string(kOracleFormatVersion));
  }
  OracleModel oracle;
  oracle.agent = common::require(j, "agent", Type::string, source).get<std::string>();
  for (const json& name : common::require(j, "joints", Type::array, source)) {
    if (!name.is_string()) fail(source, "'joints' must be an array of names");
    oracle.joints.push_back(name.get<std::string>());
  }
  const json& repeats = common::require(j, "repeats", Type::number_integer, source);
  if (!(repeats >= 1)) {
    fail(source, "an oracle of " + repeats.dump() + " repeats estimates nothing (at least 1)");
  }
  oracle.repeats = whole(j, "repeats", source, "", 1, 1000000);
  oracle.seed = common::require(j, "seed", Type::number_unsigned, source).get<std::uint64_t>();
  oracle.samples = read_samples(j, source);
  const int states = static_cast<int>(oracle.samples.size());
  if (oracle.joints.size() != oracle.samples[0].size()) {
    fail(source, "has " + std::to_string(oracle.joints.size()) + " joints but samples of " +
                     std::to_string(oracle.samples[0].size()) + " coordinates");
  }
  oracle.k = whole(j, "k", source, "", 1, std::max(1, states - 1));
  oracle.metadata = common::require(j, "metadata", Type::object, source);
  oracle.starts = read_starts(j, source, states, oracle.joints.size());
  const json& entries = common::require(j, "entries", Type::array, source);
  for (size_t i = 0; i < entries.size(); ++i) {
    oracle.entries.push_back(read_entry(entries[i], source, i, states, oracle.repeats));
    if (i > 0) {
      const OracleEntry& a = oracle.entries[i - 1];
      const OracleEntry& b = oracle.entries[i];
      if (std::pair{a.state, a.goal} >= std::pair{b.state, b.goal}) {
        fail(source, "entries[" + std::to_string(i) +
                         "] is not after the one before it in (state, goal) order");
      }
    }
  }
  StateSpace space = [&] {
    try {
      return oracle_space(oracle);
    } catch (const std::invalid_argument& e) {
      fail(source, std::string("its samples make no state space: ") + e.what());
    }
  }();
  size_t expected = 0;
  for (int s = 0; s < states; ++s) {
    for (int goal : space.possible_goals(s)) {
      ++expected;
      if (!oracle.find(s, goal)) {
        fail(source, "has no entry of state " + std::to_string(s) + " toward goal " +
                         std::to_string(goal) +
                         ", which a graph with k = " + std::to_string(oracle.k) + " can give it");
      }
    }
  }
  if (expected != oracle.entries.size()) {
    fail(source, "has " + std::to_string(oracle.entries.size()) +
                     " entries, but its samples and k give " + std::to_string(expected) +
                     " (state, goal) pairs");
  }
  return oracle;
}

OracleModel load_oracle(const std::string& path) {
  const std::filesystem::path given(path);
  const std::string file =
      std::filesystem::is_directory(given) ? (given / "oracle.json").string() : path;
  return oracle_from_json(common::read_json_file(file, "oracle"), file);
}

}  // namespace curious::agent
