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

namespace curious::render {
namespace {

namespace fs = std::filesystem;

struct PoseTable {
  std::vector<std::string> joint_names;  // the columns after robot_s
  std::vector<std::vector<double>> rows_deg;
};

std::string read_text(const std::string& path) {
  if (!fs::is_regular_file(path)) throw std::runtime_error(path + ": file does not exist");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw std::runtime_error(path + ": cannot be read");
  return text.str();
}

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trimmed(line.substr(start, comma - start)));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

PoseTable read_poses(const std::string& path, const std::vector<std::string>& model_joints) {
  std::istringstream text(read_text(path));
  PoseTable table;
  std::string line;
  int line_number = 0;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(path + ":" + std::to_string(line_number) + ": " + what);
  };

  ++line_number;
  if (!std::getline(text, line) || trimmed(line).empty()) fail("no header line");
  const std::vector<std::string> header = split_fields(line);
  if (header.front() != "robot_s") fail("header must start with robot_s, not '" + header[0] + "'");
  std::set<std::string> seen;
  for (std::size_t i = 1; i < header.size(); ++i) {
    const std::string& name = header[i];
    if (std::find(model_joints.begin(), model_joints.end(), name) == model_joints.end()) {
      fail("unknown joint column '" + name + "'");
    }
    if (!seen.insert(name).second) fail("joint column '" + name + "' appears twice");
    table.joint_names.push_back(name);
  }

  while (std::getline(text, line)) {
    ++line_number;
    if (trimmed(line).empty()) continue;
    const std::vector<std::string> fields = split_fields(line);
    if (fields.size() != header.size()) {
      fail(std::to_string(fields.size()) + " columns, the header has " +
           std::to_string(header.size()));
    }
    std::vector<double> row;
    row.reserve(fields.size() - 1);
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::string& field = fields[i];
      double value = 0.0;
      const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
      if (field.empty() || error != std::errc() || end != field.data() + field.size() ||
          !std::isfinite(value)) {
        fail("column '" + header[i] + "': '" + field + "' is not a finite number");
      }
      if (i > 0) row.push_back(value);
    }
    table.rows_deg.push_back(std::move(row));
  }
  if (table.rows_deg.empty()) fail("no pose rows after the header");
  return table;
}

JointPose pose_of(const PoseTable& table, std::size_t row) {
  JointPose pose;
  pose.reserve(table.joint_names.size());
  for (std::size_t j = 0; j < table.joint_names.size(); ++j) {
    pose.emplace_back(table.joint_names[j], table.rows_deg[row][j]);
  }
  return pose;
}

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
  if (options.max_composite_poses < 1) {
    throw std::runtime_error("max_composite_poses must be at least 1");
  }
  const std::string poses_path = (fs::path(run_dir) / "poses.csv").string();
  if (!fs::is_regular_file(poses_path)) {
    throw std::runtime_error(poses_path + ": file does not exist");
  }

  // Everything that can be wrong with the run is found before the (slow) OpenGL set-up.
  const PoseTable table = read_poses(poses_path, hinge_joint_names(model));

  const fs::path figures = out_dir.empty() ? fs::path(run_dir) / "figures" : fs::path(out_dir);
  std::error_code error;
  fs::create_directories(figures, error);
  if (error || !fs::is_directory(figures)) {
    throw std::runtime_error("cannot create output directory '" + figures.string() +
                             "': " + (error ? error.message() : "not a directory"));
  }

  Renderer renderer(model, options.width, options.height);
  const Camera camera = view ? *view : renderer.framing();
  const std::size_t rows = table.rows_deg.size();
  auto write = [&](const Image& image, const std::string& name) {
    const std::string path = (figures / name).string();
    write_png(image, path);
    out << path << "\n";
  };
  write(renderer.render(pose_of(table, rows - 1), camera), "snapshot.png");
  write(renderer.render(pose_of(table, 0), camera), "snapshot_first.png");

  std::vector<JointPose> sampled;
  for (const std::size_t row :
       evenly_spaced(rows, static_cast<std::size_t>(options.max_composite_poses))) {
    sampled.push_back(pose_of(table, row));
  }
  write(composite(renderer, sampled, camera), "composite.png");
  return 0;
}

}  // namespace curious::render
