// `curious study-run DIR NAME`: one run of a study and its steps, or the command a run is,
// doing only what is left.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <thread>

#include "run_store/output_dir.h"
#include "run_store/run_database.h"
#include "spec/experiment_spec.h"
#include "study/process.h"
#include "study/run_files.h"
#include "study/study_runner.h"

namespace curious::study {
namespace {
namespace fs = std::filesystem;
using experiments::RunDatabase;

std::vector<std::string> program(const StudyRunOptions& options) {
  std::vector<std::string> argv = {options.curious_binary};
  if (!options.robots_dir.empty()) argv.insert(argv.end(), {"--robots", options.robots_dir});
  return argv;
}

std::string command_text(const std::vector<std::string>& argv) {
  std::string text;
  for (const auto& word : argv) {
    if (!text.empty()) text += ' ';
    text += shell_quote(word);
  }
  return text;
}

// The exploration: continued from its database when it has one, else from the start (a
// directory without a database holds nothing a run needs: --overwrite).
int explore(const StudyRunOptions& options, const PlannedRun& run, const std::string& run_dir) {
  std::vector<std::string> argv = program(options);
  argv.push_back("explore");
  if (RunDatabase::exists(run_dir)) {
    argv.insert(argv.end(), {"--resume", run_dir});
  } else if (!run.spec.path.empty()) {
    argv.insert(argv.end(), {"--spec", run.spec.path, "--out", run_dir, "--overwrite"});
  } else {
    argv.insert(argv.end(), {"--experiment", run.spec.experiment, "--out", run_dir, "--overwrite"});
  }
  // Resuming, the same settings are given again: the preparation then refuses a run that
  // some other study made differently, naming the key.
  for (const Setting& s : run.set) argv.insert(argv.end(), {"--set", s.key + "=" + s.value});
  argv.push_back("--no-progress");
  std::cout << "study-run: " << command_text(argv) << std::endl;
  const int code = run_process(argv);
  if (code != 0) return code;
  if (run_end(run_dir) != "complete") {
    std::cerr << "study-run: the exploration of '" << run.name << "' was interrupted\n";
    return 1;
  }
  return 0;
}

std::vector<std::string> step_command(const StudyRunOptions& options, const Step& step,
                                      const std::string& run_dir) {
  std::vector<std::string> argv = program(options);
  argv.push_back(step_command_name(step.command));
  switch (step.command) {
    case StepCommand::kPlan:
      argv.insert(argv.end(), {"--model", run_dir});
      break;
    case StepCommand::kComparePlanners:
      argv.insert(argv.end(), {"--model", run_dir, "--out", run_dir + "/" + step.name});
      break;
    case StepCommand::kCheckSafety:
      argv.insert(argv.end(), {"--spec", run_dir + "/spec.yaml"});
      break;
    case StepCommand::kMissingInformation:
      argv.push_back(run_dir);  // the oracle comes with the step's extra arguments
      break;
    case StepCommand::kAccuracy:
    case StepCommand::kOracle:
      throw std::logic_error(std::string(step_command_name(step.command)) + " is not a step");
  }
  const std::vector<std::string> arguments = step_option_arguments(step);
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  return argv;
}

// A step's stdout goes to a temporary file renamed into place when it succeeds, so that
// its output's presence means it is done.
int run_step(const StudyRunOptions& options, const Step& step, const std::string& run_dir,
             const std::vector<std::string>& extra = {}) {
  const std::string output = step_output(run_dir, step);
  if (fs::exists(output)) return 0;
  std::vector<std::string> argv = step_command(options, step, run_dir);
  argv.insert(argv.end(), extra.begin(), extra.end());
  std::cout << "study-run: " << command_text(argv) << " >" << shell_quote(output) << std::endl;
  const std::string partial = output + ".partial";
  const int code = run_process(argv, {.out = partial});
  if (code != 0) {
    std::error_code ignored;
    fs::remove(partial, ignored);
    // Nothing more on stderr: its last line, the step's own error, is what the status shows.
    return code;
  }
  fs::rename(partial, output);
  return 0;
}

// A run that is a command, not an exploration: the run's spec, its overrides applied and
// every default filled (what an exploration would store), written as RUN/spec.yaml for the
// command, which is then given the run's seed.
int run_command(const StudyRunOptions& options, const Study& study, const PlannedRun& run,
                const std::string& run_dir) {
  if (fs::exists(step_output(run_dir, *study.run))) {
    std::cout << "study-run: '" << run.name << "' has its " << study.run->name
              << " output; nothing to do\n";
    return 0;
  }
  const std::string path =
      run.spec.path.empty() ? spec::shipped_spec_by_name(run.spec.experiment) : run.spec.path;
  spec::SpecOverrides overrides{.set = {}, .robots_dir = options.robots_dir};
  for (const Setting& s : run.set) overrides.set.emplace_back(s.key, s.value);
  fs::create_directories(run_dir);
  experiments::write_file_atomically(
      run_dir + "/spec.yaml", spec::spec_to_yaml(spec::load_experiment_spec(path, overrides)));
  return run_step(options, *study.run, run_dir, {"--seed", std::to_string(run.seed)});
}

// `curious oracle` into DIR/oracles/NAME: resumed where a killed build stopped.
std::vector<std::string> oracle_command(const StudyRunOptions& options, const Study& study,
                                        const StudyLayout& layout, const PlannedOracle& oracle) {
  std::vector<std::string> argv = program(options);
  argv.push_back("oracle");
  if (!oracle.spec.path.empty()) {
    argv.insert(argv.end(), {"--spec", oracle.spec.path});
  } else {
    argv.insert(argv.end(), {"--experiment", oracle.spec.experiment});
  }
  for (const Setting& s : oracle.set) argv.insert(argv.end(), {"--set", s.key + "=" + s.value});
  const std::vector<std::string> arguments =
      step_option_arguments({StepCommand::kOracle, "oracle", study.oracle->options});
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  argv.insert(argv.end(), {"--out", layout.oracle_dir(oracle.name)});
  return argv;
}

// The oracle built, by this process or another: while another holds its lock (its own
// manifest line, or a run that needed it first), this one waits, so that one process
// builds it and no two explore its reference run at once; then whatever is left is built
// here. Its oracle.json's presence means done.
int ensure_oracle(const StudyRunOptions& options, const Study& study, const StudyLayout& layout,
                  const PlannedOracle& oracle) {
  bool told = false;
  for (;;) {
    if (fs::exists(layout.oracle_file(oracle.name))) return 0;
    const FileLock lock(layout.log(oracle.name, "lock"));
    if (lock.held()) {
      if (fs::exists(layout.oracle_file(oracle.name))) return 0;
      fs::create_directories(layout.oracles());
      const std::vector<std::string> argv = oracle_command(options, study, layout, oracle);
      std::cout << "study-run: " << command_text(argv) << std::endl;
      const int code = run_process(argv);
      if (code == 0 && !fs::exists(layout.oracle_file(oracle.name))) {
        std::cerr << "study-run: oracle '" << oracle.name << "' was not merged\n";
        return 1;
      }
      return code;
    }
    if (!told) {
      std::cout << "study-run: waiting for oracle '" << oracle.name
                << "', being built by another process" << std::endl;
      told = true;
    }
    std::this_thread::sleep_for(std::chrono::seconds(2));
  }
}

int run_and_steps(const StudyRunOptions& options, const Study& study, const PlannedRun& run,
                  const std::string& run_dir, const StudyLayout& layout) {
  if (run_end(run_dir) != "complete") {
    const int code = explore(options, run, run_dir);
    if (code != 0) return code;
  } else {
    std::cout << "study-run: '" << run.name << "' is explored; nothing to explore\n";
  }
  const std::vector<PlannedOracle> oracles = plan_oracles(study, plan_runs(study));
  for (const Step& step : study.steps) {
    std::vector<std::string> extra;
    if (step.command == StepCommand::kMissingInformation &&
        !fs::exists(step_output(run_dir, step))) {
      const PlannedOracle* oracle = oracle_of(oracles, run.name);
      if (oracle == nullptr) throw std::logic_error("run '" + run.name + "' has no oracle");
      const int code = ensure_oracle(options, study, layout, *oracle);
      if (code != 0) return code;
      extra = {"--oracle", layout.oracle_dir(oracle->name)};
    }
    const int code = run_step(options, step, run_dir, extra);
    if (code != 0) return code;
  }
  return 0;
}

// A manifest line that is an oracle: built (or waited for) under its lock; DIR/logs/NAME.exit
// written as a run's.
int run_study_oracle(const StudyRunOptions& options, const Study& study, const StudyLayout& layout,
                     const PlannedOracle& oracle) {
  const std::string exit_file = layout.log(oracle.name, "exit");
  int code = 1;
  try {
    if (fs::exists(layout.oracle_file(oracle.name))) {
      std::cout << "study-run: oracle '" << oracle.name << "' is built; nothing to do\n";
      code = 0;
    } else {
      code = ensure_oracle(options, study, layout, oracle);
    }
  } catch (const std::exception& e) {
    std::cerr << "study-run: " << e.what() << "\n";
  }
  std::ofstream(exit_file) << code << "\n";
  return code;
}

}  // namespace

int run_study_run(const StudyRunOptions& options) {
  const StudyLayout layout{fs::absolute(options.dir).lexically_normal().string()};
  if (!fs::exists(layout.study_file())) {
    throw std::runtime_error("'" + options.dir + "' is no study directory (no study.yaml)");
  }
  if (!is_run_name(options.name)) {
    throw std::invalid_argument("'" + options.name + "' is no run name of a study");
  }
  fs::create_directories(layout.logs());
  // An oracle's line: its lock is taken by whoever builds it (ensure_oracle), waited for
  // by the others. A study that cannot be read is left to the run's path below, which
  // says why and leaves the exit code the status reads.
  std::optional<Study> study_read;
  try {
    study_read = read_study_file(layout.study_file());
  } catch (const std::exception&) {
  }
  if (study_read) {
    for (const PlannedOracle& oracle : plan_oracles(*study_read, plan_runs(*study_read))) {
      if (oracle.name == options.name) {
        return run_study_oracle(options, *study_read, layout, oracle);
      }
    }
  }
  const FileLock lock(layout.log(options.name, "lock"));
  if (!lock.held()) {
    throw std::runtime_error("run '" + options.name + "' of the study in '" + layout.dir +
                             "' is being run by another process");
  }
  const std::string exit_file = layout.log(options.name, "exit");
  fs::remove(exit_file);
  // Everything from reading the study on is inside: a run that cannot start (its spec gone,
  // say) leaves an exit code, so the status lists it as failed with its error, not as
  // "not started".
  int code = 1;
  try {
    const Study study = read_study_file(layout.study_file());
    const std::vector<PlannedRun> runs = plan_runs(study);
    const PlannedRun& run = find_run(study, runs, options.name);
    fs::create_directories(layout.runs());
    const std::string run_dir = layout.run_dir(run.name);
    code = study.run ? run_command(options, study, run, run_dir)
                     : run_and_steps(options, study, run, run_dir, layout);
  } catch (const std::exception& e) {
    std::cerr << "study-run: " << e.what() << "\n";
  }
  std::ofstream(exit_file) << code << "\n";
  return code;
}

}  // namespace curious::study
