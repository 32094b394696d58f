#include "results/compare.hpp"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/results/raw_hdf5.hpp"

namespace vsopt::results {
namespace {

using testing::FreshDir;
using ::testing::HasSubstr;

RunRecord MakeRun(const std::string& optimiser, double f_best, long n_evaluations,
                  double violation = 0.0) {
  RunRecord r;
  r.study = "problem:hs071";
  r.optimiser = optimiser;
  r.seed = 1;
  r.run_id = MakeRunId(r.study, "", r.optimiser, r.seed);
  r.summary.f_best = f_best;
  r.summary.f_initial = 16.0;
  r.summary.n_evaluations = n_evaluations;
  r.summary.constraint_violation_best = violation;
  r.summary.termination = optimisers::Termination::kConverged;
  return r;
}

Verdict VerdictOf(const Comparison& c, const std::string& optimiser) {
  for (const RunComparison& r : c.runs) {
    if (r.run_id == MakeRunId("problem:hs071", "", optimiser, 1)) return r.verdict;
  }
  ADD_FAILURE() << "no run for " << optimiser;
  return Verdict::kOk;
}

TEST(CompareTest, IdenticalAndWithinToleranceResultsPass) {
  const std::vector<RunRecord> base = {MakeRun("lfopc", 17.0140173, 100),
                                       MakeRun("ipopt", 0.0, 40)};
  const CompareTolerances tol;  // 1e-6 relative, 1e-9 absolute, 1.10 x evaluations
  EXPECT_TRUE(CompareRuns(base, base, tol).passed);
  // 17.0140173 * (1 + 0.9e-6) is inside; f = 0.5e-9 above an optimum at 0 is inside.
  const std::vector<RunRecord> cand = {MakeRun("lfopc", 17.0140173 * (1 + 0.9e-6), 110),
                                       MakeRun("ipopt", 0.5e-9, 44)};
  const Comparison c = CompareRuns(base, cand, tol);
  EXPECT_TRUE(c.passed) << c.Table();
  EXPECT_THAT(c.Table(), HasSubstr("PASS: 2 runs, 0 regressions"));
}

TEST(CompareTest, EachRegressionFails) {
  const std::vector<RunRecord> base = {MakeRun("lfopc", 17.0, 100), MakeRun("ipopt", 0.0, 40),
                                       MakeRun("dynamic-q", 17.0, 50), MakeRun("ceres", 17.0, 30),
                                       MakeRun("nlopt:LD_SLSQP", 17.0, 60)};
  const std::vector<RunRecord> cand = {
      MakeRun("lfopc", 17.0 * (1 + 2e-6), 100),  // worse f
      MakeRun("ipopt", 0.0, 45),                 // 45 > 1.1 x 40 evaluations
      MakeRun("dynamic-q", 17.0, 50, 1e-3),      // became infeasible
      MakeRun("ceres", std::nan(""), 30),        // no f any more
      // nlopt:LD_SLSQP missing
      MakeRun("nlopt:LN_COBYLA", 20.0, 10),  // new: not a regression
  };
  const Comparison c = CompareRuns(base, cand);
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(VerdictOf(c, "lfopc"), Verdict::kWorseF);
  EXPECT_EQ(VerdictOf(c, "ipopt"), Verdict::kMoreEvaluations);
  EXPECT_EQ(VerdictOf(c, "dynamic-q"), Verdict::kInfeasible);
  EXPECT_EQ(VerdictOf(c, "ceres"), Verdict::kWorseF);
  EXPECT_EQ(VerdictOf(c, "nlopt:LD_SLSQP"), Verdict::kMissing);
  EXPECT_EQ(VerdictOf(c, "nlopt:LN_COBYLA"), Verdict::kNew);
  EXPECT_THAT(c.Table(), HasSubstr("FAIL: 6 runs, 5 regressions"));

  // A missing run alone fails; a new run alone passes.
  EXPECT_FALSE(CompareRuns(base, std::vector<RunRecord>(base.begin(), base.end() - 1)).passed);
  std::vector<RunRecord> more = base;
  more.push_back(MakeRun("nlopt:LN_COBYLA", 20.0, 10));
  EXPECT_TRUE(CompareRuns(base, more).passed);
  // Better f and fewer evaluations pass.
  EXPECT_TRUE(CompareRuns({MakeRun("lfopc", 17.0, 100)}, {MakeRun("lfopc", 16.0, 20)}).passed);
}

TEST(CompareTest, FromFilesAndReport) {
  const auto dir = FreshDir();
  WriteRuns(dir / "base.h5", {}, std::vector<RunRecord>{MakeRun("lfopc", 17.0, 0)});
  WriteRuns(dir / "cand.h5", {},
            std::vector<RunRecord>{MakeRun("lfopc", 17.5, 0), MakeRun("ipopt", 17.01, 0)});
  EXPECT_FALSE(CompareRuns(dir / "base.h5", dir / "cand.h5").passed);
  EXPECT_TRUE(CompareRuns(dir / "base.h5", dir / "base.h5").passed);

  const std::string report = ReportRuns(dir / "cand.h5");
  EXPECT_THAT(report, HasSubstr("## problem:hs071\n"));
  EXPECT_THAT(report, HasSubstr("2 runs"));
  // Sorted by f_best: ipopt (17.01) before lfopc (17.5).
  const auto ipopt = report.find("| ipopt | 1 | converged | 16 | 17.01 |");
  const auto lfopc = report.find("| lfopc | 1 | converged | 16 | 17.5 |");
  ASSERT_NE(ipopt, std::string::npos) << report;
  ASSERT_NE(lfopc, std::string::npos) << report;
  EXPECT_LT(ipopt, lfopc);
}

}  // namespace
}  // namespace vsopt::results
