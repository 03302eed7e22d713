#include "render/video.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "common/directories.h"

extern char** environ;

namespace curious::render {
namespace {

namespace fs = std::filesystem;

// An hour of video is 108 000 frames at 30 fps: far beyond what a clip of a run is for,
// and hours of software rendering.
constexpr double kMaxVideoS = 3600.0;

std::string seconds_text(double s) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << s;
  return out.str();
}

// The ffmpeg child with its stdin a pipe we write raw RGB frames into. Started with
// posix_spawnp, not a shell, so that no path needs quoting.
class Encoder {
 public:
  Encoder(const std::string& path, int width, int height, double fps) {
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) {
      throw std::runtime_error(std::string("cannot make a pipe for ffmpeg: ") +
                               std::strerror(errno));
    }
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    std::ostringstream rate;
    rate << std::setprecision(10) << fps;
    std::vector<std::string> args = {
        "ffmpeg",   "-nostdin", "-hide_banner", "-loglevel", "error",      "-y",       "-f",
        "rawvideo", "-pix_fmt", "rgb24",        "-s",        size,         "-r",       rate.str(),
        "-i",       "-",        "-c:v",         "libx264",   "-preset",    "veryfast", "-crf",
        "20",       "-pix_fmt", "yuv420p",      "-movflags", "+faststart", path};
    std::vector<char*> argv;
    for (std::string& arg : args) argv.push_back(arg.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
    const int rc = posix_spawnp(&pid_, "ffmpeg", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[0]);
    if (rc != 0) {
      ::close(fds[1]);
      throw std::runtime_error(
          "cannot run ffmpeg (" + std::string(std::strerror(rc)) +
          "); it is Debian's package ffmpeg, installed by scripts/install-deps.sh");
    }
    fd_ = fds[1];
  }
  Encoder(const Encoder&) = delete;
  Encoder& operator=(const Encoder&) = delete;
  ~Encoder() {
    if (fd_ >= 0) ::close(fd_);
    if (pid_ > 0) {
      int status = 0;
      waitpid(pid_, &status, 0);
    }
  }

  // False when ffmpeg has gone (it said why on stderr).
  bool write(const std::vector<std::uint8_t>& bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      done += static_cast<std::size_t>(n);
    }
    return true;
  }

  // Closes the pipe and waits: ffmpeg's exit status.
  int finish() {
    ::close(fd_);
    fd_ = -1;
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
};

}  // namespace

Captions::Captions(std::vector<CaptionedTransition> transitions) {
  for (CaptionedTransition& t : transitions) {
    auto found = std::find(agents_.begin(), agents_.end(), t.agent);
    if (found == agents_.end()) {
      agents_.push_back(t.agent);
      by_agent_.emplace_back();
      found = agents_.end() - 1;
    }
    by_agent_[static_cast<std::size_t>(found - agents_.begin())].push_back(std::move(t));
  }
  for (auto& list : by_agent_) {
    std::stable_sort(list.begin(), list.end(),
                     [](const auto& a, const auto& b) { return a.start_s < b.start_s; });
  }
}

std::pair<std::string, std::string> caption_text(double robot_s,
                                                 const std::vector<AgentCaption>& agents) {
  std::ostringstream labels, values;
  labels << "robot time";
  values << std::fixed << std::setprecision(1) << robot_s << " s";
  for (const AgentCaption& a : agents) {
    labels << "\n" << a.agent;
    if (!a.started) {
      values << "\nbefore its first transition";
      continue;
    }
    values << "\ntransition " << a.n << ": state " << a.state << " -> goal " << a.goal
           << ", last ended " << (a.last_ending.empty() ? "-" : a.last_ending) << ", tried "
           << a.state_actions_tried << "/" << a.state_actions_total << " state-actions"
           << (a.under_way ? "" : " (holding)");
  }
  return {labels.str(), values.str()};
}

std::pair<std::string, std::string> Captions::at(double robot_s) const {
  std::vector<AgentCaption> agents;
  for (std::size_t a = 0; a < agents_.size(); ++a) {
    const auto& list = by_agent_[a];
    const auto after =
        std::upper_bound(list.begin(), list.end(), robot_s,
                         [](double t, const CaptionedTransition& row) { return t < row.start_s; });
    AgentCaption caption;
    caption.agent = agents_[a];
    if (after != list.begin()) {
      const CaptionedTransition& now = *(after - 1);
      caption.started = true;
      caption.n = now.n;
      caption.state = now.state;
      caption.goal = now.goal;
      caption.under_way = robot_s < now.start_s + now.duration_s;
      // The ending of the transition under way is not known yet at that moment: the caption
      // tells the last one that had ended, and the coverage up to it.
      const CaptionedTransition* ended =
          caption.under_way ? (after - 1 == list.begin() ? nullptr : &*(after - 2)) : &now;
      if (ended != nullptr) {
        caption.last_ending = ended->ending;
        caption.state_actions_tried = ended->state_actions_tried;
      }
      caption.state_actions_total = now.state_actions_total;
    }
    agents.push_back(std::move(caption));
  }
  return caption_text(robot_s, agents);
}

void check_video_path(const std::string& path) {
  const fs::path p(path);
  if (p.extension() != ".mp4") {
    throw std::invalid_argument("video path '" + path + "': the file must end in .mp4");
  }
  // A missing directory is made when the video is written (as mkdir -p); a file in the
  // way is refused now.
  if (const std::string obstacle = common::directory_obstacle(p.parent_path().string());
      !obstacle.empty()) {
    throw std::invalid_argument("video path '" + path + "': " + obstacle);
  }
  std::error_code error;
  if (fs::is_directory(p, error)) {
    throw std::invalid_argument("video path '" + path + "' is a directory");
  }
}

VideoPlan plan_video(const Trajectory& trajectory, const VideoOptions& options) {
  if (trajectory.size() == 0) throw std::invalid_argument("the run has no trajectory samples");
  const double first = trajectory.robot_s.front(), last = trajectory.robot_s.back();
  std::ostringstream bounds;
  bounds << '[' << seconds_text(first) << ", " << seconds_text(last) << "] s";
  const std::string range = bounds.str();
  VideoPlan plan;
  plan.from_s = options.from_s.value_or(first);
  plan.to_s = options.to_s.value_or(last);
  if (!std::isfinite(plan.from_s) || plan.from_s < first - 1e-9 || plan.from_s > last) {
    throw std::invalid_argument("from_s " + seconds_text(plan.from_s) +
                                " is outside the run's trajectory, " + range);
  }
  if (!std::isfinite(plan.to_s) || plan.to_s > last + 1e-9 || plan.to_s < first) {
    throw std::invalid_argument("to_s " + seconds_text(plan.to_s) +
                                " is outside the run's trajectory, " + range);
  }
  if (!(plan.to_s > plan.from_s)) {
    throw std::invalid_argument("to_s must be after from_s (" + seconds_text(plan.from_s) +
                                " s to " + seconds_text(plan.to_s) + " s)");
  }
  if (!(std::isfinite(options.fps) && options.fps >= 1.0 && options.fps <= 120.0)) {
    throw std::invalid_argument("fps must be within [1, 120]");
  }
  if (options.width < 16 || options.height < 16 || options.width > 4096 || options.height > 4096 ||
      options.width % 2 != 0 || options.height % 2 != 0) {
    throw std::invalid_argument("a video's width and height must be even and within 16..4096");
  }
  const double span = plan.to_s - plan.from_s;
  if (options.speed) {
    if (!(std::isfinite(*options.speed) && *options.speed > 0.0)) {
      throw std::invalid_argument("speed must be a positive number");
    }
    plan.speed = *options.speed;
  } else {
    plan.speed = std::max(1.0, span / options.max_default_video_s);
  }
  plan.fps = options.fps;
  const double video_s = span / plan.speed;
  if (video_s > kMaxVideoS) {
    throw std::invalid_argument(
        "the clip would last " + seconds_text(video_s) +
        " s, more than an hour: a higher speed or a shorter from_s to to_s");
  }
  plan.frames = std::max(1, static_cast<int>(std::floor(video_s * plan.fps + 1e-9)));
  return plan;
}

void write_video(Renderer& renderer, const Trajectory& trajectory, const Captions& captions,
                 const Camera& camera, const VideoPlan& plan, const std::string& path,
                 std::ostream& log) {
  check_video_path(path);
  if (fs::path(path).has_parent_path()) {
    common::make_directories(fs::path(path).parent_path().string(), "video path '" + path + "'");
  }
  // ffmpeg gone mid-stream must be an error we report, not a SIGPIPE that kills us.
  struct sigaction ignore {
  }, previous{};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ignore, &previous);
  struct Restore {
    struct sigaction& previous;
    ~Restore() { sigaction(SIGPIPE, &previous, nullptr); }
  } restore{previous};

  Encoder encoder(path, renderer.width(), renderer.height(), plan.fps);
  const auto start = std::chrono::steady_clock::now();
  const int step = std::max(1, plan.frames / 10);
  for (int frame = 0; frame < plan.frames; ++frame) {
    const double t = plan.from_s + frame / plan.fps * plan.speed;
    const auto [labels, values] = captions.at(t);
    const Image image = renderer.render_captioned(trajectory.pose_at(t), camera, labels, values);
    if (!encoder.write(image.rgb)) {
      encoder.finish();
      throw std::runtime_error("ffmpeg stopped taking frames for '" + path +
                               "' (its message above)");
    }
    if ((frame + 1) % step == 0 || frame + 1 == plan.frames) {
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      log << "  frame " << frame + 1 << "/" << plan.frames << ", " << seconds_text(wall) << " s\n"
          << std::flush;
    }
  }
  const int status = encoder.finish();
  if (status != 0) {
    throw std::runtime_error("ffmpeg failed (exit " + std::to_string(status) + ") writing '" +
                             path + "'");
  }
}

}  // namespace curious::render
