// A study's `after` entries (docs/study-format.md, "After"): one command per group of runs,
// over all the group's models at once, run by `curious study` once every run of the group
// is finished. A group's stdout goes to DIR/after/GROUP.out, written to a temporary and
// renamed when the command succeeds, so that its presence means done and a study run again
// skips it; the command writes its own files into DIR/after/GROUP/. Its stderr goes to
// DIR/logs/after/GROUP.err and its exit code to GROUP.exit, for the status.
#pragma once

#include <string>
#include <vector>

#include "study/study_file.h"
#include "study/study_plan.h"

namespace curious::study {

enum class AfterState { kDone, kFailed, kReady, kWaiting };

const char* after_state_name(AfterState state);  // "done", "failed", "ready", "waiting"

struct AfterStatus {
  std::string name;  // the group's
  AfterState state = AfterState::kWaiting;
  int finished = 0;        // of its runs
  int runs = 0;            // in the group
  std::string error = {};  // failed: the last line of its stderr
};

// Each group's state: done (its output exists), failed (it ran and exited non-zero),
// ready (every run finished, not yet run) or waiting (some run is not finished).
// `finished_runs` names the study's finished runs.
std::vector<AfterStatus> after_statuses(const StudyLayout& layout,
                                        const std::vector<AfterGroup>& groups,
                                        const std::vector<std::string>& finished_runs);

struct AfterOptions {
  std::string curious_binary;
  std::string robots_dir;  // passed on as --robots; empty: the default
};

// Runs every group that is ready (or failed before and now ready again), one after
// another, and says on stderr what each did. Returns how many failed.
int run_after_groups(const StudyLayout& layout, const std::vector<AfterGroup>& groups,
                     const std::vector<std::string>& finished_runs, const AfterOptions& options);

}  // namespace curious::study
