#include "render/trajectory.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace curious::render {
namespace {

namespace fs = std::filesystem;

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

}  // namespace

JointPose Trajectory::sample(std::size_t i) const {
  JointPose pose;
  pose.reserve(joint_names.size());
  for (std::size_t j = 0; j < joint_names.size(); ++j)
    pose.emplace_back(joint_names[j], q_deg[i][j]);
  return pose;
}

JointPose Trajectory::pose_at(double t_s) const {
  if (robot_s.empty()) return {};
  const auto after = std::upper_bound(robot_s.begin(), robot_s.end(), t_s);
  if (after == robot_s.begin()) return sample(0);
  if (after == robot_s.end()) return sample(size() - 1);
  const std::size_t hi = static_cast<std::size_t>(after - robot_s.begin());
  const std::size_t lo = hi - 1;
  const double span = robot_s[hi] - robot_s[lo];
  const double w = span > 0.0 ? (t_s - robot_s[lo]) / span : 1.0;
  JointPose pose;
  pose.reserve(joint_names.size());
  for (std::size_t j = 0; j < joint_names.size(); ++j) {
    pose.emplace_back(joint_names[j], q_deg[lo][j] + w * (q_deg[hi][j] - q_deg[lo][j]));
  }
  return pose;
}

void check_trajectory(const Trajectory& trajectory, const std::vector<std::string>& model_joints,
                      const std::string& source) {
  auto fail = [&](const std::string& what) { throw std::runtime_error(source + ": " + what); };
  if (trajectory.robot_s.empty()) fail("the run has no trajectory samples");
  if (trajectory.q_deg.size() != trajectory.robot_s.size()) fail("samples without times");
  std::set<std::string> seen;
  for (const std::string& name : trajectory.joint_names) {
    if (std::find(model_joints.begin(), model_joints.end(), name) == model_joints.end()) {
      fail("joint '" + name + "' is not in the run's model");
    }
    if (!seen.insert(name).second) fail("joint '" + name + "' appears twice");
  }
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const double t = trajectory.robot_s[i];
    if (!std::isfinite(t) || (i > 0 && t < trajectory.robot_s[i - 1])) {
      fail("sample " + std::to_string(i + 1) + ": its time is not finite or goes back");
    }
    if (trajectory.q_deg[i].size() != trajectory.joint_names.size()) {
      fail("sample " + std::to_string(i + 1) + " has " +
           std::to_string(trajectory.q_deg[i].size()) + " joints, the run's robot " +
           std::to_string(trajectory.joint_names.size()));
    }
    for (const double q : trajectory.q_deg[i]) {
      if (!std::isfinite(q)) fail("sample " + std::to_string(i + 1) + ": an angle is not finite");
    }
  }
}

Trajectory read_pose_csv(const std::string& path, const std::vector<std::string>& model_joints) {
  std::istringstream text(read_text(path));
  Trajectory table;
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
    double time = 0.0;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::string& field = fields[i];
      double value = 0.0;
      const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
      if (field.empty() || error != std::errc() || end != field.data() + field.size() ||
          !std::isfinite(value)) {
        fail("column '" + header[i] + "': '" + field + "' is not a finite number");
      }
      if (i > 0)
        row.push_back(value);
      else
        time = value;
    }
    if (!table.robot_s.empty() && time < table.robot_s.back()) fail("robot_s goes back");
    table.robot_s.push_back(time);
    table.q_deg.push_back(std::move(row));
  }
  if (table.robot_s.empty()) fail("no pose rows after the header");
  return table;
}

void write_pose_csv(const std::string& path, const Trajectory& trajectory) {
  std::ostringstream text;
  text << "robot_s";
  for (const std::string& name : trajectory.joint_names) text << "," << name;
  text << "\n";
  char field[64];
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    if (trajectory.q_deg[i].size() != trajectory.joint_names.size()) {
      throw std::invalid_argument(path + ": row " + std::to_string(i) + " has " +
                                  std::to_string(trajectory.q_deg[i].size()) + " angles for " +
                                  std::to_string(trajectory.joint_names.size()) + " joints");
    }
    std::snprintf(field, sizeof field, "%.6f", trajectory.robot_s[i]);
    text << field;
    for (double q : trajectory.q_deg[i]) {
      std::snprintf(field, sizeof field, ",%.6f", q);
      text << field;
    }
    text << "\n";
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text.str();
  if (!out.flush()) throw std::runtime_error(path + ": cannot be written");
}

}  // namespace curious::render
