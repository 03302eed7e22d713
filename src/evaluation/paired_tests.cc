#include "evaluation/paired_tests.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace curious::evaluation {

McNemarResult mcnemar_exact(const std::vector<bool>& first, const std::vector<bool>& second) {
  if (first.size() != second.size()) {
    throw std::invalid_argument("mcnemar_exact: the two outcome lists differ in length");
  }
  McNemarResult result;
  for (size_t i = 0; i < first.size(); ++i) {
    result.only_first += first[i] && !second[i] ? 1 : 0;
    result.only_second += second[i] && !first[i] ? 1 : 0;
  }
  const int n = result.only_first + result.only_second;
  const int low = std::min(result.only_first, result.only_second);
  // P(X <= low) for X ~ Binomial(n, 1/2), summed in logs so that large n cannot overflow.
  double tail = 0.0;
  for (int x = 0; x <= low; ++x) {
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(x + 1.0) - std::lgamma(n - x + 1.0) -
                     n * std::log(2.0));
  }
  result.p_value = std::min(1.0, 2.0 * tail);
  return result;
}

WilcoxonResult wilcoxon_signed_rank(std::span<const double> first, std::span<const double> second) {
  if (first.size() != second.size()) {
    throw std::invalid_argument("wilcoxon_signed_rank: the two lists differ in length");
  }
  std::vector<double> all, differences;
  for (size_t i = 0; i < first.size(); ++i) {
    const double d = first[i] - second[i];
    if (!std::isfinite(d))
      throw std::invalid_argument("wilcoxon_signed_rank: a value is not finite");
    all.push_back(d);
    if (d != 0.0) differences.push_back(d);
  }
  WilcoxonResult result;
  if (!all.empty()) {
    std::sort(all.begin(), all.end());
    const size_t n = all.size();
    result.median_difference = n % 2 ? all[n / 2] : 0.5 * (all[n / 2 - 1] + all[n / 2]);
  }
  const int n = static_cast<int>(differences.size());
  result.pairs = n;
  if (n == 0) return result;
  std::sort(differences.begin(), differences.end(),
            [](double a, double b) { return std::abs(a) < std::abs(b); });
  // Twice the mean ranks, so that tied ranks (halves) stay whole numbers for the exact
  // distribution below.
  std::vector<int> twice_rank(static_cast<size_t>(n));
  for (int i = 0; i < n;) {
    int j = i;
    while (j + 1 < n && std::abs(differences[j + 1]) == std::abs(differences[i])) ++j;
    for (int t = i; t <= j; ++t) twice_rank[t] = i + j + 2;  // 2 * mean of ranks i+1..j+1
    i = j + 1;
  }
  int observed = 0, total = 0;
  for (int i = 0; i < n; ++i) {
    total += twice_rank[i];
    if (differences[i] > 0.0) observed += twice_rank[i];
  }
  result.positive_rank_sum = observed / 2.0;
  // The distribution of the positive ranks' sum: each rank in or out with probability 1/2.
  std::vector<double> ways(static_cast<size_t>(total) + 1, 0.0);
  ways[0] = 1.0;
  int reach = 0;
  for (int r : twice_rank) {
    for (int s = reach; s >= 0; --s) {
      if (ways[s] != 0.0) ways[s + r] += ways[s];
    }
    reach += r;
    for (int s = 0; s <= reach; ++s) ways[s] *= 0.5;
  }
  double lower = 0.0, upper = 0.0;
  for (int s = 0; s <= total; ++s) {
    if (s <= observed) lower += ways[s];
    if (s >= observed) upper += ways[s];
  }
  result.p_value = std::min(1.0, 2.0 * std::min(lower, upper));
  return result;
}

}  // namespace curious::evaluation
