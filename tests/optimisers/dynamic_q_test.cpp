// Dynamic-Q through the Harness on the analytic problem table (TEST_PROBLEMS.md).
#include <gtest/gtest.h>

#include "tests/optimisers/snyman_problems.hpp"

namespace vsopt::optimisers {
namespace {

class DynamicQProblems : public ::testing::TestWithParam<testing::TableCase> {};

TEST_P(DynamicQProblems, ReachesThePublishedOptimum) {
  // Known failures (README.md of the optimiser): none at present.
  testing::CheckTableCase("dynamic-q", GetParam(), {});
}

INSTANTIATE_TEST_SUITE_P(Table, DynamicQProblems, ::testing::ValuesIn(testing::AllTableCases()),
                         testing::TableCaseName);

// The same run twice gives identical histories (no randomness, no dependence on threads).
TEST(Determinism, SameRunTwiceGivesIdenticalHistories) {
  for (const char* name : {"lfopc", "dynamic-q"}) {
    const testing::Score a = testing::Run(name, "hs071", false);
    const testing::Score b = testing::Run(name, "hs071", false);
    ASSERT_EQ(a.summary.history.rows.size(), b.summary.history.rows.size()) << name;
    for (std::size_t r = 0; r < a.summary.history.rows.size(); ++r) {
      ASSERT_EQ(a.summary.history.rows[r].x, b.summary.history.rows[r].x) << name << " row " << r;
      ASSERT_EQ(a.summary.history.rows[r].f, b.summary.history.rows[r].f) << name << " row " << r;
    }
  }
}

}  // namespace
}  // namespace vsopt::optimisers
