// Robot descriptions as data: robots/NAME/robot.yaml (docs/spec-format.md, "Robot
// descriptions"). Reading one checks its types and ranges; its names are checked against
// the model when a spec that uses it is read (experiment_spec.h).
#pragma once

#include <string>

#include "exploration/world.h"
#include "spec/spec_node.h"

namespace curious::spec {

// The folder of shipped robot descriptions: $CURIOUS_ROBOTS if set, else the source
// tree's robots/.
std::string default_robots_dir();

// Where a spec's `robot:` value points: a bare name is a folder of `robots_dir`;
// anything with a '/' is a folder (or its robot.yaml) relative to `relative_to`.
std::string robot_description_path(const std::string& reference, const std::string& robots_dir,
                                   const std::string& relative_to);

// Reads a description (a robot.yaml, or the folder holding one). Throws SpecError.
experiments::RobotDescription load_robot_description(const std::string& path);

// Fails at the first joint that is in two of `groups` (joint groups, body parts).
void check_disjoint(const std::vector<std::pair<std::string, SpecNode>>& groups);

// The reactive parameters a description or a spec gives (reactive::reactive_parameters()
// names), over `config`; other keys of `node` are the caller's (`extra_keys`).
void read_reactive_parameters(const SpecNode& node, reactive::ReactiveConfig& config,
                              const std::vector<std::string>& extra_keys = {});
YAML::Node reactive_parameters_to_yaml(const reactive::ReactiveConfig& config);

}  // namespace curious::spec
