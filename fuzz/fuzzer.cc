// A libFuzzer harness for one loader: this file is built once per loader, with
// CURIOUS_FUZZ_LOADER naming its Loader (fuzz/CMakeLists.txt). Every input goes through
// the loader the program calls (fuzz/loaders.h); anything but a clean one-line error aborts,
// so libFuzzer saves the input and stops, as it does for the sanitizers' findings.
#include <stdlib.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "loaders.h"

namespace {

constexpr curious::fuzz::Loader kLoader = curious::fuzz::Loader::CURIOUS_FUZZ_LOADER;

std::filesystem::path work_dir;

void remove_work_dir() {
  std::error_code ignored;
  std::filesystem::remove_all(work_dir, ignored);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // Each process its own directory, so that harnesses (and libFuzzer's -fork children)
  // never read each other's inputs; under TMPDIR, which scripts/fuzz.sh points into
  // build-fuzz/ so that what an aborted process leaves is cleaned with the build.
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/curious-fuzz-XXXXXX";
  if (mkdtemp(pattern.data()) == nullptr) {
    std::perror("mkdtemp");
    std::abort();
  }
  work_dir = pattern;
  std::atexit(remove_work_dir);
  curious::fuzz::prepare(kLoader, work_dir, CURIOUS_SOURCE_DIR);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string error;
  const std::string finding = curious::fuzz::check(
      kLoader, std::string_view(reinterpret_cast<const char*>(data), size), work_dir, &error);
  // CURIOUS_FUZZ_VERBOSE=1: what the loader said of each input (to see a corpus's reach).
  static const bool verbose = std::getenv("CURIOUS_FUZZ_VERBOSE") != nullptr;
  if (verbose)
    std::fprintf(stderr, "==curious-fuzz== %s\n", error.empty() ? "loaded" : error.c_str());
  if (!finding.empty()) {
    std::fprintf(stderr, "==curious-fuzz== FINDING in %s: %s\n", CURIOUS_FUZZ_NAME,
                 finding.c_str());
    std::abort();
  }
  return 0;
}
