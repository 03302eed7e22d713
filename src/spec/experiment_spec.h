// Experiments as data: a spec file (YAML, docs/spec-format.md) says everything an
// exploration needs — the robot, the scene, the body parts, the agents with their state
// spaces, the explorer, transitions and seed, the robot's imperfections, the reactive
// parameters and constraints, and the events to count. `curious explore --spec FILE` runs
// one; the paper's two experiments are shipped specs (experiments/icub-single-arm.yaml,
// experiments/icub-table.yaml), and every shipped spec is found by its name
// (shipped_spec_by_name: --experiment NAME).
//
// Reading a spec checks everything before anything runs: unknown keys, wrong types, values
// out of range, and every joint and body against the robot's model. Each mistake is one
// line naming the file, the key and what was expected (SpecError).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "agent/explorer.h"
#include "exploration/body_events.h"
#include "exploration/exploration.h"
#include "exploration/world.h"

namespace curious::spec {

struct ExperimentSpec {
  std::string name;    // "single-arm": summary.json's and the models' "experiment"
  std::string source;  // the file it was read from
  experiments::WorldSpec world;
  std::vector<experiments::AgentSpec> agents;
  agent::ExplorerKind explorer = agent::ExplorerKind::kCurious;
  // The name of an explorer the program does not have (kind: external; one written in
  // Python), which then replaces `explorer`; empty: the built-in one. Only the program that
  // has it can run the spec; reports read such a run's record (agent::RecordedExplorer).
  std::string external_explorer;
  agent::ValueIterationOptions value_iteration = {};
  int transitions = 4000;  // per agent
  std::uint64_t seed = 1;
  experiments::Schedule schedule = experiments::Schedule::kLockstep;
  bool until_covered = false;
  double robot_seconds = 0.0;   // a robot time budget per agent, s; 0: none
  double trajectory_hz = 10.0;  // samples of every joint per second of robot time
  std::vector<experiments::EventSpec> events;
  // The agent whose part, moving on its own, disturbs the others' plans when planners are
  // tried in this world with a disturbance (curious plan --disturb, compare-planners);
  // empty: none.
  std::string disturbance;
  // As the spec gave them, so that the filled spec says them again: the rules added to
  // the robot's, and whether its strict rules are on (both are in world.reactive too).
  std::vector<reactive::LinearConstraint> added_constraints;
  bool strict_constraints = false;
  // The part names the spec gave (empty: the robot's joint groups).
  bool parts_given = false;
  // A parent agent over some of the agents (`hierarchy:`); unset: none.
  std::optional<experiments::HierarchySpec> hierarchy;
};

// Overrides from the command line, applied to the file's tree before it is read, so they
// are checked like the file's own values.
struct SpecOverrides {
  std::vector<std::pair<std::string, std::string>> set = {};  // --set key=value, in order
  std::string robots_dir = {};                                // empty: default_robots_dir()
};

// Reads and checks a spec (see the header comment). Throws SpecError.
ExperimentSpec load_experiment_spec(const std::string& path, const SpecOverrides& overrides = {});

// The same for a spec's text; `path` names it in messages and relative paths resolve from
// its folder (a run database's stored spec, say).
ExperimentSpec load_experiment_spec_text(const std::string& text, const std::string& path,
                                         const SpecOverrides& overrides = {});

// The spec with every default filled in, paths made absolute: what a run stores as
// spec.yaml. Reading it back gives the same spec.
std::string spec_to_yaml(const ExperimentSpec& spec);

// A spec shipped in default_experiments_dir(): its `name:` and its file.
struct ShippedSpec {
  std::string name;
  std::string path;
};
// Every shipped spec, sorted by name; files that are not specs with a name are skipped.
std::vector<ShippedSpec> shipped_specs();
// The shipped spec whose `name:` is `name` ("single-arm", "whole-arm", ...). Throws
// std::invalid_argument, one line naming the known ones, for anything else.
std::string shipped_spec_by_name(const std::string& name);
// The same, and a scene's name for the experiment that has it: "alone" is the single
// arm's (the scene its spec gives; every other shipped scene is its experiment's name).
// For worlds named by scene (demo's --scene, run_model) and runs made before specs, whose
// summaries say "alone".
std::string shipped_spec_path(const std::string& name_or_scene);
// The folder of shipped specs: $CURIOUS_EXPERIMENTS if set, else the source tree's
// experiments/.
std::string default_experiments_dir();

// The spec of a run directory: its spec.yaml, or for a run made before specs existed, the
// shipped spec its summary's "experiment" names, with the run's seed, explorer and
// imperfection. Throws SpecError or std::runtime_error naming the run.
ExperimentSpec load_run_spec(const std::string& run_dir, const std::string& robots_dir = "");

// The keys, their descriptions and differing_keys: spec/spec_keys.h.

}  // namespace curious::spec
