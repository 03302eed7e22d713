// A spec wired into a run: the exploration's options, what the run database records about
// the run, and the events to count. What `curious explore` and Python's curious.explore
// share, so that both write the same run directory.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "exploration/body_events.h"
#include "exploration/exploration.h"
#include "exploration/world.h"
#include "spec/experiment_spec.h"

namespace curious::spec {

// What the spec says of the exploration itself, with the filled spec among the run's
// files (spec.yaml). An external explorer is made as an agent::RecordedExplorer, which
// replays a record but cannot choose: whoever runs such a spec sets make_explorer.
experiments::ExplorationOptions exploration_options(const ExperimentSpec& spec);

// The run's default explorer as records give it (explorer.kind): the built-in kind's, or
// the external one's.
std::string default_explorer_label(const ExperimentSpec& spec);
// The explorer of one of the spec's agents: its own (agents.NAME.explorer.kind) or the run's.
std::string agent_explorer_label(const ExperimentSpec& spec, const experiments::AgentSpec& agent);
// What explores in the run, for records and reports that name one: the explorer every agent
// has, or "mixed (torso curious, left_arm random, right_arm random)" when agents differ.
std::string explorer_label(const ExperimentSpec& spec);

// What a run database records about its run (docs/run-format.md, "meta").
std::vector<std::pair<std::string, std::string>> run_meta(const ExperimentSpec& spec,
                                                          const experiments::Rig& rig);

// The spec's events, counted on the rig's geometric model; none: no observer.
std::unique_ptr<experiments::BodyEventObserver> event_observer(const ExperimentSpec& spec,
                                                               const experiments::Rig& rig);

// This build's version, as run databases record it: the project's and its git commit.
const char* software_version();

}  // namespace curious::spec
