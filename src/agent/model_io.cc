#include "agent/model_io.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "common/json_file.h"

namespace curious::agent {
namespace {

constexpr const char* kFormat = "curious-model";
// Version 2 stores each state's goal list, which is authoritative, and how it was made;
// version 1 files (goals implied by the samples with index ties) are still read. Version 3
// is a grown space's (issue 16): states added after `initial_states`, and goal lists (so
// state-actions per state) that may be longer than k. A space that did not grow is still
// written as version 2, byte for byte as before growth existed.
constexpr int kVersion = 2;
constexpr int kGrownVersion = 3;

using nlohmann::json;

// Field access that says which field of which file is wrong, instead of nlohmann's
// generic type errors (common/json_file.h's messages, with this file's ranges).
class Reader {
 public:
  explicit Reader(const std::string& source) : source_(source) {}

  // `what` may quote the file's own strings (an unknown tie rule), line breaks and all.
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(source_ + ": " + common::one_line(what));
  }

  const json& field(const json& object, const char* key, const std::string& where) const {
    return common::require(object, key, source_, where);
  }

  const json& typed(const json& object, const char* key, json::value_t type,
                    const std::string& where = {}) const {
    return common::require(object, key, type, source_, where);
  }

  int integer(const json& object, const char* key, const std::string& where = {}) const {
    const json& value = common::require(object, key, json::value_t::number_integer, source_, where);
    return in_int_range(value, where + "'" + key + "'");
  }

  // The counts and indices this reader keeps are ints: a whole number beyond them, or beyond
  // int64 (which nlohmann holds as unsigned, and get<int64_t> would wrap to a negative
  // one), is refused rather than wrapped or truncated.
  int in_int_range(const json& value, const std::string& what) const {
    constexpr std::int64_t kMax = 2147483647;
    const bool fits = value.is_number_unsigned()
                          ? value.get<std::uint64_t>() <= static_cast<std::uint64_t>(kMax)
                          : value.get<std::int64_t>() >= -kMax && value.get<std::int64_t>() <= kMax;
    if (!fits) fail(what + " is out of range (" + value.dump() + "; at most 2147483647)");
    return value.get<int>();
  }

  double number(const json& object, const char* key, const std::string& where = {}) const {
    return common::require(object, key, json::value_t::number_float, source_, where).get<double>();
  }

  const json& array(const json& object, const char* key, const std::string& where = {}) const {
    return common::require(object, key, json::value_t::array, source_, where);
  }

 private:
  const std::string& source_;
};

// An object on one line with `keys` first, in that order (nlohmann sorts keys), so a
// state-action reads "state, action, goal, ..." left to right.
std::string dump_in_order(const json& object, std::initializer_list<const char*> keys) {
  std::string out = "{";
  const auto append = [&](const std::string& key, const std::string& value) {
    if (out.size() > 1) out += ",";
    out += json(key).dump() + ":" + value;
  };
  for (const char* key : keys) {
    if (object.contains(key)) append(key, object.at(key).dump());
  }
  for (const auto& [key, value] : object.items()) {
    if (std::find(keys.begin(), keys.end(), std::string_view(key)) == keys.end()) {
      append(key, value.dump());
    }
  }
  return out + "}";
}

std::string dump_state_action(const json& entry) {
  json plain = entry;
  plain.erase("outcomes");
  std::string outcomes = "[";
  for (const json& bin : entry.at("outcomes")) {
    if (outcomes.size() > 1) outcomes += ",";
    outcomes += dump_in_order(bin, {"state", "count"});
  }
  outcomes += "]";
  std::string line = dump_in_order(plain, {"state", "action", "goal", "tries", "reward"});
  line.insert(line.size() - 1, ",\"outcomes\":" + outcomes);
  return line;
}

// One sample or state-action per line: readable, greppable and diffable, unlike both
// nlohmann's single-line and fully indented output.
std::string format_model(const json& j) {
  std::ostringstream out;
  out << "{\n";
  for (const char* key : {"format", "version", "agent", "dims", "k", "initial_states", "tie_rule",
                          "tie_seed", "metadata"}) {
    if (!j.contains(key)) continue;  // initial_states: version 3 only
    out << "  \"" << key << "\": " << j.at(key).dump() << ",\n";
  }
  for (const char* key : {"samples", "goals"}) {
    out << "  \"" << key << "\": [";
    const json& rows = j.at(key);
    for (size_t i = 0; i < rows.size(); ++i) {
      out << (i == 0 ? "\n    " : ",\n    ") << rows[i].dump();
    }
    out << "\n  ],\n";
  }
  out << "  \"state_actions\": [";
  const json& state_actions = j.at("state_actions");
  for (size_t i = 0; i < state_actions.size(); ++i) {
    out << (i == 0 ? "\n    " : ",\n    ") << dump_state_action(state_actions[i]);
  }
  out << "\n  ],\n  \"visits\": " << j.at("visits").dump() << "\n}\n";
  return out.str();
}

std::vector<std::vector<int>> read_goals(const Reader& read, const json& j, size_t states) {
  const json& goals_json = read.array(j, "goals");
  if (goals_json.size() != states) {
    read.fail("'goals' has " + std::to_string(goals_json.size()) + " lists, expected " +
              std::to_string(states) + " (one per sample)");
  }
  std::vector<std::vector<int>> goals;
  goals.reserve(states);
  for (size_t s = 0; s < states; ++s) {
    const json& list = goals_json[s];
    if (!list.is_array()) read.fail("goals[" + std::to_string(s) + "] must be an array");
    std::vector<int> row;
    for (const json& g : list) {
      if (!g.is_number_integer() || g.get<int64_t>() < 0 || g.get<int64_t>() > 2147483647) {
        read.fail("goals[" + std::to_string(s) + "] has an entry that is not a state index");
      }
      row.push_back(g.get<int>());
    }
    goals.push_back(std::move(row));
  }
  return goals;
}

Connectivity read_connectivity(const Reader& read, const json& j, int k) {
  const json& rule = read.typed(j, "tie_rule", json::value_t::string);
  Connectivity connectivity;
  connectivity.k = k;
  try {
    connectivity.ties = parse_tie_rule(rule.get<std::string>());
  } catch (const std::invalid_argument& e) {
    read.fail(e.what());
  }
  const json& seed = read.typed(j, "tie_seed", json::value_t::number_unsigned);
  connectivity.tie_seed = seed.get<std::uint64_t>();
  return connectivity;
}

}  // namespace

json model_to_json(const std::string& agent, const TransitionModel& model, const json& metadata) {
  const StateSpace& space = model.space();
  json j;
  j["format"] = kFormat;
  const bool grown = space.states_added() > 0;
  j["version"] = grown ? kGrownVersion : kVersion;
  j["agent"] = agent;
  j["dims"] = space.dims();
  j["k"] = space.k();
  if (grown) j["initial_states"] = space.initial_states();
  j["tie_rule"] = tie_rule_name(space.tie_rule());
  j["tie_seed"] = space.tie_seed();
  j["metadata"] = metadata;
  json samples = json::array();
  json goals = json::array();
  for (int s = 0; s < space.num_states(); ++s) {
    const auto sample = space.sample(s);
    samples.push_back(json(std::vector<double>(sample.begin(), sample.end())));
    std::vector<int> list;
    for (int a = 0; a < space.num_actions(s); ++a) list.push_back(space.goal(s, a));
    goals.push_back(json(list));
  }
  j["samples"] = std::move(samples);
  j["goals"] = std::move(goals);
  json state_actions = json::array();
  for (int s = 0; s < space.num_states(); ++s) {
    for (int a = 0; a < space.num_actions(s); ++a) {
      json outcomes = json::array();
      for (const Bin& bin : model.outcomes(s, a)) {
        outcomes.push_back({{"state", bin.state}, {"count", bin.count}});
      }
      state_actions.push_back({{"state", s},
                               {"action", a},
                               {"goal", space.goal(s, a)},
                               {"tries", model.tries(s, a)},
                               {"reward", model.reward(s, a)},
                               {"outcomes", std::move(outcomes)}});
    }
  }
  j["state_actions"] = std::move(state_actions);
  const auto visits = model.visits();
  j["visits"] = std::vector<int>(visits.begin(), visits.end());
  return j;
}

LoadedModel model_from_json(const json& j, const std::string& source) {
  const Reader read(source);
  if (!j.is_object()) read.fail("not a JSON object");
  const json& format = read.field(j, "format", {});
  if (!format.is_string() || format.get<std::string>() != kFormat) {
    read.fail("format is " + format.dump() + ", expected \"" + kFormat + "\"");
  }
  const int version = read.integer(j, "version");
  if (version < 1 || version > kGrownVersion) {
    read.fail("unsupported version " + std::to_string(version) + " (this build reads 1 to " +
              std::to_string(kGrownVersion) + ")");
  }
  const json& agent = read.typed(j, "agent", json::value_t::string);
  const int dims = read.integer(j, "dims");
  const int k = read.integer(j, "k");
  if (k < 1) read.fail("'k' must be >= 1, got " + std::to_string(k));

  const json& samples_json = read.array(j, "samples");
  std::vector<std::vector<double>> samples;
  samples.reserve(samples_json.size());
  for (size_t i = 0; i < samples_json.size(); ++i) {
    const json& sample = samples_json[i];
    const std::string where = "sample " + std::to_string(i) + " ";
    if (!sample.is_array()) read.fail(where + "must be an array");
    if (sample.size() != static_cast<size_t>(dims)) {
      read.fail(where + "has " + std::to_string(sample.size()) + " coordinates, dims is " +
                std::to_string(dims));
    }
    std::vector<double> coordinates;
    for (const json& x : sample) {
      if (!x.is_number()) read.fail(where + "has a coordinate that is not a number");
      coordinates.push_back(x.get<double>());
    }
    samples.push_back(std::move(coordinates));
  }
  std::optional<StateSpace> space;
  const int initial_states = version == kGrownVersion ? read.integer(j, "initial_states")
                                                      : static_cast<int>(samples.size());
  try {
    space = version == 1
                ? StateSpace::from_samples(samples, Connectivity{k, TieRule::kIndex, 0})
                : StateSpace::from_grown_goals(samples, read_goals(read, j, samples.size()),
                                               read_connectivity(read, j, k), initial_states);
  } catch (const std::invalid_argument& e) {
    read.fail(std::string("bad state space: ") + e.what());
  }

  const json& state_actions = read.array(j, "state_actions");
  const size_t n = space->num_state_actions();
  if (state_actions.size() != n) {
    read.fail("'state_actions' has " + std::to_string(state_actions.size()) +
              " entries, expected " + std::to_string(n) + " (" +
              std::to_string(space->num_states()) + " states' actions)");
  }
  std::vector<std::vector<Bin>> outcomes(n);
  std::vector<int> tries(n);
  std::vector<double> rewards(n);
  for (int s = 0; s < space->num_states(); ++s) {
    for (int a = 0; a < space->num_actions(s); ++a) {
      const int sa = space->state_action_index(s, a);
      const json& entry = state_actions[sa];
      const std::string where = "state_actions[" + std::to_string(sa) + "]: ";
      if (read.integer(entry, "state", where) != s || read.integer(entry, "action", where) != a) {
        read.fail(where + "expected state " + std::to_string(s) + " action " + std::to_string(a) +
                  " at this position");
      }
      const int goal = read.integer(entry, "goal", where);
      if (goal != space->goal(s, a)) {
        read.fail(where + "goal " + std::to_string(goal) + " differs from " +
                  std::to_string(space->goal(s, a)) +
                  (version == 1 ? ", the nearest-neighbour goal of the samples"
                                : ", the goal in 'goals'"));
      }
      tries[sa] = read.integer(entry, "tries", where);
      rewards[sa] = read.number(entry, "reward", where);
      for (const json& bin : read.array(entry, "outcomes", where)) {
        outcomes[sa].push_back({read.integer(bin, "state", where + "bin "),
                                read.integer(bin, "count", where + "bin ")});
      }
    }
  }

  const json& visits_json = read.array(j, "visits");
  if (visits_json.size() != static_cast<size_t>(space->num_states())) {
    read.fail("'visits' has " + std::to_string(visits_json.size()) + " entries, expected " +
              std::to_string(space->num_states()));
  }
  std::vector<int> visits;
  for (const json& v : visits_json) {
    if (!v.is_number_integer()) read.fail("'visits' entries must be integers");
    visits.push_back(read.in_int_range(v, "'visits' entry " + std::to_string(visits.size())));
  }

  const json metadata = j.contains("metadata") ? j.at("metadata") : json();
  try {
    return LoadedModel{agent.get<std::string>(), metadata,
                       TransitionModel(*space, std::move(outcomes), std::move(tries),
                                       std::move(rewards), std::move(visits))};
  } catch (const std::invalid_argument& e) {
    read.fail(e.what());
  }
}

void save_model(const std::string& path, const std::string& agent, const TransitionModel& model,
                const json& metadata) {
  const std::string text = format_model(model_to_json(agent, model, metadata));
  // Unique per process and call, so concurrent saves (several agents) never share a
  // temporary; same directory, so the rename cannot cross file systems.
  static std::atomic<int> counter{0};
  const std::string temp =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write temporary file " + temp);
    out << text;
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temp, ignored);
      throw std::runtime_error(path + ": write failed");
    }
  }
  std::error_code error;
  std::filesystem::rename(temp, path, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    throw std::runtime_error(path + ": cannot replace: " + error.message());
  }
}

LoadedModel load_model(const std::string& path) {
  return model_from_json(common::read_json_file(path, "model file"), path);
}

}  // namespace curious::agent
