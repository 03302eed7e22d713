#include "spec/spec_run.h"

#include <nlohmann/json.hpp>

#include "reactive/reactive_config.h"
#include "spec/spec_node.h"

namespace curious::spec {

std::string default_explorer_label(const ExperimentSpec& spec) {
  return spec.external_explorer.empty() ? agent::explorer_name(spec.explorer)
                                        : spec.external_explorer;
}

std::string agent_explorer_label(const ExperimentSpec& spec, const experiments::AgentSpec& agent) {
  return agent.explorer ? agent::explorer_name(*agent.explorer) : default_explorer_label(spec);
}

std::string explorer_label(const ExperimentSpec& spec) {
  std::string each;
  bool mixed = false;
  for (const auto& agent : spec.agents) {
    const std::string label = agent_explorer_label(spec, agent);
    mixed = mixed || label != agent_explorer_label(spec, spec.agents.front());
    each += (each.empty() ? "" : ", ") + agent.name + " " + label;
  }
  if (!mixed) return agent_explorer_label(spec, spec.agents.front());
  return "mixed (" + each + ")";
}

experiments::ExplorationOptions exploration_options(const ExperimentSpec& spec) {
  experiments::ExplorationOptions options;
  options.experiment = spec.name;
  options.explorer = spec.explorer;
  if (!spec.external_explorer.empty()) {
    options.make_explorer = [name = spec.external_explorer](const agent::StateSpace& space,
                                                            std::uint64_t, int) {
      return std::make_unique<agent::RecordedExplorer>(space, name);
    };
  }
  options.value_iteration = spec.value_iteration;
  options.transitions = spec.transitions;
  options.seed = spec.seed;
  options.schedule = spec.schedule;
  options.hierarchy = spec.hierarchy;
  options.until_covered = spec.until_covered;
  options.robot_seconds = spec.robot_seconds;
  options.trajectory_hz = spec.trajectory_hz;
  options.extra_files = {{"spec.yaml", spec_to_yaml(spec)}};
  return options;
}

std::unique_ptr<experiments::BodyEventObserver> event_observer(const ExperimentSpec& spec,
                                                               const experiments::Rig& rig) {
  if (spec.events.empty()) return nullptr;
  std::vector<std::string> names;
  for (const auto& agent : spec.agents) names.push_back(agent.name);
  return std::make_unique<experiments::BodyEventObserver>(*rig.controller, spec.events, names);
}

std::vector<std::pair<std::string, std::string>> run_meta(const ExperimentSpec& spec,
                                                          const experiments::Rig& rig) {
  nlohmann::json agents = nlohmann::json::array(), joints = nlohmann::json::array(),
                 reactive = nlohmann::json::object();
  for (const auto& agent : spec.agents) agents.push_back(agent.name);
  for (const auto& joint : rig.robot->joints()) joints.push_back(joint.name);
  for (const auto& parameter : reactive::reactive_parameters()) {
    reactive[parameter.key] = reactive::parameter_value(spec.world.reactive, parameter);
  }
  return {{"spec", spec_to_yaml(spec)},
          {"experiment", spec.name},
          {"explorer", explorer_label(spec)},
          {"seed", std::to_string(spec.seed)},
          {"tie_rule", agent::tie_rule_name(spec.agents[0].ties)},
          {"transitions", std::to_string(spec.transitions)},
          {"schedule", experiments::schedule_name(spec.schedule)},
          {"until_covered", spec.until_covered ? "true" : "false"},
          {"imperfection", number_text(spec.world.imperfection)},
          {"model_file", spec.world.robot.mjcf_path},
          {"reactive_config", reactive.dump()},
          {"agents", agents.dump()},
          {"joints", joints.dump()},
          {"software_version", software_version()}};
}

const char* software_version() { return CURIOUS_VERSION; }

}  // namespace curious::spec
