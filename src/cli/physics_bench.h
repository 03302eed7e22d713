// `curious bench`: how fast the layers run, measured in one process, one after another,
// on the same world model: bare MuJoCo stepping, stepping through the robot interface (servos,
// encoders), and the same with the reactive layer running actions.
#pragma once

#include <nlohmann/json.hpp>

#include "exploration/exploration.h"

namespace curious::experiments {

struct BenchOptions {
  WorldSpec world;
  AgentSpec agent;    // whose part moves between random states of its lattice
  int steps = 40000;  // physics steps per measurement
};

// raw_steps_per_s, robot_steps_per_s, reactive_steps_per_s, reactive_to_raw_ratio,
// control_tick_us (the reactive layer's own cost per tick, physics excluded), and the
// settings they were measured with.
nlohmann::json run_physics_bench(const BenchOptions& options);

}  // namespace curious::experiments
