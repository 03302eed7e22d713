// `curious render DIR --video FILE.mp4`: a run replayed as motion from its trajectory,
// rendered offscreen frame by frame and encoded by ffmpeg (Debian's) through a pipe, with
// the same caption the live viewer shows (transition, state and goal, ending, coverage).
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "render/renderer.h"
#include "render/trajectory.h"

namespace curious::render {

// One transition of one agent, as the caption tells it.
struct CaptionedTransition {
  std::string agent;
  int n = 0;  // 1-based, within the agent
  int state = 0, goal = 0, outcome = 0;
  std::string ending;                      // "settled", "timeout"
  double start_s = 0.0, duration_s = 0.0;  // robot time
  int state_actions_tried = 0;             // of the agent, this transition included
  int state_actions_total = 0;
};

// One agent's line of the caption at a moment.
struct AgentCaption {
  std::string agent;
  bool started = false;  // it has begun its first transition
  int n = 0, state = 0, goal = 0;
  bool under_way = false;   // else it holds its part (done, or waiting for the others)
  std::string last_ending;  // of its last ended transition; "" before the first
  int state_actions_tried = 0, state_actions_total = 0;
};
// The caption's two columns: what the live viewer and the videos show alike.
std::pair<std::string, std::string> caption_text(double robot_s,
                                                 const std::vector<AgentCaption>& agents);

// What the caption says at a moment of robot time: for each agent its transition under way
// (or its last), state and goal, how its last transition ended, its coverage.
class Captions {
 public:
  // `transitions` in any order; agents are listed in the order they first appear.
  explicit Captions(std::vector<CaptionedTransition> transitions);
  // Two columns, as Renderer::render_captioned takes them.
  std::pair<std::string, std::string> at(double robot_s) const;

 private:
  std::vector<std::string> agents_;
  std::vector<std::vector<CaptionedTransition>> by_agent_;  // by start time
};

struct VideoOptions {
  std::optional<double> from_s, to_s;  // robot time; default the trajectory's first and last
  std::optional<double> speed;         // robot seconds per video second; default below
  double fps = 30.0;
  int width = 960, height = 720;  // even: H.264 in yuv420p halves both for colour
  // Without --speed, the speed that fits [from, to] into at most this much video (and no
  // slower than real time): a default clip is a minute at most, minutes to render.
  double max_default_video_s = 60.0;
};

// What will be rendered: checked options with the defaults filled in.
struct VideoPlan {
  double from_s = 0.0, to_s = 0.0, speed = 1.0, fps = 30.0;
  int frames = 0;
  double video_s() const { return frames / fps; }
};

// Fills in and checks the options against the trajectory. Throws std::invalid_argument
// with one line for anything out of range: times outside the trajectory or not in order, a
// speed or frame rate not positive, a size that is odd or outside 16..4096, or a clip
// longer than an hour.
VideoPlan plan_video(const Trajectory& trajectory, const VideoOptions& options);

// Renders the plan's frames and pipes them to ffmpeg, which writes `path` (an .mp4, its
// directory made with missing parents, the file replaced if it exists). Prints progress lines to
// `log`. Throws std::runtime_error with one line when ffmpeg is missing or fails.
void write_video(Renderer& renderer, const Trajectory& trajectory, const Captions& captions,
                 const Camera& camera, const VideoPlan& plan, const std::string& path,
                 std::ostream& log);

// That `path` can be written as a video before anything is rendered: it ends in .mp4 and
// its directory exists or can be made (write_video makes it and its missing parents).
// Throws std::invalid_argument with one line.
void check_video_path(const std::string& path);

}  // namespace curious::render
