#include "agent/state_space.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace curious::agent {
namespace {

// The index of the lattice state with these coordinates (each 0.25, 0.5 or 0.75).
int lattice_index(const StateSpace& space, const std::vector<double>& point) {
  return space.nearest_state(point);
}

TEST(StateSpaceTest, LatticeSizesMatchThePaper) {
  const StateSpace arm = StateSpace::lattice(4);
  EXPECT_EQ(arm.dims(), 4);
  EXPECT_EQ(arm.num_states(), 81);
  EXPECT_EQ(arm.k(), 16);
  EXPECT_EQ(arm.num_actions(40), 16);
  EXPECT_EQ(arm.num_state_actions(), 1296);

  const StateSpace torso = StateSpace::lattice(3);
  EXPECT_EQ(torso.num_states(), 27);
  EXPECT_EQ(torso.k(), 8);
  EXPECT_EQ(torso.num_state_actions(), 216);

  EXPECT_EQ(StateSpace::lattice(2, {0.0, 0.5, 1.0}, 3).num_state_actions(), 27);
}

TEST(StateSpaceTest, LatticeSamplesAreEveryCombinationLastDimensionFastest) {
  const StateSpace space = StateSpace::lattice(4);
  std::set<std::vector<double>> seen;
  for (int s = 0; s < space.num_states(); ++s) {
    const auto sample = space.sample(s);
    ASSERT_EQ(sample.size(), 4u);
    for (double x : sample) EXPECT_TRUE(x == 0.25 || x == 0.5 || x == 0.75) << x;
    seen.insert(std::vector<double>(sample.begin(), sample.end()));
  }
  EXPECT_EQ(seen.size(), 81u);
  EXPECT_EQ(std::vector<double>(space.sample(0).begin(), space.sample(0).end()),
            (std::vector<double>{0.25, 0.25, 0.25, 0.25}));
  EXPECT_EQ(std::vector<double>(space.sample(1).begin(), space.sample(1).end()),
            (std::vector<double>{0.25, 0.25, 0.25, 0.5}));
  EXPECT_EQ(std::vector<double>(space.sample(80).begin(), space.sample(80).end()),
            (std::vector<double>{0.75, 0.75, 0.75, 0.75}));
}

TEST(StateSpaceTest, EachStatesGoalsAreItsSixteenNearestOthersInOrder) {
  const StateSpace space = StateSpace::lattice(4);
  for (int s = 0; s < space.num_states(); ++s) {
    std::vector<double> all;
    for (int j = 0; j < space.num_states(); ++j) {
      if (j != s) all.push_back(distance(space.sample(s), space.sample(j)));
    }
    std::sort(all.begin(), all.end());
    std::set<int> goals;
    double previous = 0.0;
    for (int a = 0; a < 16; ++a) {
      const int g = space.goal(s, a);
      ASSERT_NE(g, s);
      goals.insert(g);
      const double d = distance(space.sample(s), space.sample(g));
      EXPECT_DOUBLE_EQ(d, all[a]) << "state " << s << " action " << a;
      EXPECT_GE(d, previous);
      previous = d;
    }
    EXPECT_EQ(goals.size(), 16u) << "state " << s;
  }
}

constexpr Connectivity kIndexTies{-1, TieRule::kIndex, 0};

std::set<int> axis_neighbours_of_centre(const StateSpace& space) {
  std::set<int> result;
  for (int d = 0; d < 4; ++d) {
    for (double x : {0.25, 0.75}) {
      std::vector<double> p(4, 0.5);
      p[d] = x;
      result.insert(lattice_index(space, p));
    }
  }
  return result;
}

TEST(StateSpaceTest, CentreReachesItsEightAxisNeighboursFirst) {
  for (const Connectivity& connectivity :
       {kIndexTies, Connectivity{}, Connectivity{-1, TieRule::kRandom, 9}}) {
    const StateSpace space = StateSpace::lattice(4, {0.25, 0.5, 0.75}, connectivity);
    const int centre = lattice_index(space, {0.5, 0.5, 0.5, 0.5});
    EXPECT_EQ(centre, 40);
    std::set<int> first_eight;
    for (int a = 0; a < 8; ++a) first_eight.insert(space.goal(centre, a));
    EXPECT_EQ(first_eight, axis_neighbours_of_centre(space));
    // The other eight are diagonal neighbours (two coordinates off by 0.25), 8 of the 24
    // equidistant ones, listed by index.
    std::vector<int> diagonal_goals;
    for (int a = 8; a < 16; ++a) {
      EXPECT_NEAR(distance(space.sample(centre), space.sample(space.goal(centre, a))),
                  0.25 * std::sqrt(2.0), 1e-12);
      diagonal_goals.push_back(space.goal(centre, a));
    }
    EXPECT_TRUE(std::is_sorted(diagonal_goals.begin(), diagonal_goals.end()));
  }
}

TEST(StateSpaceTest, TheIndexRuleTakesTheLowestIndicesAmongTies) {
  const StateSpace space =
      StateSpace::from_samples({{0.5}, {0.0}, {1.0}}, Connectivity{1, TieRule::kIndex, 0});
  EXPECT_EQ(space.goal(0, 0), 1);
  EXPECT_EQ(space.goal(1, 0), 0);
  EXPECT_EQ(space.goal(2, 0), 0);
  const StateSpace lattice = StateSpace::lattice(4, {0.25, 0.5, 0.75}, kIndexTies);
  EXPECT_EQ(lattice.goal(40, 8), lattice_index(lattice, {0.25, 0.25, 0.5, 0.5}));
}

// The graph as the index rule has always built it: every other sample stably sorted by
// distance, the first k taken. Written independently of StateSpace's partial sort.
std::vector<int> index_rule_reference(const StateSpace& space) {
  std::vector<int> goals;
  for (int s = 0; s < space.num_states(); ++s) {
    std::vector<std::pair<double, int>> others;
    for (int j = 0; j < space.num_states(); ++j) {
      if (j != s) {
        double d2 = 0.0;
        for (int i = 0; i < space.dims(); ++i) {
          d2 +=
              (space.sample(s)[i] - space.sample(j)[i]) * (space.sample(s)[i] - space.sample(j)[i]);
        }
        others.push_back({d2, j});
      }
    }
    std::stable_sort(others.begin(), others.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (int a = 0; a < space.k(); ++a) goals.push_back(others[a].second);
  }
  return goals;
}

std::vector<int> goals_of(const StateSpace& space) {
  std::vector<int> goals;
  for (int s = 0; s < space.num_states(); ++s) {
    for (int a = 0; a < space.k(); ++a) goals.push_back(space.goal(s, a));
  }
  return goals;
}

TEST(StateSpaceTest, TheIndexRuleReproducesTheEarlierGraph) {
  const StateSpace arm = StateSpace::lattice(4, {0.25, 0.5, 0.75}, kIndexTies);
  EXPECT_EQ(goals_of(arm), index_rule_reference(arm));
  const StateSpace torso = StateSpace::lattice(3, {0.25, 0.5, 0.75}, kIndexTies);
  EXPECT_EQ(goals_of(torso), index_rule_reference(torso));
  // The lopsided shape the review found: in-degree 4 to 39, 988 of 1296 actions reversible.
  const GraphShape shape = arm.graph_shape();
  EXPECT_EQ(shape.in_degree_min, 4);
  EXPECT_EQ(shape.in_degree_max, 39);
  EXPECT_EQ(shape.without_reverse, 1296 - 988);
  EXPECT_EQ(arm.tie_rule(), TieRule::kIndex);
}

TEST(StateSpaceTest, TheRandomRuleGivesOneGraphPerSeed) {
  const auto graph = [](std::uint64_t seed) {
    return goals_of(StateSpace::lattice(4, {0.25, 0.5, 0.75}, {-1, TieRule::kRandom, seed}));
  };
  EXPECT_EQ(graph(7), graph(7));
  EXPECT_NE(graph(7), graph(8));
  EXPECT_NE(graph(7), goals_of(StateSpace::lattice(4, {0.25, 0.5, 0.75}, kIndexTies)));
  // Only the tied places are drawn: every state keeps its k nearest distances.
  const StateSpace space = StateSpace::lattice(4, {0.25, 0.5, 0.75}, {-1, TieRule::kRandom, 7});
  const StateSpace reference = StateSpace::lattice(4, {0.25, 0.5, 0.75}, kIndexTies);
  for (int s = 0; s < space.num_states(); ++s) {
    for (int a = 0; a < space.k(); ++a) {
      EXPECT_DOUBLE_EQ(distance(space.sample(s), space.sample(space.goal(s, a))),
                       distance(reference.sample(s), reference.sample(reference.goal(s, a))));
    }
  }
  EXPECT_EQ(space.tie_rule(), TieRule::kRandom);
  EXPECT_EQ(space.tie_seed(), 7u);
}

// The state whose sample is s's with coordinate d flipped (x -> 1 - x).
int mirror(const StateSpace& space, int s, int d) {
  std::vector<double> p(space.sample(s).begin(), space.sample(s).end());
  p[d] = 1.0 - p[d];
  return space.nearest_state(p);
}

// Mean in-degree of every state over `seeds` graphs, and the largest gap between a state
// and any of its mirror images measured in standard errors of that gap.
double worst_mirror_gap_in_standard_errors(TieRule rule, int seeds) {
  const int m = 81;
  std::vector<std::vector<int>> in_degree(seeds, std::vector<int>(m, 0));
  for (int seed = 0; seed < seeds; ++seed) {
    const StateSpace space = StateSpace::lattice(
        4, {0.25, 0.5, 0.75}, {-1, rule, static_cast<std::uint64_t>(seed) * 7919 + 1});
    for (int g : goals_of(space)) ++in_degree[seed][g];
  }
  const StateSpace space = StateSpace::lattice(4);
  double worst = 0.0;
  for (int s = 0; s < m; ++s) {
    for (int d = 0; d < 4; ++d) {
      const int t = mirror(space, s, d);
      double mean = 0.0, square = 0.0;
      for (int seed = 0; seed < seeds; ++seed) {
        const double gap = in_degree[seed][s] - in_degree[seed][t];
        mean += gap;
        square += gap * gap;
      }
      mean /= seeds;
      const double variance = square / seeds - mean * mean;
      // A gap that never varies is either exactly 0 (fine) or a fixed bias.
      const double standard_error = std::sqrt(std::max(variance, 0.0) / seeds);
      const double z =
          standard_error > 0.0 ? std::abs(mean) / standard_error : (mean == 0.0 ? 0.0 : 1e9);
      worst = std::max(worst, z);
    }
  }
  return worst;
}

TEST(StateSpaceTest, TheRandomRuleIsUnbiasedUnderMirroring) {
  // A mirror image of a lattice state has the same neighbourhood, so an unbiased rule
  // gives both the same expected in-degree. With 300 seeds the mean gap is within 5
  // standard errors of 0 unless biased: over the 324 (state, coordinate) pairs the chance
  // that an unbiased rule exceeds 5 anywhere is about 324 * 6e-7, 2e-4. The index rule
  // misses by far more: its gaps are fixed, up to 35 actions.
  EXPECT_LT(worst_mirror_gap_in_standard_errors(TieRule::kRandom, 300), 5.0);
  EXPECT_LT(worst_mirror_gap_in_standard_errors(TieRule::kReciprocal, 300), 5.0);
  EXPECT_LT(worst_mirror_gap_in_standard_errors(TieRule::kBalanced, 300), 5.0);
  EXPECT_GT(worst_mirror_gap_in_standard_errors(TieRule::kIndex, 300), 5.0);
}

TEST(StateSpaceTest, TheReciprocalRuleGivesMoreActionsAReverse) {
  // Ties decide only some places, so some actions stay one-way under any rule; preferring
  // candidates with an action back leaves fewer of them on every seed (measured: about
  // 215 of 1296 against 281 at random and 308 by index).
  const Connectivity index{-1, TieRule::kIndex, 0};
  const int by_index =
      StateSpace::lattice(4, {0.25, 0.5, 0.75}, index).graph_shape().without_reverse;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const StateSpace reciprocal =
        StateSpace::lattice(4, {0.25, 0.5, 0.75}, {-1, TieRule::kReciprocal, seed});
    const StateSpace random =
        StateSpace::lattice(4, {0.25, 0.5, 0.75}, {-1, TieRule::kRandom, seed});
    EXPECT_LT(reciprocal.graph_shape().without_reverse, random.graph_shape().without_reverse)
        << "seed " << seed;
    EXPECT_LT(reciprocal.graph_shape().without_reverse, by_index) << "seed " << seed;
    EXPECT_EQ(goals_of(reciprocal), goals_of(StateSpace::lattice(
                                        4, {0.25, 0.5, 0.75}, {-1, TieRule::kReciprocal, seed})));
  }
}

TEST(StateSpaceTest, GivenGoalsAreTakenAsTheyAreAndChecked) {
  const std::vector<std::vector<double>> samples = {{0.0}, {0.5}, {1.0}};
  const StateSpace space =
      StateSpace::from_goals(samples, {{2}, {0}, {1}}, {-1, TieRule::kRandom, 3});
  EXPECT_EQ(space.goal(0, 0), 2);
  EXPECT_EQ(space.goal(1, 0), 0);
  EXPECT_EQ(space.goal(2, 0), 1);
  EXPECT_EQ(space.tie_seed(), 3u);
  EXPECT_THROW(StateSpace::from_goals(samples, {{2}, {0}}, {}), std::invalid_argument);
  EXPECT_THROW(StateSpace::from_goals(samples, {{0}, {0}, {1}}, {}), std::invalid_argument);
  EXPECT_THROW(StateSpace::from_goals(samples, {{3}, {0}, {1}}, {}), std::invalid_argument);
  EXPECT_THROW(StateSpace::from_goals(samples, {{1, 1}, {0, 2}, {0, 1}}, {}),
               std::invalid_argument);
  EXPECT_THROW(StateSpace::from_goals(samples, {{1}, {0, 2}, {0}}, {}), std::invalid_argument);
  EXPECT_THROW(StateSpace::from_goals(samples, {{1}, {0}, {0}}, {2, TieRule::kRandom, 0}),
               std::invalid_argument);
}

TEST(StateSpaceTest, TheBalancedRuleSpreadsIncomingActionsMostEvenly) {
  // Measured over seeds 1-10: in-degree 9-11 to 27-29 balanced, 7-9 to 36-46 at random,
  // 4 to 39 by index. The lattice's geometry bounds how even it can get: a corner is
  // among few states' nearest.
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const GraphShape balanced =
        StateSpace::lattice(4, {0.25, 0.5, 0.75}, {-1, TieRule::kBalanced, seed}).graph_shape();
    const GraphShape random =
        StateSpace::lattice(4, {0.25, 0.5, 0.75}, {-1, TieRule::kRandom, seed}).graph_shape();
    EXPECT_GT(balanced.in_degree_min, random.in_degree_min) << "seed " << seed;
    EXPECT_LT(balanced.in_degree_max, random.in_degree_max) << "seed " << seed;
    EXPECT_LE(balanced.in_degree_max - balanced.in_degree_min, 20) << "seed " << seed;
  }
}

TEST(StateSpaceTest, TieRulesHaveNames) {
  EXPECT_EQ(parse_tie_rule("random"), TieRule::kRandom);
  EXPECT_EQ(parse_tie_rule("index"), TieRule::kIndex);
  EXPECT_EQ(parse_tie_rule("reciprocal"), TieRule::kReciprocal);
  EXPECT_STREQ(tie_rule_name(TieRule::kReciprocal), "reciprocal");
  EXPECT_EQ(parse_tie_rule(tie_rule_name(TieRule::kBalanced)), TieRule::kBalanced);
  EXPECT_STREQ(tie_rule_name(TieRule::kIndex), "index");
  EXPECT_THROW(parse_tie_rule("lowest"), std::invalid_argument);
}

TEST(StateSpaceTest, NearestStateIsTheVoronoiRegion) {
  const StateSpace space = StateSpace::lattice(4);
  for (int s = 0; s < space.num_states(); ++s) {
    EXPECT_EQ(space.nearest_state(space.sample(s)), s);
  }
  EXPECT_EQ(space.nearest_state(std::vector<double>{0.0, 0.0, 0.0, 0.0}), 0);
  EXPECT_EQ(space.nearest_state(std::vector<double>{1.0, 1.0, 1.0, 1.0}), 80);
  EXPECT_EQ(space.nearest_state(std::vector<double>{-5.0, 0.5, 0.5, 7.0}),
            lattice_index(space, {0.25, 0.5, 0.5, 0.75}));
  EXPECT_EQ(space.nearest_state(std::vector<double>{0.6, 0.37, 0.5, 0.5}),
            lattice_index(space, {0.5, 0.25, 0.5, 0.5}));
  EXPECT_EQ(space.nearest_state(std::vector<double>{0.6, 0.38, 0.5, 0.5}), 40);

  const StateSpace uneven = StateSpace::from_samples({{0.1, 0.1}, {0.9, 0.2}, {0.4, 0.8}}, 1);
  EXPECT_EQ(uneven.nearest_state(std::vector<double>{0.45, 0.1}), 0);
  EXPECT_EQ(uneven.nearest_state(std::vector<double>{0.55, 0.1}), 1);
  EXPECT_EQ(uneven.nearest_state(std::vector<double>{0.5, 0.6}), 2);
}

TEST(StateSpaceTest, StateActionIndexIsDense) {
  const StateSpace space = StateSpace::lattice(3);
  std::vector<int> seen(space.num_state_actions(), 0);
  for (int s = 0; s < space.num_states(); ++s) {
    for (int a = 0; a < space.num_actions(s); ++a) ++seen[space.state_action_index(s, a)];
  }
  for (int count : seen) EXPECT_EQ(count, 1);
}

TEST(StateSpaceTest, RejectsBadArguments) {
  EXPECT_THROW(StateSpace::lattice(0), std::invalid_argument);
  EXPECT_THROW(StateSpace::lattice(2, {}), std::invalid_argument);
  EXPECT_THROW(StateSpace::lattice(1, {0.25, 0.5, 0.75}, 3), std::invalid_argument);
  EXPECT_THROW(StateSpace::lattice(2, {0.5, 1.5}), std::invalid_argument);
  EXPECT_THROW(StateSpace::from_samples({}), std::invalid_argument);
  EXPECT_THROW(StateSpace::from_samples({{0.1, 0.2}, {0.3}}, 1), std::invalid_argument);
  EXPECT_THROW(StateSpace::from_samples({{0.1}, {0.1}}, 1), std::invalid_argument);
  EXPECT_THROW(StateSpace::from_samples({{0.1}, {-0.1}}, 1), std::invalid_argument);
  EXPECT_THROW(StateSpace::from_samples({{0.1}, {NAN}}, 1), std::invalid_argument);
  EXPECT_THROW(StateSpace::from_samples({{0.1}, {0.2}}, 2), std::invalid_argument);
  EXPECT_THROW(StateSpace::from_samples({{0.1}, {0.2}}, 0), std::invalid_argument);

  const StateSpace space = StateSpace::lattice(2);
  EXPECT_THROW(space.sample(9), std::invalid_argument);
  EXPECT_THROW(space.goal(0, 4), std::invalid_argument);
  EXPECT_THROW(space.goal(-1, 0), std::invalid_argument);
  EXPECT_THROW(space.num_actions(9), std::invalid_argument);
  EXPECT_THROW(space.nearest_state(std::vector<double>{0.5}), std::invalid_argument);
  EXPECT_THROW(space.nearest_state(std::vector<double>{0.5, INFINITY}), std::invalid_argument);
}

TEST(StateSpaceTest, LatticeOneDimensionDefaultKNeedsMoreThanTwoSamples) {
  // 2^1 = 2 neighbours need 3 samples; with 3 fractions that works.
  EXPECT_EQ(StateSpace::lattice(1, {0.25, 0.5, 0.75}).k(), 2);
  EXPECT_THROW(StateSpace::lattice(1, {0.25, 0.75}), std::invalid_argument);
}

class SampleFileTest : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    path_ = (std::filesystem::temp_directory_path() /
             ("curious_samples_" + std::to_string(::getpid()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".txt"))
                .string();
    std::ofstream(path_) << text;
    return path_;
  }
  void TearDown() override {
    if (!path_.empty()) std::filesystem::remove(path_);
  }

  // The message of the runtime_error that reading `text` throws.
  std::string error_of(const std::string& text, int k = -1) {
    const std::string path = write(text);
    try {
      StateSpace::from_file(path, k);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no error";
  }

  std::string path_;
};

TEST_F(SampleFileTest, ReadsSamplesWithCommentsAndBlankLines) {
  const std::string path = write(
      "# three samples in 2-D\n"
      "0.1 0.1\n"
      "\n"
      "  0.9\t0.2   # right\n"
      "0.4 0.8\n");
  const StateSpace space = StateSpace::from_file(path, 1);
  EXPECT_EQ(space.dims(), 2);
  EXPECT_EQ(space.num_states(), 3);
  EXPECT_EQ(space.sample(1)[0], 0.9);
  EXPECT_EQ(space.sample(1)[1], 0.2);
  EXPECT_EQ(space.goal(0, 0), 2);  // (0.4,0.8) is nearer (0.1,0.1) than (0.9,0.2)
}

TEST_F(SampleFileTest, ErrorsNameTheFileAndLine) {
  const std::string bad_number = error_of("0.1 0.1\n0.2 x\n0.3 0.3\n", 1);
  EXPECT_NE(bad_number.find(path_ + ":2:"), std::string::npos) << bad_number;
  EXPECT_NE(bad_number.find("'x'"), std::string::npos) << bad_number;

  const std::string half_number = error_of("0.1 0.1\n0.2 0.3e\n", 1);
  EXPECT_NE(half_number.find(":2:"), std::string::npos) << half_number;

  const std::string wrong_dims = error_of("# c\n0.1 0.1\n0.2 0.3 0.4\n", 1);
  EXPECT_NE(wrong_dims.find(":3:"), std::string::npos) << wrong_dims;
  EXPECT_NE(wrong_dims.find("expected 2"), std::string::npos) << wrong_dims;

  const std::string outside = error_of("0.1 0.1\n0.2 1.5\n", 1);
  EXPECT_NE(outside.find(":2:"), std::string::npos) << outside;
  EXPECT_NE(outside.find("outside [0,1]"), std::string::npos) << outside;

  const std::string duplicate = error_of("0.1 0.1\n0.2 0.2\n0.1 0.1\n", 1);
  EXPECT_NE(duplicate.find(":3:"), std::string::npos) << duplicate;
  EXPECT_NE(duplicate.find("line 1"), std::string::npos) << duplicate;

  const std::string too_few = error_of("0.1 0.1\n0.2 0.2\n0.3 0.3\n");  // k = 4
  EXPECT_NE(too_few.find(path_ + ": k = 4"), std::string::npos) << too_few;

  EXPECT_NE(error_of("# nothing\n\n").find("no samples"), std::string::npos);

  for (const std::string& message : {bad_number, wrong_dims, outside, duplicate, too_few}) {
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  EXPECT_THROW(StateSpace::from_file("/nonexistent/curious/samples.txt"), std::runtime_error);
}

}  // namespace
}  // namespace curious::agent
