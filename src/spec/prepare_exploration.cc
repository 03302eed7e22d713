#include "spec/prepare_exploration.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "common/json_file.h"
#include "run_store/run_database.h"
#include "spec/dynamics_fingerprint.h"
#include "spec/spec_keys.h"
#include "spec/spec_node.h"
#include "spec/spec_run.h"
#include "spec/stop_on_signal.h"

namespace curious::spec {

namespace {

constexpr const char* kDynamicsChangesKey = "dynamics.changes";

// --- the key-by-key comparison of two specs' texts ----------------------------------------

YAML::Node parse_yaml(const std::string& text, const char* which) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string(which) + " is not YAML: " + e.msg);
  }
}

std::string joined(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

// The first dotted key under `path` at which a and b differ; empty: none.
std::string first_difference(const YAML::Node& a, const YAML::Node& b, const std::string& path,
                             const std::vector<std::string>& ignored) {
  if (std::find(ignored.begin(), ignored.end(), path) != ignored.end()) return "";
  // A whole value that is there in one and not the other, or of another shape, differs
  // here, not somewhere under it.
  if (a.Type() != b.Type()) return path;
  if (a.IsScalar()) return a.Scalar() == b.Scalar() ? "" : path;
  if (a.IsSequence()) {
    if (a.size() != b.size()) return path;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string key =
          first_difference(a[i], b[i], joined(path, std::to_string(i)), ignored);
      if (!key.empty()) return key;
    }
    return "";
  }
  if (!a.IsMap()) return "";  // both null
  for (const auto& item : a) {
    const std::string name = item.first.as<std::string>();
    const YAML::Node other = b[name];
    const std::string key =
        first_difference(item.second, other ? other : YAML::Node(YAML::NodeType::Undefined),
                         joined(path, name), ignored);
    if (!key.empty()) return key;
  }
  for (const auto& item : b) {
    const std::string name = item.first.as<std::string>();
    if (!a[name] && std::find(ignored.begin(), ignored.end(), joined(path, name)) == ignored.end())
      return joined(path, name);
  }
  return "";
}

// The first key other than transitions that `set` changes in a spec's text, compared as
// written (before the spec is read); empty: none.
std::string first_key_changed(const std::string& text,
                              const std::vector<std::pair<std::string, std::string>>& set) {
  const YAML::Node before = parse_yaml(text, "the run's spec");
  YAML::Node after = YAML::Clone(before);
  for (const auto& [key, value] : set) set_value(after, key, value);
  return first_difference(before, after, "", {"transitions"});
}

// --- the stages of a preparation ----------------------------------------------------------

// A resume to `transitions` per agent extends a run, never cuts it.
void check_resume_extends(const std::string& dir, int transitions) {
  for (const auto& [agent, count] :
       experiments::RunDatabase::open_for_reading(dir).transition_counts()) {
    if (transitions < count) {
      throw std::invalid_argument("resume: transitions " + std::to_string(transitions) +
                                  " is fewer than the " + std::to_string(count) +
                                  " transitions agent '" + agent + "' has made");
    }
  }
}

// A run in `dir` that ended (not interrupted) and asked for no fewer than `transitions`
// per agent: resuming it to `transitions` has nothing to do.
bool run_is_complete(const std::string& dir, int transitions) {
  const std::string summary_path = dir + "/summary.json";
  if (!std::filesystem::exists(summary_path)) return false;
  const nlohmann::json summary = common::read_json_file(summary_path, "run summary");
  const auto asked = experiments::RunDatabase::open_for_reading(dir).meta("transitions");
  return summary.is_object() && summary.value("interrupted", true) == false &&
         transitions <= std::stoi(asked);
}

ExperimentSpec read_new_spec(const ExplorationRequest& request) {
  ExperimentSpec spec =
      load_experiment_spec(spec_source_path(request.experiment), {request.set, request.robots_dir});
  if (request.after_reading) request.after_reading(spec);
  return spec;
}

// A run continues as it was made: its stored spec, with only more transitions. The
// request's overrides are applied to the stored spec and the result compared with it key
// by key, so that the first key they would change is named, whichever caller gave it.
ExperimentSpec read_resumed_spec(const ExplorationRequest& request) {
  const std::string& dir = request.out_dir;
  const std::string stored = experiments::RunDatabase::open_for_reading(dir).meta("spec");
  const std::string origin = dir + "/run.sqlite";
  ExperimentSpec as_made = load_experiment_spec_text(stored, origin, {{}, request.robots_dir});
  auto contradiction = [&](const std::string& key) {
    return std::invalid_argument("resume: " + key + " contradicts the run in '" + dir +
                                 "' (its settings are in its spec.yaml); only transitions may "
                                 "change");
  };
  ExperimentSpec asked;
  try {
    asked = load_experiment_spec_text(stored, origin, {request.set, request.robots_dir});
  } catch (const SpecError&) {
    // A key that is no spec key is a mistake, not a contradiction: the reader's error.
    for (const auto& [key, value] : request.set) {
      if (!is_spec_key(key)) throw;
    }
    // Overrides that make the run's spec unreadable (a built-in explorer.kind beside the
    // run's external explorer.name, say) change it all the same: the first key they
    // change, as written, is the contradiction.
    const std::string key = first_key_changed(stored, request.set);
    if (!key.empty()) throw contradiction(key);
    throw;
  }
  if (request.after_reading) request.after_reading(asked);
  ExperimentSpec extended = as_made;
  extended.transitions = asked.transitions;
  const std::vector<std::string> keys = differing_keys(extended, asked);
  if (!keys.empty()) throw contradiction(keys.front());
  check_resume_extends(dir, asked.transitions);
  as_made.transitions = asked.transitions;
  return as_made;
}

// The dynamics a resume continues under are the run's, or the change is the caller's
// explicit choice and is recorded: meta pairs to add to the run's, and warnings to show.
void check_resume_dynamics(const ExplorationRequest& request, const DynamicsFingerprint& current,
                           PreparedExploration& prepared) {
  const auto database = experiments::RunDatabase::open_for_reading(request.out_dir);
  const auto recorded = recorded_fingerprint(database.all_meta());
  if (!recorded) {
    prepared.warnings.push_back("resume: the run in '" + request.out_dir +
                                "' predates the dynamics fingerprint; its robot, reactive layer "
                                "and MuJoCo cannot be checked against this one");
    return;
  }
  const std::string change =
      first_dynamics_change(*recorded, current, prepared.rig->world.robot.description_file);
  if (change.empty()) return;
  if (!request.allow_changed_dynamics) {
    throw std::invalid_argument("resume: " + change + "; " + request.changed_dynamics_remedy);
  }
  int transitions = 0;
  for (const auto& [agent, count] : database.transition_counts()) transitions += count;
  nlohmann::json changes = nlohmann::json::array();
  if (const auto earlier = database.find_meta(kDynamicsChangesKey)) {
    changes = nlohmann::json::parse(*earlier, nullptr, false);
    if (!changes.is_array()) changes = nlohmann::json::array();
  }
  changes.push_back({{"after_transitions", transitions}, {"change", change}});
  prepared.options.meta.emplace_back(kDynamicsChangesKey, changes.dump());
  prepared.warnings.push_back("resume: " + change + "; resumed anyway, as asked (recorded in " +
                              database.path() + ", meta " + kDynamicsChangesKey + ")");
}

// An external explorer comes from the caller, and only for a spec that asks for one.
void check_explorer(const ExperimentSpec& spec, const ExplorationRequest& request) {
  if (!spec.external_explorer.empty() && !request.make_explorer) {
    throw std::invalid_argument(
        (request.resume ? "resume: the run in '" + request.out_dir + "' was made by explorer '"
                        : std::string("the spec's explorer '")) +
        spec.external_explorer + (request.resume ? "'" : "' is external") +
        " (written in Python): " + request.external_explorer_remedy);
  }
  if (spec.external_explorer.empty() && request.make_explorer) {
    throw std::invalid_argument("an explorer was given, but the spec's is the built-in '" +
                                default_explorer_label(spec) +
                                "' (explorer.kind: external takes one)");
  }
}

}  // namespace

std::string spec_source_path(const std::string& experiment) {
  const bool file = std::filesystem::exists(experiment) ||
                    experiment.find('/') != std::string::npos || experiment.ends_with(".yaml") ||
                    experiment.ends_with(".yml");
  return file ? experiment : shipped_spec_by_name(experiment);
}

std::string first_differing_key(const std::string& yaml_a, const std::string& yaml_b,
                                const std::vector<std::string>& ignored) {
  return first_difference(parse_yaml(yaml_a, "the first spec"),
                          parse_yaml(yaml_b, "the second spec"), "", ignored);
}

PreparedExploration prepare_exploration(const ExplorationRequest& request) {
  if (request.out_dir.empty()) throw std::invalid_argument("out: a run directory is required");
  PreparedExploration prepared;
  prepared.spec = request.resume ? read_resumed_spec(request) : read_new_spec(request);
  const ExperimentSpec& spec = prepared.spec;
  check_explorer(spec, request);
  if (request.resume && run_is_complete(request.out_dir, spec.transitions)) {
    prepared.complete = true;
    return prepared;
  }
  prepared.rig = experiments::make_rig(spec.world, spec.seed, request.pacing);
  experiments::ExplorationOptions& options = prepared.options;
  options = exploration_options(spec);
  options.out_dir = request.out_dir;
  options.overwrite = request.overwrite && !request.resume;
  options.resume = request.resume;
  options.progress = request.progress;
  options.meta = run_meta(spec, *prepared.rig);
  const DynamicsFingerprint fingerprint = dynamics_fingerprint(*prepared.rig);
  if (request.resume) check_resume_dynamics(request, fingerprint, prepared);
  // Recorded again at each resume: after an allowed change, the run goes on under these.
  for (auto& pair : fingerprint_meta(fingerprint)) options.meta.push_back(std::move(pair));
  if (request.make_explorer) options.make_explorer = request.make_explorer;
  prepared.events = event_observer(spec, *prepared.rig);
  return prepared;
}

experiments::ExplorationResult run_prepared_exploration(PreparedExploration& prepared) {
  if (prepared.complete || !prepared.rig) {
    throw std::logic_error("run_prepared_exploration: nothing was prepared to run");
  }
  StopOnSignal stop_on_signal;
  prepared.options.stop = &StopOnSignal::stop_requested();
  return experiments::run_exploration(*prepared.rig, prepared.spec.agents, prepared.options,
                                      prepared.events.get());
}

}  // namespace curious::spec
