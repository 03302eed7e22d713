// Every random stream a run draws from, named in one place and derived from the run's seed.
//
// New streams use seed_stream(run_seed, stream, index): it mixes all three inputs
// (SplitMix64's finaliser over the seed, a hash of the stream's name and the index), so two
// streams coincide only by a 64-bit accident, and nearby seeds (1, 2, 3) give unrelated
// streams.
//
// The streams in `legacy` predate it. Each is the formula that published runs and results
// (docs/results.md) were made with, kept because changing it would change those runs' robot
// motion, choices and trials. Most are one multiplier plus an offset, which does not keep
// them apart in general (plan_trial_chance(s, t) and target_trial_rig(s', t') can meet); a
// new stream must not be added there.
#pragma once

#include <cstdint>
#include <string_view>

namespace curious::common {

// SplitMix64's finaliser: a bijection that spreads nearby inputs over the whole range.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// FNV-1a of a stream's name.
constexpr std::uint64_t stream_hash(std::string_view name) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (char c : name) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
  return h;
}

// The seed of element `index` of the stream named `stream` in a run seeded `run_seed`.
constexpr std::uint64_t seed_stream(std::uint64_t run_seed, std::string_view stream,
                                    std::uint64_t index = 0) {
  return splitmix64(splitmix64(run_seed ^ stream_hash(stream)) ^ splitmix64(index));
}

namespace legacy {

inline constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ull;

// The encoders' noise of a robot seeded `seed` is drawn from `seed` itself
// (robot/sim_robot.cc); moving body i's travels from this.
constexpr std::uint64_t moving_body(std::uint64_t seed, std::uint64_t i) {
  return seed * kGolden + 0xB0C5 + i;
}
// Agent `agent`'s explorer (0 for the first) in a run (experiments/agent_stepper.cc).
constexpr std::uint64_t explorer(std::uint64_t seed, std::uint64_t agent) {
  return seed * kGolden + agent + 1;
}
// The tie rule's generator of a run's state graphs: mixed, with a constant of its own
// ("ties" in ASCII), apart from every explorer's.
constexpr std::uint64_t tie_rule(std::uint64_t seed) {
  return splitmix64(seed ^ 0x7469657300000000ull);
}
// Plan trials (evaluation/): the start/goal pairs drawn, the redraws of trial t's start,
// trial t's chance (encoder noise and moving bodies, SimRobot::reseed), and the disturbing
// part's wandering from that chance's seed.
constexpr std::uint64_t plan_trial_pairs(std::uint64_t seed) { return seed * kGolden + 0x51; }
constexpr std::uint64_t plan_start_redraws(std::uint64_t seed, std::uint64_t t) {
  return seed * 0x2545F4914F6CDD1Dull + t;
}
constexpr std::uint64_t plan_trial_chance(std::uint64_t seed, std::uint64_t t) {
  return seed * 0xD1B54A32D192ED03ull + t;
}
constexpr std::uint64_t disturber_wandering(std::uint64_t chance_seed) {
  return chance_seed * 31 + 7;
}
// The PRM's sampler in plan trials, from the trials' seed: OMPL refuses 0.
constexpr std::uint32_t prm_seed(std::uint64_t seed) {
  return static_cast<std::uint32_t>(seed % 0xFFFFFFFFull) + 1;
}
// Target trials (evaluation/target_trials.cc): the targets and starts drawn, and trial t's
// rig.
constexpr std::uint64_t target_draws(std::uint64_t seed) { return seed * kGolden + 0x7a; }
constexpr std::uint64_t target_trial_rig(std::uint64_t seed, std::uint64_t t) {
  return seed + 1 + t;
}
// A planner comparison's model m (0 for the first): its pairs and its world
// (evaluation/planner_comparison.cc).
constexpr std::uint64_t comparison_model(std::uint64_t seed, std::uint64_t m) { return seed + m; }
// The tie rule's draw for a state added to a space (growth), from the space's tie seed.
constexpr std::uint64_t added_state_ties(std::uint64_t tie_seed, std::uint64_t state) {
  return tie_seed ^ (kGolden * (state + 1));
}
// The agent benchmark's simulated world (cli's bench-agent).
constexpr std::uint64_t agent_bench_world(std::uint64_t seed) { return seed * 31 + 7; }

}  // namespace legacy
}  // namespace curious::common
