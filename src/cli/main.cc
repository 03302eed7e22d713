// The `curious` command line: parses and checks arguments, runs one command of the
// experiments layer, prints its result. Errors are one line on stderr and a non-zero exit.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "cli/agent_bench.h"
#include "cli/demo.h"
#include "cli/figure_scripts.h"
#include "cli/graph_study.h"
#include "cli/info_world.h"
#include "cli/physics_bench.h"
#include "cli/run_replay.h"
#include "cli/run_verification.h"
#include "cli/trial_recordings.h"
#include "common/directories.h"
#include "common/duration_text.h"
#include "common/json_file.h"
#include "common/parse_number.h"
#include "evaluation/hand_target_trials.h"
#include "evaluation/oracle_build.h"
#include "evaluation/plan_report.h"
#include "evaluation/plan_trials.h"
#include "evaluation/planner_comparison.h"
#include "evaluation/run_missing_information.h"
#include "evaluation/safety_check.h"
#include "evaluation/target_trials.h"
#include "exploration/body_events.h"
#include "exploration/exploration.h"
#include "exploration/world.h"
#include "render/render_run.h"
#include "render/video.h"
#include "run_store/derived_files.h"
#include "run_store/output_dir.h"
#include "run_store/run_database.h"
#include "spec/experiment_spec.h"
#include "spec/prepare_exploration.h"
#include "spec/robot_description.h"
#include "spec/spec_keys.h"
#include "spec/spec_run.h"
#include "spec/stop_on_signal.h"
#include "study/study_runner.h"
#include "viewer/viewer.h"

namespace {

using namespace curious;

std::atomic<bool> g_stop{false};

void on_interrupt(int) { g_stop = true; }

// The world of demo, bench and check-safety: a spec's, or the shipped spec a scene names.
spec::ExperimentSpec world_spec(const std::string& spec_path, const std::string& scene,
                                const std::string& robots_dir) {
  return spec::load_experiment_spec(spec_path.empty() ? spec::shipped_spec_path(scene) : spec_path,
                                    {{}, robots_dir});
}

// A reactive configuration file (JSON) over the spec's parameters; its strict_constraints
// switch the spec's on, so that the filled spec says what ran.
void apply_reactive_config(spec::ExperimentSpec& spec, const std::string& path) {
  if (path.empty()) return;
  auto& world = spec.world;
  const auto rules = world.reactive.constraints;
  world.reactive =
      reactive::load_reactive_config(path, world.reactive, world.robot.strict_constraints);
  if (world.reactive.constraints.size() > rules.size()) {
    // Strict rules asked for twice (spec and file) are enforced once.
    if (spec.strict_constraints) world.reactive.constraints = rules;
    spec.strict_constraints = true;
  }
}

// A run's wall and robot times for people: "36.5 s (3.1 h of robot time)"; summary.json
// keeps them in seconds.
std::string run_times(const nlohmann::json& s) {
  return common::duration_text(s["wall_seconds"].get<double>()) + " (" +
         common::duration_text(s["robot_seconds"].get<double>()) + " of robot time)";
}

// What a run did, in a few lines; each event the spec counts is named with its count.
void print_exploration(const nlohmann::json& s, const std::vector<experiments::EventSpec>& events,
                       const std::string& out_dir) {
  if (s.contains("agents")) {
    int all = 0;
    for (const auto& [name, agent] : s["agents"].items()) all += agent["transitions"].get<int>();
    std::cout << "explored " << all << " transitions of " << s["agents"].size() << " agents in "
              << run_times(s) << "\n";
    for (const auto& [name, agent] : s["agents"].items()) {
      std::cout << "  " << name << ": " << agent["transitions"]
                << " transitions, first full coverage at " << agent["first_full_coverage"];
      for (const auto& event : events) {
        if (event.agent == name) std::cout << ", " << event.name << " in " << agent[event.name];
      }
      std::cout << "\n";
    }
  } else {
    std::cout << "explored " << s["transitions"] << " transitions in " << run_times(s) << "\n";
    std::cout << "first full coverage at " << s["first_full_coverage"] << "\n";
  }
  std::cout << "run written to " << out_dir << "\n";
}

// --- numbers: every numeric option is added with its range, and refused outside it in the
// one form of a bad value, "--transitions: 99999999999 is out of range (1 to 10^9)".

// " (1 to 10^9)", or "" for any number.
std::string range_note(const spec::NumberRange& range) {
  const std::string text = spec::range_text(range);
  return text.empty() ? "" : " (" + text + ")";
}

// Ranges of options that set no spec key (a spec key's range is spec::key_range's).
constexpr spec::NumberRange kCount{1, 1000000000, true};  // trials, attractors, steps, ...
constexpr spec::NumberRange kPixels{16, 4096, true};      // a picture's or video's side
// Any finite number: the options whose range the library checks once it knows the run.
constexpr spec::NumberRange kAnyNumber{-std::numeric_limits<long double>::infinity(),
                                       std::numeric_limits<long double>::infinity(), false};

// The range of the spec key an option sets: one source for the spec and its flag.
spec::NumberRange spec_range(const std::string& key) {
  const auto range = spec::key_range(key);
  if (!range) throw std::logic_error("spec key '" + key + "' has no range");
  return *range;
}

// "" when `text` is a number of the range's kind within it, else why not (without the
// option's name, which CLI11 puts before it).
std::string out_of_range(const std::string& text, const spec::NumberRange& range) {
  const char* kind = range.whole ? "a whole number" : "a number";
  const std::string refused = "'" + text + "' is not " + kind + range_note(range);
  long double value = 0;
  if (range.whole) {
    const size_t first = !text.empty() && text[0] == '-' ? 1 : 0;
    if (text.size() == first || text.find_first_not_of("0123456789", first) != std::string::npos) {
      return refused;
    }
    value = std::strtold(text.c_str(), nullptr);  // any length: 40 digits are out of range too
  } else {
    const bool spaced = text.find_first_of(" \t\n") != std::string::npos;
    const std::optional<double> number = spaced ? std::nullopt : common::parse_number(text);
    if (!number) return refused;
    value = *number;
  }
  if (value < range.lower || value > range.upper) {
    return text + " is out of range" + range_note(range);
  }
  return "";
}

// Adds a numeric option whose every value is checked against `range` before CLI11 converts
// it, so that no value reaches a conversion that could fail or wrap.
template <typename T>
CLI::Option* add_number(CLI::App* command, const std::string& flag, T& value,
                        const std::string& description, const spec::NumberRange& range) {
  static_assert(std::is_arithmetic_v<T>);
  // A floating option's bounds may be infinite: every finite value fits its type.
  const bool fits = std::is_floating_point_v<T> ||
                    (range.lower >= static_cast<long double>(std::numeric_limits<T>::lowest()) &&
                     range.upper <= static_cast<long double>(std::numeric_limits<T>::max()));
  if (range.whole != std::is_integral_v<T> || !fits) {
    throw std::logic_error(flag + ": its range does not fit its type");
  }
  const CLI::Validator in_range([range](std::string& text) { return out_of_range(text, range); },
                                range.whole ? "INT" : "NUMBER");
  return command->add_option(flag, value, description)->check(in_range);
}

// CLI11 validator: a whole number >= 1, with a message a person reads.
const CLI::Validator kPositive(
    [](std::string& text) -> std::string {
      try {
        size_t used = 0;
        const long long value = std::stoll(text, &used);
        if (used == text.size() && value >= 1) return "";
      } catch (const std::exception&) {
      }
      return "must be a whole number >= 1, not '" + text + "'";
    },
    "POSITIVE");

// CLI11 validator: a file to write, in a directory that exists or can be made with its
// parents (checked before any work; made when the file is written).
const CLI::Validator kNewFilePath(
    [](std::string& text) -> std::string {
      const std::filesystem::path path(text);
      if (text.empty()) return "needs a file name";
      if (std::filesystem::is_directory(path)) return "'" + text + "' is a directory";
      return common::directory_obstacle(path.parent_path().string());
    },
    "FILE");

// Writes a file a command was asked for, its directory made with missing parents first.
void write_output_file(const std::string& path, const std::string& text) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) common::make_directories(parent.string());
  experiments::write_file_atomically(path, text);
}

// --- one struct of arguments, one function that declares them, one that runs, per command.

// Options every command shares.
struct Common {
  std::string robots_dir;
};

// The world a command without a run of its own uses: a spec's, or a shipped one by scene.
struct WorldArgs {
  std::string scene = "alone";
  std::string spec;
};

void add_world_options(CLI::App* command, WorldArgs& args, const char* what) {
  auto* scene = command->add_option("--scene", args.scene, "alone or table")
                    ->check(CLI::IsMember({"alone", "table"}));
  command->add_option("--spec", args.spec, what)->check(CLI::ExistingFile)->excludes(scene);
}

struct DemoArgs {
  WorldArgs world;
  bool real_time = false;
  bool view = false;
};

CLI::App* add_demo(CLI::App& app, DemoArgs& args) {
  auto* demo = app.add_subcommand("demo", "move each body part through part of its range");
  add_world_options(demo, args.world, "a spec file: its robot and scene");
  demo->add_flag("--real-time", args.real_time, "pace simulated time with the wall clock");
  demo->add_flag("--view", args.view,
                 "watch it in a window (a display is needed; with --real-time as fast as life)");
  return demo;
}

std::vector<std::pair<std::string, std::string>> touching(
    const reactive::ReactiveController& controller);
std::unique_ptr<viewer::Viewer> open_viewer(const experiments::Rig& rig, const std::string& title);
std::unique_ptr<viewer::Viewer> open_viewer_window(const experiments::Rig& rig,
                                                   const std::string& title);
void require_display_for_view();

int run_demo_command(const DemoArgs& args, const Common& common) {
  if (args.view) require_display_for_view();
  const auto world = world_spec(args.world.spec, args.world.scene, common.robots_dir).world;
  auto rig = experiments::make_rig(
      world, 1, args.real_time ? robot::Pacing::kRealTime : robot::Pacing::kAsFastAsPossible);
  if (!args.view) return experiments::run_demo(rig, std::cout) == 0 ? 0 : 1;
  const auto window = open_viewer(rig, "demo");
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  const int timeouts = experiments::run_demo(
      rig, std::cout,
      [&](const reactive::ReactiveController& controller, const experiments::DemoMove& move) {
        viewer::FrameInfo info;
        info.ghosts.push_back(
            {controller.part_joints(controller.part_index(move.part)), move.attractor_deg});
        std::ostringstream time;
        time << std::fixed << std::setprecision(1) << controller.robot().time_s() << " s";
        info.labels = "robot time\n" + move.part;
        info.values = time.str() + "\n" + move.what;
        return window->update(controller.positions_deg(), touching(controller), info) && !g_stop;
      });
  if (g_stop || window->closed()) return 130;
  return timeouts == 0 ? 0 : 1;
}

struct BenchArgs {
  WorldArgs world;
  int steps = 40000;
};

CLI::App* add_bench(CLI::App& app, BenchArgs& args) {
  auto* bench = app.add_subcommand("bench", "physics and control speed, as one JSON object");
  add_world_options(bench, args.world, "a spec file: its world and first agent");
  add_number(bench, "--steps", args.steps, "physics steps per measurement", kCount);
  return bench;
}

int run_bench_command(const BenchArgs& args, const Common& common) {
  const auto spec = world_spec(args.world.spec, args.world.scene, common.robots_dir);
  std::cout << experiments::run_physics_bench({spec.world, spec.agents[0], args.steps}).dump(1)
            << "\n";
  return 0;
}

struct AgentBenchArgs {
  long long state_actions = 279936;
  int decisions = 1000;
  std::string solver = "incremental";
  std::uint64_t seed = 1;
};

CLI::App* add_agent_bench(CLI::App& app, AgentBenchArgs& args) {
  auto* bench = app.add_subcommand(
      "bench-agent", "the cost of one curious decision on a synthetic model, as JSON");
  add_number(bench, "--state-actions", args.state_actions,
             "size of the state-action space (src/experiments/agent_bench.h: how it "
             "becomes states x k)",
             {272, 10000000, true});
  add_number(bench, "--decisions", args.decisions, "decisions timed", kCount);
  bench->add_option("--solver", args.solver, "incremental (default) or full")
      ->check(CLI::IsMember({"full", "incremental"}));
  add_number(bench, "--seed", args.seed, "seed of the samples and the outcomes",
             spec_range("seed"));
  return bench;
}

int run_agent_bench_command(const AgentBenchArgs& args) {
  std::cout << experiments::run_agent_bench({args.state_actions, args.decisions,
                                             agent::parse_solver(args.solver), args.seed})
                   .dump(1)
            << "\n";
  return 0;
}

struct SafetyArgs {
  WorldArgs world;
  int attractors = 100;
  std::uint64_t seed = 1;
  std::string reactive_config;
  std::string trace_csv;
  std::string trace_of = "timeout";
};

CLI::App* add_safety(CLI::App& app, SafetyArgs& args) {
  auto* safety = app.add_subcommand("check-safety", "fire random attractors, report violations");
  add_number(safety, "--attractors", args.attractors, "number of random attractors", kCount);
  add_number(safety, "--seed", args.seed, "random seed", spec_range("seed"));
  add_world_options(safety, args.world, "a spec file: its robot and scene");
  safety
      ->add_option("--reactive-config", args.reactive_config,
                   "JSON overriding the reactive defaults")
      ->check(CLI::ExistingFile);
  safety
      ->add_option("--trace", args.trace_csv,
                   "CSV of the forces and motion of one action (--trace-of)")
      ->check(kNewFilePath);
  safety
      ->add_option("--trace-of", args.trace_of,
                   "which action --trace writes: timeout (the first), deepest (contact), or the "
                   "number of an attractor (from 1)")
      ->check(CLI::IsMember({"timeout", "deepest"}) | kPositive)
      ->needs("--trace");
  return safety;
}

// check-safety: random attractors on the world's rig; prints the result's JSON.
int run_safety_command(const SafetyArgs& args, const Common& common) {
  auto spec = world_spec(args.world.spec, args.world.scene, common.robots_dir);
  apply_reactive_config(spec, args.reactive_config);
  evaluation::SafetyCheckOptions options;
  options.attractors = args.attractors;
  options.seed = args.seed;
  if (!args.trace_csv.empty()) {
    if (args.trace_of == "timeout") {
      options.trace = evaluation::TraceSelection::kFirstTimeout;
    } else if (args.trace_of == "deepest") {
      options.trace = evaluation::TraceSelection::kDeepestContact;
    } else {
      options.trace = evaluation::TraceSelection::kAction;
      const long long number = std::stoll(args.trace_of);  // kPositive checked it
      if (number > args.attractors) {
        std::cerr << "curious: --trace-of " << args.trace_of << " is beyond --attractors "
                  << args.attractors << "\n";
        return 2;
      }
      options.trace_action = static_cast<int>(number);
    }
  }
  auto rig = experiments::make_rig(spec.world, args.seed);
  const auto result = evaluation::run_safety_check(rig, options);
  if (!args.trace_csv.empty()) {
    if (result.trace.rows.empty()) {
      std::cerr << "curious: no action to trace ("
                << (options.trace == evaluation::TraceSelection::kFirstTimeout
                        ? "none timed out"
                        : "no body touched another")
                << "); " << args.trace_csv << " not written\n";
    } else {
      write_output_file(args.trace_csv, evaluation::to_csv(result.trace));
    }
  }
  std::cout << evaluation::to_json(result).dump(1) << "\n";
  return 0;
}

struct ExploreArgs {
  std::string experiment = "single-arm";
  std::string spec;
  std::vector<std::string> set;
  std::string explorer = "curious";
  int transitions = 4000;
  std::uint64_t seed = 1;
  std::string ties = "random";
  std::string schedule = "lockstep";
  double imperfection = 1.0;
  std::string out_dir;
  bool overwrite = false;
  std::string samples;
  bool no_progress = false;
  bool until_covered = false;
  std::string reactive_config;
  std::string k;                // actions per state of every agent: a number, 2n or 2^n
  std::string solver = "full";  // the curious explorer's value iteration
  std::string resume;           // a run directory to continue
  bool view = false;            // the live viewer
  bool real_time = false;       // paced by the wall clock, to watch it
  bool grow = false;            // growing the state space (issue 16)
  double robot_seconds = 0.0;   // a robot time budget per agent
  CLI::App* command = nullptr;  // to ask which flags were given

  // With resume: continue across a changed dynamics fingerprint (recorded in the run).
  bool allow_changed_dynamics = false;
};

CLI::App* add_explore(CLI::App& app, ExploreArgs& args) {
  auto* explore = app.add_subcommand("explore", "run an exploration experiment");
  args.command = explore;
  // Any shipped spec by its name: the names are the specs' own, not a list kept here.
  std::string names;
  for (const auto& shipped : spec::shipped_specs()) {
    names += (names.empty() ? "" : ", ") + shipped.name;
  }
  const CLI::Validator shipped_name(
      [](const std::string& name) -> std::string {
        try {
          spec::shipped_spec_by_name(name);
          return "";
        } catch (const std::invalid_argument& e) {
          return std::string(e.what()) + "; or a spec file with --spec";
        }
      },
      "NAME", "shipped experiment");
  auto* experiment =
      explore->add_option("--experiment", args.experiment, "a shipped spec by its name: " + names)
          ->check(shipped_name);
  explore->add_option("--spec", args.spec, "a spec file (docs/spec-format.md)")
      ->check(CLI::ExistingFile)
      ->excludes(experiment);
  explore->add_option("--set", args.set, "KEY=VALUE: override any key of the spec (repeatable)");
  explore
      ->add_option("--explorer", args.explorer,
                   "curious, random, least-tried, pig, pig-greedy or count-bonus")
      ->check(
          CLI::IsMember({"curious", "random", "least-tried", "pig", "pig-greedy", "count-bonus"}));
  add_number(explore, "--transitions", args.transitions, "transitions of each agent",
             spec_range("transitions"));
  explore->add_option("--k", args.k,
                      "actions per state of every agent: a number, 2n or 2^n (the paper's, "
                      "default)");
  explore
      ->add_option("--solver", args.solver,
                   "the curious explorer's value iteration: full (default; from zero after "
                   "every transition) or incremental (prioritized sweeping, for large spaces)")
      ->check(CLI::IsMember({"full", "incremental"}));
  explore
      ->add_option("--ties", args.ties,
                   "how equidistant goals are chosen: random (default), index (lower first), "
                   "reciprocal (random, reverse actions first) or balanced")
      ->check(CLI::IsMember({"random", "index", "reciprocal", "balanced"}));
  explore
      ->add_option("--schedule", args.schedule,
                   "several agents: lockstep (default; all start together) or async")
      ->check(CLI::IsMember({"lockstep", "async"}));
  add_number(explore, "--imperfection", args.imperfection,
             "scale of the simulated robot's imperfections (noise, backlash, cable "
             "compliance, friction): 0 ideal, 1 default",
             spec_range("imperfection"));
  add_number(explore, "--seed", args.seed, "random seed (robot noise and explorer choices)",
             spec_range("seed"));
  auto* out = explore->add_option("--out", args.out_dir, "run directory to write");
  explore
      ->add_option("--resume", args.resume,
                   "continue the run in DIR from its last checkpoint (to --transitions, if "
                   "given, else to what it asked for)")
      ->check(CLI::ExistingDirectory)
      ->excludes(out)
      ->excludes(experiment);
  explore->add_flag("--allow-changed-dynamics", args.allow_changed_dynamics,
                    "with --resume: continue even if the robot description, its model, the "
                    "scene, the reactive layer or MuJoCo changed since the run began "
                    "(recorded in the run)");
  explore->add_flag("--overwrite", args.overwrite, "replace a run already in --out");
  explore
      ->add_option("--samples", args.samples,
                   "one agent: a file of samples instead of the lattice (one normalised "
                   "configuration per line)")
      ->check(CLI::ExistingFile);
  explore->add_flag("--no-progress", args.no_progress, "no progress bar even on a terminal");
  explore->add_flag("--view", args.view,
                    "watch it in a window (a display is needed); closing it stops the run");
  explore->add_flag("--real-time", args.real_time,
                    "pace robot time with the wall clock (to watch it; the result is the same)");
  explore->add_flag("--until-covered", args.until_covered,
                    "stop once every state-action was tried (--transitions is then a cap)");
  add_number(explore, "--robot-seconds", args.robot_seconds,
             "each agent stops once this much robot time has passed (s; 0: no budget; "
             "--transitions is then a cap)",
             spec_range("robot_seconds"));
  explore->add_flag("--grow", args.grow,
                    "every agent adds states where its experience shows the lattice is blind "
                    "(the spec's agents.NAME.grow, defaults where it says none)");
  explore
      ->add_option("--reactive-config", args.reactive_config,
                   "JSON overriding the reactive defaults")
      ->check(CLI::ExistingFile);
  return explore;
}

// The overrides the given flags make in a spec's tree, as spec keys: for a new run and a
// resumed one alike, whose preparation then names the key a flag would change.
std::vector<std::pair<std::string, std::string>> explore_overrides(const ExploreArgs& args) {
  std::vector<std::pair<std::string, std::string>> set;
  auto given = [&](const char* flag) { return args.command->count(flag) > 0; };
  if (given("--set")) {
    for (const std::string& item : args.set) {
      const auto eq = item.find('=');
      if (eq == std::string::npos) {
        throw std::invalid_argument("--set '" + item + "': expected KEY=VALUE");
      }
      set.emplace_back(item.substr(0, eq), item.substr(eq + 1));
    }
  }
  if (given("--explorer")) set.emplace_back("explorer.kind", args.explorer);
  if (given("--k")) set.emplace_back("agents.*.k", args.k);
  if (given("--solver")) set.emplace_back("explorer.solver", args.solver);
  if (given("--transitions")) set.emplace_back("transitions", std::to_string(args.transitions));
  if (given("--seed")) set.emplace_back("seed", std::to_string(args.seed));
  if (given("--schedule")) set.emplace_back("schedule", args.schedule);
  if (given("--imperfection")) {
    set.emplace_back("imperfection", spec::number_text(args.imperfection));
  }
  if (given("--until-covered")) set.emplace_back("until_covered", "true");
  if (given("--robot-seconds")) {
    set.emplace_back("robot_seconds", spec::number_text(args.robot_seconds));
  }
  return set;
}

// The given flags that apply to a spec once read.
void apply_flags_after_reading(spec::ExperimentSpec& spec, const ExploreArgs& args) {
  auto given = [&](const char* flag) { return args.command->count(flag) > 0; };
  if (given("--ties")) {
    for (auto& agent : spec.agents) agent.ties = agent::parse_tie_rule(args.ties);
  }
  if (given("--samples")) {
    if (spec.agents.size() != 1) {
      throw std::invalid_argument("--samples applies to an experiment of one agent only");
    }
    spec.agents[0].samples_path = std::filesystem::absolute(args.samples).string();
  }
  if (given("--reactive-config")) apply_reactive_config(spec, args.reactive_config);
  if (given("--grow")) {
    for (auto& agent : spec.agents) {
      if (!agent.growth) agent.growth = agent::GrowthOptions{};
    }
  }
}

// The flags as a request of the one preparation Python's curious.explore shares. The flags
// override the spec only when given: their defaults are the shipped specs' (curious, 4000
// transitions, seed 1). --resume DIR continues the run with its own spec: only
// --transitions (to extend it) and flags that change nothing in it may be given.
spec::ExplorationRequest explore_request(const ExploreArgs& args, const Common& common) {
  spec::ExplorationRequest request;
  request.resume = !args.resume.empty();
  if (!request.resume) {
    request.experiment =
        args.spec.empty() ? spec::shipped_spec_by_name(args.experiment) : args.spec;
  }
  request.set = explore_overrides(args);
  request.after_reading = [&args](spec::ExperimentSpec& spec) {
    apply_flags_after_reading(spec, args);
  };
  request.robots_dir = common.robots_dir;
  request.out_dir = request.resume ? args.resume : args.out_dir;
  request.overwrite = args.overwrite;
  request.progress = !args.no_progress && isatty(STDERR_FILENO);
  request.pacing = args.real_time ? robot::Pacing::kRealTime : robot::Pacing::kAsFastAsPossible;
  request.external_explorer_remedy = "run it with curious.explore";
  request.allow_changed_dynamics = args.allow_changed_dynamics;
  request.changed_dynamics_remedy = "--allow-changed-dynamics to resume anyway";
  return request;
}

// The files a finished run has, for a run as its database holds it now (one in progress,
// or killed), written into `out`: what report and render read. The run is not disturbed.
void write_run_view(const std::string& dir, const std::string& out, const Common& common) {
  const spec::ExperimentSpec spec = spec::load_run_spec(dir, common.robots_dir);
  auto rig = experiments::make_rig(spec.world, spec.seed);
  experiments::ExplorationOptions options = spec::exploration_options(spec);
  options.out_dir = out;
  options.view_of = dir;
  const auto events = spec::event_observer(spec, rig);
  std::filesystem::create_directories(out);
  experiments::run_exploration(rig, spec.agents, options, events.get());
}

// A run directory whose database has no summary yet: in progress, or killed.
bool in_progress(const std::string& dir) {
  return experiments::RunDatabase::exists(dir) &&
         !std::filesystem::exists(std::filesystem::path(dir) / "summary.json");
}

// A temporary directory of this process's own, removed when it goes.
struct TemporaryDirectory {
  std::string path;
  TemporaryDirectory() {
    std::string pattern = (std::filesystem::temp_directory_path() / "curious-view.XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot make a temporary directory");
    path = pattern;
  }
  ~TemporaryDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

// The pairs of bodies whose envelopes overlap now, by name.
std::vector<std::pair<std::string, std::string>> touching(
    const reactive::ReactiveController& controller) {
  std::vector<std::pair<std::string, std::string>> pairs;
  const auto& geometry = controller.geometric_model();
  for (const auto& contact : geometry.field_contacts()) {
    pairs.emplace_back(geometry.body_name(contact.body1), geometry.body_name(contact.body2));
  }
  return pairs;
}

std::vector<std::string> joint_names(const robot::Robot& robot) {
  std::vector<std::string> names;
  for (const auto& joint : robot.joints()) names.push_back(joint.name);
  return names;
}

// --view's display, said as the command line's.
void require_display_for_view() {
  try {
    viewer::require_display();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("--view: ") + e.what());
  }
}

std::unique_ptr<viewer::Viewer> open_viewer(const experiments::Rig& rig, const std::string& title) {
  try {
    return open_viewer_window(rig, title);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("--view: ") + e.what());
  }
}

std::unique_ptr<viewer::Viewer> open_viewer_window(const experiments::Rig& rig,
                                                   const std::string& title) {
  return std::make_unique<viewer::Viewer>(experiments::world_model(rig.world),
                                          joint_names(*rig.robot), rig.world.robot.camera,
                                          "curious: " + title);
}

// The live viewer of --view: every agent's goal as a ghost, captions of what each does.
experiments::RunWatcher watch_in(viewer::Viewer& window) {
  return [&window](const reactive::ReactiveController& controller,
                   const std::vector<experiments::AgentProgress>& agents) {
    viewer::FrameInfo info;
    std::vector<render::AgentCaption> captions;
    for (const auto& agent : agents) {
      if (agent.under_way) {
        info.ghosts.push_back({controller.part_joints(agent.part), agent.attractor_deg});
      }
      captions.push_back({.agent = agent.name,
                          .started = agent.transitions > 0 || agent.under_way,
                          .n = agent.transitions + (agent.under_way ? 1 : 0),
                          .state = agent.state,
                          .goal = agent.goal,
                          .under_way = agent.under_way,
                          .last_ending = agent.last_ending,
                          .state_actions_tried = agent.state_actions_tried,
                          .state_actions_total = agent.state_actions_total});
    }
    std::tie(info.labels, info.values) =
        render::caption_text(controller.robot().time_s(), captions);
    // Closing the window is Ctrl-C: the loop stops at the next tick and writes the run.
    if (!window.update(controller.positions_deg(), touching(controller), info)) {
      spec::StopOnSignal::request_stop();
    }
  };
}

int run_explore_command(const ExploreArgs& args, const Common& common) {
  // Before anything runs: no spec read, no directory touched.
  if (args.view) require_display_for_view();
  const bool resume = !args.resume.empty();
  if (!resume && args.out_dir.empty()) {
    throw std::invalid_argument("--out DIR is required (or --resume DIR to continue a run)");
  }
  if (resume && !args.spec.empty()) {
    throw std::invalid_argument("--resume takes the run's own spec: drop --spec");
  }
  if (args.allow_changed_dynamics && !resume) {
    throw std::invalid_argument("--allow-changed-dynamics applies to --resume only");
  }
  spec::PreparedExploration prepared = spec::prepare_exploration(explore_request(args, common));
  for (const std::string& warning : prepared.warnings) std::cerr << "warning: " << warning << "\n";
  if (prepared.complete) {
    std::cout << "the run in '" << args.resume << "' is complete; nothing to do\n";
    return 0;
  }
  std::unique_ptr<viewer::Viewer> window;
  if (args.view) {
    window = open_viewer(*prepared.rig, prepared.spec.name);
    prepared.options.watch = watch_in(*window);
  }
  const auto result = spec::run_prepared_exploration(prepared);
  if (resume) {
    std::cout << "resumed after " << result.resumed_from << " committed transitions\n";
  }
  print_exploration(result.summary, prepared.spec.events, prepared.options.out_dir);
  return result.interrupted ? 130 : 0;
}

struct ReportArgs {
  std::vector<std::string> runs;
  std::string out_dir;
  std::string oracle;  // draws each run's missing information against it
};

CLI::App* add_report(CLI::App& app, ReportArgs& args) {
  auto* report = app.add_subcommand("report", "draw the figures of one or several runs");
  report->add_option("runs", args.runs, "run directories")->required();
  report->add_option("--out", args.out_dir, "figure directory (required for several runs)");
  report->add_option("--oracle", args.oracle,
                     "an oracle (curious oracle): also draw each run's missing information");
  return report;
}

// report: the figure script on each run; a run in progress is drawn from a view of its
// database as it is now, its figures in its own figures/ unless --out says otherwise.
// The library's refusal of a run whose derived files changed, with the command that mends it.
void require_unchanged_run_files(const std::string& dir) {
  try {
    experiments::require_derived_files_unchanged(dir);
  } catch (const experiments::DerivedFilesChanged& e) {
    throw std::runtime_error(std::string(e.what()) + ": curious export " + dir + " --out D");
  }
}

int run_report_command(const ReportArgs& args, const Common& common) {
  std::vector<std::unique_ptr<TemporaryDirectory>> views;
  std::vector<std::string> script_args;
  std::string out_dir = args.out_dir;
  for (const std::string& dir : args.runs) {
    if (!in_progress(dir)) {
      // The figures are drawn from the derived files: never from ones changed since.
      require_unchanged_run_files(dir);
      script_args.push_back(dir);
      continue;
    }
    views.push_back(std::make_unique<TemporaryDirectory>());
    write_run_view(dir, views.back()->path, common);
    script_args.push_back(views.back()->path);
    if (out_dir.empty() && args.runs.size() == 1) out_dir = dir + "/figures";
  }
  if (!out_dir.empty()) {
    // The script makes the figure directory itself, in a parent that exists: made here.
    auto figures = std::filesystem::absolute(out_dir).lexically_normal();
    if (!figures.has_filename()) figures = figures.parent_path();  // "figs/" names figs
    common::make_directories(figures.parent_path().string());
    script_args.push_back("--out");
    script_args.push_back(out_dir);
  }
  if (!args.oracle.empty()) {
    // Each run's curve is computed here, by the one implementation, and drawn by the script.
    views.push_back(std::make_unique<TemporaryDirectory>());
    script_args.push_back("--missing-information");
    for (size_t i = 0; i < args.runs.size(); ++i) {
      const std::string csv =
          views.back()->path + "/missing_information_" + std::to_string(i) + ".csv";
      const auto curve = evaluation::run_missing_information(
          {.run_dir = args.runs[i], .oracle = args.oracle, .robots_dir = common.robots_dir});
      experiments::write_file_atomically(csv, evaluation::missing_information_csv(curve));
      script_args.push_back(csv);
    }
  }
  return experiments::run_figure_script("report.py", script_args);
}

// --- the oracle model of a world and a run's missing information against it (issue 29).

struct OracleArgs {
  evaluation::OracleBuildOptions options;
  std::string spec;
  std::string experiment = "single-arm";
  std::vector<std::string> set;
  std::string states;  // "A-B"
};

CLI::App* add_oracle(CLI::App& app, OracleArgs& args) {
  auto* oracle = app.add_subcommand(
      "oracle", "estimate every state-action's outcome distribution from repeated tries");
  auto* experiment = oracle->add_option("--experiment", args.experiment,
                                        "a shipped spec by its name (default single-arm)");
  oracle->add_option("--spec", args.spec, "a spec file (docs/spec-format.md)")
      ->check(CLI::ExistingFile)
      ->excludes(experiment);
  oracle->add_option("--set", args.set, "KEY=VALUE: override any key of the spec (repeatable)");
  oracle->add_option("--agent", args.options.agent,
                     "the agent whose part is tried (default: the only one)");
  add_number(oracle, "--repeats", args.options.repeats, "tries of every (state, goal) (default 20)",
             spec::NumberRange{0, 1000000, true});
  add_number(oracle, "--seed", args.options.seed, "the world's chance (default 1)",
             spec_range("seed"));
  oracle->add_option("--out", args.options.out_dir, "the oracle's directory")->required();
  oracle->add_option("--states", args.states,
                     "A-B: only states A to B now, a shard of the work (default: all)");
  oracle
      ->add_option("--starts", args.options.starts_run,
                   "a run whose end configurations are the start poses (default: a reference "
                   "exploration in OUT/reference)")
      ->check(CLI::ExistingDirectory);
  add_number(oracle, "--reference-transitions", args.options.reference_transitions,
             "transitions of the reference exploration (default 2000)", kCount);
  add_number(oracle, "--start-attempts", args.options.start_attempts,
             "draws of a start pose before a try counts as a start miss (default 5)", kCount);
  return oracle;
}

// "A-B" as a state range, or a one-line error naming --states.
std::pair<int, int> parse_state_range(const std::string& text) {
  const auto dash = text.find('-');
  const auto number = [&](const std::string& part) {
    if (part.empty() || part.size() > 9 ||
        part.find_first_not_of("0123456789") != std::string::npos) {
      throw std::invalid_argument("--states '" + text + "': expected A-B, two whole numbers");
    }
    return std::stoi(part);
  };
  if (dash == std::string::npos) return {number(text), number(text)};
  return {number(text.substr(0, dash)), number(text.substr(dash + 1))};
}

int run_oracle_command(OracleArgs& args, const Common& common) {
  evaluation::OracleBuildOptions options = args.options;
  options.experiment = args.spec.empty() ? spec::shipped_spec_by_name(args.experiment) : args.spec;
  for (const std::string& item : args.set) {
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("--set '" + item + "': expected KEY=VALUE");
    options.set.emplace_back(item.substr(0, eq), item.substr(eq + 1));
  }
  if (!args.states.empty()) options.states = parse_state_range(args.states);
  options.robots_dir = common.robots_dir;
  options.progress = isatty(STDERR_FILENO);
  if (options.repeats < 1) {
    throw std::invalid_argument("--repeats " + std::to_string(options.repeats) +
                                ": an oracle of 0 repeats estimates nothing (at least 1)");
  }
  const auto result = evaluation::build_oracle(options);
  std::cout << result.states_done_now << " states tried now, " << result.states_done << " of "
            << result.states_total << " done\n";
  if (result.merged) {
    std::cout << "oracle written to " << result.oracle_path << "\n";
  } else {
    std::cout << "oracle.json is merged when every state is done\n";
  }
  return 0;
}

struct MissingInformationArgs {
  evaluation::RunMissingInformationOptions options;
  std::string out;
};

CLI::App* add_missing_information(CLI::App& app, MissingInformationArgs& args) {
  auto* command = app.add_subcommand(
      "missing-information", "a run's missing information against an oracle, per transition (CSV)");
  command->add_option("run", args.options.run_dir, "the run directory")->required();
  command->add_option("--oracle", args.options.oracle, "the oracle's directory or oracle.json")
      ->required();
  add_number(command, "--every", args.options.every,
             "a row after every K-th transition (default 1)", kCount);
  command->add_option("--out", args.out, "also write the CSV to FILE")->check(kNewFilePath);
  return command;
}

int run_missing_information_command(MissingInformationArgs& args, const Common& common) {
  args.options.robots_dir = common.robots_dir;
  const auto curve = evaluation::run_missing_information(args.options);
  if (curve.unjudged > 0) {
    std::cerr << "note: " << curve.unjudged
              << " state-actions have no oracle tries (their state was never rested in) and are "
                 "left out\n";
  }
  const std::string csv = evaluation::missing_information_csv(curve);
  if (!args.out.empty()) write_output_file(args.out, csv);
  std::cout << csv;
  return 0;
}

// accuracy: the missing information of several runs summarised over seeds (a study's
// `after:`), by scripts/accuracy_stats.py from each run's missing-information.csv.
struct AccuracyArgs {
  std::vector<std::string> runs;
  std::string out_dir;
  std::string levels = "0.5,0.1,0.01";
};

CLI::App* add_accuracy(CLI::App& app, AccuracyArgs& args) {
  auto* command = app.add_subcommand(
      "accuracy",
      "the missing information of several runs over seeds: curves, levels reached, figure");
  command
      ->add_option("--model,--run", args.runs, "a run directory with its missing-information.csv")
      ->required();
  command->add_option("--out", args.out_dir, "the directory of the table and figures")->required();
  command->add_option("--levels", args.levels,
                      "shares of the initial missing information to reach (default 0.5,0.1,0.01)");
  return command;
}

int run_accuracy_command(const AccuracyArgs& args) {
  common::make_directories(args.out_dir);
  std::vector<std::string> script_args = {"--out", args.out_dir, "--levels", args.levels};
  script_args.insert(script_args.end(), args.runs.begin(), args.runs.end());
  return experiments::run_figure_script("accuracy_stats.py", script_args);
}

struct StatusArgs {
  std::string run;
  bool verify = false;  // and the verdict of `curious verify`
};

CLI::App* add_status(CLI::App& app, StatusArgs& args) {
  auto* status = app.add_subcommand("status", "how far a run is, also while it is going");
  status->add_option("run", args.run, "run directory")->required()->check(CLI::ExistingDirectory);
  status->add_flag("--verify", args.verify, "check the run as `curious verify` does, last");
  return status;
}

// status: from the database, read-only: a running run is not disturbed.
int run_status_command(const StatusArgs& args, const Common& common) {
  const auto database = experiments::RunDatabase::open_for_reading(args.run);
  const spec::ExperimentSpec spec = spec::load_experiment_spec_text(
      database.meta("spec"), database.path(), {{}, common.robots_dir});
  const int asked = std::stoi(database.meta("transitions"));
  std::string state =
      spec.external_explorer.empty()
          ? "stopped: continue it with curious explore --resume " + args.run
          : "stopped: continue it from Python, curious.explore(explorer=..., out='" + args.run +
                "', resume=True)";
  const auto summary_path = std::filesystem::path(args.run) / "summary.json";
  if (std::filesystem::exists(summary_path)) {
    const auto summary = common::read_json_file(summary_path.string(), "run summary");
    state =
        summary.value("interrupted", false) ? "interrupted: continue it with --resume" : "complete";
  } else if (experiments::RunDatabase::in_use(args.run)) {
    state = "running";
  }
  std::cout << args.run << ": " << spec.name << ", " << spec::explorer_label(spec) << ", seed "
            << spec.seed << ", " << state << "\n";
  double robot_s = 0.0;
  for (const auto& agent : spec.agents) {
    const auto rows = database.transitions(agent.name);
    std::set<std::pair<int, int>> tried;
    for (const auto& row : rows) {
      tried.insert({row.state, row.action});
      robot_s = std::max(robot_s, row.start_robot_s + row.duration_s);
    }
    const int total = experiments::state_space_for(agent, spec.seed).num_state_actions();
    std::cout << "  " << agent.name << ": " << rows.size() << "/" << asked << " transitions, "
              << tried.size() << "/" << total << " state-actions tried\n";
  }
  std::cout << "  robot time " << common::duration_text(robot_s);
  if (const auto last = database.last_commit_unix_s()) {
    const double now =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    std::cout << ", last commit " << common::duration_text(now - *last) << " ago";
  }
  std::cout << "\n";
  if (args.verify) std::cout << cli::verify_run(args.run) << "\n";
  return 0;
}

struct VerifyArgs {
  std::string run;
};

CLI::App* add_verify(CLI::App& app, VerifyArgs& args) {
  auto* verify = app.add_subcommand(
      "verify",
      "check a run can be trusted: its database's integrity, its derived files against the "
      "digests the database recorded, its models against its transitions");
  verify->add_option("run", args.run, "run directory")->required()->check(CLI::ExistingDirectory);
  return verify;
}

// verify: one line, "DIR: sound: ..." (exit 0), or the fault naming its file (exit 1).
int run_verify_command(const VerifyArgs& args) {
  std::cout << cli::verify_run(args.run) << "\n";
  return 0;
}

struct ExportArgs {
  std::string run;
  std::string out_dir;
};

CLI::App* add_export(CLI::App& app, ExportArgs& args) {
  auto* command = app.add_subcommand(
      "export",
      "a run directory written afresh from a run's database: a copy of it, the files of a "
      "finished run (summary, models, CSV files) and their digests, which verify checks");
  command->add_option("run", args.run, "run directory")->required()->check(CLI::ExistingDirectory);
  command->add_option("--out", args.out_dir, "where to write them")->required();
  return command;
}

int run_export_command(const ExportArgs& args, const Common& common) {
  if (!experiments::RunDatabase::exists(args.run)) {
    throw std::runtime_error("run directory '" + args.run + "' holds no run database (run.sqlite)");
  }
  if (std::filesystem::exists(args.out_dir) &&
      std::filesystem::equivalent(args.out_dir, args.run)) {
    throw std::invalid_argument("--out must be another directory than the run's");
  }
  if (experiments::RunDatabase::exists(args.out_dir)) {
    throw std::invalid_argument("--out '" + args.out_dir +
                                "' already holds a run database; choose another directory");
  }
  // A whole run directory: a copy of the database (a snapshot, should the run be going on),
  // the files written from that copy, and their digests, so that `curious verify D` and
  // report's check hold for it as for a run.
  std::filesystem::create_directories(args.out_dir);
  experiments::RunDatabase::open_for_reading(args.run).copy_to(args.out_dir);
  write_run_view(args.out_dir, args.out_dir, common);
  // A run of schema 1 is read but never written to: its copy goes without digests.
  if (experiments::RunDatabase::open_for_reading(args.out_dir).schema_version() ==
      experiments::RunDatabase::kSchemaVersion) {
    experiments::RunDatabase::open_for_writing(args.out_dir)
        .set_derived_files(experiments::digest_derived_files(args.out_dir));
  }
  std::cout << "exported " << args.run << " to " << args.out_dir << "\n";
  return 0;
}

struct RenderArgs {
  std::string run;
  std::string out_dir;
  std::string video;
  render::VideoOptions video_options;
  double from_s = 0.0, to_s = 0.0, speed = 0.0;
  int width = 0, height = 0;
  std::string views = "perspective,front,side,top";
  bool transparent = false, no_floor = false, no_stand = false, heights = false;
  int poses = 200;
  double every_s = 0.0;
  std::string camera_from;
  CLI::App* command = nullptr;
};

CLI::App* add_render(CLI::App& app, RenderArgs& args) {
  auto* render = app.add_subcommand(
      "render", "pictures of a run (snapshots and a pose composite), or a video of it");
  render->add_option("run", args.run, "run directory")->required();
  render->add_option("--out", args.out_dir, "figure directory (default: RUN/figures)");
  auto* video =
      render->add_option("--video", args.video,
                         "write an MP4 of the run replayed from its trajectory instead (ffmpeg)");
  // The window and the video's rates are checked against the run when it is known
  // (render::select_poses, render::plan_video).
  add_number(render, "--from", args.from_s,
             "robot time the pictures' or the video's window starts at, s (default: the start)",
             kAnyNumber);
  add_number(render, "--to", args.to_s,
             "robot time the window ends at, s (default: the end; cut at the run's end)",
             kAnyNumber);
  add_number(render, "--speed", args.speed,
             "video: robot seconds per second of video (default: the whole span in at most a "
             "minute, never slower than real time)",
             kAnyNumber)
      ->needs(video);
  add_number(render, "--fps", args.video_options.fps, "video: frames per second (default 30)",
             kAnyNumber)
      ->needs(video);
  add_number(render, "--width", args.width,
             "width in pixels (default 1024 for pictures, 960 for a video, even)", kPixels);
  add_number(render, "--height", args.height,
             "height in pixels (default 768 for pictures, 720 for a video, even)", kPixels);
  render
      ->add_option("--views", args.views,
                   "pictures: views fitted to the robot and its workspace, of perspective, "
                   "front, side, top (default: all)")
      ->excludes(video);
  render
      ->add_flag("--transparent", args.transparent, "pictures: a transparent background, no ground")
      ->excludes(video);
  render->add_flag("--no-ground", args.no_floor, "no ground plane and no shadows");
  auto* poses =
      add_number(render, "--poses", args.poses,
                 "pictures: poses in each composite, evenly over the window (default 200)", kCount)
          ->excludes(video);
  add_number(render, "--every", args.every_s,
             "pictures: one pose every this many seconds of robot time in the composite, from "
             "--from (the paper's Figure 8: --from 0 --to 3600 --every 30)",
             kAnyNumber)
      ->excludes(video)
      ->excludes(poses);
  render->add_flag("--no-stand", args.no_stand,
                   "no pedestal under the robot and no legs under tables, the ground just under "
                   "the lowest thing (the old look; by default both are drawn, pictures and "
                   "videos alike, never in the model)");
  render
      ->add_option("--camera-from", args.camera_from,
                   "pictures: the cameras another render recorded in its composite.json, so that "
                   "two runs are seen from the same viewpoint (default: fitted to this run)")
      ->excludes(video);
  render
      ->add_flag("--heights", args.heights,
                 "print, as JSON, how high the end of each arm (each part's last body) is above "
                 "the table in the composite's poses (the window, --every or --poses), and "
                 "draw nothing")
      ->excludes(video);
  args.command = render;
  return render;
}

// The views `--views` names, their directions from the robot description's camera: its
// own for the perspective, its front's for the others.
std::vector<render::ViewDirection> view_directions(const std::string& names,
                                                   const experiments::WorldSpec& world) {
  const auto& camera = world.robot.camera;
  const double azimuth = camera ? camera->azimuth_deg : -40.0;
  const double elevation = camera ? camera->elevation_deg : -22.0;
  const double front = camera ? camera->front_azimuth_deg : 0.0;
  std::vector<render::ViewDirection> views;
  std::stringstream list(names);
  for (std::string name; std::getline(list, name, ',');) {
    if (name == "perspective") {
      views.push_back({name, azimuth, elevation});
    } else if (name == "front") {
      views.push_back({name, front, -8.0});
    } else if (name == "side") {
      views.push_back({name, front - 90.0, -8.0});
    } else if (name == "top") {
      views.push_back({name, front, -89.0});
    } else {
      throw std::invalid_argument("--views: unknown view '" + name +
                                  "' (known: perspective, front, side, top)");
    }
    for (std::size_t i = 0; i + 1 < views.size(); ++i) {
      if (views[i].name == name) throw std::invalid_argument("--views: '" + name + "' twice");
    }
  }
  if (views.empty()) throw std::invalid_argument("--views: no view named");
  return views;
}

int render_video(const RenderArgs& args, const spec::ExperimentSpec& spec);

render::WindowRequest render_window(const RenderArgs& args) {
  render::WindowRequest window;
  if (args.command->count("--from")) window.from_s = args.from_s;
  if (args.command->count("--to")) window.to_s = args.to_s;
  return window;
}

// The run's body parts with their joints, in its agents' order: whose hands are measured.
std::vector<render::BodyPartChain> agent_chains(const spec::ExperimentSpec& spec) {
  std::vector<render::BodyPartChain> chains;
  for (const auto& agent : spec.agents) {
    for (const auto& part : spec.world.reactive.parts) {
      if (part.name == agent.part) chains.push_back({agent.name, part.joints});
    }
  }
  return chains;
}

// The flags of the options the render layer names in its errors.
const std::vector<std::pair<std::string, std::string>> kRenderFlags = {
    {"video path", "--video"}, {"from_s", "--from"},   {"to_s", "--to"},        {"fps", "--fps"},
    {"speed", "--speed"},      {"every_s", "--every"}, {"max_poses", "--poses"}};

// A library error about options, said in the command line's terms: each option's name as
// the library's typed options call it becomes the flag that sets it (whole words only).
std::string in_flag_terms(std::string message,
                          const std::vector<std::pair<std::string, std::string>>& flags) {
  const auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  for (const auto& [option, flag] : flags) {
    for (size_t at = message.find(option); at != std::string::npos;
         at = message.find(option, at + 1)) {
      const size_t end = at + option.size();
      if ((at > 0 && word(message[at - 1])) || (end < message.size() && word(message[end]))) {
        continue;
      }
      message.replace(at, option.size(), flag);
      at += flag.size() - 1;
    }
  }
  return message;
}

// render --video: every input checked (the path, the times against the trajectory, the
// speed) before the renderer and ffmpeg start.
int run_render_video(const RenderArgs& args, const spec::ExperimentSpec& spec) {
  try {
    return render_video(args, spec);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(in_flag_terms(e.what(), kRenderFlags));
  }
}

int render_video(const RenderArgs& args, const spec::ExperimentSpec& spec) {
  render::check_video_path(args.video);
  const cli::RunReplay replay = cli::read_run_replay(args.run, spec);
  render::VideoOptions options = args.video_options;
  if (args.command->count("--width")) options.width = args.width;
  if (args.command->count("--height")) options.height = args.height;
  if (args.command->count("--speed")) options.speed = args.speed;
  // The same window as the pictures': checked alike, cut at the run's end.
  const render::TimeWindow window = render::resolve_window(replay.trajectory, render_window(args));
  options.from_s = window.from_s;
  options.to_s = window.to_s;
  const render::VideoPlan plan = render::plan_video(replay.trajectory, options);
  const auto model = experiments::world_model(spec.world);
  render::Renderer renderer(model, options.width, options.height, 1);
  // Framed to what the clip shows: the robot over its span of the run, and its workspace.
  std::vector<render::JointPose> shown;
  for (std::size_t i = 0; i < replay.trajectory.size(); ++i) {
    const double t = replay.trajectory.robot_s[i];
    if (t >= plan.from_s && t <= plan.to_s) shown.push_back(replay.trajectory.sample(i));
  }
  if (shown.empty()) shown.push_back(replay.trajectory.pose_at(plan.from_s));
  std::vector<render::JointPose> sampled;
  const std::size_t step = std::max<std::size_t>(1, shown.size() / 400);
  for (std::size_t i = 0; i < shown.size(); i += step) sampled.push_back(shown[i]);
  const render::Bounds bounds = renderer.workspace(sampled);
  render::RenderStyle style;
  style.floor = !args.no_floor;
  style.stand = !args.no_stand;
  style.shadow_lights = 2;  // a video's frames: soft enough, and each light is a pass
  // Framed to the robot and the table, not to the stand down to the floor: the caption
  // covers the frame's top left, and a frame fitted to the floor leaves the robot small
  // under it. The stand's legs run out of the frame.
  renderer.set_style(style, bounds);
  const auto direction = view_directions("perspective", spec.world).front();
  const render::Camera camera =
      renderer.fit(bounds, direction.azimuth_deg, direction.elevation_deg);
  std::cout << "video of robot time " << plan.from_s << " s to " << plan.to_s << " s at "
            << plan.speed << "x: " << plan.frames << " frames, " << plan.video_s() << " s at "
            << plan.fps << " fps\n"
            << std::flush;
  render::write_video(renderer, replay.trajectory, render::Captions(replay.transitions), camera,
                      plan, args.video, std::cout);
  std::cout << args.video << "\n";
  return 0;
}

// render: the run's world from its spec, its robot's camera; the trajectory from its run
// database (a run in progress too: readers never disturb the writer).
int render_pictures(const RenderArgs& args, const spec::ExperimentSpec& spec);

int run_render_command(const RenderArgs& args, const Common& common) {
  const auto spec = spec::load_run_spec(args.run, common.robots_dir);
  if (!args.video.empty()) return run_render_video(args, spec);
  try {
    return render_pictures(args, spec);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(in_flag_terms(e.what(), kRenderFlags));
  }
}

// render --heights: the composite's poses, measured instead of drawn.
int print_hand_heights(const RenderArgs& args, const spec::ExperimentSpec& spec,
                       const cli::RunReplay& replay, const render::RenderRunOptions& options) {
  const render::SelectedPoses poses =
      render::select_poses(replay.trajectory, {.window = options.window,
                                               .every_s = options.every_s,
                                               .max_poses = options.max_composite_poses});
  const render::HandHeights heights = render::measure_hand_heights(
      experiments::world_model(spec.world), replay.trajectory, poses, options.parts);
  nlohmann::json out = render::to_json(heights, poses);
  out["run"] = args.run;
  std::cout << out.dump(2) << "\n";
  return 0;
}

int render_pictures(const RenderArgs& args, const spec::ExperimentSpec& spec) {
  const auto& world = spec.world;
  render::RenderRunOptions options;
  if (args.command->count("--width")) options.width = args.width;
  if (args.command->count("--height")) options.height = args.height;
  if (options.width < 16 || options.height < 16 || options.width > 2048 || options.height > 2048) {
    throw std::invalid_argument("a picture's width and height must be within 16..2048");
  }
  options.views = view_directions(args.views, world);
  options.style.floor = !args.no_floor;
  options.style.transparent = args.transparent;
  options.style.stand = !args.no_stand;
  options.max_composite_poses = args.poses;
  options.window = render_window(args);
  if (args.command->count("--every")) options.every_s = args.every_s;
  options.parts = agent_chains(spec);
  if (!args.camera_from.empty()) {
    options.cameras = render::read_sidecar_cameras(args.camera_from);
    for (const auto& view : options.views) {
      if (!options.cameras.count(view.name)) {
        throw std::invalid_argument("--camera-from " + args.camera_from +
                                    " has no camera for view '" + view.name + "'");
      }
    }
  }
  const std::string out_dir = args.out_dir.empty() ? args.run + "/figures" : args.out_dir;
  const cli::RunReplay replay = cli::read_run_replay(args.run, spec);
  if (args.heights) return print_hand_heights(args, spec, replay, options);
  return render::render_trajectory(replay.trajectory, out_dir, experiments::world_model(world),
                                   std::nullopt, std::cout, options);
}

struct PlanArgs {
  evaluation::PlanTrialOptions options;
  std::string planner = "mdp";
  std::string belief = "observed";
  std::string target;  // --target: random or degrees (evaluation/target_trials.h)
  // --target-hand: random or x,y,z metres (evaluation/hand_target_trials.h), --tolerance-m
  std::string target_hand;
  double tolerance_m = 0.05;
  std::string hand;  // --hand: the body (default: the run's hierarchy.hand)
  CLI::App* command = nullptr;
};

// The query distance's flag as plan and compare-planners take it.
constexpr spec::NumberRange kDistance{0, 1000000, true};
// RRTConnect's time per query, s, likewise.
constexpr spec::NumberRange kRrtTime{0.001, 3600, false};
constexpr const char* kRrtTimeHelp =
    "rrt-connect: seconds of wall time one query may take before it fails as \"no path in T "
    "s\" (default 5)";

CLI::App* add_plan(CLI::App& app, PlanArgs& args) {
  auto* plan = app.add_subcommand("plan", "use a learned model as a motion planner, measured");
  auto& o = args.options;
  plan->add_option("--model", o.run_dir, "run directory holding the model")->required();
  plan->add_option("--agent", o.agent, "an agent of the run (default: its first)");
  plan->add_option("--goal", o.goal, "goal state index, or random");
  add_number(plan, "--trials", o.trials, "start/goal trials", kCount);
  add_number(plan, "--seed", o.seed, "random seed", spec_range("seed"));
  // Checked by the evaluation layer's parser, whose one line names the planners it knows.
  plan->add_option("--planner", args.planner,
                   "direct (one move to the goal, no model), mdp, graph, prm or rrt-connect (prm "
                   "and rrt-connect are told the scene's geometry)");
  plan->add_option("--belief", args.belief,
                   "what mdp and graph believe: observed (real tries only; untried actions left "
                   "out; the default) or explorer (with the explorer's start-up observations)");
  add_number(plan, "--min-distance", o.min_distance,
             "start/goal pairs at least this many tried actions apart (default 0: any)", kDistance);
  plan->add_option("--scene", o.scene,
                   "the world of the shipped experiment with this scene (default: the run's)");
  plan->add_option("--disturb", o.disturb_part,
                   "an agent of the world whose part moves on its own meanwhile");
  add_number(plan, "--off-plan-cost", o.off_plan_cost,
             "mdp: cost of the learned chance of ending off the plan (0: none)", {0, 100, false});
  plan->add_flag("!--hold-obstacles", o.obstacles_move,
                 "keep the scene's moving bodies where its model puts them");
  plan->add_option("--target", args.target,
                   "plan to configurations, not states: random, or \"q1 q2 ...\" (degrees, the "
                   "model's joints); the arm plans to the target's state, then to the target");
  plan->add_option("--target-hand", args.target_hand,
                   "whole-body reaches of a hand: random, x,y,z (metres, the robot's base "
                   "frame) or @FILE (an earlier result's targets); planned by the run's parent "
                   "agent (hierarchy:), or by --agent in a run without one");
  plan->add_option("--hand", args.hand,
                   "with --target-hand: the body (default: the run's hierarchy.hand)");
  add_number(plan, "--tolerance-m", args.tolerance_m,
             "with --target-hand: metres from the target that count as reached (default 0.05)",
             {0.001, 1, false});
  add_number(plan, "--rrt-time", o.rrt.time_limit_s, kRrtTimeHelp, kRrtTime);
  add_number(plan, "--tolerance", o.tolerance_deg,
             "degrees from the goal's configuration (with --target: the target) that count as "
             "reached within tolerance (default 5)",
             {0.001, 360, false});
  args.command = plan;
  return plan;
}

// plan --target: the learned model plans to configurations (issue 16), with its MDP planner
// in the run's world or the scene given; prints the result's JSON.
int run_target_command(const PlanArgs& args) {
  for (const char* flag : {"--goal", "--disturb", "--off-plan-cost", "--hold-obstacles", "--belief",
                           "--min-distance"}) {
    if (args.command->count(flag)) {
      throw std::invalid_argument(std::string("--target does not take ") + flag);
    }
  }
  if (args.options.planner != evaluation::Planner::kMdp) {
    throw std::invalid_argument("--target plans with the learned model: --planner mdp only");
  }
  evaluation::TargetTrialOptions options;
  options.run_dir = args.options.run_dir;
  options.agent = args.options.agent;
  options.target_deg = evaluation::parse_target(args.target);
  options.trials = args.options.trials;
  options.seed = args.options.seed;
  options.tolerance_deg = args.options.tolerance_deg;
  options.scene = args.options.scene;
  options.robots_dir = args.options.robots_dir;
  std::cout << evaluation::to_json(evaluation::run_target_trials(options)).dump(1) << "\n";
  return 0;
}

// plan --target-hand: the parent agent plans whole-body reaches (issue 31); prints the
// result's JSON.
int run_hand_target_command(const PlanArgs& args) {
  for (const char* flag :
       {"--goal", "--disturb", "--off-plan-cost", "--hold-obstacles", "--belief", "--min-distance",
        "--target", "--tolerance", "--scene", "--planner", "--rrt-time"}) {
    if (args.command->count(flag)) {
      throw std::invalid_argument(std::string("--target-hand does not take ") + flag);
    }
  }
  evaluation::HandTargetOptions options;
  options.run_dir = args.options.run_dir;
  options.targets_m = evaluation::parse_hand_targets(args.target_hand);
  options.agent = args.options.agent;
  options.hand = args.hand;
  options.trials = args.options.trials;
  // Targets from an earlier result: one trial each, unless --trials says otherwise.
  if (options.targets_m.size() > 1 && !args.command->count("--trials")) {
    options.trials = static_cast<int>(options.targets_m.size());
  }
  options.seed = args.options.seed;
  options.tolerance_m = args.tolerance_m;
  options.robots_dir = args.options.robots_dir;
  std::cout << evaluation::to_json(evaluation::run_hand_target_trials(options)).dump(1) << "\n";
  return 0;
}

// plan: the planner's name becomes its enum here, at the edge; prints the result's JSON. A
// run in progress is planned with its model as its database holds it now.
// The evaluation layer's option names as plan and compare-planners take them.
const std::vector<std::pair<std::string, std::string>> kPlanFlags = {
    {"trials", "--trials"},
    {"tolerance_deg", "--tolerance"},
    {"min_distance", "--min-distance"},
    {"rrt.time_limit_s", "--rrt-time"},
    {"planners:", "--planners:"},
    {"off_plan_costs", "--off-plan-costs"},
    {"off_plan_cost", "--off-plan-cost"},
    {"disturb_part", "--disturb"},
    {"obstacles_move is false", "--hold-obstacles is given"},
    {"target_deg", "--target"},
    {"target_m", "--target-hand"},
    {"hand: the", "--hand: the"},
    {"hand: a run", "--hand: a run"},
    {"agent: the run", "--agent: the run"},
    {"run_dir:", "--model:"},
    {"tolerance_m", "--tolerance-m"},
    {"goal must", "--goal must"},
    {"goal:", "--goal:"},
    {"run_dirs", "--model"},
    {"record_trials", "--record-trials"},
    {"by its scene", "by its scene (--scene)"},
};

int plan_command(PlanArgs args, const Common& common);

int run_plan_command(PlanArgs args, const Common& common) {
  try {
    return plan_command(std::move(args), common);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(in_flag_terms(e.what(), kPlanFlags));
  }
}

int plan_command(PlanArgs args, const Common& common) {
  // The names become their enums first: a misspelt one is refused before any file is read.
  args.options.planner = evaluation::parse_planner(args.planner);
  args.options.belief = evaluation::parse_belief(args.belief);
  std::unique_ptr<TemporaryDirectory> view;
  if (!in_progress(args.options.run_dir)) {
    require_unchanged_run_files(args.options.run_dir);
  }
  if (in_progress(args.options.run_dir)) {
    view = std::make_unique<TemporaryDirectory>();
    write_run_view(args.options.run_dir, view->path, common);
    args.options.run_dir = view->path;
  }
  args.options.robots_dir = common.robots_dir;
  if (args.command->count("--target-hand")) return run_hand_target_command(args);
  for (const char* flag : {"--tolerance-m", "--hand"}) {
    if (args.command->count(flag)) {
      throw std::invalid_argument(std::string(flag) + " goes with --target-hand");
    }
  }
  if (args.command->count("--target")) return run_target_command(args);
  std::cout << evaluation::to_json(evaluation::run_plan_trials(args.options)).dump(1) << "\n";
  return 0;
}

struct CompareArgs {
  evaluation::ComparisonOptions options;
  std::vector<std::string> planners;  // --planners; empty: all
  std::string belief = "observed";
  std::string out_dir;
};

CLI::App* add_compare(CLI::App& app, CompareArgs& args) {
  auto* compare = app.add_subcommand("compare-planners",
                                     "the direct move, mdp, graph, PRM and RRTConnect on the "
                                     "same pairs");
  // An extra cost is in (0, 100]: 0 is always run.
  const CLI::Validator extra_cost(
      [](std::string& text) -> std::string {
        const std::optional<double> value = common::parse_number(text);
        if (value && *value > 0.0 && *value <= 100.0) return "";
        return "each cost must be in (0, 100], not '" + text + "'";
      },
      "COST");
  auto& o = args.options;
  compare
      ->add_option("--model", o.run_dirs,
                   "run directory holding the model; repeat for models of other seeds")
      ->required();
  compare->add_option("--agent", o.agent, "an agent of the run (default: its first)");
  add_number(compare, "--trials", o.trials, "start/goal pairs per model", kCount);
  compare
      ->add_option("--planners", args.planners,
                   "the planners to run, in this order: of direct, mdp, graph, prm, rrt-connect "
                   "(default: all)")
      ->delimiter(',');
  compare->add_option("--belief", args.belief,
                      "what mdp and graph believe: observed (the default) or explorer");
  add_number(compare, "--min-distance", o.min_distance,
             "start/goal pairs at least this many tried actions apart (default 0: any)", kDistance);
  add_number(compare, "--rrt-time", o.rrt.time_limit_s, kRrtTimeHelp, kRrtTime);
  add_number(compare, "--tolerance", o.tolerance_deg,
             "degrees from the goal's configuration that count as reached within tolerance "
             "(default 5)",
             {0.001, 360, false});
  compare
      ->add_option("--off-plan-costs", o.off_plan_costs,
                   "mdp also at these off-plan costs, for the trade-off figure")
      ->check(extra_cost)
      ->delimiter(',');
  add_number(compare, "--seed", o.seed, "random seed", spec_range("seed"));
  // A trial's index: a whole number; whether it is one of the trials is the library's check.
  const CLI::Validator trial_index(
      [](std::string& text) -> std::string {
        int value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (!text.empty() && error == std::errc() && end == text.data() + text.size()) return "";
        return "each must be a trial's index (a whole number), not '" + text + "'";
      },
      "INDEX");
  compare
      ->add_option("--record-trials", o.record_trials,
                   "record these trials (pair indices from 0) as motion, every planner and model: "
                   "OUT/trials/*/, each a directory `curious render DIR --video` replays")
      ->check(trial_index)
      ->delimiter(',');
  compare->add_option("--out", args.out_dir, "directory for planners.md, .json, .png")->required();
  return compare;
}

// compare-planners: writes planners.md, .json and the figures in the output directory; says
// which scenarios did not apply.
int compare_command(CompareArgs args, const Common& common) {
  if (!args.planners.empty()) {
    args.options.planners.clear();
    for (const std::string& name : args.planners) {
      args.options.planners.push_back(evaluation::parse_planner(name));
    }
  }
  args.options.belief = evaluation::parse_belief(args.belief);
  args.options.robots_dir = common.robots_dir;
  for (const std::string& dir : args.options.run_dirs) {
    require_unchanged_run_files(dir);
  }
  const evaluation::PlannerComparison comparison =
      evaluation::run_planner_comparison(args.options, args.out_dir);
  for (const std::string& why : comparison.skipped) std::cerr << "skipped " << why << "\n";
  const std::filesystem::path out(args.out_dir);
  const int status = experiments::run_figure_script(
      "plot_planners.py", {comparison.files.json, (out / "planners.png").string(),
                           (out / "planner_tradeoff.png").string()});
  if (status != 0) {
    throw std::runtime_error("scripts/plot_planners.py failed (exit " + std::to_string(status) +
                             "); planners.md and planners.json are written in '" + args.out_dir +
                             "'");
  }
  std::cout << "wrote " << args.out_dir
            << "/planners.md, planners.json, planners.png, planner_tradeoff.png\n";
  cli::write_trial_recordings(comparison, args.out_dir, std::cout);
  return 0;
}

int run_compare_command(CompareArgs args, const Common& common) {
  try {
    return compare_command(std::move(args), common);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(in_flag_terms(e.what(), kPlanFlags));
  }
}

struct GraphArgs {
  experiments::GraphStudyOptions options;
  std::string ties = "random";
  int seeds = 10;
};

CLI::App* add_graph(CLI::App& app, GraphArgs& args) {
  auto* graph = app.add_subcommand(
      "graph", "the state graph's shape and idealised coverage (no robot), as JSON, per seed");
  graph->add_option("--samples", args.options.samples_path, "a sample file instead of the lattice")
      ->check(CLI::ExistingFile);
  // 3^5 states, 7776 state-actions: seconds
  add_number(graph, "--dims", args.options.dims, "lattice dimensions (default 4, the arm)",
             {1, 5, true});
  graph->add_option("--ties", args.ties, "random, index, reciprocal or balanced")
      ->check(CLI::IsMember({"random", "index", "reciprocal", "balanced"}));
  add_number(graph, "--seeds", args.seeds, "seeds 1..N (default 10)", kCount);
  return graph;
}

int run_graph_command(GraphArgs args) {
  args.options.ties = agent::parse_tie_rule(args.ties);
  args.options.seeds.clear();
  for (int seed = 1; seed <= args.seeds; ++seed) args.options.seeds.push_back(seed);
  const auto runs = experiments::run_graph_study(args.options);
  std::cout << experiments::graph_study_to_json(args.options, runs).dump(1) << "\n";
  return 0;
}

CLI::App* add_info_world(CLI::App& app, experiments::InfoWorldOptions& args) {
  auto* info = app.add_subcommand(
      "info-world",
      "an explorer in a small world of Little & Sommer's (no robot): the missing information "
      "of its model after each transition, as CSV (transition,missing_information, nats)");
  info->add_option("--world", args.world, "dense or maze (default)")
      ->check(CLI::IsMember({"dense", "maze"}));
  info->add_option("--explorer", args.explorer, "any built-in explorer (default pig)")
      ->check([](const std::string& name) {
        try {
          agent::parse_explorer(name);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      });
  add_number(info, "--steps", args.run.steps, "transitions (default 3000)", {0, 10000000, true});
  add_number(info, "--every", args.run.every, "print after every K-th transition (default 1)",
             kCount);
  add_number(info, "--seed", args.seed, "seed of the world, its outcomes and the explorer",
             spec_range("seed"));
  add_number(info, "--alpha", args.run.alpha,
             "the measured estimate's prior pseudo-count per state (default 0.1, issue 29's; "
             "the explorers keep their own)",
             {1e-6, 1e6, false});
  return info;
}

struct StudyArgs {
  std::string target;  // a study file, or with --status a study directory
  std::string out_dir;
  int jobs = 0;
  bool slurm = false;
  bool wait = false;
  std::string only;
  bool dry_run = false;
  bool status = false;
  CLI::App* command = nullptr;
};

CLI::App* add_study(CLI::App& app, StudyArgs& args) {
  auto* study = app.add_subcommand(
      "study", "run a study file's grid of runs (docs/study-format.md), or show a study's status");
  study->add_option("target", args.target, "a study file (studies/NAME.yaml); with --status, DIR")
      ->required();
  study->add_option("--out", args.out_dir, "the study directory to write");
  add_number(study, "--jobs", args.jobs, "runs at a time here (default: the cores)", kCount);
  auto* slurm = study->add_flag("--slurm", args.slurm,
                                "submit the runs as one Slurm job array (sbatch) instead");
  study->add_flag("--wait", args.wait, "with --slurm: wait for the job array, then the stats")
      ->needs(slurm);
  study->add_option("--only", args.only, "only the runs whose names match this glob");
  study->add_flag("--dry-run", args.dry_run,
                  "check the study and print its manifest; write nothing");
  study->add_flag("--status", args.status, "how far each run of the study in DIR is");
  args.command = study;
  return study;
}

// The path of this program, which the manifest's lines run.
std::string this_program() {
  std::error_code error;
  const auto path = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) throw std::runtime_error("cannot find this program's path: " + error.message());
  return path.string();
}

int run_study_command(const StudyArgs& args, const Common& common) {
  if (args.status) {
    for (const char* flag : {"--out", "--jobs", "--slurm", "--only", "--dry-run"}) {
      if (args.command->count(flag)) {
        throw std::invalid_argument(std::string("--status takes a study directory alone, not ") +
                                    flag);
      }
    }
    return study::show_study_status(args.target);
  }
  if (args.out_dir.empty()) throw std::invalid_argument("--out DIR is required");
  if (args.slurm && args.command->count("--jobs")) {
    throw std::invalid_argument("--jobs applies to runs here, not with --slurm");
  }
  study::StudyOptions options;
  options.study_file = args.target;
  options.out_dir = args.out_dir;
  options.jobs = args.jobs;
  options.slurm = args.slurm;
  options.wait = args.wait;
  options.only = args.only;
  options.dry_run = args.dry_run;
  options.curious_binary = this_program();
  options.robots_dir = common.robots_dir;
  options.run_script = [](const std::string& script, const std::vector<std::string>& script_args,
                          const std::string& out) {
    return experiments::run_figure_script(script, script_args, experiments::kFigurePython, out);
  };
  return study::run_study(options);
}

struct StudyRunArgs {
  std::string dir;
  std::string name;
};

CLI::App* add_study_run(CLI::App& app, StudyRunArgs& args) {
  auto* command = app.add_subcommand(
      "study-run", "one line of a study's manifest: what is left of one run and its steps");
  command->add_option("dir", args.dir, "the study directory")->required();
  command->add_option("name", args.name, "the run's name")->required();
  return command;
}

int run_study_run_command(const StudyRunArgs& args, const Common& common) {
  return study::run_study_run({.dir = args.dir,
                               .name = args.name,
                               .curious_binary = this_program(),
                               .robots_dir = common.robots_dir});
}

// A first word that is neither an option nor a command is a mistyped command: say which
// commands there are (CLI11 alone would call it an extra argument).
bool known_command(const CLI::App& app, int argc, char** argv) {
  if (argc <= 1 || argv[1][0] == '-') return true;
  bool known = false;
  std::string names;
  for (const auto* command : app.get_subcommands({})) {
    known = known || command->get_name() == argv[1];
    names += (names.empty() ? "" : ", ") + command->get_name();
  }
  if (!known)
    std::cerr << "curious: unknown command '" << argv[1] << "' (known: " << names << ")\n";
  return known;
}

}  // namespace

// What the command line offers for a run directory that may not be replaced.
std::string remedy_in_flags(const experiments::RunDirectoryError& e) {
  switch (e.remedy) {
    case experiments::RunDirectoryError::Remedy::kOverwrite:
      return "choose another --out or pass --overwrite";
    case experiments::RunDirectoryError::Remedy::kResumeOrOverwrite:
      return "continue it with --resume DIR, or pass --overwrite to replace it";
  }
  return "";
}

int main(int argc, char** argv) {
  CLI::App app{"curious: a curious agent learns a Markov model of a robot's configuration space"};
  app.require_subcommand(1);
  Common common;
  app.add_option("--robots", common.robots_dir,
                 "robot descriptions directory, for specs naming a robot by name (default: the "
                 "source tree's robots/)")
      ->check(CLI::ExistingDirectory);
  DemoArgs demo;
  BenchArgs bench;
  AgentBenchArgs agent_bench;
  SafetyArgs safety;
  ExploreArgs explore;
  ReportArgs report;
  StatusArgs status;
  ExportArgs export_args;
  VerifyArgs verify;
  RenderArgs render;
  PlanArgs plan;
  CompareArgs compare;
  GraphArgs graph;
  experiments::InfoWorldOptions info_world;
  StudyArgs study_args;
  StudyRunArgs study_run;
  OracleArgs oracle;
  MissingInformationArgs missing_information;
  AccuracyArgs accuracy;
  const auto* demo_command = add_demo(app, demo);
  const auto* bench_command = add_bench(app, bench);
  const auto* agent_bench_command = add_agent_bench(app, agent_bench);
  const auto* safety_command = add_safety(app, safety);
  const auto* explore_command = add_explore(app, explore);
  const auto* report_command = add_report(app, report);
  const auto* status_command = add_status(app, status);
  const auto* export_command = add_export(app, export_args);
  const auto* verify_command = add_verify(app, verify);
  const auto* render_command = add_render(app, render);
  const auto* plan_command = add_plan(app, plan);
  const auto* compare_command = add_compare(app, compare);
  const auto* graph_command = add_graph(app, graph);
  const auto* info_world_command = add_info_world(app, info_world);
  const auto* study_command = add_study(app, study_args);
  const auto* study_run_command = add_study_run(app, study_run);
  const auto* oracle_command = add_oracle(app, oracle);
  const auto* missing_information_command = add_missing_information(app, missing_information);
  const auto* accuracy_command = add_accuracy(app, accuracy);

  if (!known_command(app, argc, argv)) return 2;
  // A file-size limit (ulimit -f) would kill the process mid-commit; ignored, the write
  // fails instead and the run database says "disk full" with every commit intact.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "curious: " << e.what() << "\n";
    return 2;
  }

  try {
    if (*demo_command) return run_demo_command(demo, common);
    if (*bench_command) return run_bench_command(bench, common);
    if (*agent_bench_command) return run_agent_bench_command(agent_bench);
    if (*safety_command) return run_safety_command(safety, common);
    if (*explore_command) return run_explore_command(explore, common);
    if (*report_command) return run_report_command(report, common);
    if (*status_command) return run_status_command(status, common);
    if (*export_command) return run_export_command(export_args, common);
    if (*verify_command) return run_verify_command(verify);
    if (*render_command) return run_render_command(render, common);
    if (*plan_command) return run_plan_command(plan, common);
    if (*compare_command) return run_compare_command(compare, common);
    if (*graph_command) return run_graph_command(graph);
    if (*info_world_command) {
      std::cout << experiments::info_world_csv(experiments::run_info_world(info_world));
      return 0;
    }
    if (*study_command) return run_study_command(study_args, common);
    if (*study_run_command) return run_study_run_command(study_run, common);
    if (*oracle_command) return run_oracle_command(oracle, common);
    if (*missing_information_command) {
      return run_missing_information_command(missing_information, common);
    }
    if (*accuracy_command) return run_accuracy_command(accuracy);
  } catch (const experiments::RunDirectoryError& e) {
    std::cerr << "curious: " << e.what() << ": " << remedy_in_flags(e) << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "curious: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
