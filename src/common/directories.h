// Output directories made as `mkdir -p` makes them: a command given a path whose parents
// are missing creates them, and refuses only a path that cannot be a directory.
#pragma once

#include <string>

namespace curious::common {

// Why `dir` cannot be made a directory with its missing parents, or "" when it is one or
// can be made: the nearest part of its path that exists is a file, not a directory
// ("'runs/x' is a file, not a directory"). Writes nothing, so options can be checked before
// any work.
std::string directory_obstacle(const std::string& dir);

// Makes `dir` and every missing parent; nothing when it is a directory already.
// Throws std::runtime_error with one line naming it (`what`, by default "directory 'DIR'")
// and the cause (a file in the way, a permission):
//   cannot create output directory 'runs/x/y': 'runs/x' is a file, not a directory
void make_directories(const std::string& dir, const std::string& what = "");

}  // namespace curious::common
