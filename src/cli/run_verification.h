// `curious verify DIR`: whether a run directory can be trusted as it is (a run sent by a
// colleague, copied from a cluster, or left by a crash). In order: the run database opens
// as one (defensively, run_database.h), passes SQLite's quick_check and reads whole; every
// derived file matches the digest the database recorded when it was written
// (derived_files.h); and every agent's model file agrees with the transitions in the
// database: its tries per state-action, its outcome bins (the real outcomes plus the
// optimistic start's pseudo-observations, docs/model-format.md) and its visits per state.
#pragma once

#include <stdexcept>
#include <string>

namespace curious::cli {

// One thing wrong with a run: one line, naming the file at fault (DIR/run.sqlite or a
// derived file) and what is wrong with it.
class RunFault : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The one line that says the run in `dir` is sound, and what was checked ("DIR: sound:
// run.sqlite passes quick_check, 7 derived files match their digests, model.json agrees
// with 300 transitions"). Throws RunFault at the first fault. A grown agent's model is
// checked by its digest only: growth re-bins past outcomes, so its bins are not the
// database's rows. A run that has not ended (no summary.json) has no derived files to
// check; a run made before digests has its models checked against the database all the
// same.
std::string verify_run(const std::string& dir);

}  // namespace curious::cli
