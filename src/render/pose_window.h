// Which moments of a run a picture or a video shows: a window of robot time, and for a
// composite its poses in it, either one every T seconds (the paper's Figure 8: "every
// 30 s or so over the first hour") or a count spread evenly over the window.
//
// Units: robot time in seconds, as the trajectory records it. Errors: std::invalid_argument
// with one line naming the option by its field name (from_s, to_s, every_s, max_poses),
// so that a caller can say it in its own terms (the CLI's flags).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "render/trajectory.h"

namespace curious::render {

// A window as asked for; unset ends are the trajectory's first and last samples.
struct WindowRequest {
  std::optional<double> from_s{}, to_s{};
};

// A window as shown: within the trajectory, from_s < to_s.
struct TimeWindow {
  double from_s = 0.0, to_s = 0.0;
  // The window asked for ended after the run's last sample and was cut there (a run
  // shorter than the window: a 600-transition run asked for its first hour).
  bool cut_at_end = false;
};

// The window shown for `request`. Throws for a negative or non-finite end, from_s not
// before to_s, from_s beyond the trajectory's last sample, a window that ends before its
// first sample, or an empty trajectory. A window starting before the first sample starts
// at it (a run's trajectory starts a tick after 0); one ending after the last is cut there.
TimeWindow resolve_window(const Trajectory& trajectory, const WindowRequest& request);

struct PoseSelection {
  WindowRequest window{};
  // One pose every this many seconds of robot time, from the start asked for (else the
  // first sample) to the window's end: the row nearest each moment (the earlier of two as near)
  // among the rows inside the window. Unset: max_poses rows spread evenly over the window's rows,
  // its first and last included.
  std::optional<double> every_s{};
  int max_poses = 200;
};

struct SelectedPoses {
  TimeWindow window;
  std::optional<double> every_s{};
  std::vector<std::size_t> rows;            // trajectory rows, in time order (a row may repeat)
  std::size_t first_row = 0, last_row = 0;  // the window's first and last trajectory rows
};

// At most this many poses for every_s: past a few thousand a composite is solid and
// takes hours.
inline constexpr std::size_t kMaxEveryPoses = 5000;

// The poses a composite draws and the heights measure. Throws as resolve_window, and for
// an every_s not positive and finite or giving more than kMaxEveryPoses poses, a
// max_poses below 1.
SelectedPoses select_poses(const Trajectory& trajectory, const PoseSelection& selection);

}  // namespace curious::render
