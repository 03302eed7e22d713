// Every input the fuzzers found a loader mishandling (scripts/fuzz.sh, docs/results.md),
// replayed through the same call the harness made (fuzz/loaders.h) in the normal build: it
// must be refused with a one-line error, of the type the caller expects, naming the file,
// and saying what its fix makes it say. Without the fix each one crashes, hangs or throws
// something else, so these tests fail.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "loaders.h"

namespace curious::fuzz {
namespace {

namespace fs = std::filesystem;

struct Finding {
  const char* name;      // the test's name
  Loader loader;         // the harness that found it
  const char* input;     // under tests/fuzz_regressions/inputs/
  const char* expected;  // what the error says since the fix
};

// One line per finding, in the order they were found (docs/results.md describes each).
const Finding kFindings[] = {
    // Messages that quoted the file's own line breaks, folded where each error type is made.
    {"SpecYamlErrorQuotesALineBreak", Loader::kSpec, "spec/yaml-error-line-break.yaml",
     "line 2: not valid YAML: unknown escape character"},
    {"RobotDescriptionScalarHoldsACarriageReturn", Loader::kRobotDescription,
     "robot_description/carriage-return.yaml", "expected a map of name, mjcf"},
    // Since cell_size_check (issue 27) the damaged page is found before its schema is
    // parsed: SQLite's message no longer quotes the SQL, and is still one line.
    {"RunDatabaseCorruptSchemaQuotesItsSql", Loader::kRunDatabase,
     "run_database/corrupt-schema.sqlite", "is corrupt (database disk image is malformed)"},
    // A path longer than the system allows: std::filesystem threw its own error.
    {"RobotDescriptionModelFileNameTooLong", Loader::kRobotDescription,
     "robot_description/file-name-too-long.yaml", "key 'mjcf': the model file"},
    {"ReactiveConfigKeyIsACarriageReturn", Loader::kReactiveConfig,
     "reactive_config/key-with-line-break.json", "unknown key '\\r'"},
    // Found by reading the loader, confirmed with its harness.
    {"ModelTieRuleHoldsALineBreak", Loader::kModel, "model/tie-rule-line-break.json",
     "unknown tie rule 'random index'"},
    {"ModelNestedTenThousandDeep", Loader::kModel, "model/nested-10000-deep.json",
     "model file is nested deeper than 100 levels"},
    // Whole numbers beyond what the reader keeps (issue 27): wrapped to -1, or truncated.
    {"ModelTriesBeyondInt64", Loader::kModel, "model/tries-beyond-int64.json",
     "state_actions[0]: 'tries' is out of range (18446744073709551615"},
    {"ModelVisitsBeyondInt", Loader::kModel, "model/visits-beyond-int.json",
     "'visits' entry 0 is out of range (4294967296"},
    // The oracle's reader (issue 29), found by reading it: a format of the file's own was
    // quoted with its line breaks.
    {"OracleFormatHoldsALineBreak", Loader::kOracle, "oracle/format-line-break.json",
     "not an oracle (format 'curious-oracle or not', not 'curious-oracle')"},
};

// A failure names the finding, not the struct's bytes.
void PrintTo(const Finding& finding, std::ostream* out) { *out << finding.name; }

class FuzzRegression : public ::testing::TestWithParam<Finding> {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("fuzz_regression_" + std::string(GetParam().name) + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    prepare(GetParam().loader, dir_, CURIOUS_SOURCE_DIR);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }

  fs::path dir_;
};

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

TEST_P(FuzzRegression, RefusedWithAOneLineError) {
  const Finding& finding = GetParam();
  const fs::path input = fs::path(FUZZ_INPUTS_DIR) / finding.input;
  ASSERT_TRUE(fs::is_regular_file(input)) << input;
  std::string error;
  EXPECT_EQ(check(finding.loader, read_bytes(input), dir_, &error), "");
  EXPECT_NE(error.find(finding.expected), std::string::npos)
      << "error: '" << error << "', expected it to say '" << finding.expected << "'";
}

// The oracle harness's hand-made seeds (fuzz/seeds/oracle/) are oracles the reader takes:
// a seed it refused would start the fuzzer from an error path alone.
TEST(FuzzSeeds, TheOracleSeedsLoad) {
  const fs::path seeds = fs::path(CURIOUS_SOURCE_DIR) / "fuzz" / "seeds" / "oracle";
  const fs::path dir = fs::path(::testing::TempDir()) / ("fuzz_seeds_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  int count = 0;
  for (const auto& entry : fs::directory_iterator(seeds)) {
    std::string error;
    EXPECT_EQ(check(Loader::kOracle, read_bytes(entry.path()), dir, &error), "") << entry.path();
    EXPECT_EQ(error, "") << entry.path();
    ++count;
  }
  EXPECT_GT(count, 0);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Findings, FuzzRegression, ::testing::ValuesIn(kFindings),
                         [](const ::testing::TestParamInfo<Finding>& info) {
                           return std::string(info.param.name);
                         });

}  // namespace
}  // namespace curious::fuzz
