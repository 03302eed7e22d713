// Google Benchmark for the bottom two layers on the iCub model: a bare MuJoCo step, a
// step through the simulated hardware (servos, encoders), and one reactive control tick
// (forces, geometric model, 4 physics steps). `curious bench` reports the same in one
// JSON object; this is the repeatable, statistical version.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "spec/experiment_spec.h"

namespace {

using namespace curious;

const std::string kRobotModel =
    std::string(CURIOUS_SOURCE_DIR) + "/robots/icub/icub_upper_body.xml";

void BM_RawMujocoStep(benchmark::State& state) {
  char error[1000] = "";
  mjModel* model = mj_loadXML(kRobotModel.c_str(), nullptr, error, sizeof(error));
  if (!model) {
    state.SkipWithError(error);
    return;
  }
  mjData* data = mj_makeData(model);
  for (auto _ : state) mj_step(model, data);
  mj_deleteData(data);
  mj_deleteModel(model);
}
BENCHMARK(BM_RawMujocoStep);

void BM_SimRobotStep(benchmark::State& state) {
  robot::SimRobotConfig config =
      spec::load_experiment_spec(spec::shipped_spec_path("single-arm")).world.robot.hardware;
  config.model_path = kRobotModel;
  robot::SimRobot robot(config);
  std::vector<double> q(robot.joints().size());
  for (auto _ : state) {
    robot.read_encoders(q);
    robot.step();
  }
}
BENCHMARK(BM_SimRobotStep);

void BM_ReactiveTick(benchmark::State& state) {
  const auto spec =
      spec::load_experiment_spec(spec::shipped_spec_path(state.range(0) ? "table" : "single-arm"));
  auto rig = experiments::make_rig(spec.world, 1);
  auto& controller = *rig.controller;
  const int arm = controller.part_index("right_arm");
  const std::vector<std::vector<double>> targets = {{-60, 40, 20, 40, 0, 0, 0},
                                                    {-20, 100, 50, 90, 0, 0, 0}};
  size_t next = 0;
  for (auto _ : state) {
    if (!controller.action_running(arm)) {
      controller.start_action(arm, targets[next++ % targets.size()]);
    }
    controller.tick();
  }
}
BENCHMARK(BM_ReactiveTick)->Arg(0)->Arg(1)->ArgName("table");

}  // namespace

BENCHMARK_MAIN();
