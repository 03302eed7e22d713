// `curious demo`: each arm, then the torso, through part of its range by the reactive
// layer, with what happened on the way, as lines of text.
#pragma once

#include <ostream>

#include "experiments/icub_rig.h"

namespace curious::experiments {

// Returns the number of actions that timed out (0 when all went as expected).
int run_demo(Rig& rig, std::ostream& out);

}  // namespace curious::experiments
