#include "render/render_run.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "common/json_file.h"
#include "render/composite.h"
#include "render/png.h"
#include "render/renderer.h"
#include "render/trajectory.h"

namespace curious::render {
namespace {

namespace fs = std::filesystem;

nlohmann::json or_null(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

// What the composite shows, for its caption: the window asked for and shown, the spacing,
// the poses' rows and times, the stand, and the hands' heights when there is a table.
nlohmann::json sidecar(const Trajectory& trajectory, const SelectedPoses& selected,
                       const RenderRunOptions& options, const Renderer& renderer,
                       const std::optional<HandHeights>& heights) {
  nlohmann::json window = {{"from_s", selected.window.from_s},
                           {"to_s", selected.window.to_s},
                           {"asked_from_s", or_null(options.window.from_s)},
                           {"asked_to_s", or_null(options.window.to_s)},
                           {"cut_at_end", selected.window.cut_at_end}};
  nlohmann::json times = nlohmann::json::array();
  for (const std::size_t row : selected.rows) times.push_back(trajectory.robot_s[row]);
  const Stand& stand = renderer.stand();
  nlohmann::json composite = {
      {"window", window},
      {"every_s", or_null(selected.every_s)},
      {"max_poses",
       selected.every_s ? nlohmann::json(nullptr) : nlohmann::json(options.max_composite_poses)},
      {"poses", selected.rows.size()},
      {"pose_rows", selected.rows},
      {"pose_robot_s", times},
      {"stand",
       {{"drawn", options.style.stand},
        {"pedestals", stand.pedestal_bodies.size()},
        {"legged_tops", stand.legged_geoms.size()},
        {"floor_z_m", stand.floor_z_m}}},
  };
  if (heights) composite["hand_heights"] = to_json(*heights, selected);
  return {{"composite", composite}};
}

nlohmann::json camera_json(const Camera& camera) {
  return {{"lookat_m", camera.lookat_m},
          {"distance_m", camera.distance_m},
          {"azimuth_deg", camera.azimuth_deg},
          {"elevation_deg", camera.elevation_deg},
          {"fovy_deg", camera.fovy_deg}};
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
  // The trajectory's samples are evenly spaced in robot time, and so are these: the
  // composite is densest where the robot spent its time.
  const SelectedPoses selected =
      select_poses(trajectory, {.window = options.window,
                                .every_s = options.every_s,
                                .max_poses = options.max_composite_poses});
  std::optional<HandHeights> heights;
  if (!options.parts.empty()) {
    try {
      heights = measure_hand_heights(model, trajectory, selected, options.parts);
    } catch (const std::runtime_error&) {
      // No table, or no hand: a composite all the same, its sidecar without heights.
    }
  }
  const fs::path figures(out_dir);
  std::error_code error;
  fs::create_directories(figures, error);
  if (error || !fs::is_directory(figures)) {
    throw std::runtime_error("cannot create output directory '" + figures.string() +
                             "': " + (error ? error.message() : "not a directory"));
  }

  Renderer renderer(model, options.width, options.height);
  auto write = [&](const Image& image, const std::string& name) {
    const std::string path = (figures / name).string();
    write_png(image, path);
    out << path << "\n";
  };
  std::vector<JointPose> sampled;
  for (const std::size_t row : selected.rows) sampled.push_back(trajectory.sample(row));
  const JointPose first = trajectory.sample(selected.first_row);
  const JointPose last = trajectory.sample(selected.last_row);
  const Bounds bounds = renderer.set_style(options.style, renderer.workspace(sampled));
  if (options.views.empty()) {
    const Camera camera = view ? *view : renderer.framing();
    write(renderer.render(last, camera), "snapshot.png");
    write(renderer.render(first, camera), "snapshot_first.png");
    write(composite(renderer, sampled, camera), "composite.png");
  }
  nlohmann::json cameras = nlohmann::json::object();
  for (const ViewDirection& direction : options.views) {
    const auto given = options.cameras.find(direction.name);
    const Camera camera =
        given != options.cameras.end()
            ? given->second
            : renderer.fit(bounds, direction.azimuth_deg, direction.elevation_deg);
    cameras[direction.name] = camera_json(camera);
    const bool main = direction.name == "perspective";
    const std::string suffix = main ? "" : "_" + direction.name;
    write(renderer.render(last, camera), "snapshot" + suffix + ".png");
    if (main) write(renderer.render(first, camera), "snapshot_first.png");
    write(composite(renderer, sampled, camera), "composite" + suffix + ".png");
  }
  nlohmann::json about = sidecar(trajectory, selected, options, renderer, heights);
  nlohmann::json views = nlohmann::json::array();
  for (const ViewDirection& direction : options.views) views.push_back(direction.name);
  about["composite"]["views"] = views;
  about["composite"]["cameras"] = cameras;
  const std::string path = (figures / "composite.json").string();
  std::ofstream file(path);
  file << about.dump(2) << "\n";
  if (!file) throw std::runtime_error("cannot write " + path);
  out << path << "\n";
  return 0;
}

std::map<std::string, Camera> read_sidecar_cameras(const std::string& path) {
  const nlohmann::json sidecar = common::read_json_file(path, "composite sidecar");
  const auto& composite =
      common::require(sidecar, "composite", nlohmann::json::value_t::object, path);
  const auto& cameras =
      common::require(composite, "cameras", nlohmann::json::value_t::object, path, "composite: ");
  std::map<std::string, Camera> out;
  for (const auto& [name, value] : cameras.items()) {
    const std::string where = "composite.cameras." + name + ": ";
    Camera camera;
    const auto& lookat =
        common::require(value, "lookat_m", nlohmann::json::value_t::array, path, where);
    if (lookat.size() != 3 ||
        !std::all_of(lookat.begin(), lookat.end(), [](const auto& v) { return v.is_number(); })) {
      throw std::runtime_error(path + ": " + where + "'lookat_m' must be [x, y, z], metres");
    }
    for (int k = 0; k < 3; ++k) camera.lookat_m[k] = lookat[k].get<double>();
    const auto number = [&](const char* key) {
      return common::require(value, key, nlohmann::json::value_t::number_float, path, where)
          .get<double>();
    };
    camera.distance_m = number("distance_m");
    camera.azimuth_deg = number("azimuth_deg");
    camera.elevation_deg = number("elevation_deg");
    camera.fovy_deg = number("fovy_deg");
    if (!(camera.distance_m > 0.0 && camera.fovy_deg > 0.0 && camera.fovy_deg < 180.0)) {
      throw std::runtime_error(path + ": " + where +
                               "distance_m must be > 0 and fovy_deg within (0, 180)");
    }
    out[name] = camera;
  }
  return out;
}

}  // namespace curious::render
