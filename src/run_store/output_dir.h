// Run directories: made before a run starts, never overwritten silently.
#pragma once

#include <stdexcept>
#include <string>

namespace curious::experiments {

// A run directory that holds a run and may not be replaced. The message names the
// directory; `remedy` says what the caller can do, for the CLI and Python to say in their
// own terms (a flag, a keyword).
struct RunDirectoryError : std::runtime_error {
  enum class Remedy {
    kOverwrite,          // it holds a finished run: choose another or overwrite it
    kResumeOrOverwrite,  // it holds a partial run: resume it, or overwrite it
  };
  RunDirectoryError(const std::string& message, Remedy remedy)
      : std::runtime_error(message), remedy(remedy) {}
  Remedy remedy;
};

// Makes `dir` ready to receive a run: creates it and its missing parents (as mkdir -p),
// refuses one that already holds a run (a summary.json) or a partial one (a run.sqlite)
// unless `overwrite` (RunDirectoryError), never replaces a run another process is writing,
// and checks it is writable.
// Throws std::runtime_error with a one-line message naming the directory.
void prepare_run_directory(const std::string& dir, bool overwrite);

// Writes `text` to `path` through a temporary file and a rename, so a reader never sees
// half a file and an interrupted write leaves the old one.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace curious::experiments
