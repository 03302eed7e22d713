// Paired tests for comparing two planners on the same start/goal pairs (issue 13): exact,
// so that they hold for the few discordant pairs a planner comparison gives.
//   - McNemar's test on a yes/no outcome (first-attempt success): only the pairs where the
//     two differ count; under the null hypothesis either is as likely to be the one that
//     succeeded, so their split is Binomial(n, 1/2).
//   - Wilcoxon's signed-rank test on a paired measure (robot time): the differences' ranks
//     by magnitude (ties get their mean rank, zeros are dropped), and the exact
//     distribution of the positive ranks' sum when each sign is a fair coin, given those
//     ranks.
// Both p-values are two-sided: twice the smaller tail, at most 1.
#pragma once

#include <span>
#include <vector>

namespace curious::evaluation {

struct McNemarResult {
  int only_first = 0;   // pairs where the first succeeded and the second did not
  int only_second = 0;  // and the other way round
  double p_value = 1.0;
};

// `first[i]` and `second[i]` are the outcomes of pair i; the lists must be equally long
// (std::invalid_argument otherwise).
McNemarResult mcnemar_exact(const std::vector<bool>& first, const std::vector<bool>& second);

struct WilcoxonResult {
  int pairs = 0;                 // non-zero differences
  double positive_rank_sum = 0;  // W+, the ranks of the differences first - second > 0
  double median_difference = 0;  // of all differences, zeros included (0 when there are none)
  double p_value = 1.0;
};

// The differences first[i] - second[i]; the spans must be equally long and finite.
WilcoxonResult wilcoxon_signed_rank(std::span<const double> first, std::span<const double> second);

}  // namespace curious::evaluation
