// The one reader of YAML files (specs and robot descriptions): a YAML node that knows the
// file and the key it came from, so that every mistake is one line naming the file, its
// line, the key and what was expected, before anything runs.
//
//   spec 'experiments/x.yaml' line 12: key 'agents.right_arm.k': expected a whole number
//   >= 1, got 'many'
#pragma once

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace curious::spec {

// Every mistake in a spec or a robot description: one line. Messages quote the file's own
// text (a scalar, yaml-cpp's view of a bad character), which may hold line breaks: they
// are folded here, once for every message.
class SpecError : public std::runtime_error {
 public:
  explicit SpecError(const std::string& what);
};

// Whether `path` is a regular file (a folder), false when it cannot even be looked up: a
// path a file names may be too long for the system (std::filesystem's own overloads would
// throw filesystem_error, not a SpecError naming the key).
bool is_file(const std::string& path);
bool is_folder(const std::string& path);

class SpecNode {
 public:
  // `kind` names the file in messages ("spec", "robot description").
  SpecNode(YAML::Node node, std::string file, std::string kind, std::string key = "");

  // Reads and parses `path`; a missing file or a YAML syntax error is a SpecError.
  static SpecNode load_file(const std::string& path, const std::string& kind);
  // Parses `text`, which messages call `name` (a file it came from, or stands for).
  static SpecNode parse(const std::string& text, const std::string& name, const std::string& kind);

  [[noreturn]] void fail(const std::string& what) const;

  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  const YAML::Node& yaml() const { return node_; }
  bool present() const { return node_.IsDefined() && !node_.IsNull(); }
  // Given, but with no value (`k:`, `k: ~`, or --set k= ).
  bool is_null() const { return node_.IsDefined() && node_.IsNull(); }

  // A map's value at `key` (absent when it has none, or the value is null).
  SpecNode operator[](const std::string& key) const;
  bool has(const std::string& key) const { return (*this)[key].present(); }
  // Fails unless this is a map whose keys are all `known`, each at most once; an absent
  // node passes (every key then takes its default).
  void expect_keys(std::initializer_list<const char*> known) const;
  void expect_keys(const std::vector<std::string>& known) const;

  double number(double lower, double upper) const;  // finite, within [lower, upper]
  int integer(int lower, int upper) const;
  std::uint64_t seed() const;  // a whole number >= 0
  bool boolean() const;
  std::string text() const;  // a scalar
  // One of `choices`; fails listing them.
  std::string choice(const std::vector<std::string>& choices) const;

  // A sequence's items, in order; fails for anything but a sequence (absent: none).
  std::vector<SpecNode> items() const;
  // A map's entries, in the file's order; fails for anything but a map (absent: none).
  std::vector<std::pair<std::string, SpecNode>> entries() const;
  std::vector<std::string> texts() const;  // a sequence of scalars
  std::vector<double> numbers(double lower, double upper) const;

 private:
  std::string where() const;
  std::string got() const;
  SpecNode child(YAML::Node node, const std::string& key) const;

  YAML::Node node_;
  std::string file_;
  std::string kind_;
  std::string key_;
};

// `x` as the shortest text that reads back as the same double, so a written spec is exact
// and still says 0.1, not 0.10000000000000001.
YAML::Node number_node(double x);
std::string number_text(double x);

// Sets `key` (dotted: "reactive.damping", "agents.right_arm.k", "events.0.distance_m") in
// `root` to `value` parsed as YAML: the --set of the command line. Map keys on the way that
// do not exist are made (the reader then refuses the unknown ones); a sequence index must
// exist. Throws SpecError naming the key.
void set_value(YAML::Node root, const std::string& key, const std::string& value);

}  // namespace curious::spec
