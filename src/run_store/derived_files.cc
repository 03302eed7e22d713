#include "run_store/derived_files.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "common/sha256.h"

namespace curious::experiments {
namespace fs = std::filesystem;

bool is_derived_file(const std::string& name) {
  auto starts = [&](const char* prefix) { return name.rfind(prefix, 0) == 0; };
  auto ends = [&](const char* suffix) { return name.ends_with(suffix); };
  return name == "spec.yaml" || name == "summary.json" || (starts("model") && ends(".json")) ||
         (starts("growth") && ends(".json")) ||
         ((starts("transitions") || starts("rewards")) && ends(".csv"));
}

std::vector<DerivedFileDigest> digest_derived_files(const std::string& dir) {
  std::vector<DerivedFileDigest> digests;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_regular_file() || !is_derived_file(name)) continue;
    digests.push_back({.name = name, .sha256 = common::sha256_file_hex(entry.path().string())});
  }
  std::sort(digests.begin(), digests.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  return digests;
}

std::optional<DerivedFileFault> first_changed_derived_file(const RunDatabase& database,
                                                           const std::string& dir) {
  for (const DerivedFileDigest& recorded : database.derived_files()) {
    // A name from someone else's database must not send the check outside the run.
    if (!is_derived_file(recorded.name)) {
      return DerivedFileFault{(fs::path(dir) / "run.sqlite").string(),
                              "records a digest of '" + recorded.name + "', no derived file"};
    }
    const std::string path = (fs::path(dir) / recorded.name).string();
    std::error_code error;
    if (!fs::is_regular_file(path, error)) return DerivedFileFault{path, "is missing"};
    if (common::sha256_file_hex(path) != recorded.sha256) {
      return DerivedFileFault{path, "does not match its recorded digest"};
    }
  }
  return std::nullopt;
}

void require_derived_files_unchanged(const std::string& dir) {
  if (!RunDatabase::exists(dir)) return;
  const auto fault = first_changed_derived_file(RunDatabase::open_for_reading(dir), dir);
  if (!fault) return;
  throw DerivedFilesChanged("run '" + dir + "': " + fault->path + " " + fault->what +
                            " (changed since the run wrote it); an export of the run writes "
                            "fresh files from its database");
}

}  // namespace curious::experiments
