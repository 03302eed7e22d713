// The spec's keys, each described once: its dotted path, type, default and a one-line doc,
// with how it is read into an ExperimentSpec and written out of one. Reading a spec
// (experiment_spec.h), writing the filled spec.yaml, listing the keys and comparing two
// specs key by key all come from this one table, so no key is listed twice;
// docs/spec-format.md documents exactly these keys (tests/spec/spec_keys_test.cc checks it).
//
// Paths are dotted as --set names them. In descriptions, `*` stands for every entry of a
// map (agents.*.k) and `N` for every item of a list (events.N.distance_m); differing_keys
// names the entry or the index itself (agents.right_arm.k, events.0.distance_m).
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

#include "reactive/reactive_config.h"
#include "spec/spec_node.h"

namespace curious::spec {

struct ExperimentSpec;

// The values a numeric key takes, bounds included: what the key's reading checks, and what
// a front end that takes the value by another road (the CLI's --transitions) checks too,
// so that both refuse the same values. long double: a seed's bound is exact in it.
struct NumberRange {
  long double lower = 0;
  long double upper = 0;
  bool whole = false;  // only whole numbers
};

struct KeyDescription {
  std::string path;           // "explorer.gamma", "agents.*.k", "events.N.name"
  std::string type;           // "number", "text", "map", "list", ...
  std::string default_value;  // what an absent key means: "0.9", "required", "none"
  std::string doc;            // one line
  std::optional<NumberRange> range = std::nullopt;  // the numbers it takes, when it has a range
};

// Every key, parents before their children, in the order spec.yaml writes them.
std::vector<KeyDescription> spec_keys();

// Whether `dotted` names a key of the table (agents.right_arm.k matches agents.*.k,
// events.0.name matches events.N.name), as --set would take it.
bool is_spec_key(const std::string& dotted);

// The range as people read it, "1 to 10^9" (a large power of ten as such), "0.001 to 360";
// "" when both bounds are infinite (any number).
std::string range_text(const NumberRange& range);

// The range of the key `dotted` names (as is_spec_key matches it); nullopt when it names no
// key or one without a range.
std::optional<NumberRange> key_range(const std::string& dotted);

// The dotted paths of the keys whose filled values differ between `a` and `b`, in the
// table's order: the deepest key that tells them apart (agents.right_arm.k), or a list or
// map whose entries differ in number or names (agents, events). Empty exactly when both
// write the same spec.yaml.
std::vector<std::string> differing_keys(const ExperimentSpec& a, const ExperimentSpec& b);

// What reading needs besides the tree: the folder relative paths resolve from (the spec
// file's own), and where bare robot names are looked up.
struct ReadContext {
  std::string folder;
  std::string robots_dir;
};

// Reads every key of `root` into `spec` with each key's own checks (unknown keys, types,
// ranges, references between keys); the checks against the robot's model come after, in
// experiment_spec.cc. Throws SpecError naming the file, the line and the key.
void read_spec_keys(const SpecNode& root, ExperimentSpec& spec, const ReadContext& context);

// The spec's every key with defaults filled in, as a YAML map in the table's order.
YAML::Node write_spec_keys(const ExperimentSpec& spec);

// Rules as descriptions and specs write them: {name, terms: {joint: coefficient}, offset,
// active_above: {joint, deg}} (the keys of reactive.constraints.N).
std::vector<reactive::LinearConstraint> read_constraints(const SpecNode& node);
YAML::Node constraints_to_yaml(const std::vector<reactive::LinearConstraint>& rules);

}  // namespace curious::spec
