// A study's grid expanded into runs, each with its name, its spec and its overrides, and
// the manifest that runs them: one shell command per run (docs/study-format.md, "Runs").
//
// A run's name joins, with '-': its case's name (if the study has cases); for each axis in
// the file's order, the value alone for `explorer` (explorer.kind) and `experiment`, else
// the key's last part, '_' and the value (ties_random, k_2n, imperfection_0.5); and
// seedS. Characters of a value other than letters, digits and _ . + - become '_'.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "study/study_file.h"

namespace curious::study {

struct PlannedRun {
  std::string name;          // "curious-seed3", "least-tried-ties_index-seed1"
  SpecSource spec;           // the case's, the experiment axis's, or the study's
  std::vector<Setting> set;  // the study's set, the case's, the axes', then the seed
  // Its place in the grid: each axis's key (and "case") with its part of the run's name.
  std::vector<std::pair<std::string, std::string>> coordinates = {};
  std::uint64_t seed = 0;
};

// One command of an `after` entry: over the runs of one combination of its group_by
// axes' values.
struct AfterGroup {
  // The entry's name, then the group's values as in run names, joined with '-'
  // ("compare-planners-table"); the entry's name alone when it groups by nothing.
  std::string name;
  const After* after = nullptr;   // the entry, of the Study given to plan_after_groups
  std::vector<std::string> runs;  // the group's run names, in the grid's order
};

// One oracle of the study's `oracle:`: of the world of the runs of one combination of its
// group_by axes' values.
struct PlannedOracle {
  // "oracle", then the group's values as in run names, joined with '-'
  // ("oracle-imperfection_1"). Also its manifest line's name: it is refused as a run's.
  std::string name;
  SpecSource spec;                // the group's first run's
  std::vector<Setting> set;       // the grouped axes' values (a case's set), then oracle.set
  std::vector<std::string> runs;  // the runs judged against it, in the grid's order
};

// The study's oracles, in the order of their first runs; none without `oracle:`. Throws
// spec::SpecError naming the study file when an oracle would share a run's name.
std::vector<PlannedOracle> plan_oracles(const Study& study, const std::vector<PlannedRun>& runs);

// The oracle the run `run` is judged against; nullptr when the study has none.
const PlannedOracle* oracle_of(const std::vector<PlannedOracle>& oracles, const std::string& run);

// Reads every oracle's spec (its settings, its seed) and the spec of each of its runs'
// combinations (at the first seed), and refuses a run of another world than its oracle's:
// spec::SpecError, "study 'FILE': run 'NAME' is not of the world of oracle 'ORACLE':
// imperfection differs ...".
void check_oracle_worlds(const Study& study, const std::vector<PlannedRun>& runs,
                         const std::vector<PlannedOracle>& oracles, const std::string& robots_dir);

// The option `name` of the study's oracle (`repeats`, `seed`), or `fallback`.
std::string oracle_option(const Oracle& oracle, const std::string& name,
                          const std::string& fallback);

// Every after entry's groups, in the order of the entries, then of each group's first run.
// Throws spec::SpecError naming the study file when two groups would share a name.
std::vector<AfterGroup> plan_after_groups(const Study& study, const std::vector<PlannedRun>& runs);

// Every run of the grid: cases x axes (the first axis outermost) x seeds (innermost).
// Throws spec::SpecError naming the study file when two runs would share a name.
std::vector<PlannedRun> plan_runs(const Study& study);

// Reads the spec of every combination of the grid (at the first seed) with its overrides,
// so that a value the spec refuses fails before anything runs: spec::SpecError, "study
// 'FILE': run 'NAME': " and the spec reader's one line.
void check_runs_against_specs(const Study& study, const std::vector<PlannedRun>& runs,
                              const std::string& robots_dir);

// The runs whose names match the shell glob `pattern` (fnmatch); all when it is empty.
std::vector<PlannedRun> select_runs(const std::vector<PlannedRun>& runs,
                                    const std::string& pattern);

// The run named `name`; throws std::invalid_argument naming the study file if there is none.
const PlannedRun& find_run(const Study& study, const std::vector<PlannedRun>& runs,
                           const std::string& name);

// Whether `name` can be a run's name: a single file name (no '/', not "." or ".."), so that
// a name from the command line cannot reach outside the study directory.
bool is_run_name(const std::string& name);

// `text` quoted for bash, so that any path reaches the program as given.
std::string shell_quote(const std::string& text);

// Where a study directory keeps its parts.
struct StudyLayout {
  std::string dir;  // absolute
  std::string study_file() const { return dir + "/study.yaml"; }
  std::string manifest() const { return dir + "/manifest.txt"; }
  std::string sbatch() const { return dir + "/study.sbatch"; }
  std::string runs() const { return dir + "/runs"; }
  std::string logs() const { return dir + "/logs"; }
  std::string stats() const { return dir + "/stats"; }
  std::string after() const { return dir + "/after"; }
  // An after group's folder (the command's --out) and its stdout, whose presence means done.
  std::string after_dir(const std::string& group) const { return after() + "/" + group; }
  std::string after_output(const std::string& group) const { return after_dir(group) + ".out"; }
  std::string after_log(const std::string& group, const char* ending) const {
    return logs() + "/after/" + group + "." + ending;
  }
  std::string run_dir(const std::string& name) const { return runs() + "/" + name; }
  // An oracle's directory (`curious oracle --out`) and its file, whose presence means done.
  std::string oracles() const { return dir + "/oracles"; }
  std::string oracle_dir(const std::string& oracle) const { return oracles() + "/" + oracle; }
  std::string oracle_file(const std::string& oracle) const {
    return oracle_dir(oracle) + "/oracle.json";
  }
  std::string log(const std::string& name, const char* ending) const {
    return logs() + "/" + name + "." + ending;
  }
};

// One run's manifest line: `curious study-run DIR NAME`, its stdout and stderr into
// DIR/logs/NAME.out and .err. Safe to run again: study-run decides from the run's database
// what is left to do.
std::string manifest_line(const StudyLayout& layout, const std::string& name,
                          const std::string& curious_binary, const std::string& robots_dir);

// DIR/study.sbatch for `sbatch --array=1-N`: task i runs manifest line i.
std::string sbatch_script(const Study& study, const StudyLayout& layout, int tasks);

}  // namespace curious::study
