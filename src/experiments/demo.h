// `curious demo`: each body part through part of its range by the reactive layer (the
// robot description's demo moves), with what happened on the way, as lines of text.
#pragma once

#include <ostream>

#include "experiments/world.h"

namespace curious::experiments {

// Returns the number of actions that timed out (0 when all went as expected).
int run_demo(Rig& rig, std::ostream& out);

}  // namespace curious::experiments
