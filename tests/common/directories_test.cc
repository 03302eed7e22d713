// Output directories as mkdir -p makes them, and the one thing that refuses: a file in the way.
#include "common/directories.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "common/error_of.h"

namespace curious::common {
namespace {
namespace fs = std::filesystem;
using testing_support::error_of;

class Directories : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(testing::TempDir()) / ("directories_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "file") << "not a directory";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string at(const std::string& relative) const { return (dir_ / relative).string(); }

  fs::path dir_;
};

TEST_F(Directories, MissingParentsAreMade) {
  EXPECT_EQ(directory_obstacle(at("a/b/c")), "");
  EXPECT_FALSE(fs::exists(at("a")));  // asking writes nothing
  make_directories(at("a/b/c"));
  EXPECT_TRUE(fs::is_directory(at("a/b/c")));
  make_directories(at("a/b/c"));  // again: nothing to do
  make_directories(at("a/b/d/"));
  EXPECT_TRUE(fs::is_directory(at("a/b/d")));
}

TEST_F(Directories, AFileInThePathIsRefusedByName) {
  // Built by append: GCC 12 warns (-Wrestrict) on "'" + a temporary string at -O2.
  const std::string blocked =
      std::string("'").append(at("file")).append("' is a file, not a directory");
  EXPECT_EQ(directory_obstacle(at("file/x/y")), blocked);
  EXPECT_EQ(directory_obstacle(at("file")), blocked);
  EXPECT_EQ(error_of<std::runtime_error>([&] { make_directories(at("file/x")); }),
            "cannot create directory '" + at("file/x") + "': " + blocked);
  EXPECT_EQ(error_of<std::runtime_error>(
                [&] { make_directories(at("file/x"), "output directory 'runs/x'"); }),
            "cannot create output directory 'runs/x': " + blocked);
  EXPECT_FALSE(fs::exists(at("file/x")));
}

}  // namespace
}  // namespace curious::common
