// The parent agent's model and explorer (agent/parent_model.h, parent_explorer.h): the
// product space, which actions it learns, the lifted boring actions, planning to a goal set.
#include "agent/parent_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

#include "agent/parent_explorer.h"
#include "agent/value_iteration.h"

namespace curious::agent {
namespace {

// A "torso" of 3 states on a line (k 2) and an "arm" of 9 states (2-D lattice, k 4).
StateSpace torso() { return StateSpace::lattice(1, {0.25, 0.5, 0.75}, 2); }
StateSpace arm() { return StateSpace::lattice(2, {0.25, 0.5, 0.75}, 4); }

// A torso and an arm with optimistic models, and their parent, which learns the torso's
// first state-action and the arm's action 1 of its middle state.
struct Family {
  StateSpace t = torso(), a = arm();
  ParentModel parent{{t, a}, {{0}, {a.state_action_index(4, 1)}}};
  TransitionModel torso_model{t}, arm_model{a};
  Family() {
    torso_model.initialise_optimistic();
    arm_model.initialise_optimistic();
  }
};

ValueIterationOptions aiming_at(std::span<const int> goals) {
  ValueIterationOptions options;
  options.goal_states = goals;
  return options;
}

TEST(ParentModel, TheProductNumbersStatesLastChildFastestAndMovesOneChildAtATime) {
  const StateSpace t = torso(), a = arm();
  const ParentModel parent({t, a}, {{0}, {0}});
  const StateSpace& p = parent.space();
  ASSERT_EQ(p.num_states(), 27);
  EXPECT_EQ(p.k(), 6);
  EXPECT_EQ(p.dims(), 3);
  for (int x = 0; x < 27; ++x) {
    const std::vector<int> s = parent.child_states(x);
    EXPECT_EQ(s[0], x / 9);
    EXPECT_EQ(s[1], x % 9);
    EXPECT_EQ(parent.product_state(s), x);
    // The sample is the children's side by side.
    EXPECT_EQ(p.sample(x)[0], t.sample(s[0])[0]);
    EXPECT_EQ(p.sample(x)[1], a.sample(s[1])[0]);
    EXPECT_EQ(p.sample(x)[2], a.sample(s[1])[1]);
    for (int act = 0; act < 6; ++act) {
      const auto [c, ca] = parent.child_action(x, act);
      EXPECT_EQ(c, act < 2 ? 0 : 1);
      EXPECT_EQ(ca, act < 2 ? act : act - 2);
      std::vector<int> g = s;
      g[c] = (c == 0 ? t : a).goal(s[c], ca);
      EXPECT_EQ(p.goal(x, act), parent.product_state(g)) << x << " " << act;
    }
  }
  EXPECT_THROW(parent.child_states(27), std::invalid_argument);
  EXPECT_THROW(parent.product_state(std::vector<int>{3, 0}), std::invalid_argument);
  EXPECT_THROW(parent.product_state(std::vector<int>{0}), std::invalid_argument);
  EXPECT_THROW(parent.child_action(0, 6), std::invalid_argument);
}

TEST(ParentModel, LearnsItsChildrensInterestingStateActionsInEveryOtherChildsState) {
  const StateSpace t = torso(), a = arm();
  // The arm's action 1 of state 4 (the middle) is interesting; the torso's action 0 of 2.
  const int arm_sa = a.state_action_index(4, 1), torso_sa = t.state_action_index(2, 0);
  ParentModel parent({t, a}, {{torso_sa}, {arm_sa}});
  // Interesting arm action: once per torso state (3); torso action: once per arm state (9).
  EXPECT_EQ(parent.learned_state_actions().size(), 3u + 9u);
  for (int ts = 0; ts < 3; ++ts) {
    const int x = parent.product_state(std::vector<int>{ts, 4});
    EXPECT_TRUE(parent.learned(x, 2 + 1));
    EXPECT_FALSE(parent.learned(x, 2 + 0));
  }
  const int x = parent.product_state(std::vector<int>{1, 4});
  const int goal = parent.space().goal(x, 3);
  const int elsewhere = parent.product_state(std::vector<int>{2, 4});
  // Algorithm 1 on the parent's own distribution: a surprising outcome earns a reward.
  EXPECT_GT(parent.observe(x, 3, elsewhere), 0.0);
  EXPECT_EQ(parent.learned_model().tries()[parent.space().state_action_index(x, 3)], 1);
  // A boring action teaches the parent nothing.
  EXPECT_EQ(parent.observe(x, 2, goal), 0.0);
  EXPECT_EQ(parent.learned_model().tries()[parent.space().state_action_index(x, 2)], 0);
  EXPECT_THROW(parent.observe(x, 2, 27), std::invalid_argument);
  // Rewards: the parent's on learned state-actions, 0 elsewhere.
  const std::vector<double> r = parent.rewards();
  EXPECT_GT(r[parent.space().state_action_index(x, 3)], 0.0);
  EXPECT_EQ(r[parent.space().state_action_index(x, 2)], 0.0);
}

TEST(ParentModel, TheProductModelLiftsBoringActionsFromTheChildAndTakesLearnedOnesFromItself) {
  Family family;
  const StateSpace& a = family.a;
  ParentModel& parent = family.parent;
  TransitionModel &torso_model = family.torso_model, &arm_model = family.arm_model;
  // The arm's action 0 of state 4 once ended in state 8 instead of its goal.
  arm_model.observe(4, 0, 8);
  arm_model.observe(4, 1, 0);  // learned by the parent: the child's data must not leak in
  const int upright = parent.product_state(std::vector<int>{0, 4});
  const int leaning = parent.product_state(std::vector<int>{2, 4});
  // Leaning, the interesting action is blocked: the arm stays.
  parent.observe(leaning, 2 + 1, leaning);
  const TransitionModel* children[] = {&torso_model, &arm_model};
  const TransitionModel product = parent.product_model(children);
  for (int x : {upright, leaning}) {
    // Boring: the child's distribution, the torso where it is.
    const int stay = x, to8 = x + (8 - 4), goal = parent.space().goal(x, 2);
    EXPECT_DOUBLE_EQ(product.probability(x, 2, to8), arm_model.probability(4, 0, 8));
    EXPECT_DOUBLE_EQ(product.probability(x, 2, goal), arm_model.probability(4, 0, a.goal(4, 0)));
    EXPECT_DOUBLE_EQ(product.probability(x, 2, stay), arm_model.probability(4, 0, 4));
    EXPECT_EQ(product.tries(x, 2), 1);
  }
  // Learned: the parent's, conditioned on the torso; the child's try of it is not here.
  TransitionModel same(parent.space());  // what Algorithm 1 makes of the parent's one try
  same.initialise_optimistic();
  same.observe(leaning, 3, leaning);
  EXPECT_DOUBLE_EQ(product.probability(leaning, 3, leaning), same.probability(leaning, 3, leaning));
  EXPECT_GT(product.probability(leaning, 3, leaning), 0.5);
  EXPECT_DOUBLE_EQ(product.probability(upright, 3, upright), 0.5);
  EXPECT_EQ(product.tries(leaning, 3), 1);
  EXPECT_EQ(product.tries(upright, 3), 0);
  // A model on another space is refused.
  TransitionModel other(StateSpace::lattice(2, {0.25, 0.5, 0.75}, 3));
  const TransitionModel* wrong[] = {&torso_model, &other};
  EXPECT_THROW(parent.product_model(wrong), std::invalid_argument);
  const TransitionModel* one[] = {&torso_model};
  EXPECT_THROW(parent.product_model(one), std::invalid_argument);
}

TEST(ParentModel, RefusesChildrenItCannotServe) {
  const StateSpace t = torso(), a = arm();
  EXPECT_THROW(ParentModel({}, {}), std::invalid_argument);
  EXPECT_THROW(ParentModel({t, a}, {{0}}), std::invalid_argument);
  EXPECT_THROW(ParentModel({t, a}, {{0}, {}}), std::invalid_argument);      // none interesting
  EXPECT_THROW(ParentModel({t, a}, {{0}, {36}}), std::invalid_argument);    // out of range
  EXPECT_THROW(ParentModel({t, a}, {{1, 0}, {0}}), std::invalid_argument);  // not ascending
  StateSpace grown = arm();
  grown.add_state(std::vector<double>{0.1, 0.1});
  EXPECT_THROW(ParentModel({t, grown}, {{0}, {0}}), std::invalid_argument);
  const StateSpace big = StateSpace::lattice(4, {0.25, 0.5, 0.75}, 8);
  EXPECT_THROW(ParentModel({big, big, big}, {{0}, {0}, {0}}), std::invalid_argument);
}

TEST(InterestingStateActions, AreThoseAtOrAboveThePercentileAndAboveTheLeast) {
  TransitionModel child(torso());
  child.initialise_optimistic();
  // 6 state-actions; tries 0, 0, 0, 1, 1, 5.
  child.observe(1, 0, child.space().goal(1, 0));
  child.observe(1, 1, child.space().goal(1, 1));
  for (int i = 0; i < 5; ++i) child.observe(2, 0, 0);
  const int top = child.space().state_action_index(2, 0);
  // The 90th percentile of (0, 0, 0, 1, 1, 5) is 3 (position 4.5): only the 5 reaches it.
  EXPECT_EQ(interesting_state_actions(child, {InterestingBy::kTries, 90.0}), std::vector<int>{top});
  // The 80th is 1 (position 4): the three tried ones; so is the 50th (0.5).
  EXPECT_EQ(interesting_state_actions(child, {InterestingBy::kTries, 80.0}).size(), 3u);
  EXPECT_EQ(interesting_state_actions(child, {InterestingBy::kTries, 50.0}).size(), 3u);
  // The 100th is the maximum itself.
  EXPECT_EQ(interesting_state_actions(child, {InterestingBy::kTries, 100.0}),
            std::vector<int>{top});
  // The least is never interesting, so the 0th gives the tried ones, and a child whose
  // state-actions are all equal has none.
  EXPECT_EQ(interesting_state_actions(child, {InterestingBy::kTries, 0.0}).size(), 3u);
  TransitionModel untried(torso());
  untried.initialise_optimistic();
  EXPECT_TRUE(interesting_state_actions(untried, {InterestingBy::kTries, 50.0}).empty());
  // By reward: every chosen one's reward is above every other's.
  const std::vector<int> by_reward =
      interesting_state_actions(child, {InterestingBy::kReward, 50.0});
  EXPECT_FALSE(by_reward.empty());
  EXPECT_LT(by_reward.size(), 6u);
  for (int sa = 0; sa < 6; ++sa) {
    if (std::find(by_reward.begin(), by_reward.end(), sa) != by_reward.end()) continue;
    for (int chosen : by_reward) EXPECT_GT(child.rewards()[chosen], child.rewards()[sa]);
  }
  EXPECT_THROW(interesting_state_actions(child, {InterestingBy::kTries, 101.0}),
               std::invalid_argument);
  EXPECT_THROW(interesting_state_actions(child, {InterestingBy::kTries, -1.0}),
               std::invalid_argument);
  EXPECT_EQ(parse_interesting_by("reward"), InterestingBy::kReward);
  EXPECT_THROW(parse_interesting_by("most"), std::invalid_argument);
}

TEST(ParentExplorer, CuriousHeadsForTheLearnedStateActionsAndRandomIsUniform) {
  Family family;
  const StateSpace& t = family.t;
  ParentModel& parent = family.parent;
  TransitionModel &torso_model = family.torso_model, &arm_model = family.arm_model;
  // Every child action tried and boring, so only the parent's rewards lead.
  for (int s = 0; s < 3; ++s) {
    for (int act = 0; act < 2; ++act) torso_model.observe(s, act, t.goal(s, act));
  }
  const TransitionModel* children[] = {&torso_model, &arm_model};
  ParentExplorer curious(ParentExplorerKind::kCurious, 7);
  // From the arm's state 4, the interesting action itself is the best.
  const int x = parent.product_state(std::vector<int>{1, 4});
  EXPECT_EQ(curious.choose_action(parent, children, x), 2 + 1);
  // The same seed restores the same choices.
  ParentExplorer random(ParentExplorerKind::kRandom, 3);
  const std::string state = random.save_state();
  std::vector<int> first, again, counts(6, 0);
  for (int i = 0; i < 600; ++i) first.push_back(random.choose_action(parent, children, x));
  random.restore_state(state);
  for (int i = 0; i < 600; ++i) again.push_back(random.choose_action(parent, children, x));
  EXPECT_EQ(first, again);
  for (int c : first) ++counts[c];
  for (int c : counts) EXPECT_GT(c, 60);  // 100 expected each
  EXPECT_THROW(random.restore_state("not a generator"), std::invalid_argument);
  EXPECT_THROW(curious.choose_action(parent, children, 27), std::invalid_argument);
  const int g = 0;
  EXPECT_THROW(
      ParentExplorer(ParentExplorerKind::kCurious, 1, aiming_at(std::span<const int>(&g, 1))),
      std::invalid_argument);
  EXPECT_EQ(parse_parent_explorer("random"), ParentExplorerKind::kRandom);
  EXPECT_THROW(parse_parent_explorer("pig"), std::invalid_argument);
}

TEST(ValueIterationGoalSet, EveryStateOfTheSetAbsorbsAndIsWorthOneToReach) {
  // A line of 5 states, k 2: actions go to the two nearest.
  const StateSpace line = StateSpace::lattice(1, {0.1, 0.3, 0.5, 0.7, 0.9}, 2);
  TransitionModel model(line);
  model.initialise_optimistic();
  const std::vector<int> goals = {0, 4};
  const ValueIterationOptions options = aiming_at(goals);
  const ValueIterationResult v = value_iteration(model, {}, options);
  EXPECT_EQ(v.state_values[0], 0.0);
  EXPECT_EQ(v.state_values[4], 0.0);
  // The middle is as far from either goal; its neighbours one step nearer are worth more.
  EXPECT_GT(v.state_values[1], v.state_values[2]);
  EXPECT_NEAR(v.state_values[1], v.state_values[3], 1e-12);
  // With the one goal 0, state 3 is worth less than with the set.
  ValueIterationOptions one;
  one.goal_state = 0;
  EXPECT_LT(value_iteration(model, {}, one).state_values[3], v.state_values[3]);
  const std::vector<int> twice = {1, 1}, outside = {5};
  EXPECT_THROW(value_iteration(model, {}, aiming_at(twice)), std::invalid_argument);
  EXPECT_THROW(value_iteration(model, {}, aiming_at(outside)), std::invalid_argument);
  ValueIterationOptions both = aiming_at(goals);
  both.goal_state = 0;
  EXPECT_THROW(value_iteration(model, {}, both), std::invalid_argument);
}

}  // namespace
}  // namespace curious::agent
