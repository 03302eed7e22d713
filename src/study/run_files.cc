#include "study/run_files.h"

#include <filesystem>
#include <numeric>

#include "run_store/run_database.h"

namespace curious::study {

using experiments::RunDatabase;

std::optional<std::string> run_end(const std::string& run_dir) {
  if (!RunDatabase::exists(run_dir)) return std::nullopt;
  return RunDatabase::open_for_reading(run_dir).find_meta(RunDatabase::kEndedKey);
}

int committed_transitions(const std::string& run_dir) {
  if (!RunDatabase::exists(run_dir)) return 0;
  const auto counts = RunDatabase::open_for_reading(run_dir).transition_counts();
  return std::accumulate(counts.begin(), counts.end(), 0,
                         [](int sum, const auto& entry) { return sum + entry.second; });
}

std::string step_output(const std::string& run_dir, const Step& step) {
  const char* ending = step.command == StepCommand::kComparePlanners      ? ".out"
                       : step.command == StepCommand::kMissingInformation ? ".csv"
                                                                          : ".json";
  return run_dir + "/" + step.name + ending;
}

bool run_finished(const Study& study, const std::string& run_dir) {
  if (study.run) return std::filesystem::exists(step_output(run_dir, *study.run));
  if (run_end(run_dir) != "complete") return false;
  for (const Step& step : study.steps) {
    if (!std::filesystem::exists(step_output(run_dir, step))) return false;
  }
  return true;
}

}  // namespace curious::study
