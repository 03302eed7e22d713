#include "robot/mjcf.h"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace curious::robot {
namespace {

void warn_on_stderr(const char* message) { std::fprintf(stderr, "MuJoCo: %s\n", message); }

}  // namespace

std::string one_line(std::string text) {
  std::string line;
  for (char c : text) {
    if (c == '\n' || c == '\r') {
      if (!line.empty() && line.back() != ' ') line += ' ';
    } else {
      line += c;
    }
  }
  while (!line.empty() && line.back() == ' ') line.pop_back();
  return line;
}

MjModelPtr load_mjcf(const std::string& path) {
  // MuJoCo's default prints warnings to stdout, into the JSON a command prints.
  mju_user_warning = warn_on_stderr;
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error("model file '" + path + "' does not exist");
  }
  char error[1000] = "";
  MjModelPtr model(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  if (!model) throw std::runtime_error("cannot load model '" + path + "': " + one_line(error));
  return model;
}

}  // namespace curious::robot
