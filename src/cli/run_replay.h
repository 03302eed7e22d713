// A run as `curious render` replays it: its trajectory and its transitions' captions, read
// from its run database (or, for a run made before the database, its poses.csv), with the
// joint names of its world's robot.
#pragma once

#include <string>

#include "render/trajectory.h"
#include "render/video.h"
#include "spec/experiment_spec.h"

namespace curious::cli {

struct RunReplay {
  render::Trajectory trajectory;
  std::vector<render::CaptionedTransition> transitions;  // empty for a run without database
};

// Throws std::runtime_error (one line) for a run directory without a run, or a trajectory
// that does not fit the run's model.
RunReplay read_run_replay(const std::string& run_dir, const spec::ExperimentSpec& spec);

}  // namespace curious::cli
