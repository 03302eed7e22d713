// The project's figure scripts (scripts/*.py, matplotlib), run as child processes with
// Debian's interpreter: the `python3` on PATH may be another one, without matplotlib.
#pragma once

#include <string>
#include <vector>

namespace curious::experiments {

inline constexpr const char* kFigurePython = "/usr/bin/python3";

// Runs scripts/<script> with `args` and waits; returns its exit code (1 if it did not
// exit normally). Its stdout goes to the file `stdout_path` when one is given (a study's
// stats), else to this process's. Throws std::runtime_error when the interpreter cannot be
// started.
int run_figure_script(const std::string& script, const std::vector<std::string>& args,
                      const std::string& python = kFigurePython,
                      const std::string& stdout_path = "");

}  // namespace curious::experiments
