// A run's dynamics fingerprint: what decides how its robot moves for the same actions,
// recorded in the run database's meta when the run begins (and again at each resume), so
// that a resume under other dynamics is refused rather than mixing two in one run that
// looks whole (docs/run-format.md, "The dynamics fingerprint").
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "exploration/world.h"

namespace curious::spec {

struct DynamicsFingerprint {
  std::string reactive_version{};  // reactive::kReactiveLayerVersion
  std::string mujoco_version{};    // mj_version() of the library the run is linked with
  // robot::kSimulatedHardwareVersion; "" in a fingerprint recorded before it was kept,
  // which then is not compared.
  std::string hardware_version{};
  std::string robot_description{};  // SHA-256 of the robot description file's bytes
  // SHA-256 of MuJoCo's compiled model as loaded (mj_saveModel's bytes): the robot's MJCF
  // with every file it includes, its meshes, the description's edits and the scene's
  // additions, as MuJoCo simulates them.
  std::string model{};
  std::string scene{};  // the scene's name

  bool operator==(const DynamicsFingerprint&) const = default;
};

// The fingerprint of a rig made from `world` (the robot description's file is read again).
// Throws std::runtime_error naming the description if it cannot be read.
DynamicsFingerprint dynamics_fingerprint(const experiments::Rig& rig);

// The fingerprint as meta pairs (keys "dynamics.*"), for the run database.
std::vector<std::pair<std::string, std::string>> fingerprint_meta(const DynamicsFingerprint& f);

// The fingerprint a run recorded; none for a run made before fingerprints (no
// "dynamics.reactive_version").
std::optional<DynamicsFingerprint> recorded_fingerprint(
    const std::vector<std::pair<std::string, std::string>>& meta);

// What changed from `recorded` to `current`, said for a person and in the order a reader
// would look: "the reactive layer's version changed since the run began (1, now 2)", "the
// robot description changed since the run began (PATH)", ...; empty when nothing did.
// `description_path` names the description in its message.
std::string first_dynamics_change(const DynamicsFingerprint& recorded,
                                  const DynamicsFingerprint& current,
                                  const std::string& description_path);

}  // namespace curious::spec
