// The `curious render DIR [--out FIGDIR]` command: pictures of a finished exploration run
// from its world's model (the caller reads it from the run's spec) and its trajectory (the
// run database's, or the poses.csv of a run made before the database).
#pragma once

#include <map>
#include <optional>
#include <ostream>
#include <string>

#include "render/hand_heights.h"
#include "render/pose_window.h"
#include "render/renderer.h"
#include "render/trajectory.h"
#include "robot/mjcf.h"

namespace curious::render {

// A direction to look at the workspace from (Camera's convention); the distance and the
// lookat are fitted (Renderer::fit).
struct ViewDirection {
  std::string name;  // "perspective" names the files as before; others are suffixes
  double azimuth_deg = 0.0, elevation_deg = 0.0;
};

struct RenderRunOptions {
  int width = 1024;
  int height = 768;
  // Empty: one picture of each kind through the given camera (or Renderer::framing()), as
  // before. Else one of each per direction, fitted to the robot and its workspace over
  // the run: snapshot.png, snapshot_first.png and composite.png for "perspective",
  // snapshot_NAME.png and composite_NAME.png for the others.
  std::vector<ViewDirection> views;
  RenderStyle style;
  // The composite samples at most this many poses, evenly over the run (or the window),
  // first and last included: beyond a few hundred the cloud only gets more opaque.
  int max_composite_poses = 200;
  // The window of robot time the composite shows (default: the whole run), and instead
  // of max_composite_poses one pose every every_s seconds of it (pose_window.h).
  WindowRequest window;
  std::optional<double> every_s;
  // Cameras by view name (ViewDirection::name), used as given instead of fitted: another
  // render's (read_sidecar_cameras), so that two runs are seen from the same viewpoint.
  std::map<std::string, Camera> cameras;
  // The run's body parts: with a table in the world, the sidecar gives each hand's height
  // above it in every pose drawn (hand_heights.h). Empty: no heights.
  std::vector<BodyPartChain> parts;
};

// Writes into out_dir (run_dir/figures when out_dir is empty; created if need be):
// snapshot.png (the last pose of the window), snapshot_first.png (its first) and
// composite.png (see composite.h), and composite.json, the sidecar that says what the
// composite shows (docs/run-format.md, "Figures"), and prints each path written to
// `out`, one per line. `model` is the run's
// world model; `camera` its robot's framing (unset: Renderer::framing()). Returns 0.
// Throws std::runtime_error with a one-line message naming the file (and line) for a
// missing run directory, a missing or malformed poses.csv, a row with the wrong number of
// columns or a field that is not a finite number, or a joint column the model does not
// have.
int render_run(const std::string& run_dir, const std::string& out_dir,
               const robot::MjcfSource& model, const std::optional<Camera>& camera,
               std::ostream& out, const RenderRunOptions& options = {});

// The same pictures of a trajectory (a run database's), into out_dir. Throws
// std::runtime_error (one line) for an empty trajectory or one whose joints the model
// does not have (check_trajectory), std::invalid_argument (one line, naming from_s, to_s,
// every_s or max_poses) for a window or spacing select_poses refuses; nothing is
// written then.
int render_trajectory(const Trajectory& trajectory, const std::string& out_dir,
                      const robot::MjcfSource& model, const std::optional<Camera>& camera,
                      std::ostream& out, const RenderRunOptions& options = {});

// The cameras a composite's sidecar (composite.json) records, by view name. Throws
// std::runtime_error with one line starting with the path for a missing or malformed
// file, or one without composite.cameras.
std::map<std::string, Camera> read_sidecar_cameras(const std::string& path);

}  // namespace curious::render
