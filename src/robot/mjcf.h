// Loading MJCF files, shared by every layer that reads one (the simulated hardware, the
// reactive layer's geometric model, rendering, benchmarks), so that a bad file gives the
// same one-line error everywhere and MuJoCo's warnings go to stderr, never to stdout
// where a command's JSON is printed.
//
// A robot description may ask for edits to a model it does not own (a sample model of
// another project, read as shipped): fix its root to the world, add obstacles, exclude
// body pairs from contact. MuJoCo 2.2.2 has no model-editing API, so the edits are made
// to the XML in memory (compose_mjcf) and the result is loaded through MuJoCo's virtual
// file system under the original file's path, so its includes and assets still resolve.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace curious::robot {

struct MjModelDeleter {
  void operator()(mjModel* model) const { mj_deleteModel(model); }
};
struct MjDataDeleter {
  void operator()(mjData* data) const { mj_deleteData(data); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;  // what does not change
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;     // what changes each step

// Where a model comes from: the file at `path`, or, when `text` is not empty, that MJCF
// text standing in for the file at `path` (includes and assets resolve from its folder).
struct MjcfSource {
  std::string path;
  std::string text;

  bool operator==(const MjcfSource&) const = default;
};

// Edits made to a model's XML before it is loaded.
struct MjcfEdits {
  // The body whose free joint is removed, welding it to the world (empty: none). The body
  // must be in the top file, not in one it includes.
  std::string fixed_root_body = {};
  // Files whose root is <mujoco>: their children are appended to the model's <mujoco>,
  // as an <include> at the end of the file would (a <worldbody> with a table, say).
  std::vector<std::string> fragment_files = {};
  // MJCF elements appended to the model's <worldbody> ("<body name=...>...</body>").
  std::vector<std::string> worldbody_fragments = {};
  // Body pairs never in contact, neither in physics nor in the reactive layer's fields
  // (MJCF <contact><exclude>): for bodies always within a collision envelope of each
  // other, such as a shoulder and the chest it is mounted on.
  std::vector<std::pair<std::string, std::string>> excluded_body_pairs = {};

  bool empty() const {
    return fixed_root_body.empty() && fragment_files.empty() && worldbody_fragments.empty() &&
           excluded_body_pairs.empty();
  }
};

// The model at `path` with `edits` applied. Without edits, the file itself (text empty),
// so an unedited model loads exactly as before. Throws std::runtime_error with one line
// naming the file and what is wrong.
MjcfSource compose_mjcf(const std::string& path, const MjcfEdits& edits);

// Loads a model; throws std::runtime_error with one line naming the file and what is wrong
// (a missing file, MuJoCo's parse or compile error with its newlines folded).
MjModelPtr load_mjcf(const MjcfSource& source);
inline MjModelPtr load_mjcf(const std::string& path) { return load_mjcf(MjcfSource{path, ""}); }

}  // namespace curious::robot
