#include "cli/run_verification.h"

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "agent/model_io.h"
#include "agent/transition_model.h"
#include "run_store/derived_files.h"
#include "run_store/run_database.h"

namespace curious::cli {
namespace {

namespace fs = std::filesystem;
using experiments::RunDatabase;
using experiments::TransitionRow;

// Stage 1: the database is a run database, sound to SQLite, and every row of it reads.
RunDatabase open_sound_database(const std::string& dir) {
  if (!RunDatabase::exists(dir)) {
    throw RunFault("run directory '" + dir + "' holds no run database (run.sqlite)");
  }
  try {
    RunDatabase database = RunDatabase::open_for_reading(dir);
    database.check_integrity();
    // quick_check does not read the rows' contents: the readers' own checks (vectors of
    // whole doubles, events as JSON) do.
    database.all_meta();
    database.transitions();
    database.trajectory();
    database.checkpoint();
    database.derived_files();
    return database;
  } catch (const experiments::RunDatabaseError& e) {
    throw RunFault(e.what());
  }
}

std::vector<std::string> agent_names(const RunDatabase& database) {
  const auto agents = nlohmann::json::parse(database.meta("agents"), nullptr, false);
  std::vector<std::string> names;
  if (agents.is_array()) {
    for (const auto& name : agents) {
      if (name.is_string()) names.push_back(name.get<std::string>());
    }
  }
  if (names.empty()) {
    throw RunFault("run database '" + database.path() +
                   "' is damaged (meta 'agents' names no agent)");
  }
  return names;
}

// The model's counters as the transitions imply them, compared with the file's; throws at
// the first disagreement, naming the model file. What the transitions imply is what the
// model itself makes of them: a fresh model on the file's space, optimistically started
// (Algorithm 2) and given every transition in order (Algorithm 1), so that the update rule
// has one owner. An outcome first seen is binned at 1 and then counted, so its bin holds 2
// after one try, as the start-up bins do: a rule written out again here got that wrong.
void check_model_counters(const agent::LoadedModel& loaded, const std::vector<TransitionRow>& rows,
                          const std::string& path) {
  const agent::StateSpace& space = loaded.space();
  const agent::TransitionModel& model = loaded.model;
  auto fault = [&](const std::string& what) {
    throw RunFault(path + " disagrees with the run database: " + what);
  };
  agent::TransitionModel expected(space);
  expected.initialise_optimistic();
  for (const TransitionRow& row : rows) {
    if (row.state < 0 || row.state >= space.num_states() || row.outcome < 0 ||
        row.outcome >= space.num_states() || row.action < 0 ||
        row.action >= space.num_actions(row.state)) {
      fault("transition " + std::to_string(row.n) + " has a state or action outside the model's");
    }
    expected.observe(row.state, row.action, row.outcome);
  }
  const auto counts = [](std::span<const agent::Bin> bins) {
    std::map<int, int> by_state;
    for (const agent::Bin& bin : bins) by_state[bin.state] += bin.count;
    return by_state;
  };
  for (int s = 0; s < space.num_states(); ++s) {
    for (int a = 0; a < space.num_actions(s); ++a) {
      const std::string which = "state " + std::to_string(s) + " action " + std::to_string(a);
      if (model.tries(s, a) != expected.tries(s, a)) {
        fault(which + " has " + std::to_string(model.tries(s, a)) + " tries, the database " +
              std::to_string(expected.tries(s, a)) + " transitions");
      }
      if (counts(model.outcomes(s, a)) != counts(expected.outcomes(s, a))) {
        fault(which + "'s outcome counts differ from its transitions'");
      }
    }
  }
  for (int s = 0; s < space.num_states(); ++s) {
    if (model.visits(s) != expected.visits(s)) {
      fault("state " + std::to_string(s) + " has " + std::to_string(model.visits(s)) +
            " visits, the database " + std::to_string(expected.visits(s)) +
            " transitions ending there");
    }
  }
}

agent::LoadedModel load_model_file(const std::string& path) {
  try {
    return agent::load_model(path);
  } catch (const std::runtime_error& e) {
    throw RunFault(e.what());
  }
}

// Stage 3: each agent's model file against its rows; returns what was checked.
std::string check_models(const RunDatabase& database, const std::string& dir) {
  const std::vector<std::string> agents = agent_names(database);
  std::string checked;
  for (const std::string& agent : agents) {
    const std::string name = agents.size() > 1 ? "model_" + agent + ".json" : "model.json";
    const std::string path = (fs::path(dir) / name).string();
    if (!fs::is_regular_file(path)) throw RunFault(path + " is missing");
    const agent::LoadedModel loaded = load_model_file(path);
    if (loaded.agent != agent) {
      throw RunFault(path + " is the model of agent '" + loaded.agent + "', not of '" + agent +
                     "'");
    }
    const std::vector<TransitionRow> rows = database.transitions(agent);
    if (!checked.empty()) checked += ", ";
    if (loaded.space().states_added() > 0) {
      checked += name + " (grown) by its digest";
      continue;
    }
    check_model_counters(loaded, rows, path);
    checked += name + " agrees with " + std::to_string(rows.size()) + " transitions";
  }
  return checked;
}

}  // namespace

std::string verify_run(const std::string& dir) {
  const RunDatabase database = open_sound_database(dir);
  std::string line = dir + ": sound: run.sqlite passes quick_check";
  // Whether the run ended is the database's word, not the files': a deleted summary.json
  // must not turn an ended run with edited files into "not ended".
  const bool ended = database.find_meta(RunDatabase::kEndedKey).has_value();
  if (ended && !fs::exists(fs::path(dir) / "summary.json")) {
    throw RunFault((fs::path(dir) / "summary.json").string() +
                   " is missing (the run ended; an export of it writes its files again)");
  }
  if (!ended && !fs::exists(fs::path(dir) / "summary.json")) {
    const auto counts = database.transition_counts();
    int transitions = 0;
    for (const auto& [agent, count] : counts) transitions += count;
    return line + " and holds " + std::to_string(transitions) +
           " transitions; the run has not ended, so it has no derived files to check";
  }
  std::vector<experiments::DerivedFileDigest> digests;
  try {
    if (const auto fault = experiments::first_changed_derived_file(database, dir)) {
      throw RunFault(fault->path + " " + fault->what);
    }
    digests = database.derived_files();
  } catch (const experiments::RunDatabaseError& e) {
    throw RunFault(e.what());
  }
  line += digests.empty()
              ? ", made before digests (its derived files have none to match)"
              : ", " + std::to_string(digests.size()) + " derived files match their digests";
  return line + ", " + check_models(database, dir);
}

}  // namespace curious::cli
