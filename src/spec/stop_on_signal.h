// Ctrl-C (SIGINT) and SIGTERM during an exploration: they set one process-wide flag that
// the exploration loop reads (ExplorationOptions::stop), so that a run stops after the
// transitions under way and is written out, instead of dying mid-commit. What the CLI's
// explore and Python's curious.explore share.
#pragma once

#include <atomic>

namespace curious::spec {

// While one is alive, SIGINT and SIGTERM set stop_requested(). The first one alive clears
// the flag and installs the handler; the last one to go puts the previous handlers back, so
// that concurrent explorations (Python threads) share one installation and one Ctrl-C
// stops them all. The handler then calls the previous one when that was a function (not
// SIG_DFL, not SIG_IGN): Python's own, which turns Ctrl-C into KeyboardInterrupt in Python
// code running meanwhile. Thread-safe to construct and destroy; never throws.
class StopOnSignal {
 public:
  StopOnSignal();
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

  // The flag the handler sets: what ExplorationOptions::stop points to.
  static const std::atomic<bool>& stop_requested();
  // Sets the flag as a signal would (a closed viewer window, say).
  static void request_stop();
};

}  // namespace curious::spec
