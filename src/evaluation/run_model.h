// A learned model as the evaluations find it in a run directory: the one reader that plan
// trials (plan_trials.h) and target trials (target_trials.h) share, so that both refuse the
// same mistakes with the same one-line messages.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "agent/model_io.h"
#include "spec/experiment_spec.h"

namespace curious::evaluation {

// The model file of `agent` in `run_dir`: model_<agent>.json (a run of several agents)
// before model.json (a single agent's run). Throws std::invalid_argument for an empty
// directory name, std::runtime_error naming the directory when it is none or holds neither.
std::string find_model_file(const std::string& run_dir, const std::string& agent);

// The model file, or std::runtime_error with one line that starts with its path.
agent::LoadedModel load_model_file(const std::string& path);

// The spec of the run the model comes from (its spec.yaml, or its shipped experiment's).
spec::ExperimentSpec read_run_spec(const std::string& run_dir, const std::string& robots_dir);

// The imperfection the model was learned with (its metadata's "imperfection", 1 when it
// has none), so that plans are tried on the same robot. Throws std::runtime_error naming
// the file for a value that is not a number in [0, 10].
double model_imperfection(const agent::LoadedModel& loaded, const std::string& path);

// The worlds of the shipped experiments (spec::default_experiments_dir(), by file name) are
// found by what they hold, never by a name this code knows: a model is planned with on the
// robot it was learned on, so only the run's robot's worlds are offered.

// The shipped experiment of the run's robot whose scene is `scene`; of several, the one
// named like the run's experiment, else the one named like the scene, else the first. Throws std::invalid_argument naming the
// scenes there are, or the robot whose world it is.
spec::ExperimentSpec shipped_world(const std::string& scene, const spec::ExperimentSpec& run_spec,
                                   const std::string& robots_dir);

// The shipped experiment of the run's robot that has an agent of each of `agents`; of
// several, the first whose disturbance agent is `disturbance`, else the first. Unset when
// none has them all.
std::optional<spec::ExperimentSpec> shipped_world_with_agents(
    const spec::ExperimentSpec& run_spec, const std::vector<std::string>& agents,
    const std::string& disturbance, const std::string& robots_dir);

}  // namespace curious::evaluation
