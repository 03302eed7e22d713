#include "spec/robot_description.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>

#include "spec/spec_keys.h"

namespace curious::spec {
namespace {

namespace fs = std::filesystem;

constexpr double kHuge = 1e12;  // bounds for numbers whose only constraint is a sign

robot::ServoGains read_gains(const SpecNode& node, const robot::ServoGains& base,
                             std::initializer_list<const char*> keys) {
  node.expect_keys(keys);
  robot::ServoGains gains = base;
  if (node.has("kp")) gains.kp_nm_per_rad = node["kp"].number(0.0, kHuge);
  if (node.has("kd")) gains.kd_nm_s_per_rad = node["kd"].number(0.0, kHuge);
  if (node.has("ki")) gains.ki_nm_per_rad_s = node["ki"].number(0.0, kHuge);
  return gains;
}

void read_hardware(const SpecNode& node, robot::SimRobotConfig& hardware) {
  node.expect_keys({"encoder_noise_deg", "max_velocity_deg_s", "max_following_error_deg",
                    "default_gains", "gains", "cable"});
  if (node.has("encoder_noise_deg")) {
    hardware.encoder_noise_deg = node["encoder_noise_deg"].number(0.0, 10.0);
  }
  if (node.has("max_velocity_deg_s")) {
    hardware.max_velocity_deg_s = node["max_velocity_deg_s"].number(1e-3, 1e4);
  }
  if (node.has("max_following_error_deg")) {
    hardware.max_following_error_deg = node["max_following_error_deg"].number(1e-3, 180.0);
  }
  hardware.default_gains =
      read_gains(node["default_gains"], hardware.default_gains, {"kp", "kd", "ki"});
  for (const SpecNode& group : node["gains"].items()) {
    group.expect_keys({"joints", "kp", "kd", "ki"});
    if (!group.has("joints")) group.fail("expected joints: [names] with kp, kd, ki");
    const robot::ServoGains gains =
        read_gains(group, hardware.default_gains, {"joints", "kp", "kd", "ki"});
    for (const std::string& joint : group["joints"].texts()) {
      hardware.joint_gains.emplace_back(joint, gains);
    }
  }
  const SpecNode cable = node["cable"];
  cable.expect_keys({"joints", "stiffness_nm_per_rad", "backlash_deg"});
  hardware.cable_joints = cable["joints"].texts();
  if (cable.has("stiffness_nm_per_rad")) {
    hardware.cable_stiffness_nm_per_rad = cable["stiffness_nm_per_rad"].number(1e-6, kHuge);
  }
  if (cable.has("backlash_deg")) hardware.cable_backlash_deg = cable["backlash_deg"].number(0, 10);
}

}  // namespace

std::string default_robots_dir() {
  if (const char* env = std::getenv("CURIOUS_ROBOTS"); env && *env) return env;
  return std::string(CURIOUS_SOURCE_DIR) + "/robots";
}

std::string robot_description_path(const std::string& reference, const std::string& robots_dir,
                                   const std::string& relative_to) {
  fs::path path = reference.find('/') == std::string::npos ? fs::path(robots_dir) / reference
                  : fs::path(reference).is_absolute()      ? fs::path(reference)
                                                           : fs::path(relative_to) / reference;
  if (is_folder(path.string())) path /= "robot.yaml";
  return fs::absolute(path).lexically_normal().string();
}

// Each joint in at most one part: a joint two attractors pull has no one place to rest.
void check_disjoint(const std::vector<std::pair<std::string, SpecNode>>& groups) {
  std::map<std::string, std::string> owner;
  for (const auto& [name, joints] : groups) {
    const auto items = joints.items();
    for (size_t i = 0; i < items.size(); ++i) {
      const std::string joint = items[i].text();
      const auto [it, fresh] = owner.emplace(joint, name);
      if (!fresh) items[i].fail("joint '" + joint + "' is in '" + it->second + "' already");
    }
  }
}

void read_reactive_parameters(const SpecNode& node, reactive::ReactiveConfig& config,
                              const std::vector<std::string>& extra_keys) {
  std::vector<std::string> known = extra_keys;
  for (const auto& parameter : reactive::reactive_parameters()) known.push_back(parameter.key);
  node.expect_keys(known);
  for (const auto& parameter : reactive::reactive_parameters()) {
    // Ranges are the reactive layer's to check (reactive::validate, with its reasons);
    // here only that each is a finite number.
    if (node.has(parameter.key))
      parameter.value(config) = node[parameter.key].number(-kHuge, kHuge);
  }
}

YAML::Node reactive_parameters_to_yaml(const reactive::ReactiveConfig& config) {
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& parameter : reactive::reactive_parameters()) {
    out[parameter.key] = number_node(reactive::parameter_value(config, parameter));
  }
  return out;
}

experiments::RobotDescription load_robot_description(const std::string& given) {
  const std::string path = is_folder(given) ? (fs::path(given) / "robot.yaml").string() : given;
  const SpecNode root = SpecNode::load_file(path, "robot description");
  root.expect_keys({"name", "mjcf", "fixed_root", "exclude_contacts", "joint_groups", "bodies",
                    "hardware", "reactive", "constraints", "strict_constraints", "demo", "camera"});
  experiments::RobotDescription robot;
  robot.folder = fs::absolute(fs::path(path)).parent_path().lexically_normal().string();
  robot.description_file = fs::absolute(fs::path(path)).lexically_normal().string();
  if (!root.has("name")) root.fail("expected name: the robot's name");
  robot.name = root["name"].text();
  if (!root.has("mjcf")) root.fail("expected mjcf: the robot's MJCF file");
  const fs::path mjcf = root["mjcf"].text();
  robot.mjcf_path =
      (mjcf.is_absolute() ? mjcf : fs::path(robot.folder) / mjcf).lexically_normal().string();
  if (!is_file(robot.mjcf_path)) {
    root["mjcf"].fail("the model file '" + robot.mjcf_path + "' does not exist");
  }
  if (root.has("fixed_root")) robot.edits.fixed_root_body = root["fixed_root"].text();
  for (const SpecNode& pair : root["exclude_contacts"].items()) {
    const auto bodies = pair.texts();
    if (bodies.size() != 2) pair.fail("expected a pair of body names");
    robot.edits.excluded_body_pairs.emplace_back(bodies[0], bodies[1]);
  }
  check_disjoint(root["joint_groups"].entries());
  for (const auto& [name, joints] : root["joint_groups"].entries()) {
    robot.joint_groups.push_back({name, joints.texts()});
    if (robot.joint_groups.back().joints.empty()) joints.fail("a joint group needs joints");
  }
  if (robot.joint_groups.empty()) root["joint_groups"].fail("expected {group: [joints], ...}");
  for (const auto& [alias, body] : root["bodies"].entries()) {
    robot.bodies.emplace_back(alias, body.text());
  }
  read_hardware(root["hardware"], robot.hardware);
  read_reactive_parameters(root["reactive"], robot.reactive);
  robot.constraints = read_constraints(root["constraints"]);
  robot.strict_constraints = read_constraints(root["strict_constraints"]);
  for (const SpecNode& item : root["demo"].items()) {
    item.expect_keys({"part", "what", "attractor_deg"});
    experiments::DemoMove move{item["part"].text(), item["what"].text(),
                               item["attractor_deg"].numbers(-360.0, 360.0)};
    const auto group = std::find_if(robot.joint_groups.begin(), robot.joint_groups.end(),
                                    [&](const auto& g) { return g.name == move.part; });
    if (group == robot.joint_groups.end()) item["part"].fail("no joint group '" + move.part + "'");
    if (group->joints.size() != move.attractor_deg.size()) {
      item["attractor_deg"].fail("expected " + std::to_string(group->joints.size()) +
                                 " angles, one per joint of '" + move.part + "'");
    }
    robot.demo_moves.push_back(move);
  }
  const SpecNode camera = root["camera"];
  camera.expect_keys(
      {"lookat_m", "distance_m", "azimuth_deg", "elevation_deg", "front_azimuth_deg"});
  if (camera.present()) {
    experiments::CameraView view;
    const auto lookat = camera["lookat_m"].numbers(-1e3, 1e3);
    if (lookat.size() != 3) camera["lookat_m"].fail("expected [x, y, z] in metres");
    std::copy(lookat.begin(), lookat.end(), view.lookat_m.begin());
    view.distance_m = camera["distance_m"].number(1e-3, 1e3);
    view.azimuth_deg = camera["azimuth_deg"].number(-360.0, 360.0);
    view.elevation_deg = camera["elevation_deg"].number(-90.0, 90.0);
    view.front_azimuth_deg = camera.has("front_azimuth_deg")
                                 ? camera["front_azimuth_deg"].number(-360.0, 360.0)
                                 : view.azimuth_deg;
    robot.camera = view;
  }
  return robot;
}

}  // namespace curious::spec
