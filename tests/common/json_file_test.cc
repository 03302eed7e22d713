// The shared JSON reader: a file's value, or one line naming the file and what is wrong.
#include "common/json_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>

namespace curious::common {
namespace {
namespace fs = std::filesystem;

class JsonFile : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(testing::TempDir()) / ("json_file_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  fs::path dir_;
};

std::string error_of_read(const std::string& path, std::string_view what) {
  try {
    read_json_file(path, what);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

bool one_line_naming(const std::string& message, const std::string& path) {
  return message.rfind(path + ": ", 0) == 0 && message.find('\n') == std::string::npos;
}

TEST_F(JsonFile, ReadsAValue) {
  const std::string path = write("ok.json", "{\"a\": [1, 2.5, \"x\"],\n \"b\": null}\n");
  const nlohmann::json j = read_json_file(path, "test file");
  EXPECT_EQ(j, nlohmann::json::parse(R"({"a": [1, 2.5, "x"], "b": null})"));
}

TEST_F(JsonFile, MissingFile) {
  const std::string path = (dir_ / "absent.json").string();
  const std::string message = error_of_read(path, "model file");
  EXPECT_TRUE(one_line_naming(message, path)) << message;
  EXPECT_EQ(message, path + ": cannot open model file (no such file)");
  EXPECT_EQ(error_of_read(path, ""), path + ": cannot open (no such file)");
}

TEST_F(JsonFile, DirectoryIsNotAFile) {
  const std::string message = error_of_read(dir_.string(), "run summary");
  EXPECT_EQ(message, dir_.string() + ": cannot open run summary (not a regular file)");
}

TEST_F(JsonFile, BadJsonIsOneLine) {
  const std::string path = write("bad.json", "{\"scene\": \"table\",\n\n");
  const std::string message = error_of_read(path, "run summary");
  EXPECT_TRUE(one_line_naming(message, path)) << message;
  EXPECT_EQ(message.rfind(path + ": run summary is not valid JSON: ", 0), 0u) << message;
  EXPECT_NE(message.find("parse error"), std::string::npos) << message;

  const std::string empty = write("empty.json", "");
  EXPECT_TRUE(one_line_naming(error_of_read(empty, "x"), empty));
  EXPECT_NE(error_of_read(empty, "x").find("not valid JSON"), std::string::npos);
}

TEST_F(JsonFile, NumberOutOfRangeIsNotValidJson) {
  const std::string path = write("big.json", "{\"imperfection\": 1e999}");
  const std::string message = error_of_read(path, "");
  EXPECT_TRUE(one_line_naming(message, path)) << message;
  EXPECT_EQ(message.rfind(path + ": not valid JSON: ", 0), 0u) << message;
  EXPECT_NE(message.find("1e999"), std::string::npos) << message;
}

std::string error_of_require(const nlohmann::json& object, std::string_view key,
                             std::optional<nlohmann::json::value_t> type,
                             std::string_view where = {}) {
  try {
    if (type) {
      require(object, key, *type, "f.json", where);
    } else {
      require(object, key, "f.json", where);
    }
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Require, NamesFileAndKey) {
  using value_t = nlohmann::json::value_t;
  const nlohmann::json j = nlohmann::json::parse(
      R"({"n": 3, "u": 4, "neg": -1, "x": 1.5, "s": "a", "a": [], "o": {}, "b": true})");
  EXPECT_EQ(require(j, "n", value_t::number_integer, "f.json"), 3);
  EXPECT_EQ(require(j, "x", value_t::number_float, "f.json"), 1.5);
  EXPECT_EQ(require(j, "n", value_t::number_float, "f.json"), 3);  // any number
  EXPECT_EQ(require(j, "u", value_t::number_unsigned, "f.json"), 4);
  EXPECT_EQ(require(j, "s", "f.json"), "a");
  EXPECT_EQ(error_of_require(j, "absent", std::nullopt), "f.json: missing field 'absent'");
  EXPECT_EQ(error_of_require(j, "absent", value_t::array, "state 3: "),
            "f.json: state 3: missing field 'absent'");
  EXPECT_EQ(error_of_require(j, "x", value_t::number_integer), "f.json: 'x' must be an integer");
  EXPECT_EQ(error_of_require(j, "neg", value_t::number_unsigned),
            "f.json: 'neg' must be a whole number >= 0");
  EXPECT_EQ(error_of_require(j, "s", value_t::number_float), "f.json: 's' must be a number");
  EXPECT_EQ(error_of_require(j, "o", value_t::array), "f.json: 'o' must be an array");
  EXPECT_EQ(error_of_require(j, "a", value_t::object), "f.json: 'a' must be an object");
  EXPECT_EQ(error_of_require(j, "b", value_t::string), "f.json: 'b' must be a string");
  EXPECT_EQ(error_of_require(j, "n", value_t::boolean), "f.json: 'n' must be a boolean");
  EXPECT_EQ(error_of_require(nlohmann::json::array(), "k", std::nullopt), "f.json: not an object");
}

TEST(OneLine, JoinsLines) {
  EXPECT_EQ(one_line("a\nb\r\nc\n"), "a b c");
  EXPECT_EQ(one_line("plain"), "plain");
}

}  // namespace
}  // namespace curious::common
