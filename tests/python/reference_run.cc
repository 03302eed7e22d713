// The C++ side of the Python explorer test (test_explore.py): a shipped experiment explored
// by least-tried with ties broken by the lowest action index, a deterministic rule that the
// test writes once more in Python. Same spec and seed, so the two runs must agree.
//   python_reference_run EXPERIMENT OUT TRANSITIONS SEED
#include <cstdlib>
#include <iostream>
#include <string>

#include "exploration/exploration.h"
#include "spec/experiment_spec.h"
#include "spec/spec_run.h"

namespace {

using namespace curious;

class LowestLeastTried : public agent::Explorer {
 public:
  LowestLeastTried(const agent::StateSpace& space, std::uint64_t seed) : Explorer(space, seed) {}
  std::string_view name() const override { return "lowest-least-tried"; }
  int choose_action(int state) override {
    int best = 0;
    for (int a = 1; a < space().num_actions(state); ++a) {
      if (model().tries(state, a) < model().tries(state, best)) best = a;
    }
    return best;
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: python_reference_run EXPERIMENT OUT TRANSITIONS SEED\n";
    return 2;
  }
  try {
    spec::ExperimentSpec spec = spec::load_experiment_spec(
        spec::shipped_spec_path(argv[1]), {{{"transitions", argv[3]}, {"seed", argv[4]}}, ""});
    auto rig = experiments::make_rig(spec.world, spec.seed);
    experiments::ExplorationOptions options = spec::exploration_options(spec);
    options.out_dir = argv[2];
    options.meta = spec::run_meta(spec, rig);
    options.make_explorer = [](const agent::StateSpace& space, std::uint64_t seed, int) {
      return std::make_unique<LowestLeastTried>(space, seed);
    };
    const auto events = spec::event_observer(spec, rig);
    experiments::run_exploration(rig, spec.agents, options, events.get());
  } catch (const std::exception& e) {
    std::cerr << "python_reference_run: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
