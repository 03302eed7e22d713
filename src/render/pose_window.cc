#include "render/pose_window.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace curious::render {
namespace {

std::string seconds(double s) {
  std::ostringstream text;
  text << s;
  return text.str();
}

void check_end(const std::optional<double>& value, const char* name) {
  if (!value) return;
  if (!std::isfinite(*value)) throw std::invalid_argument(std::string(name) + " is not a number");
  if (*value < 0.0) {
    throw std::invalid_argument(std::string(name) + " " + seconds(*value) +
                                " s is outside the run's trajectory: negative, robot time "
                                "starts at 0");
  }
}

// `count` of the rows first..last spread evenly, both included.
std::vector<std::size_t> evenly_spaced(std::size_t first, std::size_t last, std::size_t count) {
  const std::size_t rows = last - first + 1;
  count = std::min(count, rows);
  if (count == 1) return {last};
  std::vector<std::size_t> indices;
  for (std::size_t i = 0; i < count; ++i) {
    indices.push_back(first + static_cast<std::size_t>(std::llround(
                                  static_cast<double>(i) * static_cast<double>(rows - 1) /
                                  static_cast<double>(count - 1))));
  }
  return indices;
}

}  // namespace

TimeWindow resolve_window(const Trajectory& trajectory, const WindowRequest& request) {
  if (trajectory.size() == 0) throw std::invalid_argument("the run has no trajectory samples");
  check_end(request.from_s, "from_s");
  check_end(request.to_s, "to_s");
  const double first = trajectory.robot_s.front(), last = trajectory.robot_s.back();
  if (request.from_s && request.to_s && !(*request.from_s < *request.to_s)) {
    throw std::invalid_argument("to_s must be after from_s (" + seconds(*request.from_s) +
                                " s to " + seconds(*request.to_s) + " s)");
  }
  if (request.from_s && *request.from_s > last) {
    throw std::invalid_argument("from_s " + seconds(*request.from_s) +
                                " s is outside the run's trajectory: beyond its end, " +
                                seconds(last) + " s");
  }
  if (request.to_s && *request.to_s < first) {
    throw std::invalid_argument("to_s " + seconds(*request.to_s) +
                                " s is outside the run's trajectory: before its first pose, at " +
                                seconds(first) + " s");
  }
  TimeWindow window;
  window.from_s = std::max(request.from_s.value_or(first), first);
  window.to_s = std::min(request.to_s.value_or(last), last);
  window.cut_at_end = request.to_s && *request.to_s > last;
  if (!(window.from_s < window.to_s)) {
    // A one-sample trajectory, or a window the size of the gap between two samples.
    throw std::invalid_argument("the window " + seconds(window.from_s) + " s to " +
                                seconds(window.to_s) + " s of the run (from_s to to_s) is empty");
  }
  return window;
}

SelectedPoses select_poses(const Trajectory& trajectory, const PoseSelection& selection) {
  SelectedPoses selected;
  selected.window = resolve_window(trajectory, selection.window);
  const auto& times = trajectory.robot_s;
  const auto begin = std::lower_bound(times.begin(), times.end(), selected.window.from_s);
  const auto end = std::upper_bound(times.begin(), times.end(), selected.window.to_s);
  if (begin == end) {
    throw std::invalid_argument("the window " + seconds(selected.window.from_s) + " s to " +
                                seconds(selected.window.to_s) +
                                " s (from_s to to_s) holds no pose of the run");
  }
  const auto first = static_cast<std::size_t>(begin - times.begin());
  const auto last = static_cast<std::size_t>(end - times.begin()) - 1;
  selected.first_row = first;
  selected.last_row = last;
  if (!selection.every_s) {
    if (selection.max_poses < 1) throw std::invalid_argument("max_poses must be at least 1");
    selected.rows = evenly_spaced(first, last, static_cast<std::size_t>(selection.max_poses));
    return selected;
  }
  const double every = *selection.every_s;
  if (!(std::isfinite(every) && every > 0.0)) {
    throw std::invalid_argument("every_s must be a positive number of seconds");
  }
  // Counted from the start asked for: "every 30 s from 0" means 0, 30, 60, ... even
  // though the trajectory's first sample is a tick later.
  const double start = selection.window.from_s.value_or(selected.window.from_s);
  const double span = selected.window.to_s - start;
  const double count = std::floor(span / every) + 1.0;
  if (count > static_cast<double>(kMaxEveryPoses)) {
    throw std::invalid_argument("every_s " + seconds(every) + " s gives " + seconds(count) +
                                " poses over the window; at most " +
                                std::to_string(kMaxEveryPoses));
  }
  selected.every_s = every;
  for (std::size_t k = 0; k < static_cast<std::size_t>(count); ++k) {
    // Each moment from the start, not by adding: no drift over thousands of steps.
    const double t = start + static_cast<double>(k) * every;
    const auto after = std::lower_bound(times.begin() + static_cast<std::ptrdiff_t>(first),
                                        times.begin() + static_cast<std::ptrdiff_t>(last) + 1, t);
    std::size_t row = static_cast<std::size_t>(after - times.begin());
    if (row > last) {
      row = last;
    } else if (row > first && t - times[row - 1] <= times[row] - t) {
      row -= 1;
    }
    selected.rows.push_back(row);
  }
  return selected;
}

}  // namespace curious::render
