// Dynamic-Q through the Harness on the analytic problem table (TEST_PROBLEMS.md).
#include <gtest/gtest.h>

#include <cstdio>

#include <set>
#include "optimisers/dynamic_q/dynamic_q.hpp"

#include "tests/optimisers/snyman_problems.hpp"

namespace vsopt::optimisers {
namespace {

struct Case {
  std::string problem;
  bool exact;
};
class DynamicQProblems : public ::testing::TestWithParam<Case> {};

TEST_P(DynamicQProblems, ReachesThePublishedOptimum) {
  const Case& c = GetParam();
  testing::Score s = testing::Run("dynamic-q", c.problem, c.exact);
  std::printf("TABLE dynamic-q %s %s evals %ld iters %ld f %.10g rel %.2e viol %.2e %s\n",
              c.problem.c_str(), c.exact ? "exact" : "fd", s.summary.n_evaluations,
              s.summary.n_iterations, s.f, s.relative_error, s.violation,
              s.summary.message.c_str());
  // Known failures (README.md of the optimiser), reported as skipped with the measured error; a
  // listed case that starts to pass fails, so the list stays true. None at present.
  const std::set<std::string> known = {};
  const bool ok = s.relative_error <= (c.exact ? 1e-4 : 1e-3) && s.violation <= 1e-4;
  if (known.count(c.problem) || known.count(c.problem + (c.exact ? "_exact" : "_fd"))) {
    ASSERT_FALSE(ok) << "known failure now passes: remove it from the list";
    GTEST_SKIP() << "known failure: relative error " << s.relative_error;
  }
  EXPECT_LE(s.relative_error, c.exact ? 1e-4 : 1e-3) << s.summary.BriefReport();
  EXPECT_LE(s.violation, 1e-4) << s.summary.BriefReport();
}

std::vector<Case> AllCases() {
  std::vector<Case> cases;
  for (const problems::ProblemInfo& p : problems::ListProblems()) {
    cases.push_back({p.name, true});
    cases.push_back({p.name, false});
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Table, DynamicQProblems, ::testing::ValuesIn(AllCases()),
                         [](const ::testing::TestParamInfo<Case>& p) {
                           return p.param.problem + (p.param.exact ? "_exact" : "_fd");
                         });

}  // namespace
}  // namespace vsopt::optimisers

namespace vsopt::optimisers {
namespace {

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
