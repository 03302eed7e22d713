// Child processes of the study runner (`curious` itself, GNU parallel, sbatch): started
// without a shell, so that any path reaches them as given, their standard streams to
// files where asked.
#pragma once

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace curious::study {

// Where a child's standard streams go; empty: this process's own.
struct ChildStreams {
  std::string in = {};
  std::string out = {};
  std::string err = {};
};

// Starts argv[0] (looked up in PATH when it has no '/'). Throws std::runtime_error naming
// the program when it cannot be started.
pid_t start_process(const std::vector<std::string>& argv, const ChildStreams& streams = {});

// Waits for the child; its exit code, or 128 + the signal that ended it.
int wait_process(pid_t pid);

// The same without waiting: nothing while the child still runs.
std::optional<int> poll_process(pid_t pid);

// Starts and waits.
int run_process(const std::vector<std::string>& argv, const ChildStreams& streams = {});

// An exclusive lock on `path` (flock, made if missing) held while this object lives, which
// the kernel releases when the process dies however it dies. O_CLOEXEC: children do not
// hold it.
class FileLock {
 public:
  // Throws std::runtime_error when the file cannot be opened; `held()` says whether the
  // lock was taken (false: another process holds it).
  explicit FileLock(const std::string& path);
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();
  bool held() const { return held_; }

 private:
  int fd_ = -1;
  bool held_ = false;
};

// Whether another process holds the lock on `path` (absent: no).
bool lock_is_held(const std::string& path);

}  // namespace curious::study
