// compare-planners --record-trials: each recorded trial's motion as a directory that
// `curious render` replays like a run (its world's spec.yaml and a poses.csv,
// render/trajectory.h), one per model, planner and scenario:
//   OUT/trials/model<i>-<planner>[-cost<c>]-<scenario>-trial<t>/
// where i counts the models from 0 as --model gives them, <planner> is its name (mdp with
// an off-plan cost c > 0 gets -cost<c>), <scenario> the result's and t the pair's index
// (planners.json's `pair`). Beside spec.yaml and poses.csv, trial.json holds what the name
// says: {"model": i, "planner": name, "off_plan_cost": c (0 but for mdp at a cost),
// "scenario", "pair": t}. A pair skipped for every planner (no valid goal) has no trial
// and so no directory. Robot time is the world's clock: each trial starts where the arm
// reached its start state.
#pragma once

#include <ostream>
#include <string>

#include "evaluation/planner_comparison.h"

namespace curious::cli {

// Writes every recorded trial of `comparison` under out_dir/trials and prints each
// directory written, one a line. Throws std::runtime_error naming the path it cannot
// write or the model run whose spec.yaml is missing.
void write_trial_recordings(const evaluation::PlannerComparison& comparison,
                            const std::string& out_dir, std::ostream& out);

}  // namespace curious::cli
