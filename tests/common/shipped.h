// The shipped specs (experiments/*.yaml) as tests use them: the paper's two experiments,
// their worlds and their agents, read the way `curious explore --experiment` reads them.
#pragma once

#include <cstdint>
#include <string>

#include "exploration/world.h"
#include "spec/experiment_spec.h"

namespace curious::testing_support {

// "single-arm" or "table".
inline spec::ExperimentSpec shipped(const std::string& experiment) {
  return spec::load_experiment_spec(spec::shipped_spec_path(experiment));
}

inline experiments::Rig shipped_rig(const std::string& experiment, std::uint64_t seed = 1) {
  return experiments::make_rig(shipped(experiment).world, seed);
}

inline experiments::AgentSpec shipped_agent(const std::string& experiment,
                                            const std::string& agent) {
  for (const auto& spec : shipped(experiment).agents) {
    if (spec.name == agent) return spec;
  }
  throw std::invalid_argument("no agent '" + agent + "' in " + experiment);
}

}  // namespace curious::testing_support
