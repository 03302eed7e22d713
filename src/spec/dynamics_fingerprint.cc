#include "spec/dynamics_fingerprint.h"

#include <mujoco/mujoco.h>

#include <algorithm>

#include "common/sha256.h"
#include "reactive/controller.h"
#include "robot/sim_robot.h"

namespace curious::spec {
namespace {

constexpr const char* kReactiveKey = "dynamics.reactive_version";
constexpr const char* kMujocoKey = "dynamics.mujoco_version";
constexpr const char* kHardwareKey = "dynamics.hardware_version";
constexpr const char* kDescriptionKey = "dynamics.robot_description_sha256";
constexpr const char* kModelKey = "dynamics.model_sha256";
constexpr const char* kSceneKey = "dynamics.scene";

// The compiled model rather than the MJCF's text: the files it includes and its meshes
// count too, and so do the edits made to it in memory, which no file on disk holds.
std::string model_digest(const mjModel* model) {
  std::string bytes(static_cast<std::size_t>(mj_sizeModel(model)), '\0');
  mj_saveModel(model, nullptr, bytes.data(), static_cast<int>(bytes.size()));
  return common::sha256_hex(bytes);
}

}  // namespace

DynamicsFingerprint dynamics_fingerprint(const experiments::Rig& rig) {
  return {.reactive_version = std::to_string(reactive::kReactiveLayerVersion),
          .mujoco_version = std::to_string(mj_version()),
          .hardware_version = std::to_string(robot::kSimulatedHardwareVersion),
          // A description made in code, from no file, has nothing to digest.
          .robot_description = rig.world.robot.description_file.empty()
                                   ? std::string()
                                   : common::sha256_file_hex(rig.world.robot.description_file),
          .model = model_digest(rig.robot->model()),
          .scene = rig.world.scene.name};
}

std::vector<std::pair<std::string, std::string>> fingerprint_meta(const DynamicsFingerprint& f) {
  return {{kReactiveKey, f.reactive_version},
          {kMujocoKey, f.mujoco_version},
          {kHardwareKey, f.hardware_version},
          {kDescriptionKey, f.robot_description},
          {kModelKey, f.model},
          {kSceneKey, f.scene}};
}

std::optional<DynamicsFingerprint> recorded_fingerprint(
    const std::vector<std::pair<std::string, std::string>>& meta) {
  auto value = [&](const char* key) -> std::optional<std::string> {
    const auto found =
        std::find_if(meta.begin(), meta.end(), [&](const auto& pair) { return pair.first == key; });
    if (found == meta.end()) return std::nullopt;
    return found->second;
  };
  if (!value(kReactiveKey)) return std::nullopt;
  // A part missing from a recorded fingerprint reads as empty: it differs from any real one.
  return DynamicsFingerprint{.reactive_version = *value(kReactiveKey),
                             .mujoco_version = value(kMujocoKey).value_or(""),
                             .hardware_version = value(kHardwareKey).value_or(""),
                             .robot_description = value(kDescriptionKey).value_or(""),
                             .model = value(kModelKey).value_or(""),
                             .scene = value(kSceneKey).value_or("")};
}

std::string first_dynamics_change(const DynamicsFingerprint& recorded,
                                  const DynamicsFingerprint& current,
                                  const std::string& description_path) {
  const std::string since = " changed since the run began";
  if (recorded.reactive_version != current.reactive_version) {
    return "the reactive layer's version" + since + " (" + recorded.reactive_version + ", now " +
           current.reactive_version + ")";
  }
  if (!recorded.hardware_version.empty() && recorded.hardware_version != current.hardware_version) {
    return "the simulated hardware's version" + since + " (" + recorded.hardware_version +
           ", now " + current.hardware_version + ")";
  }
  if (recorded.mujoco_version != current.mujoco_version) {
    return "MuJoCo's version" + since + " (" + recorded.mujoco_version + ", now " +
           current.mujoco_version + ")";
  }
  if (recorded.robot_description != current.robot_description) {
    return "the robot description" + since + " (" + description_path + ")";
  }
  if (recorded.scene != current.scene) {
    return "the scene" + since + " ('" + recorded.scene + "', now '" + current.scene + "')";
  }
  if (recorded.model != current.model) {
    return "the robot's model as MuJoCo loads it (its MJCF, the files it includes or the "
           "scene's additions)" +
           since;
  }
  return "";
}

}  // namespace curious::spec
