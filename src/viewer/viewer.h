// The live viewer of `curious explore --view` and `curious demo --view`: a GLFW window in
// which MuJoCo draws the robot as its encoders are, each moving part's attractor as a
// translucent ghost, the bodies whose envelopes touch something coloured, and a caption
// (transition, state and goal, ending, coverage). The mouse moves the camera as in
// MuJoCo's own viewer: left drag orbits, right drag pans, the wheel zooms. Closing the
// window asks the run to stop, as Ctrl-C does.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "exploration/world.h"
#include "robot/mjcf.h"

namespace curious::viewer {

// Throws std::runtime_error with one line when there is no display to open a window on:
// neither DISPLAY nor WAYLAND_DISPLAY is set. Checked before GLFW is initialised, so that
// no library message adds lines to it, and before anything runs.
void require_display();

// A part's attractor, drawn as a ghost of the robot with those joints there.
struct Ghost {
  std::vector<int> joints;  // robot joint indices
  std::vector<double> attractor_deg;
};

// What one frame shows besides the robot.
struct FrameInfo {
  std::vector<Ghost> ghosts;
  std::string labels, values;  // the caption's two columns, lines apart by '\n'
};

class Viewer {
 public:
  // Opens the window for the world's model. `joint_names` are the robot's joints in the
  // order positions come in. Throws std::runtime_error (one line) when no window can be
  // opened (require_display first).
  Viewer(const robot::MjcfSource& model, const std::vector<std::string>& joint_names,
         const std::optional<experiments::CameraView>& camera, const std::string& title);
  ~Viewer();
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;

  // After a control tick: handles the window's events and, at most 30 times a second of
  // wall time, draws the robot at `q_deg` with `touching` (pairs of body names whose
  // envelopes overlap) coloured. Returns false once the window was closed.
  bool update(std::span<const double> q_deg,
              const std::vector<std::pair<std::string, std::string>>& touching,
              const FrameInfo& info);
  bool closed() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace curious::viewer
