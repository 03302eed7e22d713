// The program's loaders, each fed one file's bytes the way the program meets that file,
// and the rule every loader's failure must keep: a one-line error, of the type its caller
// expects, naming the file. Shared by the fuzz harnesses (fuzz/fuzzer.cc, built apart in
// build-fuzz/) and by the regression tests of their findings (tests/fuzz_regressions/, in
// `make test`), so a saved input is replayed through exactly the call that failed.
//
// Header-only on purpose: the normal build includes it without knowing about the fuzz
// build, and the fuzz build compiles it with the sanitizers.
#pragma once

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <typeinfo>

#include "agent/model_io.h"
#include "agent/oracle_model.h"
#include "agent/state_space.h"
#include "reactive/reactive_config.h"
#include "run_store/run_database.h"
#include "spec/experiment_spec.h"
#include "spec/robot_description.h"
#include "spec/spec_node.h"

namespace curious::fuzz {

enum class Loader {
  kModel,             // model.json: agent::load_model (plan, compare-planners)
  kSamples,           // --samples FILE: agent::StateSpace::from_file (explore, graph)
  kReactiveConfig,    // --reactive-config FILE: reactive::load_reactive_config
  kSpec,              // --spec FILE: spec::load_experiment_spec
  kRobotDescription,  // robots/NAME/robot.yaml, which a spec names: spec::load_robot_description
  kRunDatabase,       // DIR/run.sqlite: RunDatabase::open_for_reading and every reader
  kOracle,            // oracle.json (missing-information --oracle): agent::load_oracle
};

// The reactive layer's parameters and the robot's strict rules a --reactive-config file
// is read over: those of the shipped single-arm experiment, as `curious check-safety` and
// `curious plan` have them. Read once; reading a spec loads the robot's model.
struct ReactiveBase {
  reactive::ReactiveConfig config;
  std::vector<reactive::LinearConstraint> strict_rules;
};
inline const ReactiveBase& reactive_base() {
  static const ReactiveBase base = [] {
    const spec::ExperimentSpec shipped =
        spec::load_experiment_spec(spec::shipped_spec_path("single-arm"));
    return ReactiveBase{shipped.world.reactive, shipped.world.robot.strict_constraints};
  }();
  return base;
}

// The files a loader needs beside its input, made once in `dir` (a fresh directory the
// caller owns): the folder layout the shipped files expect, so that real files work as
// seeds. `source_dir` is the source tree (for scenes/ and the robots' MJCF files).
inline void prepare(Loader loader, const std::filesystem::path& dir,
                    const std::filesystem::path& source_dir) {
  namespace fs = std::filesystem;
  if (loader == Loader::kReactiveConfig) {
    reactive_base();  // loads a model: once, before the first input is timed
  } else if (loader == Loader::kSpec) {
    // A spec in experiments/ names the scene fragment ../scenes/table.xml.
    fs::create_directories(dir / "experiments");
    fs::create_directory_symlink(source_dir / "scenes", dir / "scenes");
  } else if (loader == Loader::kRobotDescription) {
    // A description names its MJCF beside itself (robots/icub/icub_upper_body.xml).
    fs::create_directories(dir / "robot");
    fs::create_symlink(source_dir / "robots" / "icub" / "icub_upper_body.xml",
                       dir / "robot" / "icub_upper_body.xml");
  }
}

// Where the input is written in `dir`: the path every message must name.
inline std::filesystem::path input_path(Loader loader, const std::filesystem::path& dir) {
  switch (loader) {
    case Loader::kModel:
      return dir / "model.json";
    case Loader::kSamples:
      return dir / "samples.txt";
    case Loader::kReactiveConfig:
      return dir / "reactive.json";
    case Loader::kSpec:
      return dir / "experiments" / "spec.yaml";
    case Loader::kRobotDescription:
      return dir / "robot" / "robot.yaml";
    case Loader::kRunDatabase:
      return dir / "run.sqlite";
    case Loader::kOracle:
      return dir / "oracle.json";
  }
  return dir / "input";
}

// Writes `bytes` to input_path(loader, dir) and loads it as the program does. A run
// database is opened read-only and every reader a view of a run uses is called (status,
// report, export, --resume's first look).
inline void load(Loader loader, std::string_view bytes, const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const fs::path path = input_path(loader, dir);
  if (loader == Loader::kRunDatabase) {
    // A WAL or journal left by an earlier input would be read as part of this one.
    for (const char* suffix : {"-wal", "-shm", "-journal"}) {
      std::error_code ignored;
      fs::remove(path.string() + suffix, ignored);
    }
  }
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw std::logic_error("cannot write the input to " + path.string());
  }
  switch (loader) {
    case Loader::kModel:
      agent::load_model(path.string());
      return;
    case Loader::kOracle:
      agent::load_oracle(path.string());
      return;
    case Loader::kSamples:
      // A spec's agent without k or ties, seed 1, as `explore --samples` gives it.
      agent::StateSpace::from_file(path.string(), agent::Connectivity{});
      return;
    case Loader::kReactiveConfig: {
      const ReactiveBase& base = reactive_base();
      reactive::load_reactive_config(path.string(), base.config, base.strict_rules);
      return;
    }
    case Loader::kSpec:
      spec::load_experiment_spec(path.string());
      return;
    case Loader::kRobotDescription:
      spec::load_robot_description(path.string());
      return;
    case Loader::kRunDatabase: {
      const auto database = experiments::RunDatabase::open_for_reading(dir.string());
      database.all_meta();
      database.find_meta("spec");
      database.find_meta("transitions");
      database.transitions();
      for (const auto& [agent, count] : database.transition_counts()) {
        database.transitions(agent);
        database.reward_snapshots(agent);
      }
      database.trajectory();
      database.checkpoint();
      database.last_commit_unix_s();
      return;
    }
  }
}

// What is wrong with an error `message` for the file at `path`, or empty: it must be one
// line, and name the file, since a person reads it without the program's source.
inline std::string message_problem(const std::string& message, const std::string& path) {
  if (message.find_first_of("\n\r") != std::string::npos) return "a message of several lines";
  if (message.find(path) == std::string::npos) return "a message that does not name the file";
  return {};
}

// Whether `error` is of the type `loader`'s callers expect (its header says which).
inline bool expected_type(Loader loader, const std::exception& error) {
  switch (loader) {
    case Loader::kSpec:
    case Loader::kRobotDescription:
      return dynamic_cast<const spec::SpecError*>(&error) != nullptr;
    case Loader::kRunDatabase:
      return dynamic_cast<const experiments::RunDatabaseError*>(&error) != nullptr;
    default:
      return dynamic_cast<const std::runtime_error*>(&error) != nullptr;
  }
}

// Loads the input and judges the outcome: empty when it loaded or failed cleanly, else a
// description of the finding. `error`, if given, receives the loader's message (empty when
// it loaded). Anything not derived from std::exception escapes (a fuzzer reports it as a
// crash, a test as an error).
inline std::string check(Loader loader, std::string_view bytes, const std::filesystem::path& dir,
                         std::string* error = nullptr) {
  const std::string path = input_path(loader, dir).string();
  if (error) error->clear();
  try {
    load(loader, bytes, dir);
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    if (!expected_type(loader, e)) {
      return std::string("unexpected exception ") + typeid(e).name() + ": " + e.what();
    }
    if (std::string problem = message_problem(e.what(), path); !problem.empty()) {
      return problem + ": " + e.what();
    }
  }
  return {};
}

}  // namespace curious::fuzz
