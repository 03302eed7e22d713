// Run directories: made before a run starts, never overwritten silently.
#pragma once

#include <string>

namespace curious::experiments {

// Makes `dir` ready to receive a run: creates it if its parent exists, refuses one that
// already holds a run (a summary.json) or a partial one (a run.sqlite: it names --resume)
// unless `overwrite`, never replaces a run another process is writing, and checks it is
// writable.
// Throws std::runtime_error with a one-line message naming the directory.
void prepare_run_directory(const std::string& dir, bool overwrite);

// Writes `text` to `path` through a temporary file and a rename, so a reader never sees
// half a file and an interrupted write leaves the old one.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace curious::experiments
