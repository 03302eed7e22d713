// A run directory's derived files: those written from its database when a run ends (or by
// `curious export`), whose digests the database records (docs/run-format.md, "Digests").
// A reader of the files alone (report, plan) checks them against the digests first, so a
// file changed since it was written is never taken for the run's.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "run_store/run_database.h"

namespace curious::experiments {

// Whether a file name is one of a run's derived files: spec.yaml, summary.json, model*.json,
// transitions*.csv, rewards*.csv, growth*.json.
bool is_derived_file(const std::string& name);

// The digest of every derived file in `dir`, ordered by name. Throws std::runtime_error
// naming a file that cannot be read.
std::vector<DerivedFileDigest> digest_derived_files(const std::string& dir);

// A derived file that is not what the database recorded.
struct DerivedFileFault {
  std::string path;  // DIR/NAME
  std::string what;  // "is missing" or "does not match its recorded digest"
};

// The first recorded derived file of `dir` (by name) that is missing or changed; none for a
// sound run or a run without digests (made before them).
std::optional<DerivedFileFault> first_changed_derived_file(const RunDatabase& database,
                                                           const std::string& dir);

// Throws std::runtime_error, one line naming the file and the remedy, if a run whose
// derived files are read (report, plan) has one that changed: "run 'DIR': DIR/model.json
// does not match its recorded digest (changed since the run wrote it); curious export DIR
// --out D writes fresh files from the run's database". A directory without a run database,
// or a run without digests, passes.
// What require_derived_files_unchanged throws; its message names no front end's command.
class DerivedFilesChanged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void require_derived_files_unchanged(const std::string& dir);

}  // namespace curious::experiments
