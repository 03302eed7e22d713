// A learned model as the evaluations find it in a run directory: the one reader that plan
// trials (plan_trials.h) and target trials (target_trials.h) share, so that both refuse the
// same mistakes with the same one-line messages.
#pragma once

#include <string>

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

// A shipped experiment's world by its scene ("alone", "table"), for a run of the same robot:
// a model is planned with on the robot it was learned on. Throws std::invalid_argument for
// another scene or another robot's world.
spec::ExperimentSpec shipped_world(const std::string& scene, const spec::ExperimentSpec& run_spec,
                                   const std::string& robots_dir);

}  // namespace curious::evaluation
