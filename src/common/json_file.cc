#include "common/json_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace curious::common {
namespace {

using nlohmann::json;

// Far deeper than any file of ours nests (a model: 4 levels). nlohmann parses any depth,
// but copying or printing a value recurses once per level, and a file of 20 KB of brackets
// overflows the stack of whoever does.
constexpr int kMaxJsonDepth = 100;

// " <what>" or nothing, so messages read well with or without a kind.
std::string kind(std::string_view what) {
  std::string text;
  if (!what.empty()) {
    text.push_back(' ');
    text.append(what);
  }
  return text;
}

bool has_type(const json& value, json::value_t type) {
  switch (type) {
    case json::value_t::number_float:
      return value.is_number();
    case json::value_t::number_integer:
      return value.is_number_integer();
    case json::value_t::number_unsigned:
      return value.is_number_unsigned();
    default:
      return value.type() == type;
  }
}

const char* type_phrase(json::value_t type) {
  switch (type) {
    case json::value_t::object:
      return "an object";
    case json::value_t::array:
      return "an array";
    case json::value_t::string:
      return "a string";
    case json::value_t::boolean:
      return "a boolean";
    case json::value_t::number_float:
      return "a number";
    case json::value_t::number_integer:
      return "an integer";
    case json::value_t::number_unsigned:
      return "a whole number >= 0";
    case json::value_t::null:
      return "null";
    default:
      return "a JSON value";
  }
}

}  // namespace

std::string one_line(std::string_view text) {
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

json read_json_file(const std::string& path, std::string_view what) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (!fs::exists(status)) {
    throw std::runtime_error(path + ": cannot open" + kind(what) + " (no such file)");
  }
  if (!fs::is_regular_file(status)) {
    throw std::runtime_error(path + ": cannot open" + kind(what) + " (not a regular file)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open" + kind(what));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path + ": cannot read" + kind(what));
  try {
    return json::parse(text.str(), [&](int depth, json::parse_event_t, json&) {
      if (depth > kMaxJsonDepth) {
        throw std::runtime_error(path + ":" + kind(what) + (what.empty() ? " " : " is ") +
                                 "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
      }
      return true;
    });
  } catch (const json::exception& e) {  // parse_error, and out_of_range for 1e999
    throw std::runtime_error(path + ":" + kind(what) + (what.empty() ? " " : " is ") +
                             "not valid JSON: " + one_line(e.what()));
  }
}

const json& require(const json& object, std::string_view key, const std::string& source,
                    std::string_view where) {
  const std::string prefix = source + ": " + std::string(where);
  if (!object.is_object()) throw std::runtime_error(prefix + "not an object");
  const auto it = object.find(std::string(key));
  if (it == object.end()) {
    throw std::runtime_error(prefix + "missing field '" + std::string(key) + "'");
  }
  return *it;
}

const json& require(const json& object, std::string_view key, json::value_t type,
                    const std::string& source, std::string_view where) {
  const json& value = require(object, key, source, where);
  if (!has_type(value, type)) {
    throw std::runtime_error(source + ": " + std::string(where) + "'" + std::string(key) +
                             "' must be " + type_phrase(type));
  }
  return value;
}

}  // namespace curious::common
