// A study file (studies/NAME.yaml, docs/study-format.md): a grid of explorations over seeds
// (or of commands run instead of an exploration, `run:`), the steps run on each run after
// it, the commands run over a group of runs once they are all finished (`after:`), and the
// statistics made of them all. Read with the
// spec layer's YAML reader, so that a mistake is one line naming the file, the line and the
// key, before anything runs:
//
//   study 'studies/x.yaml' line 4: key 'axes.explorer.kindd': names no spec key (the keys
//   are in docs/spec-format.md)
//
// Reading checks the study's own keys and values; the checks against the spec (each run's
// overrides applied, every value read by the spec's reader) are plan_study's
// (study/study_plan.h).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace curious::study {

// A spec key set to a value, as `curious explore --set key=value` sets it.
struct Setting {
  std::string key;    // dotted, as --set names it: "explorer.kind", "agents.*.k"
  std::string value;  // YAML text
};

// Where a spec comes from: a file (absolute once read) or a shipped spec's name.
struct SpecSource {
  std::string path;        // a spec file; empty when `experiment` is given
  std::string experiment;  // a shipped spec's name (spec::shipped_spec_by_name)
  bool given() const { return !path.empty() || !experiment.empty(); }
};

// One axis of the grid: a spec key and the values it takes, one run per value (times the
// other axes, cases and seeds). The key `experiment` is the shipped spec itself.
struct Axis {
  std::string key;
  std::vector<std::string> values;  // YAML text each
  int line = 0;                     // of its key in the study file, for messages
};

// A named set of settings (and, optionally, its own spec): one value of the grid's case
// dimension, for settings that go together (curious for 4000 transitions, the others
// until covered).
struct Case {
  std::string name;
  SpecSource spec;  // not given: the study's
  std::vector<Setting> set;
  // Its own seeds (more seeds for the conditions compared most); empty: the study's.
  std::vector<std::uint64_t> seeds;
};

// A `curious` command run on each run directory after its exploration.
enum class StepCommand {
  kPlan,
  kComparePlanners,
  kCheckSafety,
  kMissingInformation,  // a step: the run's missing information against its world's oracle
  kAccuracy,            // an after command: the missing information summarised over runs
  kOracle,              // the study's `oracle:`, its options as `curious oracle` takes them
};

struct Step {
  StepCommand command = StepCommand::kPlan;
  // Names its output in the run directory: the command's name ("plan"), then "plan-2",
  // "plan-3" for later steps of the same command.
  std::string name;
  std::vector<Setting> options;  // the command's option (without --) and its value
};

// A command run over several runs' models once every run of its group is finished: one
// command per combination of the `group_by` axes' values, over the runs of that
// combination (every seed, and every value of the other axes) in the grid's order.
struct After {
  Step step;  // its name: the entry's `name`, default the command's ("compare-planners")
  // Axis keys as Axis::key has them (`explorer` resolved to explorer.kind), or "case" for
  // the cases; empty: one command over every run of the study.
  std::vector<std::string> group_by;
};

// The study's `oracle:` (docs/study-format.md, "Oracles"): an oracle model of each world
// its runs explore (`curious oracle`), built once into DIR/oracles/NAME/ and shared by the
// missing-information steps of that world's runs. One oracle per combination of the
// `group_by` axes' values (none: one for the study), made with the spec of the group's
// first run, the group's values of those axes and `set`; every run must be of its
// oracle's world (evaluation/oracle_world.h), checked before anything runs.
struct Oracle {
  // repeats, seed, reference-transitions, start-attempts, agent: `curious oracle`'s options.
  std::vector<Setting> options;
  std::vector<Setting> set;           // spec keys of its world beyond the grouped axes'
  std::vector<std::string> group_by;  // as After::group_by
};

// One statistics script run once every run and step is done.
struct Stats {
  std::string name;    // its output: DIR/stats/NAME.out (stdout); default the script's stem
  std::string script;  // a file of the source tree's scripts/
  // Its arguments; `{dir}`, `{runs}`, `{after}` and `{stats}` in one stand for the study
  // directory, its runs/, after/ and stats/; an argument that is exactly `{run_dirs}` becomes every
  // run's directory, one argument each.
  std::vector<std::string> args;
};

struct Study {
  std::string name;
  std::string file;  // the study file it was read from
  SpecSource spec;   // not given: every case gives its own
  std::vector<std::uint64_t> seeds;
  std::vector<Axis> axes;
  std::vector<Setting> set;
  std::vector<Case> cases;
  // Given: each run is this command (check-safety) on the run's filled spec with the run's
  // seed, not an exploration; then the study has no steps and no after entries, which need
  // a model. Its name is the command's; its output RUN/NAME.json.
  std::optional<Step> run;
  std::optional<Oracle> oracle;
  std::vector<Step> steps;
  std::vector<After> after;
  std::vector<Stats> stats;
};

// The command's name as a study file and the command line write it ("compare-planners").
const char* step_command_name(StepCommand command);

// Whether the command's option is a flag (true: given, false: left out) rather than one
// that takes a value.
bool step_option_is_flag(StepCommand command, const std::string& option);

// A step's options as its command's arguments: "--NAME VALUE", or "--NAME" for a flag set
// true (a flag set false is left out). For a step run on one run and for an `after:` group.
std::vector<std::string> step_option_arguments(const Step& step);

// Reads and checks `path` (see the header comment). Relative spec paths resolve from the
// study file's folder. Throws spec::SpecError, one line.
Study read_study_file(const std::string& path);

// The same for a study file's text; `path` names it in messages and relative paths resolve
// from its folder.
Study read_study_text(const std::string& text, const std::string& path);

// The study as a study file, spec paths absolute and seeds listed: what a study directory
// keeps as study.yaml, which reads back as the same study from anywhere.
std::string study_to_yaml(const Study& study);

}  // namespace curious::study
