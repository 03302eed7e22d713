// What a study's run has made, read from its files: the run database's end, its steps'
// outputs. Shared by study-run, which decides what is left to do, and the status.
#pragma once

#include <optional>
#include <string>

#include "study/study_file.h"
#include "study/study_plan.h"

namespace curious::study {

// The run database's meta `ended` ("complete", "interrupted"); nothing when there is no
// database or it has not ended.
std::optional<std::string> run_end(const std::string& run_dir);

// Transitions committed so far, of all agents; 0 without a database.
int committed_transitions(const std::string& run_dir);

// The file whose presence says a step is done: its stdout, renamed into place when the
// step succeeded (plan, check-safety: NAME.json; compare-planners: NAME.out beside its
// NAME/ folder; missing-information: NAME.csv).
std::string step_output(const std::string& run_dir, const Step& step);

// Whether the run ended complete and every step has its output; for a study whose runs are
// a command (Study::run), whether that command's output is there.
bool run_finished(const Study& study, const std::string& run_dir);

}  // namespace curious::study
