// How far each run of a study is, from its database, its steps' outputs and its logs.
#include <filesystem>
#include <fstream>

#include "common/json_file.h"
#include "study/process.h"
#include "study/run_files.h"
#include "study/study_runner.h"

namespace curious::study {
namespace {
namespace fs = std::filesystem;

std::string read_first_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  return last;
}

bool ended_interrupted(const std::string& run_dir) {
  try {
    return run_end(run_dir) == "interrupted";
  } catch (const std::exception&) {
    return false;
  }
}

RunStatus status_of(const Study& study, const StudyLayout& layout, const PlannedRun& run) {
  RunStatus status{run.name};
  const std::string run_dir = layout.run_dir(run.name);
  if (lock_is_held(layout.log(run.name, "lock"))) {
    status.state = RunState::kRunning;
    // A database being created cannot be read yet: no transitions so far.
    try {
      status.transitions = committed_transitions(run_dir);
    } catch (const std::exception&) {
    }
    return status;
  }
  const std::string exit_file = layout.log(run.name, "exit");
  const std::string exit_code = fs::exists(exit_file) ? read_first_line(exit_file) : "";
  // A run stopped by a signal (Ctrl-C, Slurm's time limit) ended interrupted: partial, not
  // failed; the study run again continues it.
  if (!exit_code.empty() && exit_code != "0" && !ended_interrupted(run_dir)) {
    status.state = RunState::kFailed;
    status.error = last_line(layout.log(run.name, "err"));
    if (status.error.empty()) status.error = "exit " + exit_code;
    try {
      status.transitions = committed_transitions(run_dir);
    } catch (const std::exception&) {
    }
    return status;
  }
  try {
    status.transitions = committed_transitions(run_dir);
    if (run_finished(study, run_dir)) {
      status.state = RunState::kFinished;
    } else if (fs::exists(run_dir + "/run.sqlite")) {
      status.state = RunState::kPartial;
    }
  } catch (const std::exception& e) {
    // A database that cannot be read (damaged, of a newer schema) fails this run alone.
    status.state = RunState::kFailed;
    status.error = common::one_line(e.what());
  }
  return status;
}

}  // namespace

const char* run_state_name(RunState state) {
  switch (state) {
    case RunState::kFinished:
      return "finished";
    case RunState::kRunning:
      return "running";
    case RunState::kPartial:
      return "partial";
    case RunState::kFailed:
      return "failed";
    case RunState::kNotStarted:
      return "not started";
  }
  return "";
}

const char* oracle_state_name(OracleState state) {
  switch (state) {
    case OracleState::kDone:
      return "done";
    case OracleState::kBuilding:
      return "building";
    case OracleState::kPartial:
      return "partial";
    case OracleState::kFailed:
      return "failed";
    case OracleState::kNotStarted:
      return "not started";
  }
  return "";
}

std::vector<OracleStatus> oracle_statuses(const StudyLayout& layout,
                                          const std::vector<PlannedOracle>& oracles) {
  std::vector<OracleStatus> statuses;
  for (const PlannedOracle& oracle : oracles) {
    OracleStatus status{oracle.name};
    const fs::path states = fs::path(layout.oracle_dir(oracle.name)) / "states";
    std::error_code ignored;
    if (fs::is_directory(states, ignored)) {
      for (const auto& entry : fs::directory_iterator(states, ignored)) {
        if (entry.path().extension() == ".json") ++status.states_done;
      }
    }
    const std::string exit_file = layout.log(oracle.name, "exit");
    const std::string code = fs::exists(exit_file) ? read_first_line(exit_file) : "";
    if (fs::exists(layout.oracle_file(oracle.name))) {
      status.state = OracleState::kDone;
    } else if (lock_is_held(layout.log(oracle.name, "lock"))) {
      status.state = OracleState::kBuilding;
    } else if (!code.empty() && code != "0") {
      status.state = OracleState::kFailed;
      status.error = last_line(layout.log(oracle.name, "err"));
      if (status.error.empty()) status.error = "exit " + code;
    } else if (status.states_done > 0 || fs::exists(layout.oracle_dir(oracle.name))) {
      status.state = OracleState::kPartial;
    }
    statuses.push_back(status);
  }
  return statuses;
}

std::vector<RunStatus> run_statuses(const Study& study, const StudyLayout& layout,
                                    const std::vector<PlannedRun>& runs) {
  std::vector<RunStatus> statuses;
  for (const PlannedRun& run : runs) statuses.push_back(status_of(study, layout, run));
  return statuses;
}

}  // namespace curious::study
