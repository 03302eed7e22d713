#include "common/directories.h"

#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace curious::common {
namespace fs = std::filesystem;

std::string directory_obstacle(const std::string& dir) {
  std::error_code error;
  // The path and then each parent, until one exists: that one decides.
  for (fs::path path = fs::path(dir).lexically_normal(); !path.empty(); path = path.parent_path()) {
    if (fs::exists(path, error)) {
      if (fs::is_directory(path, error)) return "";
      // Appended, not "'" + path: GCC 12 warns falsely (-Wrestrict) on that concatenation.
      std::string text = "'";
      text += path.string();
      text += "' is a file, not a directory";
      return text;
    }
    if (path == path.parent_path()) break;  // the root
  }
  return "";  // a relative path none of whose parts exists: made in the working directory
}

void make_directories(const std::string& dir, const std::string& what) {
  if (dir.empty()) throw std::runtime_error("no output directory given");
  const std::string named = what.empty() ? "directory '" + dir + "'" : what;
  if (const std::string obstacle = directory_obstacle(dir); !obstacle.empty()) {
    throw std::runtime_error("cannot create " + named + ": " + obstacle);
  }
  std::error_code error;
  fs::create_directories(dir, error);
  if (error || !fs::is_directory(dir)) {
    throw std::runtime_error("cannot create " + named + ": " +
                             (error ? error.message() : "not a directory"));
  }
}

}  // namespace curious::common
