// One preparation of an exploration, for `curious explore` and Python's curious.explore
// alike: the spec (a file or a shipped experiment, with overrides), a resume's checks
// against the run it continues, the rig, the exploration's options and the event
// observer. Then one way to run it, stoppable by Ctrl-C. Whatever a caller's own arguments
// are (flags, keyword arguments), it says them as spec keys here, so that both refuse the
// same things with the same messages, which name spec keys, never a caller's flags.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "exploration/body_events.h"
#include "exploration/exploration.h"
#include "exploration/world.h"
#include "robot/sim_robot.h"
#include "spec/experiment_spec.h"

namespace curious::spec {

struct ExplorationRequest {
  // A spec file's path, or a shipped experiment's name (shipped_spec_path). Not read when
  // resuming: a run continues from the spec it stored.
  std::string experiment = "single-arm";
  // Overrides of spec keys, dotted as `--set` takes them ("seed", "agents.*.k"), each value
  // YAML text; applied in order to the spec's tree before it is read, so they are checked
  // like the file's own values.
  std::vector<std::pair<std::string, std::string>> set = {};
  // Changes to the spec once read, for what no key says alone (a reactive configuration
  // file, say); applied to a resumed run's spec too, so they are checked like `set`.
  std::function<void(ExperimentSpec&)> after_reading = {};
  std::string robots_dir = {};  // empty: default_robots_dir()
  // The run directory to write; with `resume`, the run to continue.
  std::string out_dir = {};
  bool overwrite = false;  // replace a run already in out_dir (not with resume)
  // Continue the run in out_dir from its last checkpoint. The overrides may then only
  // extend `transitions`; any other key they change is refused (see prepare_exploration).
  bool resume = false;
  // Resume even if the run's dynamics fingerprint (dynamics_fingerprint.h) differs from
  // this build's and this robot's; the change is recorded in the run's meta.
  bool allow_changed_dynamics = false;
  // What to tell a user whose resume is refused for changed dynamics, in the caller's terms
  // ("--allow-changed-dynamics to resume anyway").
  std::string changed_dynamics_remedy = "allow changed dynamics to resume anyway";
  bool progress = false;  // a progress bar on stderr
  robot::Pacing pacing = robot::Pacing::kAsFastAsPossible;
  // The explorer for a spec whose explorer is external (kind: external), which only the
  // caller has (one written in Python); empty: the caller has none.
  experiments::ExplorerFactory make_explorer = {};
  // What to tell a user whose spec's explorer is external when make_explorer is empty, in
  // the caller's terms ("give the object as explorer").
  std::string external_explorer_remedy = "this program has no explorer of that name";
};

struct PreparedExploration {
  ExperimentSpec spec;  // filled in: what runs, and what the run stores as spec.yaml
  // A resumed run that already made what it asked for: nothing to run; no rig is made.
  bool complete = false;
  std::optional<experiments::Rig> rig;
  experiments::ExplorationOptions options;  // with the run database's meta; stop: unset
  std::unique_ptr<experiments::BodyEventObserver> events;  // the spec's events; null: none
  // One-line warnings for the caller to show (a resume of a run made before fingerprints,
  // one allowed across changed dynamics); nothing was refused.
  std::vector<std::string> warnings;
};

// The spec file `experiment` names: itself when it is a file, or looks like a path (a
// missing file is then the reader's error), else the shipped spec of that name
// (shipped_spec_path, which throws std::invalid_argument naming the known ones).
std::string spec_source_path(const std::string& experiment);

// Reads the spec (or, resuming, the run's stored spec) with the request's overrides and
// makes everything a run needs. Resuming, the spec the overrides make is compared with the
// stored one key by key, and the first key that differs other than `transitions` is
// refused: "resume: seed contradicts the run in 'DIR' (its settings are in its spec.yaml);
// only transitions may change"; fewer transitions than an agent has made are refused too.
// Throws SpecError, std::invalid_argument (the messages above; an external explorer not
// given, with the request's remedy) or the run database's and the rig's errors, each one
// line; nothing is written.
PreparedExploration prepare_exploration(const ExplorationRequest& request);

// Runs what was prepared (not a complete one) and writes the run directory; SIGINT and
// SIGTERM meanwhile stop it after the transitions under way (StopOnSignal), the result then
// says interrupted. Needs no Python lock: Python releases it around this call.
experiments::ExplorationResult run_prepared_exploration(PreparedExploration& prepared);

// Two read specs are compared by spec_keys.h's differing_keys; this compares texts, for
// overrides that leave a run's stored spec unreadable.
// The first key, dotted ("reactive.damping", "events.0.name"), at which two YAML texts
// differ, walking maps in the first's key order (then keys only the second has) and lists
// by index; a dotted key listed in `ignored` is passed over, with all under it. Empty when they
// are the same. Throws std::invalid_argument if either text is not YAML.
std::string first_differing_key(const std::string& yaml_a, const std::string& yaml_b,
                                const std::vector<std::string>& ignored = {});

}  // namespace curious::spec
