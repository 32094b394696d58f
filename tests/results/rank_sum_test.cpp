#include "results/rank_sum.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace vsopt::results {
namespace {

TEST(RankSumTest, ExactSmallSamplesFromCounting) {
  // [4, 5, 6] above all of [1, 2, 3]: U = 9, the one most extreme of C(6, 3) = 20 rank sets.
  RankSumResult r = RankSumGreater(std::vector<double>{4, 5, 6}, std::vector<double>{1, 2, 3});
  EXPECT_TRUE(r.exact);
  EXPECT_EQ(r.u, 9.0);
  EXPECT_NEAR(r.p, 1.0 / 20.0, 1e-15);
  // m = n = 2: U = 0..4 with counts 1, 1, 2, 1, 1 of 6. [3, 2] against [1, 4]: U = 2 (3 > 1 and
  // 2 > 1), so P(U >= 2) = (2 + 1 + 1) / 6.
  r = RankSumGreater(std::vector<double>{3, 2}, std::vector<double>{1, 4});
  EXPECT_EQ(r.u, 2.0);
  EXPECT_NEAR(r.p, 4.0 / 6.0, 1e-15);
  // The lowest U has p = 1.
  r = RankSumGreater(std::vector<double>{1, 2}, std::vector<double>{3, 4, 5});
  EXPECT_EQ(r.u, 0.0);
  EXPECT_NEAR(r.p, 1.0, 1e-15);
  // One sample small, the other large (exact because 3 <= 8): the top three ranks of 23 have
  // p = 1 / C(23, 3) = 1 / 1771.
  std::vector<double> low(20);
  for (int i = 0; i < 20; ++i) low[i] = i;
  r = RankSumGreater(std::vector<double>{100, 101, 102}, low);
  EXPECT_TRUE(r.exact);
  EXPECT_NEAR(r.p, 1.0 / 1771.0, 1e-15);
}

TEST(RankSumTest, NormalApproximationWithTiesFromTheFormula) {
  // a = [1, 2, 2], b = [2, 3, 3, 4] has ties: the normal approximation. Ranks of 1 2 2 2 3 3 4:
  // 1, 3, 3, 3, 5.5, 5.5, 7; a's rank sum 7, U = 7 - 3 * 4 / 2 = 1. Tie term: 3^3 - 3 + 2^3 - 2
  // = 30; variance = 3 * 4 / 12 * (8 - 30 / 42); z = (1 - 6 - 0.5) / sqrt(variance);
  // p = P(Z >= z) for the one-sided "a larger".
  const RankSumResult r =
      RankSumGreater(std::vector<double>{1, 2, 2}, std::vector<double>{2, 3, 3, 4});
  EXPECT_FALSE(r.exact);
  EXPECT_EQ(r.u, 1.0);
  const double z = (1.0 - 6.0 - 0.5) / std::sqrt(1.0 * (8.0 - 30.0 / 42.0));
  EXPECT_NEAR(r.p, 0.5 * std::erfc(z / std::sqrt(2.0)), 1e-15);
  EXPECT_GT(r.p, 0.9);
  // Every value equal: no evidence either way.
  EXPECT_EQ(RankSumGreater(std::vector<double>{1, 1}, std::vector<double>{1, 1, 1}).p, 1.0);
}

TEST(RankSumTest, RefusesEmptyAndNaN) {
  EXPECT_THROW(RankSumGreater(std::vector<double>{}, std::vector<double>{1}),
               std::invalid_argument);
  EXPECT_THROW(RankSumGreater(std::vector<double>{std::nan("")}, std::vector<double>{1}),
               std::invalid_argument);
}

TEST(HolmTest, StepDown) {
  // Sorted 0.01, 0.03, 0.04 times 3, 2, 1: 0.03, 0.06, 0.04, made monotone: 0.03, 0.06, 0.06.
  const std::vector<double> adjusted = HolmAdjusted(std::vector<double>{0.01, 0.04, 0.03});
  EXPECT_NEAR(adjusted[0], 0.03, 1e-15);
  EXPECT_NEAR(adjusted[1], 0.06, 1e-15);
  EXPECT_NEAR(adjusted[2], 0.06, 1e-15);
  EXPECT_EQ(HolmAdjusted(std::vector<double>{0.6, 0.7})[0], 1.0);
}

}  // namespace
}  // namespace vsopt::results
