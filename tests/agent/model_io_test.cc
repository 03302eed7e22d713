#include "agent/model_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "agent/explorer.h"

namespace curious::agent {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class ModelIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("curious_model_io_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // A model with some history: random exploration where a few actions are deflected.
  static TransitionModel explored_model() {
    const StateSpace space = StateSpace::lattice(3);
    RandomExplorer explorer(space, 17);
    int s = 0;
    for (int t = 0; t < 500; ++t) {
      const int a = explorer.choose_action(s);
      const int s_next = (s + a) % 7 == 0 ? space.goal(s, (a + 3) % 8) : space.goal(s, a);
      explorer.observe(s, a, s_next);
      s = s_next;
    }
    return explorer.model();
  }

  static json metadata() {
    return {{"joints",
             {{{"name", "torso_yaw"}, {"lower_deg", -50.0}, {"upper_deg", 50.0}},
              {{"name", "torso_roll"}, {"lower_deg", -30.0}, {"upper_deg", 30.0}},
              {{"name", "torso_pitch"}, {"lower_deg", -10.0}, {"upper_deg", 70.0}}}}};
  }

  // Writes the saved model of explored_model(), edited by `edit`, and returns the message
  // load_model throws for it.
  std::string error_after(const std::function<void(json&)>& edit) {
    json j = model_to_json("torso", explored_model(), metadata());
    edit(j);
    const std::string file = path("edited.json");
    std::ofstream(file) << j.dump(1);
    return error_of(file);
  }

  static std::string error_of(const std::string& file) {
    try {
      load_model(file);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no error";
  }

  fs::path dir_;
};

TEST_F(ModelIoTest, RoundTripKeepsEverything) {
  const TransitionModel model = explored_model();
  const std::string file = path("torso.json");
  save_model(file, "torso", model, metadata());
  const LoadedModel loaded = load_model(file);

  EXPECT_EQ(loaded.agent, "torso");
  EXPECT_EQ(loaded.metadata, metadata());
  const StateSpace& a = model.space();
  const StateSpace& b = loaded.space();
  ASSERT_EQ(b.dims(), a.dims());
  ASSERT_EQ(b.num_states(), a.num_states());
  ASSERT_EQ(b.k(), a.k());
  bool some_deflected = false;
  for (int s = 0; s < a.num_states(); ++s) {
    for (int d = 0; d < a.dims(); ++d) EXPECT_EQ(b.sample(s)[d], a.sample(s)[d]);
    EXPECT_EQ(loaded.model.visits(s), model.visits(s));
    for (int k = 0; k < a.k(); ++k) {
      EXPECT_EQ(b.goal(s, k), a.goal(s, k));
      EXPECT_EQ(loaded.model.tries(s, k), model.tries(s, k));
      EXPECT_EQ(loaded.model.reward(s, k), model.reward(s, k));  // exact: doubles round-trip
      const auto want = model.outcomes(s, k);
      const auto got = loaded.model.outcomes(s, k);
      ASSERT_EQ(got.size(), want.size());
      for (size_t i = 0; i < want.size(); ++i) EXPECT_EQ(got[i], want[i]);
      some_deflected |= want.size() > 2;
    }
  }
  EXPECT_TRUE(some_deflected);  // the test exercises more than the initial bins

  // The loaded model goes on learning exactly as the original would.
  TransitionModel original = model;
  TransitionModel restored = loaded.model;
  EXPECT_EQ(restored.observe(3, 2, 4), original.observe(3, 2, 4));
  EXPECT_EQ(restored.observe(3, 2, b.goal(3, 2)), original.observe(3, 2, a.goal(3, 2)));
}

TEST_F(ModelIoTest, FileIsReadableJsonWithTheDocumentedFields) {
  const std::string file = path("m.json");
  save_model(file, "right_arm", explored_model(), metadata());
  std::ifstream in(file);
  const json j = json::parse(in);
  EXPECT_EQ(j.at("format"), "curious-model");
  EXPECT_EQ(j.at("version"), 2);
  EXPECT_EQ(j.at("tie_rule"), "random");
  EXPECT_TRUE(j.at("tie_seed").is_number_unsigned());
  ASSERT_EQ(j.at("goals").size(), 27u);
  EXPECT_EQ(j.at("goals").at(5).size(), 8u);
  EXPECT_EQ(j.at("agent"), "right_arm");
  EXPECT_EQ(j.at("dims"), 3);
  EXPECT_EQ(j.at("k"), 8);
  EXPECT_EQ(j.at("samples").size(), 27u);
  EXPECT_EQ(j.at("state_actions").size(), 216u);
  EXPECT_EQ(j.at("visits").size(), 27u);
  const json& first = j.at("state_actions").at(0);
  for (const char* key : {"state", "action", "goal", "tries", "reward", "outcomes"}) {
    EXPECT_TRUE(first.contains(key)) << key;
  }
  EXPECT_TRUE(first.at("outcomes").at(0).contains("state"));
  EXPECT_TRUE(first.at("outcomes").at(0).contains("count"));
  // One state-action per line.
  std::ifstream text(file);
  int lines = 0;
  for (std::string line; std::getline(text, line);) ++lines;
  EXPECT_GT(lines, 216 + 27);
}

TEST_F(ModelIoTest, SaveReplacesAtomicallyAndLeavesNoTemporaries) {
  const std::string file = path("m.json");
  TransitionModel model = explored_model();
  save_model(file, "first", model);
  save_model(file, "second", model);
  EXPECT_EQ(load_model(file).agent, "second");
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 1);

  EXPECT_THROW(save_model(path("missing_dir/m.json"), "x", model), std::runtime_error);
  EXPECT_FALSE(fs::exists(path("missing_dir")));
  EXPECT_EQ(load_model(file).agent, "second");  // untouched by the failed save
}

TEST_F(ModelIoTest, ErrorsNameTheFileAndTheProblemOnOneLine) {
  const std::string not_json = path("broken.json");
  std::ofstream(not_json) << "{\"format\": \"curious-model\", ";
  std::vector<std::pair<std::string, std::string>> cases = {
      {error_of(not_json), "not valid JSON"},
      {error_of(path("absent.json")), "cannot open"},
      {error_after([](json& j) { j["format"] = "something-else"; }), "format"},
      {error_after([](json& j) { j.erase("format"); }), "missing field 'format'"},
      {error_after([](json& j) { j["version"] = 4; }), "unsupported version 4"},
      {error_after([](json& j) { j["version"] = 3; }), "missing field 'initial_states'"},
      {error_after([](json& j) {
         j["version"] = 3;
         j["initial_states"] = 0;
       }),
       "0 initial states of 27"},
      {error_after([](json& j) { j.erase("goals"); }), "missing field 'goals'"},
      {error_after([](json& j) { j["goals"].erase(3); }), "'goals' has 26 lists"},
      {error_after([](json& j) { j["goals"][3][0] = 3; }), "has itself as a goal"},
      {error_after([](json& j) { j["goals"][3][0] = -1; }), "not a state index"},
      {error_after([](json& j) { j["goals"][3][1] = j["goals"][3][0]; }), "twice"},
      {error_after([](json& j) { j["goals"][3].erase(0); }), "state 3 has 7 goals"},
      {error_after([](json& j) { j["tie_rule"] = "lowest"; }), "unknown tie rule 'lowest'"},
      {error_after([](json& j) { j["k"] = -1; }), "'k' must be >= 1"},
      {error_after([](json& j) { j["tie_seed"] = -4; }), "'tie_seed' must be a whole number"},
      {error_after([](json& j) { j["version"] = "1"; }), "'version' must be an integer"},
      {error_after([](json& j) { j["agent"] = 5; }), "'agent' must be a string"},
      {error_after([](json& j) { j["k"] = 30; }), "bad state space"},
      {error_after([](json& j) {
         j["samples"][4] = {0.5, 0.5};
       }),
       "sample 4 has 2 coordinates"},
      {error_after([](json& j) { j["samples"][4] = j["samples"][3]; }), "duplicates"},
      {error_after([](json& j) { j["samples"][4][0] = 1.5; }), "outside [0,1]"},
      {error_after([](json& j) { j["state_actions"].erase(7); }), "'state_actions' has 215"},
      {error_after([](json& j) { j["visits"].erase(0); }), "'visits' has 26"},
      {error_after([](json& j) { j["state_actions"][9]["goal"] = 20; }), "goal 20 differs"},
      {error_after([](json& j) { j["state_actions"][9]["action"] = 0; }), "state_actions[9]"},
      {error_after([](json& j) { j["state_actions"][9]["outcomes"][0]["count"] = 0; }), "count 0"},
      {error_after([](json& j) { j["state_actions"][9]["outcomes"][0]["state"] = 27; }),
       "out of range"},
      {error_after([](json& j) { j["state_actions"][9]["tries"] = 1.5; }),
       "'tries' must be an integer"},
      {error_after([](json& j) { j["state_actions"][9].erase("reward"); }),
       "missing field 'reward'"},
      {error_after([](json& j) { j = json::array(); }), "not a JSON object"},
  };
  for (const auto& [message, expected] : cases) {
    EXPECT_NE(message.find(expected), std::string::npos) << message;
    EXPECT_NE(message.find(dir_.string()), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

// Whole numbers beyond what the reader keeps (ints) are refused naming the key, never
// wrapped (above int64, nlohmann holds a number as unsigned: read as int64 it was -1) nor
// truncated (a visit count of 2^32 became 0).
TEST_F(ModelIoTest, WholeNumbersOutOfRangeAreRefusedNamingTheKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {error_after([](json& j) { j["state_actions"][9]["tries"] = 18446744073709551615ull; }),
       "state_actions[9]: 'tries' is out of range (18446744073709551615; at most 2147483647)"},
      {error_after([](json& j) { j["state_actions"][9]["tries"] = 9223372036854775808ull; }),
       "'tries' is out of range (9223372036854775808"},
      {error_after([](json& j) { j["state_actions"][9]["tries"] = 2147483648ll; }),
       "'tries' is out of range (2147483648"},
      {error_after([](json& j) { j["state_actions"][9]["outcomes"][0]["count"] = 1ull << 63; }),
       "'count' is out of range"},
      {error_after([](json& j) { j["dims"] = 18446744073709551615ull; }), "'dims' is out of range"},
      {error_after([](json& j) { j["visits"][4] = 4294967296ll; }),
       "'visits' entry 4 is out of range (4294967296; at most 2147483647)"},
      {error_after([](json& j) { j["visits"][4] = 18446744073709551615ull; }),
       "'visits' entry 4 is out of range"},
  };
  for (const auto& [message, expected] : cases) {
    EXPECT_NE(message.find(expected), std::string::npos) << message;
    EXPECT_NE(message.find(dir_.string()), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  // The largest count kept is still read.
  json j = model_to_json("torso", explored_model(), metadata());
  j["visits"][4] = 2147483647;
  std::ofstream(path("largest.json")) << j.dump(1);
  EXPECT_EQ(load_model(path("largest.json")).model.visits(4), 2147483647);
}

TEST_F(ModelIoTest, TheStoredGoalListsAreTheGraph) {
  // A random-tie graph is not what the samples imply under the index rule; it must come
  // back exactly, with its rule and seed, or plan and report would refuse the run.
  const StateSpace space = StateSpace::lattice(4, {0.25, 0.5, 0.75}, {-1, TieRule::kRandom, 42});
  const TransitionModel model(space);
  const std::string file = path("random.json");
  save_model(file, "right_arm", model);
  const LoadedModel loaded = load_model(file);
  EXPECT_EQ(loaded.space().tie_rule(), TieRule::kRandom);
  EXPECT_EQ(loaded.space().tie_seed(), 42u);
  for (int s = 0; s < space.num_states(); ++s) {
    for (int a = 0; a < space.k(); ++a) ASSERT_EQ(loaded.space().goal(s, a), space.goal(s, a));
  }
}

TEST_F(ModelIoTest, VersionOneFilesAreStillRead) {
  // Version 1 had no goal lists: the graph was the samples' under the index rule.
  const StateSpace space = StateSpace::lattice(3, {0.25, 0.5, 0.75}, {-1, TieRule::kIndex, 0});
  json j = model_to_json("torso", TransitionModel(space), metadata());
  j["version"] = 1;
  for (const char* key : {"goals", "tie_rule", "tie_seed"}) j.erase(key);
  const std::string file = path("v1.json");
  std::ofstream(file) << j.dump();
  const LoadedModel loaded = load_model(file);
  EXPECT_EQ(loaded.space().tie_rule(), TieRule::kIndex);
  EXPECT_EQ(loaded.space().goal(13, 7), space.goal(13, 7));

  // A version-1 file whose goals are not the index rule's is refused, not reinterpreted.
  json random = model_to_json(
      "torso",
      TransitionModel(StateSpace::lattice(3, {0.25, 0.5, 0.75}, {-1, TieRule::kRandom, 5})),
      metadata());
  random["version"] = 1;
  const std::string bad = path("v1_random.json");
  std::ofstream(bad) << random.dump();
  try {
    load_model(bad);
    ADD_FAILURE() << "loaded a version-1 file with non-index goals";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nearest-neighbour goal"), std::string::npos) << e.what();
  }
}

TEST_F(ModelIoTest, MetadataIsOpaqueAndOptional) {
  const std::string file = path("m.json");
  const json odd = {{"anything", {1, "two", nullptr}}, {"nested", {{"x", 1.25}}}};
  save_model(file, "a", explored_model(), odd);
  EXPECT_EQ(load_model(file).metadata, odd);
  save_model(file, "a", explored_model());
  EXPECT_EQ(load_model(file).metadata, json::object());
}

}  // namespace
}  // namespace curious::agent
