// Google Benchmark for the bottom two layers on the paper's robot (the shipped single-arm
// and table experiments' worlds): a bare MuJoCo step, a step through the simulated
// hardware (servos, encoders), and one reactive control tick (forces, geometric model, 4
// physics steps) while the first agent's part moves. `curious bench` reports the same in
// one JSON object; this is the repeatable, statistical version.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "robot/mjcf.h"
#include "spec/experiment_spec.h"

namespace {

using namespace curious;

spec::ExperimentSpec shipped(bool table) {
  return spec::load_experiment_spec(spec::shipped_spec_path(table ? "table" : "single-arm"));
}

void BM_RawMujocoStep(benchmark::State& state) {
  robot::MjModelPtr model = robot::load_mjcf(experiments::world_model(shipped(false).world));
  robot::MjDataPtr data(mj_makeData(model.get()));
  for (auto _ : state) mj_step(model.get(), data.get());
}
BENCHMARK(BM_RawMujocoStep);

void BM_SimRobotStep(benchmark::State& state) {
  auto rig = experiments::make_rig(shipped(false).world, 1);
  robot::SimRobot& robot = *rig.robot;
  std::vector<double> q(robot.joints().size());
  for (auto _ : state) {
    robot.read_encoders(q);
    robot.step();
  }
}
BENCHMARK(BM_SimRobotStep);

void BM_ReactiveTick(benchmark::State& state) {
  const auto spec = shipped(state.range(0) != 0);
  auto rig = experiments::make_rig(spec.world, 1);
  auto& controller = *rig.controller;
  const int part = controller.part_index(spec.agents[0].part);
  // Between 30 % and 70 % of every joint's range, and back.
  std::vector<std::vector<double>> targets(2);
  for (int joint : controller.part_joints(part)) {
    const auto& j = controller.robot().joints()[static_cast<size_t>(joint)];
    targets[0].push_back(j.lower_deg + 0.3 * (j.upper_deg - j.lower_deg));
    targets[1].push_back(j.lower_deg + 0.7 * (j.upper_deg - j.lower_deg));
  }
  size_t next = 0;
  for (auto _ : state) {
    if (!controller.action_running(part)) {
      controller.start_action(part, targets[next++ % targets.size()]);
    }
    controller.tick();
  }
}
BENCHMARK(BM_ReactiveTick)->Arg(0)->Arg(1)->ArgName("table");

}  // namespace

BENCHMARK_MAIN();
