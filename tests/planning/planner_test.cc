#include "planning/planner.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

#include "planning/target_plan.h"

namespace curious::planning {
namespace {

using agent::Bin;
using agent::StateSpace;
using agent::TransitionModel;

// A model with the given bins per state-action (dense index), no tries, rewards or visits.
TransitionModel hand_made(const StateSpace& space, std::vector<std::vector<Bin>> bins) {
  const int n = space.num_state_actions();
  return TransitionModel(space, std::move(bins), std::vector<int>(n), std::vector<double>(n),
                         std::vector<int>(space.num_states()));
}

// Every action reaches its intended goal, always.
TransitionModel reliable(const StateSpace& space) {
  std::vector<std::vector<Bin>> bins(space.num_state_actions());
  for (int s = 0; s < space.num_states(); ++s) {
    for (int a = 0; a < space.k(); ++a)
      bins[space.state_action_index(s, a)] = {{space.goal(s, a), 1}};
  }
  return hand_made(space, std::move(bins));
}

// Three states on a line: S = 0 at 0.0, A = 1 at 0.3, G = 2 at 0.6, two actions each
// (nearest first, ties to the lower index): S -> A, S -> G; A -> S, A -> G; G -> A, G -> S.
// The shortcut S -> G succeeds 30 % of the time (else the arm stays in S); the detour
// S -> A -> G always works.
struct Shortcut {
  static constexpr int kS = 0, kA = 1, kG = 2;
  static constexpr int kToA = 0, kShortcut = 1;
  StateSpace space = StateSpace::from_samples({{0.0}, {0.3}, {0.6}}, 2);
  TransitionModel model = hand_made(space, {
                                               {{kA, 10}},          // S -> A
                                               {{kG, 3}, {kS, 7}},  // S -> G, unreliable
                                               {{kS, 10}},          // A -> S
                                               {{kG, 10}},          // A -> G
                                               {{kA, 10}},          // G -> A
                                               {{kS, 10}},          // G -> S
                                           });
};

TEST(PlannerTest, ShortcutSpaceIsWhatTheTestAssumes) {
  const Shortcut f;
  EXPECT_EQ(f.space.goal(Shortcut::kS, Shortcut::kToA), Shortcut::kA);
  EXPECT_EQ(f.space.goal(Shortcut::kS, Shortcut::kShortcut), Shortcut::kG);
  EXPECT_EQ(f.space.goal(Shortcut::kA, 1), Shortcut::kG);
  EXPECT_NEAR(f.model.probability(Shortcut::kS, Shortcut::kShortcut, Shortcut::kG), 0.3, 1e-12);
}

TEST(PlannerTest, MdpTakesTheReliableDetourGraphTakesTheShortcut) {
  const Shortcut f;
  MdpPlanner mdp(f.model);
  GraphPlanner graph(f.space);
  mdp.plan(Shortcut::kG);
  graph.plan(Shortcut::kG);

  // Retrying the shortcut is worth 0.3 / (1 - 0.9 * 0.7) = 0.81; the detour 0.9 * 1.
  EXPECT_EQ(mdp.next_action(Shortcut::kS), Shortcut::kToA);
  EXPECT_NEAR(mdp.values()[Shortcut::kS], 0.9, 1e-5);
  EXPECT_NEAR(mdp.values()[Shortcut::kA], 1.0, 1e-5);
  EXPECT_EQ(mdp.next_action(Shortcut::kA), 1);

  EXPECT_EQ(graph.next_action(Shortcut::kS), Shortcut::kShortcut);
  EXPECT_EQ(graph.steps_to_goal()[Shortcut::kS], 1);
  EXPECT_EQ(graph.steps_to_goal()[Shortcut::kA], 1);

  EXPECT_EQ(mdp.next_action(Shortcut::kG), std::nullopt);
  EXPECT_EQ(graph.next_action(Shortcut::kG), std::nullopt);
}

TEST(PlannerTest, MdpAlsoTakesTheShortcutOnceItIsReliableEnough) {
  // At 95 % the shortcut is worth 0.95 / (1 - 0.9 * 0.05) = 0.995 > 0.9: the MDP is not
  // simply avoiding long edges.
  Shortcut f;
  f.model = hand_made(f.space, {{{Shortcut::kA, 10}},
                                {{Shortcut::kG, 19}, {Shortcut::kS, 1}},
                                {{Shortcut::kS, 10}},
                                {{Shortcut::kG, 10}},
                                {{Shortcut::kA, 10}},
                                {{Shortcut::kS, 10}}});
  MdpPlanner mdp(f.model);
  mdp.plan(Shortcut::kG);
  EXPECT_EQ(mdp.next_action(Shortcut::kS), Shortcut::kShortcut);
}

// The shortcut at 50 %: retrying it is worth 0.5 / (1 - 0.9 * 0.5) = 0.909, more than the
// detour's 0.9, so the paper's planner (no off-plan cost) takes it. The off-plan discount
// d = exp(-c / 2) makes it 0.5 d / (1 - 0.45 d), less than 0.9 from c = 0.011 on.
Shortcut coin_flip_shortcut() {
  Shortcut f;
  f.model = hand_made(f.space, {{{Shortcut::kA, 10}},
                                {{Shortcut::kG, 5}, {Shortcut::kS, 5}},
                                {{Shortcut::kS, 10}},
                                {{Shortcut::kG, 10}},
                                {{Shortcut::kA, 10}},
                                {{Shortcut::kS, 10}}});
  return f;
}

TEST(PlannerTest, TheOffPlanCostMovesTheMdpFromTheShortcutToTheDetour) {
  const Shortcut f = coin_flip_shortcut();
  MdpPlanner plain(f.model);
  plain.plan(Shortcut::kG);
  EXPECT_EQ(plain.next_action(Shortcut::kS), Shortcut::kShortcut);
  EXPECT_NEAR(plain.values()[Shortcut::kS], 0.5 / 0.55, 1e-5);

  MdpPlanner averse(f.model, {.off_plan_cost = 0.05});
  averse.plan(Shortcut::kG);
  EXPECT_EQ(averse.next_action(Shortcut::kS), Shortcut::kToA);
  EXPECT_NEAR(averse.values()[Shortcut::kS], 0.9, 1e-5);  // the detour is never off plan
  EXPECT_EQ(averse.next_action(Shortcut::kA), 1);

  // Back again: the same cost does not make it refuse a shortcut that is reliable enough.
  Shortcut reliable_enough = f;
  reliable_enough.model = hand_made(f.space, {{{Shortcut::kA, 10}},
                                              {{Shortcut::kG, 99}, {Shortcut::kS, 1}},
                                              {{Shortcut::kS, 10}},
                                              {{Shortcut::kG, 10}},
                                              {{Shortcut::kA, 10}},
                                              {{Shortcut::kS, 10}}});
  MdpPlanner averse_again(reliable_enough.model, {.off_plan_cost = 0.05});
  averse_again.plan(Shortcut::kG);
  EXPECT_EQ(averse_again.next_action(Shortcut::kS), Shortcut::kShortcut);
}

TEST(PlannerTest, ACostNeverMakesALoopOfReliableActionsBeatTheGoal) {
  // Every way into G is risky (S -> G 10 %, A -> G 50 %), and S <-> A is a loop of sure
  // actions. A subtracted cost would make every way to G worth less than the loop's 0; the
  // discount keeps them positive, so even at a large cost the arm still arrives.
  Shortcut f;
  f.model = hand_made(f.space, {{{Shortcut::kA, 10}},
                                {{Shortcut::kG, 1}, {Shortcut::kS, 9}},
                                {{Shortcut::kS, 10}},
                                {{Shortcut::kG, 5}, {Shortcut::kA, 5}},
                                {{Shortcut::kA, 10}},
                                {{Shortcut::kS, 10}}});
  MdpPlanner averse(f.model, {.off_plan_cost = 3.0});
  averse.plan(Shortcut::kG);
  EXPECT_GT(averse.values()[Shortcut::kS], 0.0);
  EXPECT_GT(averse.values()[Shortcut::kA], 0.0);
  EXPECT_EQ(averse.next_action(Shortcut::kA), 1);  // A -> G, the less risky way in
  std::mt19937_64 rng(8);
  auto act = [&](int state, int action) {
    const int goal = f.space.goal(state, action);
    return std::bernoulli_distribution(f.model.probability(state, action, goal))(rng)
               ? goal
               : (state == Shortcut::kA && goal == Shortcut::kG ? Shortcut::kA : state);
  };
  for (int trial = 0; trial < 200; ++trial) {
    EXPECT_TRUE(execute_plan(averse, Shortcut::kS, act, 200).reached_goal) << trial;
  }
  EXPECT_THROW(MdpPlanner(f.model, {.off_plan_cost = -1.0}), std::invalid_argument);
  EXPECT_THROW(MdpPlanner(f.model, {.off_plan_cost = 101.0}), std::invalid_argument);
}

// Executed on the hand-built model's own outcomes, the planners' measures come out as the
// model says: the detour reaches on the first plan every time, the shortcut half the time.
TEST(PlannerTest, OnTheKnownModelTheDetourIsNeverOffPlanAndTheShortcutOftenIs) {
  const Shortcut f;  // the shortcut at 30 %
  MdpPlanner mdp(f.model);
  GraphPlanner graph(f.space);
  mdp.plan(Shortcut::kG);
  graph.plan(Shortcut::kG);
  std::mt19937_64 rng(5);
  auto act = [&](int state, int action) {
    const int goal = f.space.goal(state, action);
    return std::bernoulli_distribution(f.model.probability(state, action, goal))(rng) ? goal
                                                                                      : state;
  };
  int first_attempt[2] = {0, 0}, steps[2] = {0, 0};
  DiscretePlanner* planners[2] = {&mdp, &graph};
  for (int trial = 0; trial < 1000; ++trial) {
    for (int p = 0; p < 2; ++p) {
      const Execution run = execute_plan(*planners[p], Shortcut::kS, act, 100);
      ASSERT_TRUE(run.reached_goal);
      bool on_plan = true;
      for (size_t i = 0; i < run.actions.size(); ++i) {
        on_plan = on_plan && run.states[i + 1] == f.space.goal(run.states[i], run.actions[i]);
      }
      first_attempt[p] += on_plan ? 1 : 0;
      steps[p] += static_cast<int>(run.actions.size());
    }
  }
  EXPECT_EQ(first_attempt[0], 1000);
  EXPECT_EQ(steps[0], 2000);
  EXPECT_NEAR(first_attempt[1], 300, 50);  // 30 % first time; 3 sigma is 43
  EXPECT_NEAR(steps[1], 1000 / 0.3, 300);  // a geometric number of tries, mean 3.33
}

TEST(PlannerTest, BothReachEveryGoalOnAReliableLatticeInTheFewestActions) {
  const StateSpace space = StateSpace::lattice(4);  // 81 states, 16 actions each
  const TransitionModel model = reliable(space);
  MdpPlanner mdp(model);
  GraphPlanner graph(space);
  auto act = [&](int s, int a) { return space.goal(s, a); };
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int goal = static_cast<int>(rng() % space.num_states());
    mdp.plan(goal);
    graph.plan(goal);
    for (int start = 0; start < space.num_states(); ++start) {
      const int fewest = graph.steps_to_goal()[start];
      ASSERT_GE(fewest, 0) << "lattice should be strongly connected";
      const Execution by_graph = execute_plan(graph, start, act, 100);
      const Execution by_mdp = execute_plan(mdp, start, act, 100);
      ASSERT_TRUE(by_graph.reached_goal) << start << " -> " << goal;
      ASSERT_TRUE(by_mdp.reached_goal) << start << " -> " << goal;
      EXPECT_EQ(static_cast<int>(by_graph.actions.size()), fewest);
      // With certain outcomes, discounting makes the MDP minimise the number of actions too.
      EXPECT_EQ(static_cast<int>(by_mdp.actions.size()), fewest);
      EXPECT_EQ(by_mdp.states.back(), goal);
    }
  }
}

// On some state-actions only: the shortcut left out, the graph takes the detour; every
// action of S left out, S has no way to G; a mask of the wrong size is refused.
TEST(PlannerTest, TheGraphOnUsableStateActionsOnly) {
  const Shortcut f;
  std::vector<bool> usable(f.space.num_state_actions(), true);
  usable[f.space.state_action_index(Shortcut::kS, Shortcut::kShortcut)] = false;
  GraphPlanner graph(f.space, usable);
  graph.plan(Shortcut::kG);
  EXPECT_EQ(graph.next_action(Shortcut::kS), Shortcut::kToA);
  EXPECT_EQ(graph.steps_to_goal()[Shortcut::kS], 2);
  usable[f.space.state_action_index(Shortcut::kS, Shortcut::kToA)] = false;
  GraphPlanner stuck(f.space, usable);
  stuck.plan(Shortcut::kG);
  EXPECT_EQ(stuck.next_action(Shortcut::kS), std::nullopt);
  EXPECT_EQ(stuck.steps_to_goal()[Shortcut::kS], -1);
  EXPECT_EQ(stuck.next_action(Shortcut::kA), 1);  // A's own way is still there
  EXPECT_THROW(GraphPlanner(f.space, std::vector<bool>(5, true)), std::invalid_argument);
}

TEST(PlannerTest, ExecutionFollowsWhereTheRobotActuallyEnds) {
  // On the shortcut model, a run that happens to be pushed back (A -> S once) still ends at G.
  const Shortcut f;
  MdpPlanner mdp(f.model);
  mdp.plan(Shortcut::kG);
  int pushes_left = 1;
  auto act = [&](int s, int a) {
    if (s == Shortcut::kA && pushes_left-- > 0) return Shortcut::kS;
    return f.space.goal(s, a);
  };
  const Execution run = execute_plan(mdp, Shortcut::kS, act, 10);
  EXPECT_TRUE(run.reached_goal);
  EXPECT_EQ(run.states, (std::vector<int>{Shortcut::kS, Shortcut::kA, Shortcut::kS, Shortcut::kA,
                                          Shortcut::kG}));
  EXPECT_EQ(run.actions.size(), 4u);
}

// The flaw the shelf and panel trials showed: the world blocks a step the plan believes in
// (the arm stays where it was), and a closed loop on a fixed plan asks again, gets the same
// step, and is blocked again until its actions run out. Setting the step aside makes both
// planners go the other way round.
TEST(PlannerTest, AFailedStepSetAsideMakesThePlanGoTheOtherWayRound) {
  const Shortcut f;
  const TransitionModel believes_every_step = reliable(f.space);
  MdpPlanner mdp(believes_every_step);
  GraphPlanner graph(f.space);
  DiscretePlanner* planners[] = {&mdp, &graph};
  // The world: the shortcut S -> G is blocked, every other step arrives.
  auto act = [&](int s, int a) {
    return s == Shortcut::kS && a == Shortcut::kShortcut ? s : f.space.goal(s, a);
  };
  for (DiscretePlanner* planner : planners) {
    planner->plan(Shortcut::kG);
    ASSERT_EQ(planner->next_action(Shortcut::kS), Shortcut::kShortcut) << planner->name();
    const Execution stuck = execute_plan(*planner, Shortcut::kS, act, 10);
    EXPECT_FALSE(stuck.reached_goal) << planner->name();
    EXPECT_EQ(stuck.actions, std::vector<int>(10, Shortcut::kShortcut)) << planner->name();
    EXPECT_TRUE(stuck.set_aside.empty());

    const Execution round = execute_plan(*planner, Shortcut::kS, act, 10,
                                         ExecutionOptions{.set_aside_failed_steps = true});
    EXPECT_TRUE(round.reached_goal) << planner->name();
    EXPECT_EQ(round.states,
              (std::vector<int>{Shortcut::kS, Shortcut::kS, Shortcut::kA, Shortcut::kG}))
        << planner->name();
    EXPECT_EQ(round.set_aside,
              (std::vector<int>{f.space.state_action_index(Shortcut::kS, Shortcut::kShortcut)}));
    // The planner is left as the execution found it: the shortcut is its plan again.
    EXPECT_TRUE(planner->excluded().empty()) << planner->name();
    EXPECT_EQ(planner->next_action(Shortcut::kS), Shortcut::kShortcut) << planner->name();
  }
}

// `plan --target` runs its plan as plan trials run theirs: where the old loop (execute_plan
// without the set-aside, what plan_to_target ran) repeats the blocked shortcut until its
// actions run out, the target's plan sets it aside and goes round.
TEST(PlannerTest, APlanToATargetSetsAFailedStepAsidePlanTrialsAlike) {
  const Shortcut f;
  const TransitionModel believes_every_step = reliable(f.space);
  auto act = [&](int s, int a) {
    return s == Shortcut::kS && a == Shortcut::kShortcut ? s : f.space.goal(s, a);
  };
  const std::vector<double> target = {0.62};  // in G's region
  const TargetPlan plan = plan_to_target(believes_every_step, target, Shortcut::kS, act, 10);
  EXPECT_EQ(plan.goal_state, Shortcut::kG);
  EXPECT_TRUE(plan.execution.reached_goal);
  EXPECT_EQ(plan.execution.states,
            (std::vector<int>{Shortcut::kS, Shortcut::kS, Shortcut::kA, Shortcut::kG}));
  EXPECT_EQ(plan.execution.set_aside,
            (std::vector<int>{f.space.state_action_index(Shortcut::kS, Shortcut::kShortcut)}));

  // The same plan in the old loop, and in the trials' loop on the planner plan trials use.
  MdpPlanner mdp(believes_every_step);
  mdp.plan(plan.goal_state);
  const Execution retried = execute_plan(mdp, Shortcut::kS, act, 10);
  EXPECT_FALSE(retried.reached_goal);
  EXPECT_EQ(retried.actions, std::vector<int>(10, Shortcut::kShortcut));
  const Execution trial = execute_trial_plan(mdp, Shortcut::kS, act, 10);
  EXPECT_EQ(trial.states, plan.execution.states);
  EXPECT_EQ(trial.set_aside, plan.execution.set_aside);
}

// With every way from a state set aside, the execution stops there rather than retrying.
TEST(PlannerTest, WithEveryWaySetAsideTheExecutionStops) {
  const Shortcut f;
  GraphPlanner graph(f.space);
  graph.plan(Shortcut::kG);
  // Both of S's steps are blocked.
  auto act = [&](int s, int a) { return s == Shortcut::kS ? s : f.space.goal(s, a); };
  const Execution run =
      execute_plan(graph, Shortcut::kS, act, 10, ExecutionOptions{.set_aside_failed_steps = true});
  EXPECT_FALSE(run.reached_goal);
  EXPECT_EQ(run.actions, (std::vector<int>{Shortcut::kShortcut, Shortcut::kToA}));
  EXPECT_EQ(run.set_aside.size(), 2u);
}

TEST(PlannerTest, ExcludedStateActionsAreLeftOutOfPlans) {
  const Shortcut f;
  const TransitionModel model = reliable(f.space);
  MdpPlanner mdp(model);
  GraphPlanner graph(f.space);
  std::vector<bool> excluded(f.space.num_state_actions(), false);
  excluded[f.space.state_action_index(Shortcut::kS, Shortcut::kShortcut)] = true;
  DiscretePlanner* planners[] = {&mdp, &graph};
  for (DiscretePlanner* planner : planners) {
    planner->set_excluded(excluded);
    planner->plan(Shortcut::kG);
    EXPECT_EQ(planner->next_action(Shortcut::kS), Shortcut::kToA) << planner->name();
    EXPECT_THROW(planner->set_excluded(std::vector<bool>(5, true)), std::invalid_argument);
    planner->set_excluded({});
    planner->plan(Shortcut::kG);
    EXPECT_EQ(planner->next_action(Shortcut::kS), Shortcut::kShortcut) << planner->name();
  }
  EXPECT_EQ(graph.steps_to_goal()[Shortcut::kS], 1);
}

TEST(PlannerTest, GraphReportsAGoalNoActionLeadsTo) {
  // k = 1 on {0, 0.1, 0.2, 1.0}: 0 -> 1, 1 -> 0 (tie with 2, lower index), 2 -> 1, 3 -> 2.
  // No action intends to reach 3.
  const StateSpace space = StateSpace::from_samples(
      {{0.0}, {0.1}, {0.2}, {1.0}}, agent::Connectivity{1, agent::TieRule::kIndex, 0});
  GraphPlanner graph(space);
  graph.plan(3);
  for (int s = 0; s < 3; ++s) {
    EXPECT_EQ(graph.next_action(s), std::nullopt) << s;
    EXPECT_EQ(graph.steps_to_goal()[s], -1) << s;
    EXPECT_EQ(graph.policy()[s], -1) << s;
  }
  // The other way round works: 3 -> 2 -> 1 -> 0.
  graph.plan(0);
  EXPECT_EQ(graph.steps_to_goal()[3], 3);
  const Execution run = execute_plan(
      graph, 3, [&](int s, int a) { return space.goal(s, a); }, 10);
  EXPECT_TRUE(run.reached_goal);
  EXPECT_EQ(run.states, (std::vector<int>{3, 2, 1, 0}));

  const TransitionModel model = reliable(space);
  MdpPlanner mdp(model);
  mdp.plan(3);
  for (int s = 0; s < 3; ++s) {
    EXPECT_EQ(mdp.next_action(s), std::nullopt) << s;
    EXPECT_EQ(mdp.values()[s], 0.0) << s;
  }
  const Execution stuck = execute_plan(
      mdp, 0, [&](int s, int a) { return space.goal(s, a); }, 10);
  EXPECT_FALSE(stuck.reached_goal);
  EXPECT_TRUE(stuck.actions.empty());
}

TEST(PlannerTest, MdpReportsAGoalTheModelNeverSawReached) {
  // The graph can reach G, but every action aimed at G was seen to stay put: the learned
  // model knows no way there, the graph planner does not care.
  Shortcut f;
  f.model = hand_made(f.space, {{{Shortcut::kA, 10}},
                                {{Shortcut::kS, 10}},
                                {{Shortcut::kS, 10}},
                                {{Shortcut::kA, 10}},
                                {{Shortcut::kA, 10}},
                                {{Shortcut::kS, 10}}});
  MdpPlanner mdp(f.model);
  mdp.plan(Shortcut::kG);
  EXPECT_EQ(mdp.next_action(Shortcut::kS), std::nullopt);
  EXPECT_EQ(mdp.next_action(Shortcut::kA), std::nullopt);
  GraphPlanner graph(f.space);
  graph.plan(Shortcut::kG);
  EXPECT_EQ(graph.next_action(Shortcut::kS), Shortcut::kShortcut);
}

TEST(PlannerTest, ReplanningReplacesThePlan) {
  const StateSpace space = StateSpace::lattice(2);  // 9 states, 4 actions
  const TransitionModel model = reliable(space);
  MdpPlanner mdp(model);
  mdp.plan(0);
  EXPECT_EQ(mdp.goal(), 0);
  EXPECT_EQ(mdp.next_action(0), std::nullopt);
  EXPECT_TRUE(mdp.next_action(8).has_value());
  mdp.plan(8);
  EXPECT_EQ(mdp.goal(), 8);
  EXPECT_EQ(mdp.next_action(8), std::nullopt);
  ASSERT_TRUE(mdp.next_action(0).has_value());
  EXPECT_TRUE(mdp.solution().converged);
}

TEST(PlannerTest, BadGoalsAndStatesAreRejected) {
  const Shortcut f;
  MdpPlanner mdp(f.model);
  GraphPlanner graph(f.space);
  DiscretePlanner* planners[] = {&mdp, &graph};
  for (DiscretePlanner* planner : planners) {
    EXPECT_EQ(planner->goal(), std::nullopt);
    EXPECT_THROW(planner->next_action(0), std::logic_error) << planner->name();
    EXPECT_THROW(planner->plan(-1), std::invalid_argument) << planner->name();
    EXPECT_THROW(planner->plan(3), std::invalid_argument) << planner->name();
    EXPECT_EQ(planner->goal(), std::nullopt) << "a rejected goal leaves no plan";
    planner->plan(Shortcut::kG);
    EXPECT_THROW(planner->next_action(3), std::invalid_argument) << planner->name();
    EXPECT_THROW(planner->next_action(-1), std::invalid_argument) << planner->name();
  }
  try {
    mdp.plan(7);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("goal state 7"), std::string::npos) << e.what();
  }
  EXPECT_EQ(mdp.name(), "mdp");
  EXPECT_EQ(graph.name(), "graph");
  EXPECT_THROW(MdpPlanner(f.model, {.gamma = 1.0}), std::invalid_argument);
  EXPECT_THROW(MdpPlanner(f.model, {.delta = 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace curious::planning
