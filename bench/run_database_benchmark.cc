// The run database's cost per transition: one commit of one transition row and a 4 KB
// checkpoint, as the exploration loop makes after every ended action (issue 11; runs make
// about 70 transitions per wall-clock second, and the goal is under 5 % overhead, i.e. under
// about 700 us per commit). With synchronous=NORMAL (the default) and FULL, on the file
// system of $TMPDIR (or /tmp): run it where runs are written.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <random>
#include <string>

#include "run_store/run_database.h"

namespace {

namespace fs = std::filesystem;
using namespace curious::experiments;

TransitionRow arm_row(int n) {
  return {.agent = "arm",
          .n = n,
          .state = n % 81,
          .action = n % 16,
          .goal = (n * 7) % 81,
          .outcome = (n * 7) % 81,
          .ending = "settled",
          .start_robot_s = 2.0 * n,
          .duration_s = 1.9,
          .reward = 0.25,
          .start_deg = {-30.0, 20.0, 10.0, 45.0, 0.0, 0.0, 0.0},
          .final_deg = {-31.0, 21.0, 11.0, 46.0, 0.0, 0.0, 0.0},
          .events = {{"contact", false}}};
}

std::string random_bytes(std::size_t size) {
  std::string bytes(size, '\0');
  std::mt19937 generator(1);
  for (char& c : bytes) c = static_cast<char>(generator() & 0xff);
  return bytes;
}

// Commits transitions one at a time into a fresh run; arg 0 is NORMAL, 1 FULL; arg 1 the
// checkpoint's bytes.
void BM_CommitOneTransition(benchmark::State& state) {
  const RunDatabaseSync sync =
      state.range(0) == 0 ? RunDatabaseSync::normal : RunDatabaseSync::full;
  const std::string checkpoint = random_bytes(static_cast<std::size_t>(state.range(1)));
  const fs::path dir =
      fs::temp_directory_path() / ("run_database_bench_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    RunDatabase db = RunDatabase::create(dir.string(), {{"experiment", "bench"}}, sync);
    int n = 0;
    for (auto _ : state) db.commit({arm_row(++n)}, {}, {}, checkpoint);
  }
  fs::remove_all(dir);
}
BENCHMARK(BM_CommitOneTransition)
    ->ArgNames({"full", "checkpoint_bytes"})
    ->Args({0, 4096})
    ->Args({1, 4096})
    ->Args({0, 65536})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

// The same with a reward snapshot of an arm's 1296 state-actions in the commit (Figure 6
// takes one after 0, 250, 500, 1000, ... transitions).
void BM_CommitWithRewardSnapshot(benchmark::State& state) {
  const std::string checkpoint = random_bytes(4096);
  const fs::path dir =
      fs::temp_directory_path() / ("run_database_bench_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    RunDatabase db = RunDatabase::create(dir.string(), {{"experiment", "bench"}});
    const std::vector<double> rewards(1296, 0.5);
    int n = 0;
    for (auto _ : state) {
      ++n;
      db.commit({arm_row(n)}, {{.agent = "arm", .n = n, .rewards = rewards}}, {}, checkpoint);
    }
  }
  fs::remove_all(dir);
}
BENCHMARK(BM_CommitWithRewardSnapshot)->Unit(benchmark::kMicrosecond)->UseRealTime();

// A commit with the trajectory's samples since the last one (issue 17): arg 0 of them, of
// the iCub's 17 joints, and a 16 KB checkpoint as an exploration's. The single-arm run at
// 10 Hz commits about 28 per transition (11 206 s of robot time over 4000 transitions).
void BM_CommitWithTrajectory(benchmark::State& state) {
  const std::string checkpoint = random_bytes(16384);
  const fs::path dir =
      fs::temp_directory_path() / ("run_database_bench_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    RunDatabase db = RunDatabase::create(dir.string(), {{"experiment", "bench"}});
    std::vector<PoseRow> samples(static_cast<std::size_t>(state.range(0)));
    for (std::size_t i = 0; i < samples.size(); ++i) {
      samples[i] = {.robot_s = 0.1 * static_cast<double>(i), .q_deg = std::vector<double>(17, 1.5)};
    }
    int n = 0;
    for (auto _ : state) db.commit({arm_row(++n)}, {}, samples, checkpoint);
  }
  fs::remove_all(dir);
}
BENCHMARK(BM_CommitWithTrajectory)
    ->ArgNames({"samples"})
    ->Arg(0)
    ->Arg(28)
    ->Unit(benchmark::kMicrosecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
