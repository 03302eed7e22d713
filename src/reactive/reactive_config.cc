#include "reactive/reactive_config.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

namespace curious::reactive {
namespace {

std::vector<std::string> prefixed(const std::string& prefix, std::vector<std::string> names) {
  for (auto& name : names) name = prefix + name;
  return names;
}

const std::vector<std::string> kArmJoints = {"shoulder_pitch", "shoulder_roll", "shoulder_yaw",
                                             "elbow",          "wrist_prosup",  "wrist_pitch",
                                             "wrist_yaw"};

}  // namespace

std::vector<LinearConstraint> icub_cable_constraints() {
  std::vector<LinearConstraint> rules;
  for (const std::string side : {"r_", "l_"}) {
    const std::string p = side + "shoulder_pitch", r = side + "shoulder_roll",
                      y = side + "shoulder_yaw";
    rules.push_back({side + "cable_1", {{p, 1.71}, {r, -1.71}}, 347.0, "", 0.0});
    rules.push_back({side + "cable_2_lower", {{p, 1.71}, {r, -1.71}, {y, -1.71}}, 366.57, "", 0.0});
    rules.push_back({side + "cable_2_upper", {{p, -1.71}, {r, 1.71}, {y, 1.71}}, 112.42, "", 0.0});
    rules.push_back({side + "cable_3_lower", {{r, 1.0}, {y, 1.0}}, 66.6, "", 0.0});
    rules.push_back({side + "cable_3_upper", {{r, -1.0}, {y, -1.0}}, 213.3, "", 0.0});
    rules.push_back({side + "forearm_prosup_upper",
                     {{side + "wrist_prosup", -1.0}},
                     45.0,
                     side + "elbow",
                     90.0});
    rules.push_back({side + "forearm_prosup_lower",
                     {{side + "wrist_prosup", 1.0}},
                     45.0,
                     side + "elbow",
                     90.0});
  }
  return rules;
}

std::vector<LinearConstraint> icub_strict_constraints() {
  std::vector<LinearConstraint> rules;
  const double m = (23.0 - 28.0) / (80.0 + 37.0);
  const double n = 28.0 + 37.0 * m;
  const double m_elbow = -2.5, n_elbow = 302.5;
  for (const std::string side : {"r_", "l_"}) {
    const std::string r = side + "shoulder_roll", y = side + "shoulder_yaw", e = side + "elbow",
                      s = side + "wrist_prosup";
    rules.push_back({side + "upper_arm_off_torso", {{r, 1.0}, {y, -m}}, -n, "", 0.0});
    rules.push_back({side + "max_abduction", {{r, -1.0}}, 100.0, "", 0.0});
    rules.push_back({side + "forearm_upper", {{e, m_elbow}, {s, -1.0}}, n_elbow, "", 0.0});
    rules.push_back({side + "forearm_lower", {{e, m_elbow}, {s, 1.0}}, n_elbow, "", 0.0});
  }
  return rules;
}

ReactiveConfig icub_reactive_config() {
  ReactiveConfig config;
  config.parts = {
      {"torso", {"torso_pitch", "torso_roll", "torso_yaw"}},
      {"right_arm", prefixed("r_", kArmJoints)},
      {"left_arm", prefixed("l_", kArmJoints)},
  };
  config.constraints = icub_cable_constraints();
  return config;
}

void validate(const ReactiveConfig& c) {
  auto positive = [](double value, const char* name) {
    if (!std::isfinite(value) || value <= 0.0) {
      throw std::invalid_argument(std::string("reactive config: ") + name +
                                  " must be finite and > 0");
    }
  };
  positive(c.control_rate_hz, "control_rate_hz");
  positive(c.mass, "mass");
  positive(c.damping, "damping");
  positive(c.attractor.stiffness, "attractor.stiffness");
  positive(c.attractor.max_force, "attractor.max_force");
  positive(c.max_velocity_deg_s, "max_velocity_deg_s");
  positive(c.joint_limit_band_deg, "joint_limit_band_deg");
  positive(c.joint_limit_max_force, "joint_limit_max_force");
  positive(c.constraint_band_deg, "constraint_band_deg");
  positive(c.constraint_max_force, "constraint_max_force");
  positive(c.envelope_margin_m, "envelope_margin_m");
  // Beyond 10 cm every body would be in every other's field at ordinary poses (and
  // MuJoCo's contact buffer overflows): surely a unit mistake.
  if (c.envelope_margin_m > 0.1) {
    throw std::invalid_argument("reactive config: envelope_margin_m must be at most 0.1 (metres)");
  }
  positive(c.field_max_force, "field_max_force");
  if (!std::isfinite(c.field_damping) || c.field_damping < 0.0) {
    throw std::invalid_argument("reactive config: field_damping must be finite and >= 0");
  }
  positive(c.settle_velocity_deg_s, "settle_velocity_deg_s");
  positive(c.settle_acceleration_deg_s2, "settle_acceleration_deg_s2");
  positive(c.action_timeout_s, "action_timeout_s");
  // Explicit Euler on the damping term diverges once C dt / M reaches 2.
  if (c.damping / (c.mass * c.control_rate_hz) >= 2.0) {
    throw std::invalid_argument(
        "reactive config: damping / (mass * control_rate_hz) must be below 2 for a stable loop");
  }
  if (c.parts.empty()) throw std::invalid_argument("reactive config: no body parts");
  std::set<std::string> part_names, joint_names;
  for (const auto& part : c.parts) {
    if (part.name.empty()) throw std::invalid_argument("reactive config: a part has no name");
    if (!part_names.insert(part.name).second) {
      throw std::invalid_argument("reactive config: part '" + part.name + "' appears twice");
    }
    if (part.joints.empty()) {
      throw std::invalid_argument("reactive config: part '" + part.name + "' has no joints");
    }
    for (const auto& joint : part.joints) {
      if (!joint_names.insert(joint).second) {
        throw std::invalid_argument("reactive config: joint '" + joint +
                                    "' belongs to more than one part");
      }
    }
  }
  for (const auto& rule : c.constraints) {
    if (rule.coefficients.empty()) {
      throw std::invalid_argument("reactive config: constraint '" + rule.name +
                                  "' has no coefficients");
    }
    double norm = 0.0;
    for (const auto& [joint, coefficient] : rule.coefficients) {
      if (!std::isfinite(coefficient)) {
        throw std::invalid_argument("reactive config: constraint '" + rule.name +
                                    "' has a non-finite coefficient");
      }
      norm += coefficient * coefficient;
    }
    if (norm == 0.0 || !std::isfinite(rule.offset)) {
      throw std::invalid_argument("reactive config: constraint '" + rule.name +
                                  "' is degenerate (zero normal or non-finite offset)");
    }
  }
}

ReactiveConfig load_reactive_config(const std::string& path, const ReactiveConfig& base) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read reactive config '" + path + "'");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e999
    throw std::runtime_error("reactive config '" + path + "' is not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw std::runtime_error("reactive config '" + path + "': not an object");
  ReactiveConfig c = base;
  const std::set<std::string> known = {"model_path",
                                       "control_rate_hz",
                                       "mass",
                                       "damping",
                                       "attractor_stiffness",
                                       "attractor_max_force",
                                       "max_velocity_deg_s",
                                       "joint_limit_band_deg",
                                       "joint_limit_max_force",
                                       "constraint_band_deg",
                                       "constraint_max_force",
                                       "envelope_margin_m",
                                       "field_max_force",
                                       "field_damping",
                                       "settle_velocity_deg_s",
                                       "settle_acceleration_deg_s2",
                                       "action_timeout_s",
                                       "strict_constraints"};
  for (const auto& [key, value] : j.items()) {
    if (!known.count(key)) {
      throw std::runtime_error("reactive config '" + path + "': unknown key '" + key + "'");
    }
    try {
      if (key == "model_path")
        c.model_path = value.get<std::string>();
      else if (key == "strict_constraints") {
        if (value.get<bool>()) {
          for (auto& rule : icub_strict_constraints()) c.constraints.push_back(rule);
        }
      } else {
        const double x = value.get<double>();
        if (key == "control_rate_hz")
          c.control_rate_hz = x;
        else if (key == "mass")
          c.mass = x;
        else if (key == "damping")
          c.damping = x;
        else if (key == "attractor_stiffness")
          c.attractor.stiffness = x;
        else if (key == "attractor_max_force")
          c.attractor.max_force = x;
        else if (key == "max_velocity_deg_s")
          c.max_velocity_deg_s = x;
        else if (key == "joint_limit_band_deg")
          c.joint_limit_band_deg = x;
        else if (key == "joint_limit_max_force")
          c.joint_limit_max_force = x;
        else if (key == "constraint_band_deg")
          c.constraint_band_deg = x;
        else if (key == "constraint_max_force")
          c.constraint_max_force = x;
        else if (key == "envelope_margin_m")
          c.envelope_margin_m = x;
        else if (key == "field_max_force")
          c.field_max_force = x;
        else if (key == "field_damping")
          c.field_damping = x;
        else if (key == "settle_velocity_deg_s")
          c.settle_velocity_deg_s = x;
        else if (key == "settle_acceleration_deg_s2")
          c.settle_acceleration_deg_s2 = x;
        else if (key == "action_timeout_s")
          c.action_timeout_s = x;
      }
    } catch (const nlohmann::json::exception&) {
      throw std::runtime_error("reactive config '" + path + "': key '" + key +
                               "' has the wrong type");
    }
  }
  try {
    validate(c);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("'" + path + "': " + e.what());
  }
  return c;
}

}  // namespace curious::reactive
