#include "spec/experiment_spec.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "common/json_file.h"
#include "robot/mjcf.h"
#include "run_store/run_database.h"
#include "spec/robot_description.h"
#include "spec/spec_keys.h"

namespace curious::spec {
namespace {

namespace fs = std::filesystem;

// --- checks against the model ----------------------------------------------------------

class ModelNames {
 public:
  explicit ModelNames(const robot::MjModelPtr& model) : model_(model.get()) {}
  bool hinge(const std::string& name) const {
    const int id = mj_name2id(model_, mjOBJ_JOINT, name.c_str());
    return id >= 0 && model_->jnt_type[id] == mjJNT_HINGE;
  }
  bool body(const std::string& name) const {
    return mj_name2id(model_, mjOBJ_BODY, name.c_str()) >= 0;
  }
  bool parent_and_child(const std::string& a, const std::string& b) const {
    const int ia = mj_name2id(model_, mjOBJ_BODY, a.c_str());
    const int ib = mj_name2id(model_, mjOBJ_BODY, b.c_str());
    return ia >= 0 && ib >= 0 &&
           (model_->body_parentid[ia] == ib || model_->body_parentid[ib] == ia);
  }
  std::string first_non_hinge() const {
    for (int j = 0; j < model_->njnt; ++j) {
      if (model_->jnt_type[j] != mjJNT_HINGE) {
        const char* name = mj_id2name(model_, mjOBJ_JOINT, j);
        return name ? name : "joint " + std::to_string(j);
      }
    }
    return "";
  }

 private:
  const mjModel* model_;
};

std::string known_list(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

std::string resolve_body(const experiments::RobotDescription& robot, const std::string& name) {
  for (const auto& [alias, body] : robot.bodies) {
    if (alias == name) return body;
  }
  return name;
}

void check_world(const SpecNode& root, const ExperimentSpec& spec, const ModelNames& names) {
  const auto& world = spec.world;
  auto joint = [&](const SpecNode& at, const std::string& name) {
    if (!names.hinge(name))
      at.fail("the robot '" + world.robot.name + "' has no joint '" + name + "'");
  };
  const SpecNode initial = root["initial_positions_deg"];
  for (const auto& [name, value] : initial.entries()) joint(value, name);
  const SpecNode parts = root["parts"];
  for (const auto& part : world.reactive.parts) {
    for (size_t i = 0; i < part.joints.size(); ++i) {
      joint(spec.parts_given ? parts[part.name].items()[i] : root["robot"], part.joints[i]);
    }
  }
  const auto added = root["reactive"]["constraints"].items();
  for (size_t r = 0; r < spec.added_constraints.size(); ++r) {
    const auto& rule = spec.added_constraints[r];
    for (const auto& [name, coefficient] : rule.coefficients) joint(added[r]["terms"], name);
    if (!rule.active_above_joint.empty()) joint(added[r]["active_above"], rule.active_above_joint);
  }
  // The robot's own names: a description that disagrees with its model is a mistake of
  // the description, but it is met here, with the model loaded.
  auto robot_joint = [&](const std::string& name, const std::string& where) {
    if (!names.hinge(name)) {
      root["robot"].fail("the description's " + where + " names joint '" + name +
                         "', which its model does not have");
    }
  };
  for (const auto& rule : world.reactive.constraints) {
    for (const auto& [name, coefficient] : rule.coefficients)
      robot_joint(name, "rule '" + rule.name + "'");
    if (!rule.active_above_joint.empty())
      robot_joint(rule.active_above_joint, "rule '" + rule.name + "'");
  }
  for (const auto& [name, gains] : world.robot.hardware.joint_gains) robot_joint(name, "gains");
  for (const auto& name : world.robot.hardware.cable_joints) robot_joint(name, "cable joints");
  for (const auto& [alias, body] : world.robot.bodies) {
    if (!names.body(body))
      root["robot"].fail("the description's body '" + alias + "' is '" + body +
                         "', which its model does not have");
  }
  if (const std::string free = names.first_non_hinge(); !free.empty()) {
    root["robot"].fail("the robot's model has joint '" + free +
                       "', which is not a hinge (a free root joint is removed with fixed_root "
                       "in the robot description)");
  }
}

void check_agents(const SpecNode& root, const ExperimentSpec& spec) {
  std::map<std::string, std::vector<std::string>> part_joints;
  std::vector<std::string> part_names;
  for (const auto& part : spec.world.reactive.parts) {
    part_joints[part.name] = part.joints;
    part_names.push_back(part.name);
  }
  std::set<std::string> parts_used;
  for (const auto& agent : spec.agents) {
    const SpecNode node = root["agents"][agent.name];
    const auto it = part_joints.find(agent.part);
    if (it == part_joints.end()) {
      node[node.has("part") ? "part" : "joints"].fail("no body part '" + agent.part +
                                                      "' (parts: " + known_list(part_names) + ")");
    }
    if (!parts_used.insert(agent.part).second) {
      node.fail("part '" + agent.part + "' already has an agent (one agent per part)");
    }
    const auto joints = node["joints"].items();
    std::set<std::string> seen;
    for (size_t i = 0; i < agent.learned_joints.size(); ++i) {
      const std::string& name = agent.learned_joints[i];
      if (std::find(it->second.begin(), it->second.end(), name) == it->second.end()) {
        joints[i].fail("'" + name + "' is not a joint of part '" + agent.part +
                       "' (its joints: " + known_list(it->second) + ")");
      }
      if (!seen.insert(name).second) joints[i].fail("'" + name + "' is given twice");
    }
  }
}

void check_events(const SpecNode& root, const ExperimentSpec& spec, const ModelNames& names) {
  if (spec.hierarchy && !spec.hierarchy->hand.empty() && !names.body(spec.hierarchy->hand)) {
    root["hierarchy"]["hand"].fail("the model has no body '" + spec.hierarchy->hand + "'");
  }
  const auto items = root["events"].items();
  std::set<std::pair<std::string, std::string>> seen;
  for (size_t i = 0; i < spec.events.size(); ++i) {
    const auto& event = spec.events[i];
    // Its count is a key of the agent's section of summary.json: one per agent and name.
    if (!seen.insert({event.agent, event.name}).second) {
      items[i]["name"].fail("agent '" + event.agent + "' already counts an event '" + event.name +
                            "'");
    }
    bool known = false;
    for (const auto& agent : spec.agents) known = known || agent.name == event.agent;
    if (!known) items[i]["agent"].fail("no agent '" + event.agent + "'");
    const auto bodies = items[i]["bodies"].items();
    for (size_t b = 0; b < 2; ++b) {
      const std::string& body = b == 0 ? event.body1 : event.body2;
      if (!names.body(body))
        items[i]["bodies"].items()[b].fail("the model has no body '" + body + "'");
    }
    // Pairs the collision filter never reports would count 0 whatever happens.
    const auto& excluded = spec.world.robot.edits.excluded_body_pairs;
    const bool is_excluded = std::any_of(excluded.begin(), excluded.end(), [&](const auto& p) {
      return (p.first == event.body1 && p.second == event.body2) ||
             (p.first == event.body2 && p.second == event.body1);
    });
    if (event.body1 == event.body2 || is_excluded ||
        names.parent_and_child(event.body1, event.body2)) {
      items[i]["bodies"].fail("'" + event.body1 + "' and '" + event.body2 +
                              "' are never in contact for the collision filter (one body, an "
                              "excluded pair, or a parent and its child): the event could not "
                              "happen");
    }
    if (event.distance_m > spec.world.reactive.envelope_margin_m) {
      items[i]["distance_m"].fail(
          "must not exceed the collision envelope (reactive."
          "envelope_margin_m, " +
          std::to_string(spec.world.reactive.envelope_margin_m) + " m)");
    }
  }
}

// --- reading ---------------------------------------------------------------------------

ExperimentSpec read_spec(const SpecNode& root, const std::string& path,
                         const std::string& robots_dir) {
  ExperimentSpec spec;
  spec.source = fs::absolute(path).lexically_normal().string();
  read_spec_keys(root, spec, {fs::absolute(fs::path(path)).parent_path().string(), robots_dir});
  const experiments::WorldSpec& world = spec.world;
  for (auto& event : spec.events) {
    event.body1 = resolve_body(world.robot, event.body1);
    event.body2 = resolve_body(world.robot, event.body2);
  }
  if (spec.hierarchy && !spec.hierarchy->hand.empty()) {
    spec.hierarchy->hand = resolve_body(world.robot, spec.hierarchy->hand);
  }

  // Names against the model itself: the robot's with the scene's additions.
  robot::MjModelPtr model;
  try {
    model = robot::load_mjcf(experiments::world_model(world));
  } catch (const std::runtime_error& e) {
    root[root.has("scene") ? "scene" : "robot"].fail(common::one_line(e.what()));
  }
  const ModelNames names(model);
  for (size_t i = 0; i < world.scene.moving_bodies.size(); ++i) {
    const std::string& body = world.scene.moving_bodies[i].body;
    const int id = mj_name2id(model.get(), mjOBJ_BODY, body.c_str());
    const SpecNode where = root["scene"]["moving"].items()[i]["body"];
    if (id < 0) where.fail("the world's model has no body '" + body + "'");
    if (model->body_mocapid[id] < 0) {
      where.fail("body '" + body + "' must be a mocap body (<body mocap=\"true\">) to move");
    }
  }
  check_world(root, spec, names);
  check_agents(root, spec);
  check_events(root, spec, names);
  return spec;
}

// Lists of scalars on one line ([a, b, c]), as people write them; maps stay in blocks.
void flow_style_lists(YAML::Node node) {
  if (node.IsSequence()) {
    bool scalars = true;  // an empty list too: []
    for (const auto& item : node) scalars = scalars && item.IsScalar();
    if (scalars) {
      node.SetStyle(YAML::EmitterStyle::Flow);
      return;
    }
  }
  if (node.IsSequence() || node.IsMap()) {
    for (auto item : node) flow_style_lists(node.IsMap() ? item.second : item);
  }
}

}  // namespace

namespace {

ExperimentSpec read_root(SpecNode root, const std::string& path, const SpecOverrides& overrides) {
  if (!root.yaml().IsMap()) root.fail("expected a map of keys (name, robot, agents, ...)");
  for (const auto& [key, value] : overrides.set) {
    try {
      set_value(root.yaml(), key, value);
    } catch (const SpecError& e) {
      throw SpecError("spec '" + path + "': " + e.what());
    }
  }
  const std::string robots_dir =
      overrides.robots_dir.empty() ? default_robots_dir() : overrides.robots_dir;
  return read_spec(root, path, robots_dir);
}

}  // namespace

ExperimentSpec load_experiment_spec(const std::string& path, const SpecOverrides& overrides) {
  return read_root(SpecNode::load_file(path, "spec"), path, overrides);
}

ExperimentSpec load_experiment_spec_text(const std::string& text, const std::string& path,
                                         const SpecOverrides& overrides) {
  return read_root(SpecNode::parse(text, path, "spec"), path, overrides);
}

std::string spec_to_yaml(const ExperimentSpec& spec) {
  YAML::Node root = write_spec_keys(spec);
  flow_style_lists(root);
  YAML::Emitter out;
  out << YAML::Comment("The spec of this run, every default filled in (docs/spec-format.md).")
      << YAML::Newline << root;
  return std::string(out.c_str()) + "\n";
}

std::string default_experiments_dir() {
  if (const char* env = std::getenv("CURIOUS_EXPERIMENTS"); env && *env) return env;
  return std::string(CURIOUS_SOURCE_DIR) + "/experiments";
}

std::vector<ShippedSpec> shipped_specs() {
  // The files are named after their robot, which this code does not know: a spec is found
  // by the name it gives itself.
  std::vector<ShippedSpec> specs;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(default_experiments_dir(), error)) {
    if (entry.path().extension() != ".yaml") continue;
    try {
      const YAML::Node root = YAML::LoadFile(entry.path().string());
      if (!root.IsMap() || !root["name"] || !root["name"].IsScalar()) continue;
      specs.push_back({root["name"].Scalar(), entry.path().string()});
    } catch (const YAML::Exception&) {
      // Not a spec to look in; a spec named by its file gets its own error.
    }
  }
  std::sort(specs.begin(), specs.end(), [](const ShippedSpec& a, const ShippedSpec& b) {
    return std::tie(a.name, a.path) < std::tie(b.name, b.path);
  });
  return specs;
}

std::string shipped_spec_by_name(const std::string& name) {
  const std::vector<ShippedSpec> specs = shipped_specs();
  std::string known;
  for (const ShippedSpec& shipped : specs) {
    if (shipped.name == name) return shipped.path;
    known += (known.empty() ? "" : ", ") + shipped.name;
  }
  throw std::invalid_argument("unknown experiment '" + name + "' (shipped in '" +
                              default_experiments_dir() + "': " + (known.empty() ? "none" : known) +
                              ")");
}

std::string shipped_spec_path(const std::string& name_or_scene) {
  return shipped_spec_by_name(name_or_scene == "alone" ? "single-arm" : name_or_scene);
}

ExperimentSpec load_run_spec(const std::string& run_dir, const std::string& robots_dir) {
  if (!fs::is_directory(run_dir)) {
    throw std::runtime_error("run directory '" + run_dir + "' does not exist");
  }
  // The run database is the run's record; spec.yaml is a copy of its spec.
  if (experiments::RunDatabase::exists(run_dir)) {
    const auto database = experiments::RunDatabase::open_for_reading(run_dir);
    return load_experiment_spec_text(database.meta("spec"), database.path(), {{}, robots_dir});
  }
  const fs::path stored = fs::path(run_dir) / "spec.yaml";
  if (fs::exists(stored)) return load_experiment_spec(stored.string(), {{}, robots_dir});
  // Runs made before specs: their summary (or, failing that, a model's metadata) names the
  // experiment, the rest is its shipped spec.
  fs::path summary_path = fs::path(run_dir) / "summary.json";
  nlohmann::json summary;
  if (fs::exists(summary_path)) {
    summary = common::read_json_file(summary_path.string(), "run summary");
  } else {
    std::vector<fs::path> models;
    for (const auto& entry : fs::directory_iterator(run_dir)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("model", 0) == 0 && entry.path().extension() == ".json") {
        models.push_back(entry.path());
      }
    }
    if (models.empty()) {
      throw std::runtime_error("'" + run_dir + "' holds no spec.yaml, summary.json or model");
    }
    std::sort(models.begin(), models.end());
    summary_path = models.front();
    const nlohmann::json model = common::read_json_file(summary_path.string(), "model file");
    if (model.is_object() && model.contains("metadata")) summary = model["metadata"];
  }
  const std::string experiment =
      summary.is_object() && summary.contains("experiment") && summary["experiment"].is_string()
          ? summary["experiment"].get<std::string>()
          : "";
  std::string path;
  try {
    path = shipped_spec_path(experiment);
  } catch (const std::invalid_argument&) {
    throw std::runtime_error("'" + summary_path.string() + "': no spec.yaml, and experiment '" +
                             experiment + "' is not a shipped one");
  }
  SpecOverrides overrides{{}, robots_dir};
  if (summary.contains("seed") && summary["seed"].is_number_unsigned()) {
    overrides.set.emplace_back("seed", std::to_string(summary["seed"].get<std::uint64_t>()));
  }
  if (summary.contains("explorer") && summary["explorer"].is_string()) {
    overrides.set.emplace_back("explorer.kind", summary["explorer"].get<std::string>());
  }
  if (summary.contains("imperfection") && summary["imperfection"].is_number()) {
    overrides.set.emplace_back("imperfection", number_text(summary["imperfection"].get<double>()));
  }
  if (summary.contains("schedule") && summary["schedule"].is_string()) {
    overrides.set.emplace_back("schedule", summary["schedule"].get<std::string>());
  }
  if (summary.contains("until_covered") && summary["until_covered"].is_boolean()) {
    overrides.set.emplace_back("until_covered",
                               summary["until_covered"].get<bool>() ? "true" : "false");
  }
  ExperimentSpec spec = load_experiment_spec(path, overrides);
  // The run's tie rule: before specs, one for all of a run's agents.
  const std::string ties = summary.contains("tie_rule") && summary["tie_rule"].is_string()
                               ? summary["tie_rule"].get<std::string>()
                               : "";
  if (!ties.empty()) {
    try {
      for (auto& agent : spec.agents) agent.ties = agent::parse_tie_rule(ties);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(summary_path.string() + ": " + e.what());
    }
  }
  return spec;
}

}  // namespace curious::spec
