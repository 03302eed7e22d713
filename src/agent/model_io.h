// Reading and writing a learned model as a JSON file ("curious-model", version 2; the
// format is documented in docs/model-format.md).
//
// The file holds the state space (samples, k), the TransitionModel (per state-action goal,
// tries, outcome bins, reward; per state visits), an agent name and caller metadata (e.g.
// joint names and ranges in degrees) that this layer stores without interpreting.
// Problems with a file throw std::runtime_error with one line naming the file.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "agent/state_space.h"
#include "agent/transition_model.h"

namespace curious::agent {

struct LoadedModel {
  std::string agent;
  nlohmann::json metadata;
  TransitionModel model;

  const StateSpace& space() const { return model.space(); }
};

// Writes atomically: a temporary file in the same directory, renamed over `path`, so a
// reader never sees half a file and a failed write leaves an existing file intact.
void save_model(const std::string& path, const std::string& agent, const TransitionModel& model,
                const nlohmann::json& metadata = nlohmann::json::object());

LoadedModel load_model(const std::string& path);

// The in-memory forms behind save_model/load_model; `source` names the origin in errors.
nlohmann::json model_to_json(const std::string& agent, const TransitionModel& model,
                             const nlohmann::json& metadata);
LoadedModel model_from_json(const nlohmann::json& j, const std::string& source);

}  // namespace curious::agent
