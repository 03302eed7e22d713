#include "cli/physics_bench.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

#include "agent/state_space.h"
#include "exploration/part_agent.h"
#include "robot/mjcf.h"

namespace curious::experiments {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

nlohmann::json run_physics_bench(const BenchOptions& options) {
  if (options.steps <= 0) throw std::invalid_argument("--steps must be positive");
  const robot::MjcfSource source = world_model(options.world);

  // Bare MuJoCo: the model's own dynamics, nothing of ours in the loop.
  robot::MjModelPtr model_owner = robot::load_mjcf(source);
  mjModel* model = model_owner.get();
  robot::MjDataPtr data_owner(mj_makeData(model));
  mjData* data = data_owner.get();
  const double timestep = model->opt.timestep;
  auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < options.steps; ++i) mj_step(model, data);
  const double raw_s = seconds_since(start);

  // Through the robot interface: servos hold a pose, encoders are read every tick.
  Rig rig = make_rig(options.world, 1);
  robot::SimRobot& robot = *rig.robot;
  std::vector<double> q(robot.joints().size());
  robot.read_encoders(q);
  for (size_t j = 0; j < q.size(); ++j) robot.command_position(static_cast<int>(j), q[j]);
  const double tick_s = rig.controller->period_s();
  const int steps_per_tick = std::max(1, static_cast<int>(std::lround(tick_s / timestep)));
  start = std::chrono::steady_clock::now();
  for (int i = 0; i < options.steps; ++i) {
    if (i % steps_per_tick == 0) robot.read_encoders(q);
    robot.step();
  }
  const double robot_s = seconds_since(start);

  // With the reactive layer: the agent's part moves between random lattice states.
  reactive::ReactiveController& controller = *rig.controller;
  const AgentSpec& spec = options.agent;
  const PartAgent arm(spec.name, controller, spec.part, spec.learned_joints);
  const agent::StateSpace space = agent::StateSpace::lattice(
      static_cast<int>(spec.learned_joints.size()), spec.lattice, agent::Connectivity{});
  std::mt19937_64 rng(1);
  std::uniform_int_distribution<int> any_state(0, space.num_states() - 1);
  const int ticks = std::max(1, options.steps / steps_per_tick);
  int actions = 0;
  start = std::chrono::steady_clock::now();
  for (int t = 0; t < ticks; ++t) {
    if (!controller.action_running(arm.part())) {
      controller.start_action(arm.part(), arm.attractor_for(space, any_state(rng)));
      ++actions;
    }
    controller.tick();
  }
  const double reactive_s = seconds_since(start);
  const double reactive_steps = static_cast<double>(ticks) * steps_per_tick;
  const double robot_step_s = robot_s / options.steps;

  return {
      {"model", source.path},
      {"scene", options.world.scene.name},
      {"timestep_s", timestep},
      {"control_rate_hz", 1.0 / tick_s},
      {"steps", options.steps},
      {"raw_steps_per_s", options.steps / raw_s},
      {"robot_steps_per_s", options.steps / robot_s},
      {"reactive_steps_per_s", reactive_steps / reactive_s},
      {"reactive_to_raw_ratio", (reactive_steps / reactive_s) / (options.steps / raw_s)},
      {"control_tick_us", (reactive_s - reactive_steps * robot_step_s) / ticks * 1e6},
      {"reactive_actions", actions},
      {"robot_seconds_per_wall_second", ticks * tick_s / reactive_s},
  };
}

}  // namespace curious::experiments
