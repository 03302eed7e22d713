#include "render/render_run.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "render/composite.h"
#include "render/png.h"
#include "render/renderer.h"
#include "render/trajectory.h"

namespace curious::render {
namespace {

namespace fs = std::filesystem;

// `count` row indices spread evenly from the first row to the last.
std::vector<std::size_t> evenly_spaced(std::size_t rows, std::size_t count) {
  if (count >= rows) count = rows;
  std::vector<std::size_t> indices;
  if (count == 1) return {rows - 1};
  for (std::size_t i = 0; i < count; ++i) {
    indices.push_back(static_cast<std::size_t>(std::llround(
        static_cast<double>(i) * static_cast<double>(rows - 1) / static_cast<double>(count - 1))));
  }
  return indices;
}

}  // namespace

int render_run(const std::string& run_dir, const std::string& out_dir,
               const robot::MjcfSource& model, const std::optional<Camera>& view, std::ostream& out,
               const RenderRunOptions& options) {
  if (!fs::is_directory(run_dir)) {
    throw std::runtime_error("run directory '" + run_dir + "' does not exist");
  }
  const std::string poses_path = (fs::path(run_dir) / "poses.csv").string();
  if (!fs::is_regular_file(poses_path)) {
    throw std::runtime_error(poses_path + ": file does not exist");
  }
  // Everything that can be wrong with the run is found before the (slow) OpenGL set-up.
  const Trajectory trajectory = read_pose_csv(poses_path, hinge_joint_names(model));
  return render_trajectory(trajectory,
                           out_dir.empty() ? (fs::path(run_dir) / "figures").string() : out_dir,
                           model, view, out, options);
}

int render_trajectory(const Trajectory& trajectory, const std::string& out_dir,
                      const robot::MjcfSource& model, const std::optional<Camera>& view,
                      std::ostream& out, const RenderRunOptions& options) {
  if (options.max_composite_poses < 1) {
    throw std::runtime_error("max_composite_poses must be at least 1");
  }
  check_trajectory(trajectory, hinge_joint_names(model), "trajectory");
  const fs::path figures(out_dir);
  std::error_code error;
  fs::create_directories(figures, error);
  if (error || !fs::is_directory(figures)) {
    throw std::runtime_error("cannot create output directory '" + figures.string() +
                             "': " + (error ? error.message() : "not a directory"));
  }

  Renderer renderer(model, options.width, options.height);
  const std::size_t rows = trajectory.size();
  auto write = [&](const Image& image, const std::string& name) {
    const std::string path = (figures / name).string();
    write_png(image, path);
    out << path << "\n";
  };
  // The trajectory's samples are evenly spaced in robot time, and so are these: the
  // composite is densest where the robot spent its time.
  std::vector<JointPose> sampled;
  for (const std::size_t row :
       evenly_spaced(rows, static_cast<std::size_t>(options.max_composite_poses))) {
    sampled.push_back(trajectory.sample(row));
  }
  const Bounds bounds = renderer.workspace(sampled);
  renderer.set_style(options.style, bounds);
  if (options.views.empty()) {
    const Camera camera = view ? *view : renderer.framing();
    write(renderer.render(trajectory.sample(rows - 1), camera), "snapshot.png");
    write(renderer.render(trajectory.sample(0), camera), "snapshot_first.png");
    write(composite(renderer, sampled, camera), "composite.png");
    return 0;
  }
  for (const ViewDirection& direction : options.views) {
    const Camera camera = renderer.fit(bounds, direction.azimuth_deg, direction.elevation_deg);
    const bool main = direction.name == "perspective";
    const std::string suffix = main ? "" : "_" + direction.name;
    write(renderer.render(trajectory.sample(rows - 1), camera), "snapshot" + suffix + ".png");
    if (main) write(renderer.render(trajectory.sample(0), camera), "snapshot_first.png");
    write(composite(renderer, sampled, camera), "composite" + suffix + ".png");
  }
  return 0;
}

}  // namespace curious::render
