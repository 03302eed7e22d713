// A model partway through exploration, shared by the benchmarks so that solves and plans
// see realistic bins: 1000 curious transitions on the 4-D arm lattice where every 11th
// action is deflected to another neighbour, most state-actions still near their
// optimistic start.
#pragma once

#include "agent/explorer.h"

namespace curious::bench {

inline agent::TransitionModel explored_arm_model() {
  const agent::StateSpace space = agent::StateSpace::lattice(4);
  agent::CuriousExplorer explorer(space, 1);
  int s = 0;
  for (int t = 0; t < 1000; ++t) {
    const int a = explorer.choose_action(s);
    const int s_next = (s + a) % 11 == 0 ? space.goal(s, (a + 5) % 16) : space.goal(s, a);
    explorer.observe(s, a, s_next);
    s = s_next;
  }
  return explorer.model();
}

}  // namespace curious::bench
