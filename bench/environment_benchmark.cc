// The C++ side of the Python stepping benchmark (scripts/python_bench.sh): an experiment's
// Environment stepped from C++ with a fixed rule (action = transition mod actions), the
// same rule bench/python_env_bench.py steps from Python, so both move the robot alike.
//   environment_bench EXPERIMENT TRANSITIONS SEED  ->  prints wall seconds per transition
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <string>

#include "exploration/environment.h"
#include "spec/experiment_spec.h"

int main(int argc, char** argv) {
  using namespace curious;
  if (argc != 4) {
    std::cerr << "usage: environment_bench EXPERIMENT TRANSITIONS SEED\n";
    return 2;
  }
  try {
    const spec::ExperimentSpec spec = spec::load_experiment_spec(spec::shipped_spec_path(argv[1]));
    const int transitions = std::stoi(argv[2]);
    experiments::Environment env(spec.world, spec.agents, std::stoull(argv[3]));
    const auto start = std::chrono::steady_clock::now();
    std::uint64_t check = 0;
    for (int n = 0; n < transitions; ++n) {
      const int action = n % env.observation(0).num_actions;
      check += static_cast<std::uint64_t>(env.step({{0, action}})[0].next_state);
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // The sum of end states shows both sides made the same transitions.
    std::cout << wall / transitions << " " << check << "\n";
  } catch (const std::exception& e) {
    std::cerr << "environment_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
