// The spec's one table of keys: it lists every key once, docs/spec-format.md documents
// exactly its keys, differing_keys names the key two specs differ in, and shipped specs
// are found by the names they give themselves.
#include "spec/spec_keys.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

#include "spec/experiment_spec.h"

namespace curious::spec {
namespace {

const KeyDescription* find_key(const std::vector<KeyDescription>& keys, const std::string& path) {
  for (const auto& key : keys) {
    if (key.path == path) return &key;
  }
  return nullptr;
}

TEST(SpecKeys, EveryKeyIsListedOnceWithItsDescription) {
  const std::vector<KeyDescription> keys = spec_keys();
  std::set<std::string> paths;
  for (const auto& key : keys) {
    EXPECT_TRUE(paths.insert(key.path).second) << key.path << " listed twice";
    EXPECT_FALSE(key.type.empty()) << key.path;
    EXPECT_FALSE(key.default_value.empty()) << key.path;
    EXPECT_FALSE(key.doc.empty()) << key.path;
    EXPECT_EQ(key.doc.find('\n'), std::string::npos) << key.path;
  }
  for (const char* path :
       {"name", "scene.add.N.file", "scene.moving.N.speed_m_s", "agents.*.k",
        "agents.*.grow.min_spacing", "explorer.solver", "pose_interval_s", "reactive.damping",
        "reactive.constraints.N.active_above.deg", "events.N.distance_m", "disturbance"}) {
    EXPECT_NE(find_key(keys, path), nullptr) << path;
  }
  // Defaults are the structs' own, not a second copy of them.
  EXPECT_EQ(find_key(keys, "explorer.gamma")->default_value, "0.9");
  EXPECT_EQ(find_key(keys, "transitions")->default_value, "4000");
  EXPECT_EQ(find_key(keys, "agents.*.ties")->default_value, "random");
  EXPECT_EQ(find_key(keys, "scene.moving.N.mean_dwell_s")->default_value, "20");
  EXPECT_EQ(find_key(keys, "agents")->default_value, "required");
  // Parents come before their children, in the order spec.yaml writes them.
  auto at = [&](const std::string& path) {
    return std::find_if(keys.begin(), keys.end(),
                        [&](const KeyDescription& key) { return key.path == path; });
  };
  EXPECT_LT(at("agents"), at("agents.*.k"));
  EXPECT_LT(at("agents.*.k"), at("explorer"));
  EXPECT_LT(at("reactive"), at("events"));
}

// The keys docs/spec-format.md's tables document, from "## Spec keys" to "## Paths": the
// first cell of every row, a key in backquotes.
std::set<std::string> documented_keys() {
  std::ifstream in(std::string(CURIOUS_SOURCE_DIR) + "/docs/spec-format.md");
  EXPECT_TRUE(in);
  std::set<std::string> keys;
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("## ", 0) == 0)
      inside = line == "## Spec keys" || (inside && line != "## Paths");
    if (!inside || line.rfind("| `", 0) != 0) continue;
    const auto end = line.find('`', 3);
    if (end != std::string::npos) keys.insert(line.substr(3, end - 3));
  }
  return keys;
}

TEST(SpecKeys, TheReferenceDocumentsExactlyTheTablesKeys) {
  const std::set<std::string> documented = documented_keys();
  std::set<std::string> listed;
  for (const auto& key : spec_keys()) listed.insert(key.path);
  for (const auto& path : listed) {
    EXPECT_TRUE(documented.count(path)) << path << " is not in docs/spec-format.md";
  }
  for (const auto& path : documented) {
    EXPECT_TRUE(listed.count(path)) << path << " is documented but is no key of the table";
  }
}

ExperimentSpec shipped(const std::string& name, const SpecOverrides& overrides = {}) {
  return load_experiment_spec(shipped_spec_by_name(name), overrides);
}

using Paths = std::vector<std::string>;

TEST(SpecKeys, DifferingKeysNameTheKeyThatDiffers) {
  const ExperimentSpec single = shipped("single-arm");
  EXPECT_EQ(differing_keys(single, shipped("single-arm")), Paths{});
  EXPECT_EQ(differing_keys(single, shipped("single-arm", {.set = {{"agents.right_arm.k", "2n"}}})),
            Paths{"agents.right_arm.k"});
  EXPECT_EQ(differing_keys(single, shipped("single-arm", {.set = {{"explorer.gamma", "0.8"},
                                                                  {"seed", "9"},
                                                                  {"reactive.damping", "30"}}})),
            (Paths{"explorer.gamma", "seed", "reactive.damping"}));
  // A key written only when set differs from its absence at the key itself.
  EXPECT_EQ(differing_keys(single, shipped("single-arm", {.set = {{"agents.*.grow", "true"}}})),
            Paths{"agents.right_arm.grow"});
  EXPECT_EQ(differing_keys(single, shipped("single-arm", {.set = {{"robot_seconds", "60"}}})),
            Paths{"robot_seconds"});
  EXPECT_EQ(differing_keys(shipped("single-arm", {.set = {{"agents.*.grow", "true"}}}),
                           shipped("single-arm", {.set = {{"agents.*.grow.min_support", "5"}}})),
            Paths{"agents.right_arm.grow.min_support"});
  // Inside lists, the item's index; lists of other lengths, the list.
  const ExperimentSpec table = shipped("table");
  EXPECT_EQ(differing_keys(table, shipped("table", {.set = {{"events.1.distance_m", "0.01"}}})),
            Paths{"events.1.distance_m"});
  EXPECT_EQ(differing_keys(table, shipped("table", {.set = {{"events", "[]"}}})), Paths{"events"});
  EXPECT_EQ(
      differing_keys(single, shipped("single-arm",
                                     {.set = {{"reactive.constraints",
                                               "[{name: r, terms: {r_elbow: 1}, offset: 3}]"}}})),
      Paths{"reactive.constraints"});
  // The pose_interval_s of older specs is the trajectory_hz it stands for.
  EXPECT_EQ(differing_keys(shipped("single-arm", {.set = {{"trajectory_hz", "2"}}}),
                           shipped("single-arm", {.set = {{"pose_interval_s", "0.5"}}})),
            Paths{});
  // Different agents: the map of agents, not their every key.
  const Paths apart = differing_keys(single, table);
  EXPECT_NE(std::find(apart.begin(), apart.end(), "agents"), apart.end());
  EXPECT_NE(std::find(apart.begin(), apart.end(), "name"), apart.end());
  EXPECT_NE(std::find(apart.begin(), apart.end(), "scene.name"), apart.end());
}

TEST(SpecKeys, NoDifferingKeysExactlyWhenTheFilledSpecsAreTheSame) {
  std::vector<ExperimentSpec> specs;
  for (const auto& s : shipped_specs()) specs.push_back(load_experiment_spec(s.path));
  specs.push_back(shipped("table", {.set = {{"agents.torso.ties", "index"}}}));
  specs.push_back(shipped("moving-box", {.set = {{"scene.moving.0.speed_m_s", "0.3"}}}));
  specs.push_back(shipped("single-arm", {.set = {{"explorer.kind", "random"}}}));
  for (const auto& a : specs) {
    for (const auto& b : specs) {
      EXPECT_EQ(differing_keys(a, b).empty(), spec_to_yaml(a) == spec_to_yaml(b))
          << a.name << " and " << b.name;
    }
  }
}

TEST(SpecKeys, IsSpecKeyMatchesEntriesAndItemsButNotMistakes) {
  EXPECT_TRUE(is_spec_key("seed"));
  EXPECT_TRUE(is_spec_key("explorer.gamma"));
  EXPECT_TRUE(is_spec_key("agents.right_arm.k"));
  EXPECT_TRUE(is_spec_key("agents.*.grow.min_support"));
  EXPECT_TRUE(is_spec_key("events.0.distance_m"));
  EXPECT_FALSE(is_spec_key("transitons"));
  EXPECT_FALSE(is_spec_key("explorer.gama"));
  EXPECT_FALSE(is_spec_key("events.first.distance_m"));
  EXPECT_FALSE(is_spec_key("agents.right_arm.k.x"));
  EXPECT_FALSE(is_spec_key(""));
}

// The ranges a front end checks a key's flag against are the ones reading the key checks:
// each bound is read, one past it is refused.
TEST(SpecKeys, KeyRangesAreTheRangesReadingChecks) {
  const auto transitions = key_range("transitions");
  ASSERT_TRUE(transitions);
  EXPECT_TRUE(transitions->whole);
  EXPECT_EQ(range_text(*transitions), "1 to 10^9");
  EXPECT_EQ(range_text(*key_range("imperfection")), "0 to 10");
  EXPECT_EQ(range_text(*key_range("seed")), "0 to 9999999999999999999");
  EXPECT_EQ(range_text({.lower = 0.001L, .upper = 360, .whole = false}), "0.001 to 360");
  EXPECT_FALSE(key_range("agents.right_arm.k"));  // text: a number, 2n or 2^n
  EXPECT_FALSE(key_range("transitons"));
  const auto reads = [](const std::string& key, const std::string& value) {
    try {
      shipped("single-arm", {.set = {{key, value}}});
      return true;
    } catch (const SpecError&) {
      return false;
    }
  };
  for (const char* key : {"transitions", "imperfection", "robot_seconds", "seed"}) {
    const NumberRange range = *key_range(key);
    const auto text = [](long double x) {
      std::ostringstream out;
      out << std::setprecision(20) << x;
      return out.str();
    };
    EXPECT_TRUE(reads(key, text(range.lower))) << key;
    EXPECT_TRUE(reads(key, text(range.upper))) << key;
    EXPECT_FALSE(reads(key, text(range.upper + 1))) << key;
    if (range.lower > 0) {
      EXPECT_FALSE(reads(key, text(range.lower - 1))) << key;
    }
  }
}

TEST(ShippedSpecs, AreFoundByTheNamesTheyGiveThemselves) {
  std::set<std::string> names;
  for (const auto& s : shipped_specs()) {
    names.insert(s.name);
    EXPECT_EQ(load_experiment_spec(shipped_spec_by_name(s.name)).name, s.name);
  }
  EXPECT_EQ(names,
            (std::set<std::string>{"humanoid-arm", "moving-box", "panel", "shelf", "single-arm",
                                   "table", "table-flat", "table-hierarchy", "whole-arm"}));
  // The scene "alone" stands for the single arm where worlds are named by scene, and only
  // there.
  EXPECT_EQ(shipped_spec_path("alone"), shipped_spec_by_name("single-arm"));
  EXPECT_EQ(shipped_spec_path("table"), shipped_spec_by_name("table"));
  EXPECT_THROW(shipped_spec_by_name("alone"), std::invalid_argument);
  try {
    shipped_spec_by_name("maze");
    ADD_FAILURE() << "maze was found";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'maze'"), std::string::npos) << message;
    for (const auto& name : names) EXPECT_NE(message.find(name), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(message.find("--"), std::string::npos) << "a library error names no flag";
  }
}

}  // namespace
}  // namespace curious::spec
