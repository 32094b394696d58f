#pragma once
// The Wilcoxon rank-sum (Mann-Whitney U) test and Holm's adjustment, for `vsopt compare`'s gate on
// stochastic optimisers (runs over several seeds compared as samples).
#include <span>
#include <vector>

namespace vsopt::results {

struct RankSumResult {
  double u = 0.0;  // U of the first sample: pairs (a_i, b_j) with a_i > b_j, ties counting 1/2
  double p = 1.0;  // one-sided p-value of H1 "a tends to be larger than b"
  bool exact = false;
};

// One-sided test of H1: the values of `a` tend to be larger than those of `b` (Mann and Whitney,
// Ann. Math. Statist. 18 (1947) 50-60). Exact null distribution of U when there are no ties and
// one sample has at most 8 values; otherwise the normal approximation with the tie correction
// and a continuity correction of 1/2. These are the choices of SciPy's
// scipy.stats.mannwhitneyu(a, b, alternative="greater"), so its p-values can be checked there.
// std::invalid_argument for an empty sample or a NaN.
RankSumResult RankSumGreater(std::span<const double> a, std::span<const double> b);

// Holm's step-down adjustment (Scand. J. Statist. 6 (1979) 65-70) of a family of p-values, in
// the order given: the i-th smallest times (m - i + 1), made non-decreasing, at most 1.
std::vector<double> HolmAdjusted(std::span<const double> p);

}  // namespace vsopt::results
