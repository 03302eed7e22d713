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

#include "common/json_file.h"
#include "run_store/run_database.h"
#include "robot/mjcf.h"
#include "spec/robot_description.h"

namespace curious::spec {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kTopKeys = {
    "name",          "robot",           "scene",         "initial_positions_deg",
    "parts",         "agents",          "explorer",      "transitions",
    "seed",          "schedule",        "until_covered", "imperfection",
    "trajectory_hz", "pose_interval_s", "reactive",      "events",
    "disturbance",   "robot_seconds"};

std::string absolute_from(const std::string& path, const fs::path& folder) {
  const fs::path p(path);
  return (p.is_absolute() ? p : folder / p).lexically_normal().string();
}

// --- the world -------------------------------------------------------------------------

// A body of the scene's additions that moves between places (robot/moving_body.h).
robot::MovingBodySpec read_moving_body(const SpecNode& node) {
  node.expect_keys({"body", "places_m", "mean_dwell_s", "speed_m_s"});
  robot::MovingBodySpec moving;
  moving.body = node["body"].text();
  for (const SpecNode& place : node["places_m"].items()) {
    const std::vector<double> xyz = place.numbers(-100.0, 100.0);
    if (xyz.size() != 3) place.fail("a place is [x, y, z] in metres");
    moving.places_m.push_back({xyz[0], xyz[1], xyz[2]});
  }
  // A day's wait at most, and no faster than a thrown ball: beyond either it is a typo.
  if (node.has("mean_dwell_s")) moving.mean_dwell_s = node["mean_dwell_s"].number(0.01, 86400.0);
  if (node.has("speed_m_s")) moving.speed_m_s = node["speed_m_s"].number(0.001, 10.0);
  try {
    robot::check_moving_body(moving);
  } catch (const std::invalid_argument& e) {
    node.fail(e.what());
  }
  return moving;
}

void read_scene(const SpecNode& node, const fs::path& folder, experiments::SceneSpec& scene) {
  node.expect_keys({"name", "add", "moving"});
  for (const SpecNode& item : node["moving"].items()) {
    scene.moving_bodies.push_back(read_moving_body(item));
    for (size_t i = 0; i + 1 < scene.moving_bodies.size(); ++i) {
      if (scene.moving_bodies[i].body == scene.moving_bodies.back().body) {
        item["body"].fail("body '" + scene.moving_bodies.back().body + "' moves twice");
      }
    }
  }
  if (node.has("name")) scene.name = node["name"].text();
  for (const SpecNode& item : node["add"].items()) {
    item.expect_keys({"file", "mjcf"});
    if (item.has("file") == item.has("mjcf")) {
      item.fail("expected either file: an MJCF file with a <mujoco> root, or mjcf: elements");
    }
    if (item.has("file")) {
      const std::string file = absolute_from(item["file"].text(), folder);
      if (!is_file(file)) item["file"].fail("the file '" + file + "' does not exist");
      scene.fragment_files.push_back(file);
    } else {
      scene.worldbody_fragments.push_back(item["mjcf"].text());
    }
  }
}

std::vector<reactive::BodyPartSpec> read_parts(const SpecNode& node) {
  std::vector<reactive::BodyPartSpec> parts;
  check_disjoint(node.entries());
  for (const auto& [name, joints] : node.entries()) {
    parts.push_back({name, joints.texts()});
    if (parts.back().joints.empty()) joints.fail("a part needs joints");
  }
  return parts;
}

// `grow: true|false`, or a map of agent::GrowthOptions (each key optional).
std::optional<agent::GrowthOptions> read_growth(const SpecNode& node) {
  if (!node.yaml().IsMap()) {
    if (!node.boolean()) return std::nullopt;
    return agent::GrowthOptions{};
  }
  node.expect_keys({"max_states", "min_spacing", "min_support", "cluster_radius"});
  agent::GrowthOptions growth;
  if (node.has("max_states")) growth.max_states = node["max_states"].integer(0, 1 << 20);
  if (node.has("min_spacing")) growth.min_spacing = node["min_spacing"].number(1e-9, 1.0);
  if (node.has("min_support")) growth.min_support = node["min_support"].integer(1, 1 << 20);
  if (node.has("cluster_radius")) growth.cluster_radius = node["cluster_radius"].number(0.0, 1.0);
  return growth;
}

experiments::AgentSpec read_agent(const std::string& name, const SpecNode& node,
                                  const fs::path& folder) {
  node.expect_keys({"part", "joints", "lattice", "samples", "k", "ties", "grow"});
  experiments::AgentSpec agent;
  agent.name = name;
  agent.part = node.has("part") ? node["part"].text() : name;
  agent.learned_joints = node["joints"].texts();
  if (agent.learned_joints.empty()) node["joints"].fail("expected the joints the agent learns");
  if (node.has("lattice")) {
    agent.lattice = node["lattice"].numbers(0.0, 1.0);
    std::set<double> unique(agent.lattice.begin(), agent.lattice.end());
    if (agent.lattice.empty() || unique.size() != agent.lattice.size()) {
      node["lattice"].fail("expected distinct levels within [0, 1]");
    }
  }
  if (node.has("samples")) {
    agent.samples_path = absolute_from(node["samples"].text(), folder);
    if (!is_file(agent.samples_path)) {
      node["samples"].fail("the sample file '" + agent.samples_path + "' does not exist");
    }
  }
  const int dims = static_cast<int>(agent.learned_joints.size());
  const double states = agent.samples_path.empty()
                            ? std::pow(static_cast<double>(agent.lattice.size()), dims)
                            : 1e9;  // the sample file's own check bounds k
  if (states > 1e6) {
    if (agent.samples_path.empty()) node["lattice"].fail("more than a million states");
  }
  if (node["k"].is_null()) node["k"].fail("expected a whole number, 2n or 2^n, got nothing");
  if (node.has("k")) {
    const int most = agent.samples_path.empty() ? static_cast<int>(states) - 1 : 1 << 20;
    if (most < 1) node["k"].fail("a state space of one state has no actions");
    // A number, or the rule by the learned joints' count n: the paper's 2^n or the
    // sparser 2n (one neighbour each way along every joint).
    const std::string text = node["k"].text();
    if (text == "2^n") {
      agent.k = 1 << dims;
    } else if (text == "2n") {
      agent.k = 2 * dims;
    } else {
      agent.k = node["k"].integer(1, most);
    }
    if (agent.k > most) {
      node["k"].fail("k " + std::to_string(agent.k) + " needs more than " + std::to_string(most) +
                     " other states");
    }
  } else if (agent.samples_path.empty() && std::pow(2.0, dims) > states - 1) {
    // The paper's 2^n needs more than 2^n states; a coarse lattice must say its k.
    node.fail("k: the default 2^" + std::to_string(dims) + " needs more than " +
              number_text(std::pow(2.0, dims)) + " states, the lattice has " + number_text(states) +
              "; give k");
  }
  if (node.has("ties")) {
    agent.ties =
        agent::parse_tie_rule(node["ties"].choice({"random", "index", "reciprocal", "balanced"}));
  }
  if (node.has("grow")) agent.growth = read_growth(node["grow"]);
  return agent;
}

experiments::EventSpec read_event(const SpecNode& node) {
  node.expect_keys({"name", "agent", "bodies", "distance_m"});
  experiments::EventSpec event;
  if (!node.has("name")) node.fail("an event needs a name");
  event.name = node["name"].text();
  // Its count becomes a key of the agent's section of summary.json (and, with one agent,
  // of the summary itself): it may not be one the summary has already.
  static const std::set<std::string> kSummaryKeys = {"agent",
                                                     "joints",
                                                     "k",
                                                     "tie_rule",
                                                     "transitions",
                                                     "finished_robot_s",
                                                     "graph",
                                                     "states_total",
                                                     "states_added",
                                                     "growth",
                                                     "state_actions_total",
                                                     "first_full_coverage",
                                                     "states_visited",
                                                     "state_actions_tried",
                                                     "settled",
                                                     "blocked",
                                                     "timeouts",
                                                     "deflected",
                                                     "coverage",
                                                     "tries",
                                                     "visits",
                                                     "experiment",
                                                     "explorer",
                                                     "seed",
                                                     "scene",
                                                     "tie_seed",
                                                     "schedule",
                                                     "imperfection",
                                                     "interrupted",
                                                     "until_covered",
                                                     "robot_seconds_budget",
                                                     "wall_seconds",
                                                     "robot_seconds",
                                                     "agents"};
  const bool curve =
      event.name.size() >= 6 && event.name.compare(event.name.size() - 6, 6, "_curve") == 0;
  if (kSummaryKeys.count(event.name) || curve || event.name.empty()) {
    node["name"].fail("'" + event.name +
                      "' is a key summary.json has already, or ends in _curve; choose another");
  }
  if (!node.has("agent")) node.fail("an event needs the agent whose transitions it counts");
  event.agent = node["agent"].text();
  const auto bodies = node["bodies"].texts();
  if (bodies.size() != 2) node["bodies"].fail("expected a pair of body names");
  event.body1 = bodies[0];
  event.body2 = bodies[1];
  if (node.has("distance_m")) event.distance_m = node["distance_m"].number(1e-6, 1.0);
  return event;
}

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
  root.expect_keys(kTopKeys);
  const fs::path folder = fs::absolute(fs::path(path)).parent_path();
  ExperimentSpec spec;
  spec.source = fs::absolute(path).lexically_normal().string();
  if (!root.has("name")) root.fail("expected name: the experiment's name");
  spec.name = root["name"].text();
  if (!root.has("robot")) root.fail("expected robot: a robot description (robots/NAME)");
  const std::string description =
      robot_description_path(root["robot"].text(), robots_dir, folder.string());
  try {
    spec.world.robot = load_robot_description(description);
  } catch (const SpecError& e) {
    root["robot"].fail(e.what());
  }
  experiments::WorldSpec& world = spec.world;
  read_scene(root["scene"], folder, world.scene);
  for (const auto& [joint, value] : root["initial_positions_deg"].entries()) {
    world.initial_positions_deg.emplace_back(joint, value.number(-360.0, 360.0));
  }
  spec.parts_given = root.has("parts");
  world.reactive = world.robot.reactive;
  world.reactive.parts = spec.parts_given ? read_parts(root["parts"]) : world.robot.joint_groups;
  const SpecNode reactive = root["reactive"];
  read_reactive_parameters(reactive, world.reactive, {"strict_constraints", "constraints"});
  world.reactive.constraints = world.robot.constraints;
  if (reactive.has("strict_constraints")) {
    spec.strict_constraints = reactive["strict_constraints"].boolean();
  }
  if (spec.strict_constraints) {
    if (world.robot.strict_constraints.empty()) {
      reactive["strict_constraints"].fail("the robot '" + world.robot.name +
                                          "' has no strict rules");
    }
    for (const auto& rule : world.robot.strict_constraints)
      world.reactive.constraints.push_back(rule);
  }
  spec.added_constraints = read_constraints(reactive["constraints"]);
  for (const auto& rule : spec.added_constraints) world.reactive.constraints.push_back(rule);
  try {
    reactive::validate(world.reactive);
  } catch (const std::invalid_argument& e) {
    reactive.fail(e.what());
  }
  if (root.has("imperfection")) world.imperfection = root["imperfection"].number(0.0, 10.0);

  for (const auto& [name, node] : root["agents"].entries()) {
    spec.agents.push_back(read_agent(name, node, folder));
  }
  if (spec.agents.empty()) root["agents"].fail("expected at least one agent: {name: {...}}");

  const SpecNode explorer = root["explorer"];
  explorer.expect_keys({"kind", "name", "gamma", "delta", "solver"});
  if (explorer.has("solver")) {
    spec.value_iteration.solver =
        agent::parse_solver(explorer["solver"].choice({"full", "incremental"}));
  }
  if (explorer.has("kind")) {
    const std::string kind =
        explorer["kind"].choice({"curious", "random", "least-tried", "external"});
    if (kind == "external") {
      if (!explorer.has("name")) explorer.fail("an external explorer needs its name: {name: ...}");
      spec.external_explorer = explorer["name"].text();
      if (spec.external_explorer.empty()) explorer["name"].fail("expected a non-empty name");
    } else {
      spec.explorer = agent::parse_explorer(kind);
    }
  }
  if (spec.external_explorer.empty() && explorer.has("name")) {
    explorer["name"].fail("only an external explorer has a name (kind: external)");
  }
  // gamma < 1 for value iteration to converge; delta > 0 for it to stop.
  if (explorer.has("gamma")) spec.value_iteration.gamma = explorer["gamma"].number(0.0, 0.999);
  if (explorer.has("delta")) spec.value_iteration.delta = explorer["delta"].number(1e-12, 1.0);
  if (root.has("transitions")) spec.transitions = root["transitions"].integer(1, 1000000000);
  if (root.has("seed")) spec.seed = root["seed"].seed();
  if (root.has("schedule")) {
    spec.schedule = experiments::parse_schedule(root["schedule"].choice({"lockstep", "async"}));
  }
  if (root.has("until_covered")) spec.until_covered = root["until_covered"].boolean();
  if (root.has("robot_seconds")) spec.robot_seconds = root["robot_seconds"].number(0.0, 1e9);
  // pose_interval_s is what specs of runs made before trajectories say (once a second).
  if (root.has("trajectory_hz") && root.has("pose_interval_s")) {
    root["pose_interval_s"].fail("give trajectory_hz or pose_interval_s, not both");
  }
  if (root.has("trajectory_hz")) spec.trajectory_hz = root["trajectory_hz"].number(0.01, 1000.0);
  if (root.has("pose_interval_s")) {
    spec.trajectory_hz = 1.0 / root["pose_interval_s"].number(0.01, 3600.0);
  }
  for (const SpecNode& item : root["events"].items()) spec.events.push_back(read_event(item));
  if (root.has("disturbance")) {
    spec.disturbance = root["disturbance"].text();
    bool known = false;
    for (const auto& agent : spec.agents) known = known || agent.name == spec.disturbance;
    if (!known) root["disturbance"].fail("no agent '" + spec.disturbance + "'");
  }
  for (auto& event : spec.events) {
    event.body1 = resolve_body(world.robot, event.body1);
    event.body2 = resolve_body(world.robot, event.body2);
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
  YAML::Node root(YAML::NodeType::Map);
  root["name"] = spec.name;
  root["robot"] = spec.world.robot.folder;
  YAML::Node scene(YAML::NodeType::Map);
  scene["name"] = spec.world.scene.name;
  YAML::Node add(YAML::NodeType::Sequence);
  for (const auto& file : spec.world.scene.fragment_files) {
    YAML::Node item;
    item["file"] = file;
    add.push_back(item);
  }
  for (const auto& text : spec.world.scene.worldbody_fragments) {
    YAML::Node item;
    item["mjcf"] = text;
    add.push_back(item);
  }
  scene["add"] = add;
  if (!spec.world.scene.moving_bodies.empty()) {
    YAML::Node moving(YAML::NodeType::Sequence);
    for (const auto& body : spec.world.scene.moving_bodies) {
      YAML::Node item;
      item["body"] = body.body;
      YAML::Node places(YAML::NodeType::Sequence);
      for (const auto& place : body.places_m) {
        YAML::Node xyz(YAML::NodeType::Sequence);
        for (double x : place) xyz.push_back(number_node(x));
        xyz.SetStyle(YAML::EmitterStyle::Flow);
        places.push_back(xyz);
      }
      item["places_m"] = places;
      item["mean_dwell_s"] = number_node(body.mean_dwell_s);
      item["speed_m_s"] = number_node(body.speed_m_s);
      moving.push_back(item);
    }
    scene["moving"] = moving;
  }
  root["scene"] = scene;
  YAML::Node initial(YAML::NodeType::Map);
  for (const auto& [joint, value] : spec.world.initial_positions_deg)
    initial[joint] = number_node(value);
  root["initial_positions_deg"] = initial;
  YAML::Node parts(YAML::NodeType::Map);
  for (const auto& part : spec.world.reactive.parts) parts[part.name] = part.joints;
  root["parts"] = parts;
  YAML::Node agents(YAML::NodeType::Map);
  for (const auto& agent : spec.agents) {
    YAML::Node a(YAML::NodeType::Map);
    a["part"] = agent.part;
    a["joints"] = agent.learned_joints;
    YAML::Node lattice(YAML::NodeType::Sequence);
    for (double level : agent.lattice) lattice.push_back(number_node(level));
    a["lattice"] = lattice;
    a["samples"] = agent.samples_path.empty() ? YAML::Node() : YAML::Node(agent.samples_path);
    // The paper's 2^n, said as the number it is.
    a["k"] = agent.k > 0 ? agent.k : 1 << agent.learned_joints.size();
    a["ties"] = agent::tie_rule_name(agent.ties);
    // Only when on, so that a run without growth stores the spec it always did.
    if (agent.growth) {
      YAML::Node grow(YAML::NodeType::Map);
      grow["max_states"] = agent.growth->max_states;
      grow["min_spacing"] = number_node(agent.growth->min_spacing);
      grow["min_support"] = agent.growth->min_support;
      grow["cluster_radius"] = number_node(agent.growth->cluster_radius);
      a["grow"] = grow;
    }
    agents[agent.name] = a;
  }
  root["agents"] = agents;
  YAML::Node explorer(YAML::NodeType::Map);
  if (spec.external_explorer.empty()) {
    explorer["kind"] = agent::explorer_name(spec.explorer);
  } else {
    explorer["kind"] = "external";
    explorer["name"] = spec.external_explorer;
  }
  explorer["gamma"] = number_node(spec.value_iteration.gamma);
  explorer["delta"] = number_node(spec.value_iteration.delta);
  explorer["solver"] = agent::solver_name(spec.value_iteration.solver);
  root["explorer"] = explorer;
  root["transitions"] = spec.transitions;
  root["seed"] = spec.seed;
  root["schedule"] = experiments::schedule_name(spec.schedule);
  root["until_covered"] = spec.until_covered;
  // Only when set, so that a run without a budget stores the spec it always did.
  if (spec.robot_seconds > 0.0) root["robot_seconds"] = number_node(spec.robot_seconds);
  root["imperfection"] = number_node(spec.world.imperfection);
  root["trajectory_hz"] = number_node(spec.trajectory_hz);
  YAML::Node reactive = reactive_parameters_to_yaml(spec.world.reactive);
  reactive["strict_constraints"] = spec.strict_constraints;
  reactive["constraints"] = constraints_to_yaml(spec.added_constraints);
  root["reactive"] = reactive;
  YAML::Node events(YAML::NodeType::Sequence);
  for (const auto& event : spec.events) {
    YAML::Node e(YAML::NodeType::Map);
    e["name"] = event.name;
    e["agent"] = event.agent;
    e["bodies"].push_back(event.body1);
    e["bodies"].push_back(event.body2);
    e["distance_m"] = number_node(event.distance_m);
    events.push_back(e);
  }
  root["events"] = events;
  root["disturbance"] = spec.disturbance.empty() ? YAML::Node() : YAML::Node(spec.disturbance);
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

std::string shipped_spec_path(const std::string& shorthand) {
  // The scene "alone" names the experiment run alone, the single arm's.
  const std::string name = shorthand == "alone" ? "single-arm" : shorthand;
  // The shipped spec whose name it is: the files are named after their robot, which this
  // code does not know.
  std::vector<fs::path> files;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(default_experiments_dir(), error)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::string known;
  for (const fs::path& file : files) {
    try {
      const YAML::Node root = YAML::LoadFile(file.string());
      if (!root.IsMap() || !root["name"] || !root["name"].IsScalar()) continue;
      if (root["name"].Scalar() == name) return file.string();
      known += (known.empty() ? "" : ", ") + root["name"].Scalar();
    } catch (const YAML::Exception&) {
      // Not a spec to look in; a spec named on the command line gets its own error.
    }
  }
  throw std::invalid_argument("unknown experiment '" + shorthand + "' (shipped in '" +
                              default_experiments_dir() + "': " + known +
                              "; or a spec file with --spec)");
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
