// The after groups of a study: their state, and running the ones that are ready.
#include "study/study_after.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "study/process.h"

namespace curious::study {
namespace {
namespace fs = std::filesystem;

std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  return last;
}

std::string first_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

int count_finished(const AfterGroup& group, const std::vector<std::string>& finished_runs) {
  return static_cast<int>(
      std::count_if(group.runs.begin(), group.runs.end(), [&](const std::string& run) {
        return std::find(finished_runs.begin(), finished_runs.end(), run) != finished_runs.end();
      }));
}

AfterStatus status_of(const StudyLayout& layout, const AfterGroup& group,
                      const std::vector<std::string>& finished_runs) {
  AfterStatus status{group.name};
  status.runs = static_cast<int>(group.runs.size());
  status.finished = count_finished(group, finished_runs);
  const std::string exit_file = layout.after_log(group.name, "exit");
  const std::string code = fs::exists(exit_file) ? first_line(exit_file) : "";
  if (fs::exists(layout.after_output(group.name))) {
    status.state = AfterState::kDone;
  } else if (!code.empty() && code != "0") {
    status.state = AfterState::kFailed;
    status.error = last_line(layout.after_log(group.name, "err"));
    if (status.error.empty()) status.error = "exit " + code;
  } else {
    status.state = status.finished == status.runs ? AfterState::kReady : AfterState::kWaiting;
  }
  return status;
}

// `curious COMMAND --model RUN ... --out DIR/after/GROUP OPTIONS`.
std::vector<std::string> after_command(const StudyLayout& layout, const AfterGroup& group,
                                       const AfterOptions& options) {
  std::vector<std::string> argv = {options.curious_binary};
  if (!options.robots_dir.empty()) argv.insert(argv.end(), {"--robots", options.robots_dir});
  const Step& step = group.after->step;
  argv.push_back(step_command_name(step.command));
  for (const std::string& run : group.runs) {
    argv.insert(argv.end(), {"--model", layout.run_dir(run)});
  }
  argv.insert(argv.end(), {"--out", layout.after_dir(group.name)});
  const std::vector<std::string> arguments = step_option_arguments(step);
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  return argv;
}

// One group: stdout to a temporary renamed into place on success; the exit code kept.
int run_group(const StudyLayout& layout, const AfterGroup& group, const AfterOptions& options) {
  fs::create_directories(layout.after());
  fs::create_directories(fs::path(layout.after_log(group.name, "err")).parent_path());
  const std::string output = layout.after_output(group.name);
  // Two runners on one study directory (two --only subsets, a local run beside --slurm
  // --wait) may both find a group ready: one runs it, the other leaves it alone.
  const FileLock lock(layout.after_log(group.name, "lock"));
  if (!lock.held()) {
    std::cerr << "after " << group.name << ": being run by another process; left to it\n";
    return 0;
  }
  if (fs::exists(output)) return 0;  // finished by that process before the lock was free
  const std::string partial = output + ".partial";
  const std::vector<std::string> argv = after_command(layout, group, options);
  std::string text;
  for (const auto& word : argv) {
    if (!text.empty()) text += ' ';
    text += shell_quote(word);
  }
  std::cerr << "after " << group.name << ": " << text << "\n";
  const int code = run_process(argv, {.out = partial, .err = layout.after_log(group.name, "err")});
  std::ofstream(layout.after_log(group.name, "exit")) << code << "\n";
  if (code != 0) {
    std::error_code ignored;
    fs::remove(partial, ignored);
    std::cerr << "after " << group.name << ": failed (exit " << code
              << "): " << last_line(layout.after_log(group.name, "err")) << "\n";
    return code;
  }
  fs::rename(partial, output);
  std::cerr << "after " << group.name << ": wrote " << layout.after_dir(group.name) << "\n";
  return 0;
}

}  // namespace

const char* after_state_name(AfterState state) {
  switch (state) {
    case AfterState::kDone:
      return "done";
    case AfterState::kFailed:
      return "failed";
    case AfterState::kReady:
      return "ready";
    case AfterState::kWaiting:
      return "waiting";
  }
  return "";
}

std::vector<AfterStatus> after_statuses(const StudyLayout& layout,
                                        const std::vector<AfterGroup>& groups,
                                        const std::vector<std::string>& finished_runs) {
  std::vector<AfterStatus> statuses;
  for (const AfterGroup& group : groups) {
    statuses.push_back(status_of(layout, group, finished_runs));
  }
  return statuses;
}

int run_after_groups(const StudyLayout& layout, const std::vector<AfterGroup>& groups,
                     const std::vector<std::string>& finished_runs, const AfterOptions& options) {
  int failed = 0;
  for (const AfterGroup& group : groups) {
    const AfterStatus status = status_of(layout, group, finished_runs);
    if (status.state == AfterState::kDone) continue;
    if (status.finished < status.runs) {
      std::cerr << "after " << group.name << ": not yet, " << status.runs - status.finished
                << " of its " << status.runs << " runs are not finished\n";
      continue;
    }
    if (run_group(layout, group, options) != 0) ++failed;
  }
  return failed;
}

}  // namespace curious::study
