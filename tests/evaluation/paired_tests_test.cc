// The paired tests against values worked out by hand from their definitions.
#include "evaluation/paired_tests.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <vector>

namespace curious::evaluation {
namespace {

TEST(McNemar, CountsOnlyTheDiscordantPairsAndIsExact) {
  // 10 pairs only the first got, 2 only the second, 5 both, 3 neither.
  std::vector<bool> first, second;
  auto add = [&](int count, bool a, bool b) {
    for (int i = 0; i < count; ++i) {
      first.push_back(a);
      second.push_back(b);
    }
  };
  add(10, true, false);
  add(2, false, true);
  add(5, true, true);
  add(3, false, false);
  const McNemarResult r = mcnemar_exact(first, second);
  EXPECT_EQ(r.only_first, 10);
  EXPECT_EQ(r.only_second, 2);
  // 2 * P(X <= 2), X ~ Bin(12, 1/2) = 2 * (1 + 12 + 66) / 4096.
  EXPECT_NEAR(r.p_value, 2.0 * 79.0 / 4096.0, 1e-12);
}

TEST(McNemar, NoDifferenceIsPOne) {
  const std::vector<bool> same = {true, false, true};
  EXPECT_DOUBLE_EQ(mcnemar_exact(same, same).p_value, 1.0);
  const std::vector<bool> one = {true}, none = {false};
  EXPECT_DOUBLE_EQ(mcnemar_exact(one, none).p_value, 1.0);  // 2 * 1/2
  const std::vector<bool> two = {true, false};
  EXPECT_THROW(mcnemar_exact(one, two), std::invalid_argument);
}

TEST(Wilcoxon, AllPositiveDifferencesOfFivePairs) {
  const double a[5] = {2, 4, 6, 8, 10}, b[5] = {1, 2, 3, 4, 5};  // differences 1..5
  const WilcoxonResult r = wilcoxon_signed_rank(a, b);
  EXPECT_EQ(r.pairs, 5);
  EXPECT_DOUBLE_EQ(r.positive_rank_sum, 15.0);
  EXPECT_DOUBLE_EQ(r.median_difference, 3.0);
  EXPECT_NEAR(r.p_value, 2.0 / 32.0, 1e-12);  // only one of 32 sign patterns is as extreme
}

TEST(Wilcoxon, TiesAndZerosAsDefined) {
  // Differences 0, 1, -1, 2, 3: the zero drops; |1| and |-1| tie at rank 1.5 each; 2 and 3
  // have ranks 3 and 4. W+ = 1.5 + 3 + 4 = 8.5 of 10. Of the 16 sign patterns, three sum
  // to 8.5 or more: {1.5, 3, 4} with either 1.5, and all four (10).
  const double a[5] = {5, 6, 4, 7, 8}, b[5] = {5, 5, 5, 5, 5};
  const WilcoxonResult r = wilcoxon_signed_rank(a, b);
  EXPECT_EQ(r.pairs, 4);
  EXPECT_DOUBLE_EQ(r.positive_rank_sum, 8.5);
  EXPECT_DOUBLE_EQ(r.median_difference, 1.0);
  EXPECT_NEAR(r.p_value, 2.0 * 3.0 / 16.0, 1e-12);
}

TEST(Wilcoxon, SymmetricDifferencesAreNotSignificantAndBadInputIsRefused) {
  const double a[4] = {1, -1, 2, -2}, zero[4] = {0, 0, 0, 0};
  EXPECT_DOUBLE_EQ(wilcoxon_signed_rank(a, zero).p_value, 1.0);
  EXPECT_DOUBLE_EQ(wilcoxon_signed_rank(zero, zero).p_value, 1.0);
  const double nan[4] = {0, 0, 0, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_THROW(wilcoxon_signed_rank(nan, zero), std::invalid_argument);
  EXPECT_THROW(wilcoxon_signed_rank(std::span(a, 3), zero), std::invalid_argument);
}

}  // namespace
}  // namespace curious::evaluation
