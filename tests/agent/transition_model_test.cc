#include "agent/transition_model.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace curious::agent {
namespace {

// The paper's tables print 4 decimals.
constexpr double kFourDecimals = 5e-5;

std::vector<int> counts(std::span<const Bin> bins) {
  std::vector<int> out;
  for (const Bin& bin : bins) out.push_back(bin.count);
  return out;
}

std::vector<int> states(std::span<const Bin> bins) {
  std::vector<int> out;
  for (const Bin& bin : bins) out.push_back(bin.state);
  return out;
}

TEST(KlDivergenceTest, Equations7To10) {
  EXPECT_NEAR(kl_divergence(std::vector<double>{1, 2, 1}, std::vector<double>{1, 1, 1}), 0.0589,
              kFourDecimals);
  EXPECT_NEAR(kl_divergence(std::vector<double>{2, 1, 1}, std::vector<double>{1, 1, 1}), 0.0589,
              kFourDecimals);
  EXPECT_NEAR(kl_divergence(std::vector<double>{1, 1, 2, 1, 1}, std::vector<double>{1, 1, 1, 1, 1}),
              0.0487, kFourDecimals);
  EXPECT_NEAR(kl_divergence(std::vector<double>{1, 1, 1, 2, 1, 1, 1},
                            std::vector<double>{1, 1, 1, 1, 1, 1, 1}),
              0.0398, kFourDecimals);
}

TEST(KlDivergenceTest, IsZeroForProportionalCountsAndNormalises) {
  EXPECT_DOUBLE_EQ(kl_divergence(std::vector<double>{2}, std::vector<double>{1}), 0.0);
  EXPECT_NEAR(kl_divergence(std::vector<double>{4, 8}, std::vector<double>{1, 2}), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(kl_divergence(std::vector<double>{1, 3}, std::vector<double>{2, 2}),
                   kl_divergence(std::vector<double>{10, 30}, std::vector<double>{7, 7}));
  EXPECT_THROW(kl_divergence(std::vector<double>{1, 2}, std::vector<double>{1}),
               std::invalid_argument);
  EXPECT_THROW(kl_divergence(std::vector<double>{1, 0}, std::vector<double>{1, 1}),
               std::invalid_argument);
  EXPECT_THROW(kl_divergence(std::vector<double>{}, std::vector<double>{}), std::invalid_argument);
}

// A state-action of the 2-D lattice and three states that are neither its start nor its goal.
struct Fixture {
  StateSpace space = StateSpace::lattice(2);
  int s = 4;  // the centre
  int a = 0;
  int goal = space.goal(4, 0);
  int s_a = 0, s_b = 8, s_c = 2;
};

// One row of a table: what is observed, then T's counts afterwards (the paper's P column)
// and the reward.
struct Row {
  int observed;
  std::vector<int> counts_after;
  double reward;
};

void expect_rows(TransitionModel& model, const Fixture& f, const std::vector<Row>& rows) {
  for (size_t i = 0; i < rows.size(); ++i) {
    const std::vector<int> before = counts(model.outcomes(f.s, f.a));
    const double reward = model.observe(f.s, f.a, rows[i].observed);
    EXPECT_NEAR(reward, rows[i].reward, kFourDecimals) << "row " << i;
    EXPECT_DOUBLE_EQ(model.reward(f.s, f.a), reward);
    const std::vector<int> after = counts(model.outcomes(f.s, f.a));
    EXPECT_EQ(after, rows[i].counts_after) << "row " << i;
    // The reward is D_KL(P||T) of the table's columns: T is the previous counts with a new
    // bin of 1 for a novel outcome.
    std::vector<double> t(before.begin(), before.end());
    if (t.size() < after.size()) t.push_back(1);
    EXPECT_NEAR(kl_divergence(std::vector<double>(after.begin(), after.end()), t), reward, 1e-12);
  }
}

TEST(TransitionModelTest, Table1InitialisationObservesStartThenGoal) {
  const Fixture f;
  TransitionModel model(f.space);
  EXPECT_TRUE(model.outcomes(f.s, f.a).empty());
  EXPECT_EQ(model.probability(f.s, f.a, f.goal), 0.0);
  expect_rows(model, f, {{f.s, {2}, 0.0}, {f.goal, {2, 2}, 0.0589}});
  EXPECT_EQ(states(model.outcomes(f.s, f.a)), (std::vector<int>{f.s, f.goal}));

  // initialise_optimistic does exactly that for every state-action, without counting tries.
  TransitionModel initialised(f.space);
  initialised.initialise_optimistic();
  for (int s = 0; s < f.space.num_states(); ++s) {
    for (int a = 0; a < f.space.num_actions(s); ++a) {
      const auto bins = initialised.outcomes(s, a);
      ASSERT_EQ(bins.size(), 2u);
      EXPECT_EQ(bins[0], (Bin{s, 2}));
      EXPECT_EQ(bins[1], (Bin{f.space.goal(s, a), 2}));
      EXPECT_NEAR(initialised.reward(s, a), 0.0589, kFourDecimals);
      EXPECT_DOUBLE_EQ(initialised.reward(s, a), model.reward(f.s, f.a));
      EXPECT_EQ(initialised.tries(s, a), 0);
      EXPECT_DOUBLE_EQ(initialised.probability(s, a, s), 0.5);
      EXPECT_DOUBLE_EQ(initialised.probability(s, a, f.space.goal(s, a)), 0.5);
    }
  }
  for (int s = 0; s < f.space.num_states(); ++s) EXPECT_EQ(initialised.visits(s), 0);
}

TEST(TransitionModelTest, Table2PredictableActionEndsInPredictedState) {
  const Fixture f;
  TransitionModel model(f.space);
  model.initialise_optimistic();
  expect_rows(model, f,
              {{f.goal, {2, 3}, 0.0201}, {f.goal, {2, 4}, 0.0095}, {f.goal, {2, 5}, 0.0052}});
  EXPECT_EQ(model.tries(f.s, f.a), 3);
  EXPECT_EQ(model.visits(f.goal), 3);
  EXPECT_DOUBLE_EQ(model.probability(f.s, f.a, f.goal), 5.0 / 7.0);
  EXPECT_DOUBLE_EQ(model.probability(f.s, f.a, f.s), 2.0 / 7.0);
}

TEST(TransitionModelTest, Table3PredictableActionEndsInSurprisingState) {
  const Fixture f;
  TransitionModel model(f.space);
  model.initialise_optimistic();
  expect_rows(model, f,
              {{f.s_a, {2, 2, 2}, 0.0487}, {f.s_a, {2, 2, 3}, 0.0196}, {f.s_a, {2, 2, 4}, 0.0103}});
  EXPECT_EQ(states(model.outcomes(f.s, f.a)), (std::vector<int>{f.s, f.goal, f.s_a}));
  EXPECT_DOUBLE_EQ(model.probability(f.s, f.a, f.s_a), 0.5);
  EXPECT_EQ(model.probability(f.s, f.a, f.s_b), 0.0);
}

// Table 4's first row follows Equation 6, D_KL(P||T); its later rows print D_KL(T||P), the
// divergence with the arguments swapped. The model follows Equation 6 and Algorithm 1
// throughout (as Tables 1-3 and Equations 7-10 do), so its rewards differ from those rows;
// both are checked here, the printed ones through kl_divergence(T, P).
TEST(TransitionModelTest, Table4UnpredictableAction) {
  const Fixture f;
  TransitionModel model(f.space);
  model.initialise_optimistic();
  expect_rows(model, f,
              {{f.s_a, {2, 2, 2}, 0.0487},
               {f.s_b, {2, 2, 2, 2}, 0.0398},
               {f.s_c, {2, 2, 2, 2, 2}, 0.0333},
               {f.goal, {2, 3, 2, 2, 2}, 0.0153},
               {f.s_a, {2, 3, 3, 2, 2}, 0.0144},
               {f.s_b, {2, 3, 3, 3, 2}, 0.0135}});
  EXPECT_EQ(states(model.outcomes(f.s, f.a)), (std::vector<int>{f.s, f.goal, f.s_a, f.s_b, f.s_c}));

  using V = std::vector<double>;
  EXPECT_NEAR(kl_divergence(V{2, 2, 2, 1}, V{2, 2, 2, 2}), 0.0345, kFourDecimals);
  EXPECT_NEAR(kl_divergence(V{2, 2, 2, 2, 1}, V{2, 2, 2, 2, 2}), 0.0283, kFourDecimals);
  EXPECT_NEAR(kl_divergence(V{2, 2, 2, 2, 2}, V{2, 3, 2, 2, 2}), 0.0142, kFourDecimals);
  EXPECT_NEAR(kl_divergence(V{2, 3, 2, 2, 2}, V{2, 3, 3, 2, 2}), 0.0133, kFourDecimals);
  EXPECT_NEAR(kl_divergence(V{2, 3, 3, 2, 2}, V{2, 3, 3, 3, 2}), 0.0125, kFourDecimals);
}

TEST(TransitionModelTest, RewardsDecayFastestForPredictableActions) {
  // The ordering the paper draws from Tables 2-4: after three tries, a predictable action
  // is least interesting, a surprising one more, an unpredictable one most.
  const Fixture f;
  TransitionModel model(f.space);
  model.initialise_optimistic();
  for (int i = 0; i < 3; ++i) model.observe(f.s, 0, f.space.goal(f.s, 0));
  for (int i = 0; i < 3; ++i) model.observe(f.s, 1, f.s_a);
  for (int s_next : {f.s_a, f.s_b, f.s_c}) model.observe(f.s, 2, s_next);
  EXPECT_LT(model.reward(f.s, 0), model.reward(f.s, 1));
  EXPECT_LT(model.reward(f.s, 1), model.reward(f.s, 2));
}

TEST(TransitionModelTest, TriesAndVisitsCountRealTransitionsOnly) {
  const Fixture f;
  TransitionModel model(f.space);
  model.initialise_optimistic();
  model.observe(f.s, f.a, f.goal);
  model.observe(f.s, f.a, f.s);
  model.observe(f.goal, 1, f.s);
  EXPECT_EQ(model.tries(f.s, f.a), 2);
  EXPECT_EQ(model.tries(f.goal, 1), 1);
  EXPECT_EQ(model.tries(f.s, 1), 0);
  EXPECT_EQ(model.visits(f.s), 2);
  EXPECT_EQ(model.visits(f.goal), 1);
  EXPECT_EQ(model.visits(f.s_a), 0);
  int total_tries = 0;
  for (int t : model.tries()) total_tries += t;
  EXPECT_EQ(total_tries, 3);
  EXPECT_EQ(model.total_count(f.space.state_action_index(f.s, f.a)), 6);
  EXPECT_EQ(model.rewards().size(), static_cast<size_t>(f.space.num_state_actions()));
}

TEST(TransitionModelTest, RejectsBadArguments) {
  const Fixture f;
  TransitionModel model(f.space);
  EXPECT_THROW(model.observe(9, 0, 0), std::invalid_argument);
  EXPECT_THROW(model.observe(0, 4, 0), std::invalid_argument);
  EXPECT_THROW(model.observe(0, 0, -1), std::invalid_argument);
  EXPECT_THROW(model.probability(0, 0, 9), std::invalid_argument);
  EXPECT_THROW(model.visits(9), std::invalid_argument);
  EXPECT_EQ(model.tries(0, 0), 0);  // nothing counted by the refused observations

  const int n = f.space.num_state_actions();
  const int m = f.space.num_states();
  using Bins = std::vector<std::vector<Bin>>;
  EXPECT_NO_THROW(TransitionModel(f.space, Bins(n), std::vector<int>(n), std::vector<double>(n),
                                  std::vector<int>(m)));
  EXPECT_THROW(TransitionModel(f.space, Bins(n - 1), std::vector<int>(n), std::vector<double>(n),
                               std::vector<int>(m)),
               std::invalid_argument);
  EXPECT_THROW(TransitionModel(f.space, Bins(n), std::vector<int>(n), std::vector<double>(n),
                               std::vector<int>(m + 1)),
               std::invalid_argument);
  Bins duplicate(n);
  duplicate[0] = {{1, 1}, {1, 2}};
  EXPECT_THROW(TransitionModel(f.space, duplicate, std::vector<int>(n), std::vector<double>(n),
                               std::vector<int>(m)),
               std::invalid_argument);
  Bins empty_bin(n);
  empty_bin[0] = {{1, 0}};
  EXPECT_THROW(TransitionModel(f.space, empty_bin, std::vector<int>(n), std::vector<double>(n),
                               std::vector<int>(m)),
               std::invalid_argument);
  Bins outside(n);
  outside[0] = {{m, 1}};
  EXPECT_THROW(TransitionModel(f.space, outside, std::vector<int>(n), std::vector<double>(n),
                               std::vector<int>(m)),
               std::invalid_argument);
}

}  // namespace
}  // namespace curious::agent
