// The trajectory as a run records it, and as a plan trial does: every joint (the robot's
// order, as the controller reads them, degrees) once per interval of robot time, on the
// first control tick at or after each multiple of the interval, so that a replay
// interpolates between samples no further apart than it. The next sample's time is part
// of a run's checkpoint (next_s, set_next_s): a resumed run samples at the same ticks as an
// uninterrupted one.
#pragma once

#include <utility>
#include <vector>

#include "reactive/controller.h"
#include "run_store/run_database.h"

namespace curious::experiments {

class PoseRecorder {
 public:
  // Samples from the controller's robot time now on; rate_hz > 0 (the caller's to check).
  PoseRecorder(const reactive::ReactiveController& controller, double rate_hz)
      : controller_(controller), interval_s_(1.0 / rate_hz), next_s_(controller.robot().time_s()) {}

  // After a control tick: keeps a sample when its time has come.
  void record() {
    const double now = controller_.robot().time_s();
    if (now + 1e-9 < next_s_) return;
    next_s_ += interval_s_;
    pending_.push_back(
        {now, {controller_.positions_deg().begin(), controller_.positions_deg().end()}});
  }
  // The samples kept since the last take, in order.
  std::vector<PoseRow> take() { return std::exchange(pending_, {}); }
  double next_s() const { return next_s_; }
  void set_next_s(double next_s) { next_s_ = next_s; }

 private:
  const reactive::ReactiveController& controller_;
  double interval_s_;
  double next_s_;
  std::vector<PoseRow> pending_;
};

}  // namespace curious::experiments
