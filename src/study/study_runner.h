// The one runner of studies (docs/study-format.md): `curious study FILE --out DIR` expands a
// study into DIR/manifest.txt and runs it with GNU parallel or as a Slurm job array;
// `curious study-run DIR NAME`, one manifest line, does what is left of one run; `curious
// study DIR --status` says how far each run is. A study directory:
//
//   DIR/study.yaml     the study as read (spec paths absolute), for study-run and --status
//   DIR/manifest.txt   one command per run
//   DIR/study.sbatch   with --slurm: the job array
//   DIR/runs/NAME/     each run's directory, its steps' outputs in it
//   DIR/oracles/NAME/  each oracle (`oracle:`), built by its own manifest line
//   DIR/logs/NAME.out, .err, .exit (study-run's exit code), .lock (held while it runs)
//   DIR/after/GROUP/   each after group's command's files; GROUP.out, its stdout, means done
//   DIR/logs/after/GROUP.err, .exit
//   DIR/stats/         the stats scripts' outputs
//
// What is finished is read from each run's database (meta `ended`, RunDatabase::kEndedKey)
// and its steps' outputs (a run that is a command: from that command's output), never from
// text, so that running the manifest again skips
// finished runs and continues interrupted ones (`explore --resume`).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "study/study_file.h"
#include "study/study_plan.h"

namespace curious::study {

enum class RunState { kFinished, kRunning, kPartial, kFailed, kNotStarted };

const char* run_state_name(RunState state);  // "finished", "running", ...

struct RunStatus {
  std::string name;
  RunState state = RunState::kNotStarted;
  int transitions = 0;     // committed so far, of all agents
  std::string error = {};  // failed: the last line of its stderr log
};

// Every run's state, from its database, its steps' outputs and its logs.
std::vector<RunStatus> run_statuses(const Study& study, const StudyLayout& layout,
                                    const std::vector<PlannedRun>& runs);

enum class OracleState { kDone, kBuilding, kPartial, kFailed, kNotStarted };

const char* oracle_state_name(OracleState state);  // "done", "building", ...

struct OracleStatus {
  std::string name;
  OracleState state = OracleState::kNotStarted;
  int states_done = 0;     // states of DIR/oracles/NAME/states/ written so far
  std::string error = {};  // failed: the last line of its stderr log
};

// Each oracle's state: done (its oracle.json exists), building (its lock is held),
// failed (its line exited non-zero), partial (some states written) or not started.
std::vector<OracleStatus> oracle_statuses(const StudyLayout& layout,
                                          const std::vector<PlannedOracle>& oracles);

// One manifest line's work (`curious study-run DIR NAME`).
struct StudyRunOptions {
  std::string dir;             // the study directory
  std::string name;            // the run
  std::string curious_binary;  // the program that explores and runs the steps
  std::string robots_dir;      // passed on as --robots; empty: the default
};

// NAME may be an oracle's (plan_oracles): it is built, or waited for while another process
// builds it. A run: takes the run's lock (refused if another process has it), then: nothing if its
// database says it ended complete, `explore --resume` if it has a database, else a fresh `explore`;
// then each step whose output is missing. Writes DIR/logs/NAME.exit. Returns the exit code
// of what failed, 0 when the run and its steps are done. Throws spec::SpecError or
// std::runtime_error (one line) for an unreadable study directory or an unknown run.
int run_study_run(const StudyRunOptions& options);

// Runs a stats script (scripts/SCRIPT with Debian's Python), its stdout into `out`; its exit
// code. Given by the caller, which knows the launcher (cli/figure_scripts.h).
using ScriptRunner = std::function<int(
    const std::string& script, const std::vector<std::string>& args, const std::string& out)>;

struct StudyOptions {
  std::string study_file;
  std::string out_dir;
  int jobs = 0;  // runs at a time locally; 0: the machine's cores
  bool slurm = false;
  bool wait = false;  // with slurm: until the job array ends
  std::string only;   // a glob of run names; empty: every run
  bool dry_run = false;
  std::string curious_binary;
  std::string robots_dir;
  ScriptRunner run_script;
  // GNU parallel, and sbatch (its path, or a name looked up in PATH).
  std::string parallel = "/usr/bin/parallel";
  std::string sbatch = "sbatch";
};

// Reads and checks the study (every run's spec with its overrides) before anything is
// written, then per the options: prints the manifest (dry run), submits the job array, or
// runs the manifest here with progress, then the after groups whose runs are all finished
// (study/study_after.h), then the stats. Returns 0 when every selected run is finished (and
// the after groups and stats that could run succeeded), 1 otherwise. Throws
// spec::SpecError, std::invalid_argument or std::runtime_error, one line.
int run_study(const StudyOptions& options);

// `curious study DIR --status`: every run's state and every after group's, printed; 1 if
// one failed, else 0.
int show_study_status(const std::string& dir);

}  // namespace curious::study
