#include "spec/spec_keys.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <set>

#include "spec/experiment_spec.h"
#include "spec/robot_description.h"

namespace curious::spec {
namespace {

namespace fs = std::filesystem;

constexpr double kHuge = 1e12;  // bounds for numbers whose only constraint is a sign

// The ranges of the keys a command line also sets by a flag of its own (key_range).
constexpr NumberRange kTransitionsRange{1, 1000000000, true};
// SpecNode::seed's: up to 19 digits, so that every seed fits in 64 bits.
constexpr NumberRange kSeedRange{0, 9999999999999999999.0L, true};
constexpr NumberRange kRobotSecondsRange{0, 1e9, false};  // 0: no budget
constexpr NumberRange kImperfectionRange{0, 10, false};

int whole_in(const SpecNode& value, const NumberRange& range) {
  return value.integer(static_cast<int>(range.lower), static_cast<int>(range.upper));
}

double number_in(const SpecNode& value, const NumberRange& range) {
  return value.number(static_cast<double>(range.lower), static_cast<double>(range.upper));
}

// How a key's value is shaped, for listing and comparing what lies beneath it.
enum class Shape {
  kValue,    // compared whole
  kSection,  // a map of keys of its own
  kEntries,  // a map of named elements, each a map of the same keys (agents)
  kItems,    // a list of elements, each a map of the same keys (events)
};

struct KeyTree {
  KeyDescription description;  // path: the key's own name
  Shape shape = Shape::kValue;
  std::vector<KeyTree> children;
};

// One key of a map whose values are read into a record of type R (the spec, an agent, an
// event, ...).
template <typename R>
struct Key {
  std::string name;
  std::string type;
  std::string default_value;
  std::string doc;
  // Reads the key's value, absent when not given, into `record`; `section` is the map that
  // holds it, for the checks that involve its neighbours. Fails through SpecNode::fail.
  std::function<void(const SpecNode& value, const SpecNode& section, R& record,
                     const ReadContext& context)>
      read;
  // The value spec.yaml says; nullopt: not written (keys written only when set, so that
  // runs without them store the spec they always did).
  std::function<std::optional<YAML::Node>(const R& record)> write;
  Shape shape = Shape::kValue;
  std::function<std::vector<KeyTree>()> children = nullptr;
  std::optional<NumberRange> range = std::nullopt;  // what `read` checks a number against
};

template <typename R>
using Keys = std::vector<Key<R>>;

template <typename R>
std::vector<std::string> names_of(const Keys<R>& keys) {
  std::vector<std::string> names;
  for (const auto& key : keys) names.push_back(key.name);
  return names;
}

template <typename R>
void read_keys(const Keys<R>& keys, const SpecNode& section, R& record,
               const ReadContext& context) {
  section.expect_keys(names_of(keys));
  for (const auto& key : keys) key.read(section[key.name], section, record, context);
}

template <typename R>
YAML::Node write_keys(const Keys<R>& keys, const R& record) {
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& key : keys) {
    if (std::optional<YAML::Node> value = key.write(record)) out[key.name] = *value;
  }
  return out;
}

template <typename R>
std::vector<KeyTree> trees_of(const Keys<R>& keys) {
  std::vector<KeyTree> trees;
  for (const auto& key : keys) {
    trees.push_back({{key.name, key.type, key.default_value, key.doc, key.range},
                     key.shape,
                     key.children ? key.children() : std::vector<KeyTree>{}});
  }
  return trees;
}

std::string absolute_from(const std::string& path, const fs::path& folder) {
  const fs::path p(path);
  return (p.is_absolute() ? p : folder / p).lexically_normal().string();
}

YAML::Node numbers_node(const std::vector<double>& values) {
  YAML::Node out(YAML::NodeType::Sequence);
  for (double x : values) out.push_back(number_node(x));
  return out;
}

// --- rules: reactive.constraints.N, and a robot description's constraints -------------

const Keys<reactive::LinearConstraint>& active_above_keys() {
  // Both keys are required once active_above is given; absent, the rule always holds.
  static const Keys<reactive::LinearConstraint> keys = {
      {.name = "joint",
       .type = "joint",
       .default_value = "required",
       .doc = "The joint whose angle switches the rule on.",
       .read =
           [](const SpecNode& value, const SpecNode& section, reactive::LinearConstraint& rule,
              const ReadContext&) {
             if (section.present()) rule.active_above_joint = value.text();
           },
       .write = [](const reactive::LinearConstraint& rule) -> std::optional<YAML::Node> {
         return YAML::Node(rule.active_above_joint);
       }},
      {.name = "deg",
       .type = "number",
       .default_value = "required",
       .doc = "The rule holds only while that joint is above this angle, in degrees.",
       .read =
           [](const SpecNode& value, const SpecNode& section, reactive::LinearConstraint& rule,
              const ReadContext&) {
             if (section.present()) rule.active_above_deg = value.number(-kHuge, kHuge);
           },
       .write = [](const reactive::LinearConstraint& rule) -> std::optional<YAML::Node> {
         return number_node(rule.active_above_deg);
       }},
  };
  return keys;
}

const Keys<reactive::LinearConstraint>& rule_keys() {
  static const Keys<reactive::LinearConstraint> keys = {
      {.name = "name",
       .type = "text",
       .default_value = "required",
       .doc = "The rule's name in outcomes; unique within its list.",
       .read =
           [](const SpecNode& value, const SpecNode& section, reactive::LinearConstraint& rule,
              const ReadContext&) {
             if (!value.present()) section.fail("a rule needs a name");
             rule.name = value.text();
           },
       .write = [](const reactive::LinearConstraint& rule) -> std::optional<YAML::Node> {
         return YAML::Node(rule.name);
       }},
      {.name = "terms",
       .type = "map joint -> number",
       .default_value = "required",
       .doc = "The coefficients of the rule's joints.",
       .read =
           [](const SpecNode& value, const SpecNode&, reactive::LinearConstraint& rule,
              const ReadContext&) {
             for (const auto& [joint, coefficient] : value.entries()) {
               rule.coefficients.emplace_back(joint, coefficient.number(-kHuge, kHuge));
             }
             if (rule.coefficients.empty()) value.fail("expected {joint: coefficient, ...}");
           },
       .write = [](const reactive::LinearConstraint& rule) -> std::optional<YAML::Node> {
         YAML::Node terms(YAML::NodeType::Map);
         for (const auto& [joint, coefficient] : rule.coefficients) {
           terms[joint] = number_node(coefficient);
         }
         return terms;
       }},
      {.name = "offset",
       .type = "number",
       .default_value = "0",
       .doc = "The constant term, in degrees.",
       .read =
           [](const SpecNode& value, const SpecNode&, reactive::LinearConstraint& rule,
              const ReadContext&) {
             rule.offset = value.present() ? value.number(-kHuge, kHuge) : 0.0;
           },
       .write = [](const reactive::LinearConstraint& rule) -> std::optional<YAML::Node> {
         return number_node(rule.offset);
       }},
      {.name = "active_above",
       .type = "map",
       .default_value = "none",
       .doc = "The rule holds only while a joint is above an angle; absent, always.",
       .read =
           [](const SpecNode& value, const SpecNode&, reactive::LinearConstraint& rule,
              const ReadContext& context) { read_keys(active_above_keys(), value, rule, context); },
       .write = [](const reactive::LinearConstraint& rule) -> std::optional<YAML::Node> {
         if (rule.active_above_joint.empty()) return std::nullopt;
         return write_keys(active_above_keys(), rule);
       },
       .shape = Shape::kSection,
       .children = [] { return trees_of(active_above_keys()); }},
  };
  return keys;
}

// --- the scene --------------------------------------------------------------------------

// An item of scene.add: exactly one of its keys.
struct SceneAddition {
  std::string file;
  std::string mjcf;
};

const Keys<SceneAddition>& addition_keys() {
  static const Keys<SceneAddition> keys = {
      {.name = "file",
       .type = "path",
       .default_value = "none",
       .doc = "An MJCF file with a <mujoco> root whose children are added; relative to the "
              "spec's folder.",
       .read =
           [](const SpecNode& value, const SpecNode& section, SceneAddition& addition,
              const ReadContext& context) {
             if (section.has("file") == section.has("mjcf")) {
               section.fail(
                   "expected either file: an MJCF file with a <mujoco> root, or mjcf: elements");
             }
             if (!value.present()) return;
             addition.file = absolute_from(value.text(), context.folder);
             if (!is_file(addition.file)) {
               value.fail("the file '" + addition.file + "' does not exist");
             }
           },
       .write = [](const SceneAddition& addition) -> std::optional<YAML::Node> {
         if (addition.file.empty()) return std::nullopt;
         return YAML::Node(addition.file);
       }},
      {.name = "mjcf",
       .type = "text",
       .default_value = "none",
       .doc = "MJCF elements added to the model's <worldbody>.",
       .read =
           [](const SpecNode& value, const SpecNode&, SceneAddition& addition, const ReadContext&) {
             if (value.present()) addition.mjcf = value.text();
           },
       .write = [](const SceneAddition& addition) -> std::optional<YAML::Node> {
         if (addition.file.empty()) return YAML::Node(addition.mjcf);
         return std::nullopt;
       }},
  };
  return keys;
}

const Keys<robot::MovingBodySpec>& moving_keys() {
  static const robot::MovingBodySpec defaults;
  static const Keys<robot::MovingBodySpec> keys = {
      {.name = "body",
       .type = "text",
       .default_value = "required",
       .doc = "A mocap body of the composed model, which moves.",
       .read = [](const SpecNode& value, const SpecNode&, robot::MovingBodySpec& moving,
                  const ReadContext&) { moving.body = value.text(); },
       .write = [](const robot::MovingBodySpec& moving) -> std::optional<YAML::Node> {
         return YAML::Node(moving.body);
       }},
      {.name = "places_m",
       .type = "list of [x, y, z]",
       .default_value = "required",
       .doc = "Where it waits, in the world frame, in metres; it starts at the first.",
       .read =
           [](const SpecNode& value, const SpecNode&, robot::MovingBodySpec& moving,
              const ReadContext&) {
             for (const SpecNode& place : value.items()) {
               const std::vector<double> xyz = place.numbers(-100.0, 100.0);
               if (xyz.size() != 3) place.fail("a place is [x, y, z] in metres");
               moving.places_m.push_back({xyz[0], xyz[1], xyz[2]});
             }
           },
       .write = [](const robot::MovingBodySpec& moving) -> std::optional<YAML::Node> {
         YAML::Node places(YAML::NodeType::Sequence);
         for (const auto& place : moving.places_m) {
           YAML::Node xyz = numbers_node({place.begin(), place.end()});
           xyz.SetStyle(YAML::EmitterStyle::Flow);
           places.push_back(xyz);
         }
         return places;
       }},
      // A day's wait at most, and no faster than a thrown ball: beyond either it is a typo.
      {.name = "mean_dwell_s",
       .type = "number",
       .default_value = number_text(defaults.mean_dwell_s),
       .doc = "The mean wait at a place, in seconds of robot time (exponential).",
       .read =
           [](const SpecNode& value, const SpecNode&, robot::MovingBodySpec& moving,
              const ReadContext&) {
             if (value.present()) moving.mean_dwell_s = value.number(0.01, 86400.0);
           },
       .write = [](const robot::MovingBodySpec& moving) -> std::optional<YAML::Node> {
         return number_node(moving.mean_dwell_s);
       }},
      {.name = "speed_m_s",
       .type = "number",
       .default_value = number_text(defaults.speed_m_s),
       .doc = "The speed at which it travels to another place, in m/s.",
       .read =
           [](const SpecNode& value, const SpecNode&, robot::MovingBodySpec& moving,
              const ReadContext&) {
             if (value.present()) moving.speed_m_s = value.number(0.001, 10.0);
           },
       .write = [](const robot::MovingBodySpec& moving) -> std::optional<YAML::Node> {
         return number_node(moving.speed_m_s);
       }},
  };
  return keys;
}

const Keys<ExperimentSpec>& scene_keys() {
  static const Keys<ExperimentSpec> keys = {
      {.name = "name",
       .type = "text",
       .default_value = experiments::SceneSpec{}.name,
       .doc = "For the record: summary.json's and the models' scene.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             if (value.present()) spec.world.scene.name = value.text();
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return YAML::Node(spec.world.scene.name);
       }},
      {.name = "add",
       .type = "list",
       .default_value = "[]",
       .doc = "What is added to the robot's model: MJCF files, or elements.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec,
              const ReadContext& context) {
             for (const SpecNode& item : value.items()) {
               SceneAddition addition;
               read_keys(addition_keys(), item, addition, context);
               if (addition.file.empty()) {
                 spec.world.scene.worldbody_fragments.push_back(addition.mjcf);
               } else {
                 spec.world.scene.fragment_files.push_back(addition.file);
               }
             }
           },
       // The files first, then the elements: the order the model is composed in.
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         YAML::Node add(YAML::NodeType::Sequence);
         for (const auto& file : spec.world.scene.fragment_files) {
           add.push_back(write_keys(addition_keys(), SceneAddition{file, ""}));
         }
         for (const auto& text : spec.world.scene.worldbody_fragments) {
           add.push_back(write_keys(addition_keys(), SceneAddition{"", text}));
         }
         return add;
       },
       .shape = Shape::kItems,
       .children = [] { return trees_of(addition_keys()); }},
      {.name = "moving",
       .type = "list",
       .default_value = "[]",
       .doc = "Bodies of the additions that move on their own between places.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec,
              const ReadContext& context) {
             auto& bodies = spec.world.scene.moving_bodies;
             for (const SpecNode& item : value.items()) {
               robot::MovingBodySpec moving;
               read_keys(moving_keys(), item, moving, context);
               try {
                 robot::check_moving_body(moving);
               } catch (const std::invalid_argument& e) {
                 item.fail(e.what());
               }
               for (const auto& earlier : bodies) {
                 if (earlier.body == moving.body) {
                   item["body"].fail("body '" + moving.body + "' moves twice");
                 }
               }
               bodies.push_back(moving);
             }
           },
       // Only when some body moves, so that a still scene stores the spec it always did.
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         if (spec.world.scene.moving_bodies.empty()) return std::nullopt;
         YAML::Node moving(YAML::NodeType::Sequence);
         for (const auto& body : spec.world.scene.moving_bodies) {
           moving.push_back(write_keys(moving_keys(), body));
         }
         return moving;
       },
       .shape = Shape::kItems,
       .children = [] { return trees_of(moving_keys()); }},
  };
  return keys;
}

// --- agents -----------------------------------------------------------------------------

const Keys<agent::GrowthOptions>& growth_keys() {
  static const agent::GrowthOptions defaults;
  static const Keys<agent::GrowthOptions> keys = {
      {.name = "max_states",
       .type = "whole number",
       .default_value = std::to_string(defaults.max_states),
       .doc = "The most states, the initial ones included; 0: twice the initial number.",
       .read =
           [](const SpecNode& value, const SpecNode&, agent::GrowthOptions& growth,
              const ReadContext&) {
             if (value.present()) growth.max_states = value.integer(0, 1 << 20);
           },
       .write = [](const agent::GrowthOptions& growth) -> std::optional<YAML::Node> {
         return YAML::Node(growth.max_states);
       }},
      {.name = "min_spacing",
       .type = "number",
       .default_value = number_text(defaults.min_spacing),
       .doc = "How far (normalised) a new state lies from every other.",
       .read =
           [](const SpecNode& value, const SpecNode&, agent::GrowthOptions& growth,
              const ReadContext&) {
             if (value.present()) growth.min_spacing = value.number(1e-9, 1.0);
           },
       .write = [](const agent::GrowthOptions& growth) -> std::optional<YAML::Node> {
         return number_node(growth.min_spacing);
       }},
      {.name = "min_support",
       .type = "whole number",
       .default_value = std::to_string(defaults.min_support),
       .doc = "The resting configurations that must agree before a state is added.",
       .read =
           [](const SpecNode& value, const SpecNode&, agent::GrowthOptions& growth,
              const ReadContext&) {
             if (value.present()) growth.min_support = value.integer(1, 1 << 20);
           },
       .write = [](const agent::GrowthOptions& growth) -> std::optional<YAML::Node> {
         return YAML::Node(growth.min_support);
       }},
      {.name = "cluster_radius",
       .type = "number",
       .default_value = number_text(defaults.cluster_radius),
       .doc = "How closely (normalised) they must agree.",
       .read =
           [](const SpecNode& value, const SpecNode&, agent::GrowthOptions& growth,
              const ReadContext&) {
             if (value.present()) growth.cluster_radius = value.number(0.0, 1.0);
           },
       .write = [](const agent::GrowthOptions& growth) -> std::optional<YAML::Node> {
         return number_node(growth.cluster_radius);
       }},
  };
  return keys;
}

// The states of an agent's lattice; a sample file's own check bounds k instead.
double lattice_states(const experiments::AgentSpec& agent) {
  if (!agent.samples_path.empty()) return 1e9;
  return std::pow(static_cast<double>(agent.lattice.size()),
                  static_cast<double>(agent.learned_joints.size()));
}

std::vector<std::string> builtin_explorer_names() {
  std::vector<std::string> names;
  for (agent::ExplorerKind kind : agent::kExplorerKinds)
    names.push_back(agent::explorer_name(kind));
  return names;
}

// An agent's own explorer: a built-in kind only. Value iteration's gamma, delta and solver
// stay the run's (explorer.*), so that every curious agent of a run plans alike; an external
// explorer is the caller's one object for the run, so it is the run's alone.
const Keys<experiments::AgentSpec>& agent_explorer_keys() {
  using experiments::AgentSpec;
  static const Keys<AgentSpec> keys = {
      {.name = "kind",
       .type = "choice",
       .default_value = "required",
       .doc = "The agent's explorer: curious, random, least-tried, pig, pig-greedy, count-bonus.",
       .read =
           [](const SpecNode& value, const SpecNode& section, AgentSpec& agent,
              const ReadContext&) {
             if (!section.present()) return;
             if (!value.present()) section.fail("expected kind: the agent's explorer");
             if (value.yaml().IsScalar() && value.yaml().Scalar() == "external") {
               value.fail(
                   "an external explorer is the run's alone (explorer.kind), not one agent's");
             }
             agent.explorer = agent::parse_explorer(value.choice(builtin_explorer_names()));
           },
       .write = [](const AgentSpec& agent) -> std::optional<YAML::Node> {
         return YAML::Node(agent::explorer_name(*agent.explorer));
       }},
  };
  return keys;
}

const Keys<experiments::AgentSpec>& agent_keys() {
  using experiments::AgentSpec;
  static const Keys<AgentSpec> keys = {
      {.name = "part",
       .type = "text",
       .default_value = "the agent's name",
       .doc = "The body part the agent acts with.",
       .read = [](const SpecNode& value, const SpecNode&, AgentSpec& agent,
                  const ReadContext&) { agent.part = value.present() ? value.text() : agent.name; },
       .write = [](const AgentSpec& agent) -> std::optional<YAML::Node> {
         return YAML::Node(agent.part);
       }},
      {.name = "joints",
       .type = "list of joints",
       .default_value = "required",
       .doc = "The joints the agent learns; the part's others are held.",
       .read =
           [](const SpecNode& value, const SpecNode&, AgentSpec& agent, const ReadContext&) {
             agent.learned_joints = value.texts();
             if (agent.learned_joints.empty()) value.fail("expected the joints the agent learns");
           },
       .write = [](const AgentSpec& agent) -> std::optional<YAML::Node> {
         return YAML::Node(agent.learned_joints);
       }},
      {.name = "lattice",
       .type = "list of numbers",
       .default_value = "[0.25, 0.5, 0.75]",
       .doc = "The lattice's levels on every learned joint, normalised to [0, 1].",
       .read =
           [](const SpecNode& value, const SpecNode&, AgentSpec& agent, const ReadContext&) {
             if (!value.present()) return;
             agent.lattice = value.numbers(0.0, 1.0);
             std::set<double> unique(agent.lattice.begin(), agent.lattice.end());
             if (agent.lattice.empty() || unique.size() != agent.lattice.size()) {
               value.fail("expected distinct levels within [0, 1]");
             }
           },
       .write = [](const AgentSpec& agent) -> std::optional<YAML::Node> {
         return numbers_node(agent.lattice);
       }},
      {.name = "samples",
       .type = "path",
       .default_value = "none",
       .doc = "A file of normalised configurations used instead of the lattice.",
       .read =
           [](const SpecNode& value, const SpecNode&, AgentSpec& agent,
              const ReadContext& context) {
             if (!value.present()) return;
             agent.samples_path = absolute_from(value.text(), context.folder);
             if (!is_file(agent.samples_path)) {
               value.fail("the sample file '" + agent.samples_path + "' does not exist");
             }
           },
       .write = [](const AgentSpec& agent) -> std::optional<YAML::Node> {
         return agent.samples_path.empty() ? YAML::Node() : YAML::Node(agent.samples_path);
       }},
      {.name = "k",
       .type = "whole number, 2n or 2^n",
       .default_value = "2^n",
       .doc = "Actions per state: the k nearest other states are its goals.",
       .read =
           [](const SpecNode& value, const SpecNode& section, AgentSpec& agent,
              const ReadContext&) {
             const int dims = static_cast<int>(agent.learned_joints.size());
             const double states = lattice_states(agent);
             if (agent.samples_path.empty() && states > 1e6)
               section["lattice"].fail("more than a million states");
             if (value.is_null()) value.fail("expected a whole number, 2n or 2^n, got nothing");
             if (value.present()) {
               const int most = agent.samples_path.empty() ? static_cast<int>(states) - 1 : 1 << 20;
               if (most < 1) value.fail("a state space of one state has no actions");
               // A number, or the rule by the learned joints' count n: the paper's 2^n or
               // the sparser 2n (one neighbour each way along every joint).
               const std::string text = value.text();
               if (text == "2^n") {
                 agent.k = 1 << dims;
               } else if (text == "2n") {
                 agent.k = 2 * dims;
               } else {
                 agent.k = value.integer(1, most);
               }
               if (agent.k > most) {
                 value.fail("k " + std::to_string(agent.k) + " needs more than " +
                            std::to_string(most) + " other states");
               }
             } else if (agent.samples_path.empty() && std::pow(2.0, dims) > states - 1) {
               // The paper's 2^n needs more than 2^n states; a coarse lattice must say k.
               section.fail("k: the default 2^" + std::to_string(dims) + " needs more than " +
                            number_text(std::pow(2.0, dims)) + " states, the lattice has " +
                            number_text(states) + "; give k");
             }
           },
       // The paper's 2^n, said as the number it is.
       .write = [](const AgentSpec& agent) -> std::optional<YAML::Node> {
         return YAML::Node(agent.k > 0 ? agent.k : 1 << agent.learned_joints.size());
       }},
      {.name = "ties",
       .type = "choice",
       .default_value = agent::tie_rule_name(AgentSpec{}.ties),
       .doc = "How equidistant goal candidates are chosen: random, index, reciprocal, balanced.",
       .read =
           [](const SpecNode& value, const SpecNode&, AgentSpec& agent, const ReadContext&) {
             if (!value.present()) return;
             agent.ties =
                 agent::parse_tie_rule(value.choice({"random", "index", "reciprocal", "balanced"}));
           },
       .write = [](const AgentSpec& agent) -> std::optional<YAML::Node> {
         return YAML::Node(agent::tie_rule_name(agent.ties));
       }},
      {.name = "grow",
       .type = "true, false or a map",
       .default_value = "false",
       .doc = "Growing the state space where the arm rests far from every state.",
       // `grow: true|false`, or a map of agent::GrowthOptions (each key optional).
       .read =
           [](const SpecNode& value, const SpecNode&, AgentSpec& agent,
              const ReadContext& context) {
             if (!value.present()) return;
             if (!value.yaml().IsMap()) {
               agent.growth =
                   value.boolean() ? std::optional(agent::GrowthOptions{}) : std::nullopt;
               return;
             }
             agent::GrowthOptions growth;
             read_keys(growth_keys(), value, growth, context);
             agent.growth = growth;
           },
       // Only when on, so that a run without growth stores the spec it always did.
       .write = [](const AgentSpec& agent) -> std::optional<YAML::Node> {
         if (!agent.growth) return std::nullopt;
         return write_keys(growth_keys(), *agent.growth);
       },
       .shape = Shape::kSection,
       .children = [] { return trees_of(growth_keys()); }},
      {.name = "explorer",
       .type = "map",
       .default_value = "the run's (explorer.kind)",
       .doc = "The agent's own explorer, {kind: ...}; the run's gamma, delta and solver apply.",
       .read =
           [](const SpecNode& value, const SpecNode&, AgentSpec& agent,
              const ReadContext& context) {
             read_keys(agent_explorer_keys(), value, agent, context);
           },
       // Only when the agent has its own, so that a run whose agents name none stores the
       // spec it always did.
       .write = [](const AgentSpec& agent) -> std::optional<YAML::Node> {
         if (!agent.explorer) return std::nullopt;
         return write_keys(agent_explorer_keys(), agent);
       },
       .shape = Shape::kSection,
       .children = [] { return trees_of(agent_explorer_keys()); }},
  };
  return keys;
}

// --- events -----------------------------------------------------------------------------

// The keys summary.json has already: an event's count becomes a key of the agent's section
// (and, with one agent, of the summary itself).
bool summary_has_key(const std::string& name) {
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
  const bool curve = name.size() >= 6 && name.compare(name.size() - 6, 6, "_curve") == 0;
  return kSummaryKeys.count(name) || curve || name.empty();
}

const Keys<experiments::EventSpec>& event_keys() {
  using experiments::EventSpec;
  static const Keys<EventSpec> keys = {
      {.name = "name",
       .type = "text",
       .default_value = "required",
       .doc = "The event's key in the agent's section of summary.json.",
       .read =
           [](const SpecNode& value, const SpecNode& section, EventSpec& event,
              const ReadContext&) {
             if (!value.present()) section.fail("an event needs a name");
             event.name = value.text();
             if (summary_has_key(event.name)) {
               value.fail("'" + event.name +
                          "' is a key summary.json has already, or ends in _curve; choose another");
             }
           },
       .write = [](const EventSpec& event) -> std::optional<YAML::Node> {
         return YAML::Node(event.name);
       }},
      {.name = "agent",
       .type = "text",
       .default_value = "required",
       .doc = "The agent whose transitions are counted.",
       .read =
           [](const SpecNode& value, const SpecNode& section, EventSpec& event,
              const ReadContext&) {
             if (!value.present())
               section.fail("an event needs the agent whose transitions it counts");
             event.agent = value.text();
           },
       .write = [](const EventSpec& event) -> std::optional<YAML::Node> {
         return YAML::Node(event.agent);
       }},
      {.name = "bodies",
       .type = "list of 2 texts",
       .default_value = "required",
       .doc = "The pair of bodies, or aliases from the robot's bodies.",
       .read =
           [](const SpecNode& value, const SpecNode&, EventSpec& event, const ReadContext&) {
             const auto bodies = value.texts();
             if (bodies.size() != 2) value.fail("expected a pair of body names");
             event.body1 = bodies[0];
             event.body2 = bodies[1];
           },
       .write = [](const EventSpec& event) -> std::optional<YAML::Node> {
         YAML::Node bodies(YAML::NodeType::Sequence);
         bodies.push_back(event.body1);
         bodies.push_back(event.body2);
         return bodies;
       }},
      {.name = "distance_m",
       .type = "number",
       .default_value = number_text(EventSpec{}.distance_m),
       .doc = "Closer than this, surface to surface, in metres, counts.",
       .read =
           [](const SpecNode& value, const SpecNode&, EventSpec& event, const ReadContext&) {
             if (value.present()) event.distance_m = value.number(1e-6, 1.0);
           },
       .write = [](const EventSpec& event) -> std::optional<YAML::Node> {
         return number_node(event.distance_m);
       }},
  };
  return keys;
}

// --- the explorer and the reactive layer --------------------------------------------------

const Keys<ExperimentSpec>& explorer_keys() {
  static const ExperimentSpec defaults;
  static const Keys<ExperimentSpec> keys = {
      {.name = "kind",
       .type = "choice",
       .default_value = agent::explorer_name(defaults.explorer),
       .doc = "The exploration strategy of every agent that names none of its own: curious, "
              "random, least-tried, pig, pig-greedy, count-bonus, external.",
       .read =
           [](const SpecNode& value, const SpecNode& section, ExperimentSpec& spec,
              const ReadContext&) {
             if (!value.present()) return;
             const std::string kind = value.choice({"curious", "random", "least-tried", "pig",
                                                    "pig-greedy", "count-bonus", "external"});
             if (kind == "external") {
               if (!section.has("name")) {
                 section.fail("an external explorer needs its name: {name: ...}");
               }
             } else {
               spec.explorer = agent::parse_explorer(kind);
             }
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         if (!spec.external_explorer.empty()) return YAML::Node("external");
         return YAML::Node(agent::explorer_name(spec.explorer));
       }},
      {.name = "name",
       .type = "text",
       .default_value = "none",
       .doc = "The external explorer's name (kind: external only, required there).",
       .read =
           [](const SpecNode& value, const SpecNode& section, ExperimentSpec& spec,
              const ReadContext&) {
             if (!value.present()) return;
             const SpecNode kind = section["kind"];
             if (!kind.yaml().IsScalar() || kind.yaml().Scalar() != "external") {
               value.fail("only an external explorer has a name (kind: external)");
             }
             spec.external_explorer = value.text();
             if (spec.external_explorer.empty()) value.fail("expected a non-empty name");
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         if (spec.external_explorer.empty()) return std::nullopt;
         return YAML::Node(spec.external_explorer);
       }},
      // gamma < 1 for value iteration to converge; delta > 0 for it to stop.
      {.name = "gamma",
       .type = "number",
       .default_value = number_text(defaults.value_iteration.gamma),
       .doc = "The curious explorer's discount in value iteration.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             if (value.present()) spec.value_iteration.gamma = value.number(0.0, 0.999);
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return number_node(spec.value_iteration.gamma);
       }},
      {.name = "delta",
       .type = "number",
       .default_value = number_text(defaults.value_iteration.delta),
       .doc = "Value iteration's stopping threshold.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             if (value.present()) spec.value_iteration.delta = value.number(1e-12, 1.0);
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return number_node(spec.value_iteration.delta);
       }},
      {.name = "solver",
       .type = "choice",
       .default_value = agent::solver_name(defaults.value_iteration.solver),
       .doc = "Value iteration from zero after every transition (full) or prioritized sweeping.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             if (!value.present()) return;
             spec.value_iteration.solver =
                 agent::parse_solver(value.choice({"full", "incremental"}));
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return YAML::Node(agent::solver_name(spec.value_iteration.solver));
       }},
  };
  return keys;
}

Keys<ExperimentSpec> make_reactive_keys() {
  Keys<ExperimentSpec> keys;
  // The parameters are the reactive layer's own table; ranges are its to check
  // (reactive::validate, with its reasons, once the section is read): here only that each
  // is a finite number.
  for (const reactive::ReactiveParameter& parameter : reactive::reactive_parameters()) {
    keys.push_back({.name = parameter.key,
                    .type = "number",
                    .default_value = "the robot's",
                    .doc = "A reactive parameter (src/reactive/reactive_config.h).",
                    .read =
                        [parameter](const SpecNode& value, const SpecNode&, ExperimentSpec& spec,
                                    const ReadContext&) {
                          if (value.present())
                            parameter.value(spec.world.reactive) = value.number(-kHuge, kHuge);
                        },
                    .write = [parameter](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
                      return number_node(reactive::parameter_value(spec.world.reactive, parameter));
                    }});
  }
  keys.push_back(
      {.name = "strict_constraints",
       .type = "boolean",
       .default_value = "false",
       .doc = "Adds the robot's strict rules to its constraints.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             if (value.present()) spec.strict_constraints = value.boolean();
             if (!spec.strict_constraints) return;
             const auto& robot = spec.world.robot;
             if (robot.strict_constraints.empty()) {
               value.fail("the robot '" + robot.name + "' has no strict rules");
             }
             for (const auto& rule : robot.strict_constraints) {
               spec.world.reactive.constraints.push_back(rule);
             }
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return YAML::Node(spec.strict_constraints);
       }});
  keys.push_back(
      {.name = "constraints",
       .type = "list of rules",
       .default_value = "[]",
       .doc = "Rules added to the robot's own.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             spec.added_constraints = read_constraints(value);
             for (const auto& rule : spec.added_constraints) {
               spec.world.reactive.constraints.push_back(rule);
             }
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return constraints_to_yaml(spec.added_constraints);
       },
       .shape = Shape::kItems,
       .children = [] { return trees_of(rule_keys()); }});
  return keys;
}

const Keys<ExperimentSpec>& reactive_keys() {
  static const Keys<ExperimentSpec> keys = make_reactive_keys();
  return keys;
}

// --- the spec ---------------------------------------------------------------------------

std::vector<reactive::BodyPartSpec> read_parts(const SpecNode& node) {
  std::vector<reactive::BodyPartSpec> parts;
  check_disjoint(node.entries());
  for (const auto& [name, joints] : node.entries()) {
    parts.push_back({name, joints.texts()});
    if (parts.back().joints.empty()) joints.fail("a part needs joints");
  }
  return parts;
}

// --- the parent agent -------------------------------------------------------------------

const Keys<ExperimentSpec>& interesting_keys() {
  static const agent::InterestingRule defaults;
  static const Keys<ExperimentSpec> keys = {
      {.name = "by",
       .type = "choice",
       .default_value = agent::interesting_by_name(defaults.by),
       .doc = "What makes a child's state-action interesting: its tries (the paper's most "
              "selected) or its intrinsic reward, when the parent begins.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             if (!value.present()) return;
             spec.hierarchy->interesting.by =
                 agent::parse_interesting_by(value.choice({"tries", "reward"}));
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return YAML::Node(agent::interesting_by_name(spec.hierarchy->interesting.by));
       }},
      {.name = "percentile",
       .type = "number",
       .default_value = number_text(defaults.percentile),
       .doc = "Interesting: at or above this percentile of the child's tries or rewards, and "
              "above their least.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             if (!value.present()) return;
             spec.hierarchy->interesting.percentile = value.number(0.0, 100.0);
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return number_node(spec.hierarchy->interesting.percentile);
       }},
  };
  return keys;
}

const Keys<ExperimentSpec>& hierarchy_keys() {
  static const Keys<ExperimentSpec> keys = {
      {.name = "children",
       .type = "list of agents",
       .default_value = "required",
       .doc = "The agents the parent coordinates, in its order (its state is their states').",
       .read =
           [](const SpecNode& value, const SpecNode& section, ExperimentSpec& spec,
              const ReadContext&) {
             if (!value.present()) section.fail("a hierarchy needs its children: [AGENT, ...]");
             spec.hierarchy->children = value.texts();
             std::set<std::string> seen;
             for (const std::string& child : spec.hierarchy->children) {
               bool known = false;
               for (const auto& agent : spec.agents) known = known || agent.name == child;
               if (!known) value.fail("no agent '" + child + "'");
               if (!seen.insert(child).second) value.fail("agent '" + child + "' twice");
             }
             if (spec.hierarchy->children.empty()) value.fail("expected at least one agent");
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return YAML::Node(spec.hierarchy->children);
       }},
      {.name = "interesting",
       .type = "map",
       .default_value = "by tries, at or above the 95th percentile",
       .doc = "How the children's interesting state-actions are chosen.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec,
              const ReadContext& context) { read_keys(interesting_keys(), value, spec, context); },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return write_keys(interesting_keys(), spec);
       },
       .shape = Shape::kSection,
       .children = [] { return trees_of(interesting_keys()); }},
      {.name = "explorer",
       .type = "choice",
       .default_value = "curious",
       .doc = "How the parent chooses its actions: curious or random.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             if (!value.present()) return;
             spec.hierarchy->explorer =
                 agent::parse_parent_explorer(value.choice({"curious", "random"}));
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return YAML::Node(agent::parent_explorer_name(spec.hierarchy->explorer));
       }},
      {.name = "hand",
       .type = "text",
       .default_value = "none",
       .doc = "The body whose position whole-body targets name (plan --target-hand).",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             if (!value.present()) return;
             spec.hierarchy->hand = value.text();
             if (spec.hierarchy->hand.empty()) value.fail("expected a body's name");
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         if (spec.hierarchy->hand.empty()) return std::nullopt;
         return YAML::Node(spec.hierarchy->hand);
       }},
      {.name = "start_after",
       .type = "whole number",
       .default_value = "each child's first full coverage",
       .doc = "The transitions every child makes before the parent begins.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             if (value.present()) spec.hierarchy->start_after = whole_in(value, kTransitionsRange);
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         if (!spec.hierarchy->start_after) return std::nullopt;
         return YAML::Node(*spec.hierarchy->start_after);
       },
       .range = kTransitionsRange},
  };
  return keys;
}

const Keys<ExperimentSpec>& top_keys() {
  static const ExperimentSpec defaults;
  static const Keys<ExperimentSpec> keys = {
      {.name = "name",
       .type = "text",
       .default_value = "required",
       .doc = "The experiment's name: summary.json's and the models' experiment.",
       .read =
           [](const SpecNode& value, const SpecNode& section, ExperimentSpec& spec,
              const ReadContext&) {
             if (!value.present()) section.fail("expected name: the experiment's name");
             spec.name = value.text();
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return YAML::Node(spec.name);
       }},
      {.name = "robot",
       .type = "text",
       .default_value = "required",
       .doc = "The robot description: a name in the robots folder, or a path.",
       .read =
           [](const SpecNode& value, const SpecNode& section, ExperimentSpec& spec,
              const ReadContext& context) {
             if (!value.present())
               section.fail("expected robot: a robot description (robots/NAME)");
             const std::string description =
                 robot_description_path(value.text(), context.robots_dir, context.folder);
             try {
               spec.world.robot = load_robot_description(description);
             } catch (const SpecError& e) {
               value.fail(e.what());
             }
             // The robot's reactive layer, which the spec's parts and reactive keys amend.
             spec.world.reactive = spec.world.robot.reactive;
             spec.world.reactive.parts = spec.world.robot.joint_groups;
             spec.world.reactive.constraints = spec.world.robot.constraints;
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return YAML::Node(spec.world.robot.folder);
       }},
      {.name = "scene",
       .type = "map",
       .default_value = "the robot alone",
       .doc = "What the world adds to the robot's model.",
       .read = [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec,
                  const ReadContext& context) { read_keys(scene_keys(), value, spec, context); },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return write_keys(scene_keys(), spec);
       },
       .shape = Shape::kSection,
       .children = [] { return trees_of(scene_keys()); }},
      {.name = "initial_positions_deg",
       .type = "map joint -> number",
       .default_value = "{}",
       .doc = "The starting pose, in degrees; joints not named start at 0.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             for (const auto& [joint, position] : value.entries()) {
               spec.world.initial_positions_deg.emplace_back(joint, position.number(-360.0, 360.0));
             }
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         YAML::Node initial(YAML::NodeType::Map);
         for (const auto& [joint, position] : spec.world.initial_positions_deg) {
           initial[joint] = number_node(position);
         }
         return initial;
       }},
      {.name = "parts",
       .type = "map part -> list of joints",
       .default_value = "the robot's joint_groups",
       .doc = "The reactive layer's body parts, each with its own attractor.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             spec.parts_given = value.present();
             if (spec.parts_given) spec.world.reactive.parts = read_parts(value);
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         YAML::Node parts(YAML::NodeType::Map);
         for (const auto& part : spec.world.reactive.parts) parts[part.name] = part.joints;
         return parts;
       }},
      {.name = "agents",
       .type = "map name -> agent",
       .default_value = "required",
       .doc = "The learners, one per body part.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec,
              const ReadContext& context) {
             for (const auto& [name, node] : value.entries()) {
               // An override that names an agent the spec has not (agents.head.explorer.kind)
               // makes an agent of nothing but that key: say so, not that joints are missing.
               if (node.yaml().IsMap() && !node.has("joints")) {
                 std::string known;
                 for (const auto& [other, entry] : value.entries()) {
                   if (entry.has("joints")) known += (known.empty() ? "" : ", ") + other;
                 }
                 if (known.empty()) node["joints"].fail("expected the joints the agent learns");
                 node.fail("no agent '" + name + "' in the spec (agents: " + known +
                           "); a new agent needs its joints");
               }
               experiments::AgentSpec agent;
               agent.name = name;
               read_keys(agent_keys(), node, agent, context);
               spec.agents.push_back(agent);
             }
             if (spec.agents.empty()) value.fail("expected at least one agent: {name: {...}}");
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         YAML::Node agents(YAML::NodeType::Map);
         for (const auto& agent : spec.agents) agents[agent.name] = write_keys(agent_keys(), agent);
         return agents;
       },
       .shape = Shape::kEntries,
       .children = [] { return trees_of(agent_keys()); }},
      {.name = "explorer",
       .type = "map",
       .default_value = "the curious explorer",
       .doc = "How every agent chooses its actions.",
       .read = [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec,
                  const ReadContext& context) { read_keys(explorer_keys(), value, spec, context); },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return write_keys(explorer_keys(), spec);
       },
       .shape = Shape::kSection,
       .children = [] { return trees_of(explorer_keys()); }},
      {.name = "transitions",
       .type = "whole number",
       .default_value = std::to_string(defaults.transitions),
       .doc = "The transitions each agent makes (a cap with until_covered or robot_seconds).",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             if (value.present()) spec.transitions = whole_in(value, kTransitionsRange);
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return YAML::Node(spec.transitions);
       },
       .range = kTransitionsRange},
      {.name = "seed",
       .type = "whole number",
       .default_value = std::to_string(defaults.seed),
       .doc = "Seeds the hardware's noise, the explorers and the state graphs' ties.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             if (value.present()) spec.seed = value.seed();
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return YAML::Node(spec.seed);
       },
       .range = kSeedRange},
      {.name = "schedule",
       .type = "choice",
       .default_value = experiments::schedule_name(defaults.schedule),
       .doc = "With several agents: lockstep (start together) or async.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             if (!value.present()) return;
             spec.schedule = experiments::parse_schedule(value.choice({"lockstep", "async"}));
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return YAML::Node(experiments::schedule_name(spec.schedule));
       }},
      {.name = "until_covered",
       .type = "boolean",
       .default_value = defaults.until_covered ? "true" : "false",
       .doc = "Each agent stops once it has tried each of its state-actions.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             if (value.present()) spec.until_covered = value.boolean();
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return YAML::Node(spec.until_covered);
       }},
      {.name = "robot_seconds",
       .type = "number",
       .default_value = "none",
       .doc = "A robot time budget per agent, in seconds.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             if (value.present()) spec.robot_seconds = number_in(value, kRobotSecondsRange);
           },
       // Only when set, so that a run without a budget stores the spec it always did.
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         if (spec.robot_seconds <= 0.0) return std::nullopt;
         return number_node(spec.robot_seconds);
       },
       .range = kRobotSecondsRange},
      {.name = "imperfection",
       .type = "number",
       .default_value = number_text(experiments::WorldSpec{}.imperfection),
       .doc = "Scales the hardware's imperfections together: 0 ideal, 1 the description's.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             if (value.present()) spec.world.imperfection = number_in(value, kImperfectionRange);
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return number_node(spec.world.imperfection);
       },
       .range = kImperfectionRange},
      {.name = "trajectory_hz",
       .type = "number",
       .default_value = number_text(defaults.trajectory_hz),
       .doc = "Samples of every joint per second of robot time in the run's trajectory.",
       .read =
           [](const SpecNode& value, const SpecNode& section, ExperimentSpec& spec,
              const ReadContext&) {
             if (value.present() && section.has("pose_interval_s")) {
               section["pose_interval_s"].fail("give trajectory_hz or pose_interval_s, not both");
             }
             if (value.present()) spec.trajectory_hz = value.number(0.01, 1000.0);
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return number_node(spec.trajectory_hz);
       }},
      // What specs of runs made before trajectories say (once a second); read, never
      // written: the filled spec says trajectory_hz.
      {.name = "pose_interval_s",
       .type = "number",
       .default_value = "none",
       .doc = "The older form of trajectory_hz, its inverse.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             if (value.present()) spec.trajectory_hz = 1.0 / value.number(0.01, 3600.0);
           },
       .write = [](const ExperimentSpec&) -> std::optional<YAML::Node> { return std::nullopt; }},
      {.name = "reactive",
       .type = "map",
       .default_value = "the robot's",
       .doc = "The reactive parameters over the robot's, and rules added to its own.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec,
              const ReadContext& context) {
             read_keys(reactive_keys(), value, spec, context);
             try {
               reactive::validate(spec.world.reactive);
             } catch (const std::invalid_argument& e) {
               value.fail(e.what());
             }
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return write_keys(reactive_keys(), spec);
       },
       .shape = Shape::kSection,
       .children = [] { return trees_of(reactive_keys()); }},
      {.name = "events",
       .type = "list",
       .default_value = "[]",
       .doc = "Body-proximity events to count, per agent.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec,
              const ReadContext& context) {
             for (const SpecNode& item : value.items()) {
               experiments::EventSpec event;
               read_keys(event_keys(), item, event, context);
               spec.events.push_back(event);
             }
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         YAML::Node events(YAML::NodeType::Sequence);
         for (const auto& event : spec.events) events.push_back(write_keys(event_keys(), event));
         return events;
       },
       .shape = Shape::kItems,
       .children = [] { return trees_of(event_keys()); }},
      {.name = "hierarchy",
       .type = "map",
       .default_value = "none",
       .doc = "A parent agent over some of the agents (the paper's section 4.4).",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec,
              const ReadContext& context) {
             if (!value.present()) return;
             spec.hierarchy.emplace();
             read_keys(hierarchy_keys(), value, spec, context);
             for (const auto& agent : spec.agents) {
               if (agent.name == experiments::kParentAgent) {
                 value.fail(std::string("an agent is named '") + experiments::kParentAgent +
                            "', the parent's name in a run's records");
               }
               bool child = false;
               for (const auto& name : spec.hierarchy->children)
                 child = child || name == agent.name;
               if (child && agent.growth) {
                 value.fail("agent '" + agent.name +
                            "' grows its state space; a parent needs "
                            "fixed ones");
               }
             }
             if (spec.schedule != experiments::Schedule::kLockstep) {
               value.fail("a parent agent needs schedule: lockstep");
             }
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         if (!spec.hierarchy) return std::nullopt;
         return write_keys(hierarchy_keys(), spec);
       },
       .shape = Shape::kSection,
       .children = [] { return trees_of(hierarchy_keys()); }},
      {.name = "disturbance",
       .type = "text",
       .default_value = "none",
       .doc = "The agent whose part moves on its own while planners are tried with a "
              "disturbance.",
       .read =
           [](const SpecNode& value, const SpecNode&, ExperimentSpec& spec, const ReadContext&) {
             if (!value.present()) return;
             spec.disturbance = value.text();
             bool known = false;
             for (const auto& agent : spec.agents) known = known || agent.name == spec.disturbance;
             if (!known) value.fail("no agent '" + spec.disturbance + "'");
           },
       .write = [](const ExperimentSpec& spec) -> std::optional<YAML::Node> {
         return spec.disturbance.empty() ? YAML::Node() : YAML::Node(spec.disturbance);
       }},
  };
  return keys;
}

// --- listing and comparing ----------------------------------------------------------------

void flatten(const std::vector<KeyTree>& trees, const std::string& prefix,
             std::vector<KeyDescription>& out) {
  for (const KeyTree& tree : trees) {
    KeyDescription description = tree.description;
    description.path = prefix + description.path;
    out.push_back(description);
    const std::string below = tree.shape == Shape::kEntries ? ".*."
                              : tree.shape == Shape::kItems ? ".N."
                                                            : ".";
    flatten(tree.children, description.path + below, out);
  }
}

bool same_value(const YAML::Node& a, const YAML::Node& b) {
  if (!a.IsDefined() || !b.IsDefined()) return a.IsDefined() == b.IsDefined();
  return YAML::Dump(a) == YAML::Dump(b);
}

// A map's value at `key`, undefined when it has none (yaml-cpp's missing-key node throws
// at every question but IsDefined).
YAML::Node value_at(const YAML::Node& map, const std::string& key) {
  if (!map.IsDefined() || !map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node value = map[key];
  return value.IsDefined() ? value : YAML::Node(YAML::NodeType::Undefined);
}

std::vector<std::string> entry_names(const YAML::Node& map) {
  std::vector<std::string> names;
  for (const auto& entry : map) names.push_back(entry.first.Scalar());
  return names;
}

void differ(const std::vector<KeyTree>& trees, const YAML::Node& a, const YAML::Node& b,
            const std::string& prefix, std::vector<std::string>& out) {
  for (const KeyTree& tree : trees) {
    const YAML::Node va = value_at(a, tree.description.path);
    const YAML::Node vb = value_at(b, tree.description.path);
    if (same_value(va, vb)) continue;
    const std::string path = prefix + tree.description.path;
    const std::size_t before = out.size();
    const bool maps = va.IsDefined() && vb.IsDefined() && va.IsMap() && vb.IsMap();
    const bool lists = va.IsDefined() && vb.IsDefined() && va.IsSequence() && vb.IsSequence();
    if (tree.shape == Shape::kSection && maps) {
      differ(tree.children, va, vb, path + ".", out);
    } else if (tree.shape == Shape::kEntries && maps && entry_names(va) == entry_names(vb)) {
      for (const std::string& name : entry_names(va)) {
        differ(tree.children, va[name], vb[name], path + "." + name + ".", out);
      }
    } else if (tree.shape == Shape::kItems && lists && va.size() == vb.size()) {
      for (std::size_t i = 0; i < va.size(); ++i) {
        differ(tree.children, va[i], vb[i], path + "." + std::to_string(i) + ".", out);
      }
    }
    // Whatever the keys beneath do not tell apart is this key's difference.
    if (out.size() == before) out.push_back(path);
  }
}

}  // namespace

std::vector<KeyDescription> spec_keys() {
  std::vector<KeyDescription> out;
  flatten(trees_of(top_keys()), "", out);
  return out;
}

std::vector<std::string> differing_keys(const ExperimentSpec& a, const ExperimentSpec& b) {
  std::vector<std::string> out;
  differ(trees_of(top_keys()), write_spec_keys(a), write_spec_keys(b), "", out);
  return out;
}

void read_spec_keys(const SpecNode& root, ExperimentSpec& spec, const ReadContext& context) {
  read_keys(top_keys(), root, spec, context);
}

YAML::Node write_spec_keys(const ExperimentSpec& spec) { return write_keys(top_keys(), spec); }

std::vector<reactive::LinearConstraint> read_constraints(const SpecNode& node) {
  std::vector<reactive::LinearConstraint> rules;
  std::set<std::string> names;
  for (const SpecNode& item : node.items()) {
    reactive::LinearConstraint rule;
    read_keys(rule_keys(), item, rule, {});
    if (!names.insert(rule.name).second) item["name"].fail("rule '" + rule.name + "' given twice");
    rules.push_back(rule);
  }
  return rules;
}

YAML::Node constraints_to_yaml(const std::vector<reactive::LinearConstraint>& rules) {
  YAML::Node out(YAML::NodeType::Sequence);
  for (const auto& rule : rules) out.push_back(write_keys(rule_keys(), rule));
  return out;
}

namespace {

std::vector<std::string> segments(const std::string& dotted) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (std::size_t dot = dotted.find('.'); dot != std::string::npos; dot = dotted.find('.', from)) {
    parts.push_back(dotted.substr(from, dot - from));
    from = dot + 1;
  }
  parts.push_back(dotted.substr(from));
  return parts;
}

bool matches(const std::vector<std::string>& pattern, const std::vector<std::string>& key) {
  if (pattern.size() != key.size()) return false;
  for (std::size_t i = 0; i < key.size(); ++i) {
    if (pattern[i] == "*") continue;
    if (pattern[i] == "N" && !key[i].empty() &&
        key[i].find_first_not_of("0123456789") == std::string::npos) {
      continue;
    }
    if (pattern[i] != key[i]) return false;
  }
  return true;
}

}  // namespace

bool is_spec_key(const std::string& dotted) {
  const std::vector<std::string> key = segments(dotted);
  for (const KeyDescription& description : spec_keys()) {
    if (matches(segments(description.path), key)) return true;
  }
  return false;
}

namespace {

// A bound: 10^9 for a large power of ten, else the number.
std::string bound_text(long double x, bool whole) {
  long double power = 1e6L;
  for (int exponent = 6; power <= x; ++exponent, power *= 10) {
    if (power == x) return "10^" + std::to_string(exponent);
  }
  if (!whole) return number_text(static_cast<double>(x));
  const bool negative = x < 0;
  std::string digits = std::to_string(static_cast<unsigned long long>(negative ? -x : x));
  if (negative) digits.insert(digits.begin(), '-');
  return digits;
}

}  // namespace

std::string range_text(const NumberRange& range) {
  if (std::isinf(range.lower) && std::isinf(range.upper)) return "";
  return bound_text(range.lower, range.whole) + " to " + bound_text(range.upper, range.whole);
}

std::optional<NumberRange> key_range(const std::string& dotted) {
  const std::vector<std::string> key = segments(dotted);
  for (const KeyDescription& description : spec_keys()) {
    if (matches(segments(description.path), key)) return description.range;
  }
  return std::nullopt;
}

}  // namespace curious::spec
