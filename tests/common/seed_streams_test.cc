#include "common/seed_streams.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace curious::common {
namespace {

// The named derivation keeps streams apart: over seeds, names and indices, no two of the
// seeds drawn coincide.
TEST(SeedStreams, NamedStreamsDoNotCoincide) {
  std::set<std::uint64_t> seen;
  int drawn = 0;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    for (const char* name : {"oracle", "oracle-start", "study", "parent"}) {
      for (std::uint64_t index = 0; index < 50; ++index) {
        seen.insert(seed_stream(seed, name, index));
        ++drawn;
      }
    }
  }
  EXPECT_EQ(static_cast<int>(seen.size()), drawn);
}

// Nearby seeds and indices differ in about half their bits.
TEST(SeedStreams, NearbyInputsGiveUnrelatedSeeds) {
  const int bits = __builtin_popcountll(seed_stream(1, "a") ^ seed_stream(2, "a"));
  EXPECT_GT(bits, 16);
  EXPECT_GT(__builtin_popcountll(seed_stream(1, "a", 0) ^ seed_stream(1, "a", 1)), 16);
  EXPECT_GT(__builtin_popcountll(seed_stream(1, "a") ^ seed_stream(1, "b")), 16);
}

// The legacy streams are the formulas published runs were made with: pinned, so that a
// change to one (which would change those runs) fails here first.
TEST(SeedStreams, LegacyStreamsKeepTheirPublishedValues) {
  EXPECT_EQ(legacy::explorer(1, 0), 0x9E3779B97F4A7C15ull + 1);
  EXPECT_EQ(legacy::explorer(3, 2), 3 * 0x9E3779B97F4A7C15ull + 3);
  EXPECT_EQ(legacy::moving_body(2, 1), 2 * 0x9E3779B97F4A7C15ull + 0xB0C5 + 1);
  EXPECT_EQ(legacy::tie_rule(1), splitmix64(1 ^ 0x7469657300000000ull));
  EXPECT_EQ(legacy::plan_trial_pairs(4), 4 * 0x9E3779B97F4A7C15ull + 0x51);
  EXPECT_EQ(legacy::plan_start_redraws(4, 5), 4 * 0x2545F4914F6CDD1Dull + 5);
  EXPECT_EQ(legacy::plan_trial_chance(4, 5), 4 * 0xD1B54A32D192ED03ull + 5);
  EXPECT_EQ(legacy::disturber_wandering(9), 9u * 31 + 7);
  EXPECT_EQ(legacy::target_draws(4), 4 * 0x9E3779B97F4A7C15ull + 0x7a);
  EXPECT_EQ(legacy::target_trial_rig(4, 5), 10u);
  EXPECT_EQ(legacy::agent_bench_world(9), 9u * 31 + 7);
  EXPECT_EQ(legacy::comparison_model(4, 2), 6u);
  EXPECT_EQ(legacy::prm_seed(0), 1u);
  EXPECT_EQ(legacy::prm_seed(0xFFFFFFFFull + 5), 6u);
  EXPECT_EQ(legacy::added_state_ties(5, 81), 5 ^ (0x9E3779B97F4A7C15ull * 82));
  // SplitMix64's published first output for state 0.
  EXPECT_EQ(splitmix64(0), 0xE220A8397B1DCDAFull);
}

}  // namespace
}  // namespace curious::common
