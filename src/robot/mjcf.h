// Loading MJCF files, shared by every layer that reads one (the simulated hardware, the
// reactive layer's geometric model, rendering, benchmarks), so that a bad file gives the
// same one-line error everywhere and MuJoCo's warnings go to stderr, never to stdout
// where a command's JSON is printed.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

namespace curious::robot {

struct MjModelDeleter {
  void operator()(mjModel* model) const { mj_deleteModel(model); }
};
struct MjDataDeleter {
  void operator()(mjData* data) const { mj_deleteData(data); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;  // what does not change
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;     // what changes each step

// Loads `path`; throws std::runtime_error with one line naming the file and what is wrong
// (a missing file, MuJoCo's parse or compile error with its newlines folded).
MjModelPtr load_mjcf(const std::string& path);

// `text` with line breaks folded into single spaces and trailing space removed.
std::string one_line(std::string text);

}  // namespace curious::robot
