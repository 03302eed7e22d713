// `curious demo`: each body part through part of its range by the reactive layer (the
// robot description's demo moves), with what happened on the way, as lines of text.
#pragma once

#include <functional>
#include <ostream>

#include "exploration/world.h"

namespace curious::experiments {

// Told after every control tick which move is under way (the live viewer); returns false
// to stop the demo there, as closing the viewer's window does.
using DemoWatcher =
    std::function<bool(const reactive::ReactiveController& controller, const DemoMove& move)>;

// Returns the number of actions that timed out (0 when all went as expected). A watcher
// that stops it ends it after the tick, with a line that says so.
int run_demo(Rig& rig, std::ostream& out, const DemoWatcher& watch = {});

}  // namespace curious::experiments
