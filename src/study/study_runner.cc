// `curious study`: the manifest, run here by GNU parallel or submitted as a Slurm job array,
// the progress, the final status and the stats.
#include "study/study_runner.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <thread>

#include "run_store/output_dir.h"
#include "study/process.h"
#include "study/study_after.h"

namespace curious::study {
namespace {
namespace fs = std::filesystem;

struct Tally {
  int finished = 0, running = 0, failed = 0, partial = 0, not_started = 0;
  bool operator==(const Tally&) const = default;
};

Tally tally(const std::vector<RunStatus>& statuses) {
  Tally t;
  for (const RunStatus& s : statuses) {
    switch (s.state) {
      case RunState::kFinished:
        ++t.finished;
        break;
      case RunState::kRunning:
        ++t.running;
        break;
      case RunState::kFailed:
        ++t.failed;
        break;
      case RunState::kPartial:
        ++t.partial;
        break;
      case RunState::kNotStarted:
        ++t.not_started;
        break;
    }
  }
  return t;
}

std::string progress_line(const std::string& name, const Tally& t, int runs) {
  return "study " + name + ": " + std::to_string(t.finished) + " finished, " +
         std::to_string(t.running) + " running, " + std::to_string(t.failed) + " failed, of " +
         std::to_string(runs);
}

// The status table: one line a run, then the tally.
void print_statuses(const Study& study, const std::vector<RunStatus>& statuses) {
  for (const RunStatus& s : statuses) {
    std::cout << s.name << "  " << run_state_name(s.state);
    // A run that is a command has no transitions to count.
    if (!study.run && (s.state == RunState::kPartial || s.state == RunState::kRunning)) {
      std::cout << " (" << s.transitions << " transitions so far)";
    }
    if (s.state == RunState::kFailed) std::cout << ": " << s.error;
    std::cout << "\n";
  }
  const Tally t = tally(statuses);
  std::cout << progress_line(study.name, t, static_cast<int>(statuses.size())) << "; " << t.partial
            << " partial, " << t.not_started << " not started\n";
}

void print_oracle_statuses(const std::vector<OracleStatus>& statuses) {
  for (const OracleStatus& o : statuses) {
    std::cout << o.name << "  " << oracle_state_name(o.state);
    if (o.state == OracleState::kBuilding || o.state == OracleState::kPartial) {
      std::cout << " (" << o.states_done << " states done)";
    }
    if (o.state == OracleState::kFailed) std::cout << ": " << o.error;
    std::cout << "\n";
  }
}

// The runs this invocation is about, checked before anything is written.
struct Checked {
  Study study;
  std::vector<PlannedRun> all = {};
  std::vector<PlannedRun> selected = {};
  std::vector<PlannedOracle> oracles = {};  // those the selected runs need
  StudyLayout layout = {};
};

Checked check(const StudyOptions& options) {
  if (options.out_dir.empty()) throw std::invalid_argument("--out DIR is required");
  if (options.wait && !options.slurm) throw std::invalid_argument("--wait applies to --slurm only");
  Checked c{read_study_file(options.study_file)};
  c.all = plan_runs(c.study);
  check_runs_against_specs(c.study, c.all, options.robots_dir);
  c.selected = select_runs(c.all, options.only);
  if (c.selected.empty()) {
    throw std::invalid_argument("--only '" + options.only + "' matches no run (they are named " +
                                "like '" + c.all.front().name + "')");
  }
  const std::vector<PlannedOracle> oracles = plan_oracles(c.study, c.all);
  check_oracle_worlds(c.study, c.all, oracles, options.robots_dir);
  for (const PlannedOracle& oracle : oracles) {
    const bool needed = std::any_of(c.selected.begin(), c.selected.end(), [&](const PlannedRun& r) {
      return std::find(oracle.runs.begin(), oracle.runs.end(), r.name) != oracle.runs.end();
    });
    if (needed) c.oracles.push_back(oracle);
  }
  c.layout.dir = fs::absolute(options.out_dir).lexically_normal().string();
  if (c.layout.dir.size() > 1 && c.layout.dir.back() == '/') c.layout.dir.pop_back();
  return c;
}

// The oracles' lines first: GNU parallel starts lines in order, so the oracles are under
// way before any run needs one (a run that needs one being built waits for it).
std::vector<std::string> manifest(const Checked& c, const StudyOptions& options) {
  std::vector<std::string> lines;
  for (const PlannedOracle& oracle : c.oracles) {
    lines.push_back(
        manifest_line(c.layout, oracle.name, options.curious_binary, options.robots_dir));
  }
  for (const PlannedRun& run : c.selected) {
    lines.push_back(manifest_line(c.layout, run.name, options.curious_binary, options.robots_dir));
  }
  return lines;
}

void write_study_directory(const Checked& c, const std::vector<std::string>& lines) {
  fs::create_directories(c.layout.runs());
  fs::create_directories(c.layout.logs());
  experiments::write_file_atomically(c.layout.study_file(), study_to_yaml(c.study));
  std::string text;
  for (const auto& line : lines) text += line + "\n";
  experiments::write_file_atomically(c.layout.manifest(), text);
}

// GNU parallel on the manifest, a progress line whenever the tally changes.
void run_locally(const Checked& c, const StudyOptions& options) {
  const int jobs =
      options.jobs > 0 ? options.jobs : static_cast<int>(std::thread::hardware_concurrency());
  std::cerr << "study " << c.study.name << ": " << c.selected.size() << " runs, "
            << std::max(jobs, 1) << " at a time; manifest " << c.layout.manifest() << "\n";
  if (access(options.parallel.c_str(), X_OK) != 0) {
    throw std::runtime_error("GNU parallel is missing at " + options.parallel +
                             " (bash scripts/install-deps.sh), or use --slurm");
  }
  const pid_t pid =
      start_process({options.parallel, "--will-cite", "--jobs", std::to_string(std::max(jobs, 1)),
                     "--halt", "never", "--joblog", c.layout.logs() + "/joblog.txt"},
                    {.in = c.layout.manifest()});
  Tally shown{-1};
  for (;;) {
    const bool done = poll_process(pid).has_value();
    const Tally now = tally(run_statuses(c.study, c.layout, c.selected));
    if (!(now == shown)) {
      std::cerr << progress_line(c.study.name, now, static_cast<int>(c.selected.size())) << "\n";
      shown = now;
    }
    if (done) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
}

// sbatch DIR/study.sbatch; without --wait, how to follow it.
void submit(const Checked& c, const StudyOptions& options, int tasks) {
  experiments::write_file_atomically(c.layout.sbatch(), sbatch_script(c.study, c.layout, tasks));
  const char* override_binary = std::getenv("CURIOUS_SBATCH");
  const std::string sbatch = override_binary && *override_binary ? override_binary : options.sbatch;
  std::vector<std::string> argv = {sbatch, "--parsable"};
  if (options.wait) argv.push_back("--wait");
  argv.push_back(c.layout.sbatch());
  const std::string reply = c.layout.logs() + "/sbatch.out";
  const int code = run_process(argv, {.out = reply});
  std::ifstream in(reply);
  std::string job;
  std::getline(in, job);
  job = job.substr(0, job.find(';'));  // "jobid;cluster" on a federation
  if (code != 0 && !options.wait) {
    throw std::runtime_error(sbatch + " failed (exit " + std::to_string(code) +
                             "); the job array is " + c.layout.sbatch());
  }
  if (!options.wait) {
    std::cout << "submitted job " << job << " (" << tasks
              << " tasks); watch it with: curious study " << c.layout.dir << " --status\n";
  }
}

// Each stats entry, once every run of the study is finished.
int run_stats(const Checked& c, const StudyOptions& options) {
  if (c.study.stats.empty()) return 0;
  fs::create_directories(c.layout.stats());
  std::vector<std::string> run_dirs;
  for (const PlannedRun& run : c.all) run_dirs.push_back(c.layout.run_dir(run.name));
  const std::map<std::string, std::string> places = {{"{dir}", c.layout.dir},
                                                     {"{runs}", c.layout.runs()},
                                                     {"{after}", c.layout.after()},
                                                     {"{stats}", c.layout.stats()}};
  int failed = 0;
  for (const Stats& stats : c.study.stats) {
    std::vector<std::string> args;
    for (const std::string& arg : stats.args) {
      if (arg == "{run_dirs}") {
        args.insert(args.end(), run_dirs.begin(), run_dirs.end());
        continue;
      }
      std::string text = arg;
      for (const auto& [place, value] : places) {
        for (auto at = text.find(place); at != std::string::npos;
             at = text.find(place, at + value.size())) {
          text.replace(at, place.size(), value);
        }
      }
      args.push_back(text);
    }
    const std::string out = c.layout.stats() + "/" + stats.name + ".out";
    const int code = options.run_script(stats.script, args, out);
    std::cerr << "stats " << stats.name << ": "
              << (code == 0 ? "wrote " + out : "failed (exit " + std::to_string(code) + ")")
              << "\n";
    if (code != 0) ++failed;
  }
  return failed == 0 ? 0 : 1;
}

std::vector<std::string> finished_names(const std::vector<RunStatus>& statuses) {
  std::vector<std::string> names;
  for (const RunStatus& s : statuses) {
    if (s.state == RunState::kFinished) names.push_back(s.name);
  }
  return names;
}

// The end of a run here or of a waited-for job array: the status, then each after group
// whose runs are all finished (of the whole study, not only the selected ones), then the
// stats once every run is.
int finish(const Checked& c, const StudyOptions& options) {
  const std::vector<RunStatus> statuses = run_statuses(c.study, c.layout, c.selected);
  print_statuses(c.study, statuses);
  print_oracle_statuses(oracle_statuses(c.layout, c.oracles));
  const bool selected_done = tally(statuses).finished == static_cast<int>(statuses.size());
  const std::vector<RunStatus> every = run_statuses(c.study, c.layout, c.all);
  const int after_failed = run_after_groups(
      c.layout, plan_after_groups(c.study, c.all), finished_names(every),
      {.curious_binary = options.curious_binary, .robots_dir = options.robots_dir});
  if (!selected_done) return 1;
  const Tally all = tally(every);
  if (all.finished != static_cast<int>(c.all.size())) {
    if (!c.study.stats.empty()) {
      std::cerr << "stats: not yet, " << c.all.size() - all.finished
                << " runs of the study are not finished\n";
    }
    return after_failed == 0 ? 0 : 1;
  }
  const int stats = run_stats(c, options);
  return stats == 0 && after_failed == 0 ? 0 : 1;
}

}  // namespace

int run_study(const StudyOptions& options) {
  const Checked c = check(options);
  const std::vector<std::string> lines = manifest(c, options);
  if (options.dry_run) {
    for (const auto& line : lines) std::cout << line << "\n";
    return 0;
  }
  write_study_directory(c, lines);
  if (options.slurm) {
    submit(c, options, static_cast<int>(lines.size()));
    return options.wait ? finish(c, options) : 0;
  }
  run_locally(c, options);
  return finish(c, options);
}

int show_study_status(const std::string& dir) {
  const StudyLayout layout{fs::absolute(dir).lexically_normal().string()};
  if (!fs::exists(layout.study_file())) {
    throw std::runtime_error("'" + dir + "' is no study directory (no study.yaml)");
  }
  const Study study = read_study_file(layout.study_file());
  const std::vector<PlannedRun> runs = plan_runs(study);
  const std::vector<RunStatus> statuses = run_statuses(study, layout, runs);
  print_statuses(study, statuses);
  const std::vector<OracleStatus> oracles = oracle_statuses(layout, plan_oracles(study, runs));
  print_oracle_statuses(oracles);
  const bool oracle_failed = std::any_of(oracles.begin(), oracles.end(), [](const OracleStatus& o) {
    return o.state == OracleState::kFailed;
  });
  int after_failed = oracle_failed ? 1 : 0;
  for (const AfterStatus& a :
       after_statuses(layout, plan_after_groups(study, runs), finished_names(statuses))) {
    std::cout << "after " << a.name << "  " << after_state_name(a.state);
    if (a.state == AfterState::kWaiting) {
      std::cout << " (" << a.finished << " of " << a.runs << " runs finished)";
    }
    if (a.state == AfterState::kFailed) {
      std::cout << ": " << a.error;
      ++after_failed;
    }
    std::cout << "\n";
  }
  return tally(statuses).failed > 0 || after_failed > 0 ? 1 : 0;
}

}  // namespace curious::study
