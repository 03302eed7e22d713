#include "spec/spec_node.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "common/json_file.h"

namespace curious::spec {
namespace {

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace

std::string number_text(double x) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), x);
  return std::string(buffer, result.ptr);
}

YAML::Node number_node(double x) { return YAML::Node(number_text(x)); }

bool is_file(const std::string& path) {
  std::error_code error;
  return std::filesystem::is_regular_file(path, error);
}

bool is_folder(const std::string& path) {
  std::error_code error;
  return std::filesystem::is_directory(path, error);
}

SpecError::SpecError(const std::string& what) : std::runtime_error(common::one_line(what)) {}

SpecNode::SpecNode(YAML::Node node, std::string file, std::string kind, std::string key)
    : node_(std::move(node)),
      file_(std::move(file)),
      kind_(std::move(kind)),
      key_(std::move(key)) {}

SpecNode SpecNode::load_file(const std::string& path, const std::string& kind) {
  if (!is_file(path)) {
    throw SpecError(kind + " '" + path + "' does not exist");
  }
  try {
    return SpecNode(YAML::LoadFile(path), path, kind);
  } catch (const YAML::Exception& e) {
    throw SpecError(kind + " '" + path + "' line " + std::to_string(e.mark.line + 1) +
                    ": not valid YAML: " + e.msg);
  }
}

SpecNode SpecNode::parse(const std::string& text, const std::string& name,
                         const std::string& kind) {
  try {
    return SpecNode(YAML::Load(text), name, kind);
  } catch (const YAML::Exception& e) {
    throw SpecError(kind + " '" + name + "' line " + std::to_string(e.mark.line + 1) +
                    ": not valid YAML: " + e.msg);
  }
}

std::string SpecNode::where() const {
  std::string out = kind_ + " '" + file_ + "'";
  const YAML::Mark mark = node_.IsDefined() ? node_.Mark() : YAML::Mark::null_mark();
  if (mark.line >= 0) out += " line " + std::to_string(mark.line + 1);
  return out;
}

void SpecNode::fail(const std::string& what) const {
  throw SpecError(where() + (key_.empty() ? "" : ": key '" + key_ + "'") + ": " + what);
}

std::string SpecNode::got() const {
  if (!node_.IsDefined() || node_.IsNull()) return "nothing";
  if (node_.IsScalar()) return "'" + node_.Scalar() + "'";
  return node_.IsMap() ? "a map" : "a list";
}

SpecNode SpecNode::child(YAML::Node node, const std::string& key) const {
  // yaml-cpp's node for a missing key is invalid and throws when asked anything but
  // IsDefined(); an empty node of undefined type answers every question.
  return SpecNode(node.IsDefined() ? node : YAML::Node(YAML::NodeType::Undefined), file_, kind_,
                  key_.empty() ? key : key_ + "." + key);
}

SpecNode SpecNode::operator[](const std::string& key) const {
  if (!node_.IsMap()) return child(YAML::Node(YAML::NodeType::Undefined), key);
  const YAML::Node& self = node_;
  return child(self[key], key);
}

void SpecNode::expect_keys(const std::vector<std::string>& known) const {
  if (!present()) return;
  if (!node_.IsMap()) fail("expected a map of " + join(known) + ", got " + got());
  std::set<std::string> seen;
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    const SpecNode at = child(entry.first, key);
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      at.fail("unknown key (known: " + join(known) + ")");
    }
    if (!seen.insert(key).second) at.fail("given twice");
  }
}

void SpecNode::expect_keys(std::initializer_list<const char*> known) const {
  expect_keys(std::vector<std::string>(known.begin(), known.end()));
}

double SpecNode::number(double lower, double upper) const {
  double x = 0.0;
  bool ok = node_.IsScalar();
  if (ok) {
    try {
      x = node_.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok || !std::isfinite(x) || x < lower || x > upper) {
    fail("expected a number within [" + number_text(lower) + ", " + number_text(upper) + "], got " +
         got());
  }
  return x;
}

int SpecNode::integer(int lower, int upper) const {
  long long x = 0;
  bool ok = node_.IsScalar();
  if (ok) {
    try {
      x = node_.as<long long>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok || x < lower || x > upper) {
    fail("expected a whole number within [" + std::to_string(lower) + ", " + std::to_string(upper) +
         "], got " + got());
  }
  return static_cast<int>(x);
}

std::uint64_t SpecNode::seed() const {
  const std::string s = node_.IsScalar() ? node_.Scalar() : "";
  if (s.empty() || s.size() > 19 || s.find_first_not_of("0123456789") != std::string::npos) {
    fail("expected a whole number >= 0, got " + got());
  }
  return std::stoull(s);
}

bool SpecNode::boolean() const {
  bool x = false;
  bool ok = node_.IsScalar();
  if (ok) {
    try {
      x = node_.as<bool>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok) fail("expected true or false, got " + got());
  return x;
}

std::string SpecNode::text() const {
  if (!node_.IsScalar()) fail("expected a text, got " + got());
  return node_.Scalar();
}

std::string SpecNode::choice(const std::vector<std::string>& choices) const {
  const std::string value = node_.IsScalar() ? node_.Scalar() : "";
  if (std::find(choices.begin(), choices.end(), value) == choices.end() || !node_.IsScalar()) {
    fail("expected one of " + join(choices) + ", got " + got());
  }
  return value;
}

std::vector<SpecNode> SpecNode::items() const {
  std::vector<SpecNode> out;
  if (!present()) return out;
  if (!node_.IsSequence()) fail("expected a list, got " + got());
  for (size_t i = 0; i < node_.size(); ++i) {
    const YAML::Node& self = node_;
    out.push_back(child(self[i], std::to_string(i)));
  }
  return out;
}

std::vector<std::pair<std::string, SpecNode>> SpecNode::entries() const {
  std::vector<std::pair<std::string, SpecNode>> out;
  if (!present()) return out;
  if (!node_.IsMap()) fail("expected a map, got " + got());
  std::set<std::string> seen;
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    if (!seen.insert(key).second) child(entry.first, key).fail("given twice");
    out.emplace_back(key, child(entry.second, key));
  }
  return out;
}

std::vector<std::string> SpecNode::texts() const {
  std::vector<std::string> out;
  for (const SpecNode& item : items()) out.push_back(item.text());
  return out;
}

std::vector<double> SpecNode::numbers(double lower, double upper) const {
  std::vector<double> out;
  for (const SpecNode& item : items()) out.push_back(item.number(lower, upper));
  return out;
}

void set_value(YAML::Node root, const std::string& key, const std::string& value) {
  if (key.empty()) throw SpecError("set: no key given (expected key=value)");
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw SpecError("set " + key + ": the value is not valid YAML: " + e.msg);
  }
  std::vector<std::string> parts;
  std::stringstream stream(key);
  for (std::string part; std::getline(stream, part, '.');) {
    if (part.empty()) throw SpecError("set: key '" + key + "' has an empty part");
    parts.push_back(part);
  }
  // yaml-cpp nodes are references: assigning `node = node[part]` would rebind, so walk
  // with reset(), which points the handle elsewhere without writing.
  YAML::Node node;
  node.reset(root);
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const bool last = i + 1 == parts.size();
    if (part == "*") {
      // Every entry of a map: agents.*.k sets every agent's k.
      if (last) throw SpecError("set: key '" + key + "': '*' must be followed by a key");
      if (!node.IsMap() || node.size() == 0) {
        throw SpecError("set: key '" + key + "': '*' is not inside a map with entries");
      }
      std::string rest = parts[i + 1];
      for (size_t j = i + 2; j < parts.size(); ++j) rest += "." + parts[j];
      for (auto entry : node) set_value(entry.second, rest, value);
      return;
    }
    if (node.IsSequence()) {
      if (part.empty() || part.size() > 9 ||
          part.find_first_not_of("0123456789") != std::string::npos ||
          std::stoul(part) >= node.size()) {
        throw SpecError("set: key '" + key + "': '" + part + "' is not an index of the list (0-" +
                        std::to_string(node.size() == 0 ? 0 : node.size() - 1) + ")");
      }
      const std::size_t index = std::stoul(part);
      if (last) {
        node[index] = parsed;
        return;
      }
      YAML::Node next = node[index];
      node.reset(next);
    } else {
      if (node.IsDefined() && !node.IsNull() && !node.IsMap()) {
        throw SpecError("set: key '" + key + "': '" + part + "' is inside a value, not a map");
      }
      if (last) {
        node[part] = parsed;
        return;
      }
      YAML::Node next = node[part];
      node.reset(next);
    }
  }
}

}  // namespace curious::spec
