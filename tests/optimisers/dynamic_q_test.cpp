// Dynamic-Q through the Harness (its problem table: problem_table_test.cpp).
#include <gtest/gtest.h>

#include "tests/optimisers/problem_table.hpp"

namespace vsopt::optimisers {
namespace {

// The same run twice gives identical histories (no randomness, no dependence on threads).
TEST(Determinism, SameRunTwiceGivesIdenticalHistories) {
  for (const char* name : {"lfopc", "dynamic-q"}) {
    const testing::TableCase c{.optimiser = name, .problem = "hs071", .exact = false};
    const testing::CaseResult a = testing::RunCase(c);
    const testing::CaseResult b = testing::RunCase(c);
    ASSERT_EQ(a.summary.history.rows.size(), b.summary.history.rows.size()) << name;
    for (std::size_t r = 0; r < a.summary.history.rows.size(); ++r) {
      ASSERT_EQ(a.summary.history.rows[r].x, b.summary.history.rows[r].x) << name << " row " << r;
      ASSERT_EQ(a.summary.history.rows[r].f, b.summary.history.rows[r].f) << name << " row " << r;
    }
  }
}

// The shared tolerances stop Dynamic-Q once an accepted step changes every x_i by at most
// x_tol |x_i| and f by at most f_tol |f|: looser tolerances stop it sooner. (At their defaults
// they leave the problem table as it was: problem_table_test.cpp, optimisers/README.md.)
TEST(DynamicQ, SharedTolerancesStopItSooner) {
  const auto problem = problems::MakeProblem("hs035");
  HarnessOptions loose;
  loose.stopping.x_tolerance_rel = 1e-2;
  loose.stopping.f_tolerance_rel = 1e-3;
  Harness harness(*problem, loose);
  const Summary s = MakeOptimiser("dynamic-q")->Minimise(harness, 0);
  EXPECT_EQ(s.status, Termination::kXTolerance) << s.BriefReport();
  Harness plain_harness(*problem, HarnessOptions{});
  const Summary plain = MakeOptimiser("dynamic-q")->Minimise(plain_harness, 0);
  EXPECT_LT(s.n_evaluations, plain.n_evaluations);
  // HS 35, f* = 1/9: a 1e-3 relative change allows only a small error.
  EXPECT_NEAR(s.f_best, 1.0 / 9.0, 1e-2);
}

}  // namespace
}  // namespace vsopt::optimisers
