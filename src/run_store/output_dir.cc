#include "run_store/output_dir.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "common/directories.h"
#include "run_store/derived_files.h"
#include "run_store/run_database.h"

namespace curious::experiments {
namespace fs = std::filesystem;

namespace {

// The files a run writes (docs/run-format.md): removed before a run replaces another, so
// the directory never mixes two runs, and summary.json first, so that a crash meanwhile
// leaves no directory that claims to hold a finished run.
bool is_run_file(const fs::path& file) {
  const std::string name = file.filename().string();
  return name == "poses.csv" || name.rfind("run.sqlite", 0) == 0 || is_derived_file(name);
}

void remove_previous_run(const fs::path& dir) {
  fs::remove(dir / "summary.json");
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && is_run_file(entry.path())) fs::remove(entry.path());
  }
  fs::remove_all(dir / "figures");
}

}  // namespace

void prepare_run_directory(const std::string& dir, bool overwrite) {
  if (dir.empty()) throw std::runtime_error("no output directory given");
  // "runs/new/" names runs/new: drop the trailing separator before asking for the parent.
  fs::path path = fs::path(dir).lexically_normal();
  if (!path.has_filename() && path.has_parent_path()) path = path.parent_path();
  std::error_code error;
  if (fs::exists(path, error)) {
    if (!fs::is_directory(path, error)) {
      throw std::runtime_error("output '" + dir + "' exists and is not a directory");
    }
    if (fs::exists(path / "summary.json") && !overwrite) {
      throw RunDirectoryError("output directory '" + dir + "' already holds a run (summary.json)",
                              RunDirectoryError::Remedy::kOverwrite);
    }
    if (RunDatabase::exists(path.string()) && !overwrite) {
      throw RunDirectoryError(
          "output directory '" + dir + "' holds a partial run (run.sqlite, no summary.json)",
          RunDirectoryError::Remedy::kResumeOrOverwrite);
    }
    if (overwrite && RunDatabase::in_use(path.string())) {
      throw std::runtime_error("output directory '" + dir +
                               "' holds a run in use by another process; it is not replaced");
    }
    if (overwrite && access(dir.c_str(), W_OK | X_OK) == 0) remove_previous_run(path);
  } else {
    // Missing parents are made as mkdir -p makes them: only a file in the way refuses.
    common::make_directories(path.string(), "output directory '" + dir + "'");
  }
  if (access(dir.c_str(), W_OK | X_OK) != 0) {
    throw std::runtime_error("output directory '" + dir + "' is not writable");
  }
}

void write_file_atomically(const std::string& path, const std::string& text) {
  // A name of this process's own, so two writers never share a temporary file.
  const std::string temporary = path + ".tmp." + std::to_string(getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write '" + temporary + "'");
    out << text;
    out.flush();
    if (!out) {
      std::remove(temporary.c_str());
      throw std::runtime_error("writing '" + temporary + "' failed");
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw std::runtime_error("cannot rename '" + temporary + "' to '" + path + "'");
  }
}

}  // namespace curious::experiments
