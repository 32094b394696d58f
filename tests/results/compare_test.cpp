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
  r.summary.max_constraint_violation = violation;
  r.summary.status = optimisers::Termination::kConverged;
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

// The run as a file holds it: a history its summary agrees with (the reader refuses one that
// does not): the initial design at f_initial = 20, then the best point.
RunRecord Recorded(RunRecord r) {
  optimisers::Summary& s = r.summary;
  s.f_initial = 20.0;
  for (const double f : {s.f_initial, s.f_best}) {
    optimisers::HistoryRow row;
    row.index = static_cast<long>(s.history.rows.size());
    row.f = f;
    row.constraint_violation = s.max_constraint_violation;
    s.history.rows.push_back(row);
  }
  s.n_evaluations = 2;
  s.n_failed_evaluations = 0;
  return r;
}

TEST(CompareTest, FromFilesAndReport) {
  const auto dir = FreshDir();
  WriteRuns(dir / "base.h5", {}, std::vector<RunRecord>{Recorded(MakeRun("lfopc", 17.0, 0))});
  WriteRuns(dir / "cand.h5", {},
            std::vector<RunRecord>{Recorded(MakeRun("lfopc", 17.5, 0)),
                                   Recorded(MakeRun("ipopt", 17.01, 0))});
  EXPECT_FALSE(CompareRuns(dir / "base.h5", dir / "cand.h5").passed);
  EXPECT_TRUE(CompareRuns(dir / "base.h5", dir / "base.h5").passed);

  const std::string report = ReportRuns(dir / "cand.h5");
  EXPECT_THAT(report, HasSubstr("## problem:hs071\n"));
  EXPECT_THAT(report, HasSubstr("2 runs"));
  // Sorted by f_best: ipopt (17.01) before lfopc (17.5).
  const auto ipopt = report.find("| ipopt | 1 | converged | 20 | 17.01 |");
  const auto lfopc = report.find("| lfopc | 1 | converged | 20 | 17.5 |");
  ASSERT_NE(ipopt, std::string::npos) << report;
  ASSERT_NE(lfopc, std::string::npos) << report;
  EXPECT_LT(ipopt, lfopc);
}

// Runs of one seeded optimiser on hs071, one per seed with these f_best.
std::vector<RunRecord> Seeds(const std::string& optimiser, const std::vector<double>& f,
                             long n_evaluations = 100) {
  std::vector<RunRecord> runs;
  for (std::size_t i = 0; i < f.size(); ++i) {
    RunRecord r = MakeRun(optimiser, f[i], n_evaluations);
    r.seed = i + 1;
    r.run_id = MakeRunId(r.study, "", r.optimiser, r.seed);
    runs.push_back(r);
  }
  return runs;
}

std::vector<RunRecord> Join(std::vector<RunRecord> a, const std::vector<RunRecord>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(CompareTest, StochasticGateJudgesSeedsAsSamples) {
  // The same spread over five seeds, each seed's value moved: run by run four are worse; as
  // samples they are not: U = 1 + 2 + 3 + 4 + 0.5 (the tie at 1.0) = 10.5 of 25, below its
  // mean 12.5 under the null hypothesis.
  const std::vector<RunRecord> base = Seeds("nlopt:GN_ISRES", {1.0, 1.1, 1.2, 1.3, 1.4});
  const std::vector<RunRecord> cand = Seeds("nlopt:GN_ISRES", {1.05, 1.15, 1.25, 1.35, 1.0});
  EXPECT_FALSE(CompareRuns(base, cand).passed);
  CompareTolerances tol;
  tol.rank_sum_level = 0.05;
  Comparison c = CompareRuns(base, cand, tol);
  EXPECT_TRUE(c.passed) << c.Table();
  ASSERT_EQ(c.groups.size(), 1u);
  EXPECT_EQ(c.groups[0].group, "problem:hs071__nlopt:GN_ISRES");
  EXPECT_EQ(c.groups[0].u, 10.5);
  EXPECT_GT(c.groups[0].p, 0.5);
  EXPECT_THAT(c.Table(), HasSubstr("PASS: 5 runs (1 groups of seeds), 0 regressions"));
  // Clearly worse: every candidate above every baseline, U = 25, exact p = 1 / C(10, 5).
  c = CompareRuns(base, Seeds("nlopt:GN_ISRES", {2.0, 2.1, 2.2, 2.3, 2.4}), tol);
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(c.groups[0].verdict, Verdict::kWorseF);
  EXPECT_NEAR(c.groups[0].p, 1.0 / 252.0, 1e-15);
  // A seed missing from the candidate stays a regression.
  std::vector<RunRecord> four = cand;
  four.pop_back();
  c = CompareRuns(base, four, tol);
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(c.runs.back().verdict, Verdict::kMissing);
  // More evaluations: the medians, 120 > 1.1 x 100.
  c = CompareRuns(base, Seeds("nlopt:GN_ISRES", {1.05, 1.15, 1.25, 1.35, 1.0}, 120), tol);
  EXPECT_EQ(c.groups[0].verdict, Verdict::kMoreEvaluations);
  // Fewer seeds than min_seeds: run by run, as without the gate.
  tol.min_seeds = 6;
  EXPECT_FALSE(CompareRuns(base, cand, tol).passed);
}

TEST(CompareTest, StochasticGateAdjustsForManyGroups) {
  // Two groups each with U = 22 of 25: P(U >= 22) = 7 / 252 (the partitions of 0..3 in a 5 x 5
  // box: 1 + 1 + 2 + 3), below 0.05 alone; Holm over the two doubles it to 0.0556: no regression.
  const std::vector<double> base_f = {1, 2, 3, 4, 5}, cand_f = {2.5, 5.5, 5.6, 5.7, 5.8};
  const std::vector<RunRecord> base =
      Join(Seeds("nlopt:GN_ISRES", base_f), Seeds("nlopt:GN_ESCH", base_f));
  const std::vector<RunRecord> cand =
      Join(Seeds("nlopt:GN_ISRES", cand_f), Seeds("nlopt:GN_ESCH", cand_f));
  CompareTolerances tol;
  tol.rank_sum_level = 0.05;
  const Comparison c = CompareRuns(base, cand, tol);
  ASSERT_EQ(c.groups.size(), 2u);
  for (const GroupComparison& g : c.groups) {
    EXPECT_EQ(g.u, 22.0);
    EXPECT_NEAR(g.p, 7.0 / 252.0, 1e-15);
    EXPECT_NEAR(g.p_holm, 14.0 / 252.0, 1e-15);
    EXPECT_EQ(g.verdict, Verdict::kOk);
  }
  EXPECT_TRUE(c.passed) << c.Table();
  EXPECT_THAT(c.Table(), HasSubstr("Holm-adjusted over the 2 groups, level 0.05"));
}

// The run of MakeRun with the provenance a run written now records: budget, harness and stop
// settings, an input file.
RunRecord WithProvenance(RunRecord r) {
  r.summary.budget = 100;
  r.summary.options = {{"delta", "0.5"}};
  r.summary.settings = {{"harness.fd_scheme", "forward"},
                        {"harness.threads", "0"},
                        {"stop.x_tolerance_rel", "1e-08"}};
  r.command_line = "vsopt optimise --study s.toml";
  r.inputs = {{"study", "/a/studies/s.toml", std::string(64, 'a'), ""},
              {"road", "/a/roads/r.toml", std::string(64, 'b'), ""}};
  return r;
}

const RunComparison& Only(const Comparison& c) {
  EXPECT_EQ(c.runs.size(), 1u) << c.Table();
  return c.runs.front();
}

TEST(CompareTest, RunsOfOtherSettingsAreNotComparedAndNamed) {
  const RunRecord base = WithProvenance(MakeRun("lfopc", 17.0, 100));
  // Each difference alone: the verdict, and what the table names. The f_best is the same, so
  // only the provenance can fail these.
  struct Case {
    void (*edit)(RunRecord&);
    Verdict verdict;
    std::string named;
  };
  const Case cases[] = {
      {[](RunRecord& r) { r.summary.budget = 200; }, Verdict::kDifferentSettings,
       "budget: 100 -> 200"},
      {[](RunRecord& r) { r.summary.options[0].second = "1"; }, Verdict::kDifferentSettings,
       "option delta: 0.5 -> 1"},
      {[](RunRecord& r) { r.summary.settings[2].second = "1e-06"; }, Verdict::kDifferentSettings,
       "stop.x_tolerance_rel: 1e-08 -> 1e-06"},
      {[](RunRecord& r) { r.summary.settings.pop_back(); }, Verdict::kDifferentSettings,
       "stop.x_tolerance_rel: 1e-08 in the baseline, not set in the candidate"},
      {[](RunRecord& r) { r.inputs[1].sha256 = std::string(64, 'c'); }, Verdict::kDifferentInputs,
       "road r.toml: sha256 bbbbbbbbbbbb... in the baseline, cccccccccccc... in the candidate"},
      {[](RunRecord& r) { r.inputs.pop_back(); }, Verdict::kDifferentInputs,
       "road r.toml: read by the baseline, not by the candidate"},
  };
  for (const Case& k : cases) {
    RunRecord cand = base;
    k.edit(cand);
    const Comparison c = CompareRuns({base}, {cand});
    EXPECT_FALSE(c.passed) << c.Table();
    EXPECT_EQ(Only(c).verdict, k.verdict) << c.Table();
    EXPECT_THAT(c.Table(), HasSubstr(k.named));
    EXPECT_THAT(c.Table(), HasSubstr("Not compared: 1 run whose inputs or settings differ"));
    EXPECT_THAT(c.Table(), HasSubstr("FAIL: 1 runs, 0 regressions, 1 not compared"));
  }
  // The same run under another folder and another thread count is the same run.
  RunRecord moved = base;
  moved.inputs[0].path = "/elsewhere/s.toml";
  moved.inputs[1].path = "r.toml";
  moved.summary.settings[1].second = "1";
  const Comparison same = CompareRuns({base}, {moved});
  EXPECT_TRUE(same.passed) << same.Table();
  EXPECT_EQ(Only(same).verdict, Verdict::kOk);
}

// A baseline written before the provenance existed (as results/reference/ci.h5 was until 24 Dec
// 2026): what it does not record is unknown, said so, and not a difference.
TEST(CompareTest, ProvenanceAbsentFromTheBaselineIsUnknownNotDiffering) {
  const RunRecord old = MakeRun("lfopc", 17.0, 100);  // budget -1, no settings or inputs
  RunRecord cand = WithProvenance(old);
  cand.summary.options.clear();
  const Comparison c = CompareRuns({old}, {cand});
  EXPECT_TRUE(c.passed) << c.Table();
  EXPECT_EQ(Only(c).verdict, Verdict::kOk);
  EXPECT_THAT(c.Table(), HasSubstr("Unknown, not differing"));
  EXPECT_THAT(c.Table(), HasSubstr("budget (not recorded in the baseline), 1 run"));
  EXPECT_THAT(c.Table(), HasSubstr("input files (not recorded in the baseline), 1 run"));
  EXPECT_THAT(c.Table(),
              HasSubstr("harness and stop settings (not recorded in the baseline), 1 run"));
  // A kind of input the baseline records none of (road tables, recorded since), and an option
  // newer than the baseline: unknown too.
  RunRecord base = WithProvenance(old);
  cand = base;
  cand.inputs.push_back({"road_table", "/a/roads/t.csv", std::string(64, 'd'), ""});
  cand.summary.options.emplace_back("restarts", "2");
  const Comparison d = CompareRuns({base}, {cand});
  EXPECT_TRUE(d.passed) << d.Table();
  EXPECT_THAT(d.Table(), HasSubstr("road_table files (not recorded in the baseline)"));
  EXPECT_THAT(d.Table(), HasSubstr("option restarts (not in the baseline)"));
  // ... but a road file the baseline did not read, where it records roads, differs.
  cand = base;
  cand.inputs.push_back({"road", "/a/roads/other.toml", std::string(64, 'e'), ""});
  EXPECT_EQ(Only(CompareRuns({base}, {cand})).verdict, Verdict::kDifferentInputs);
}

TEST(CompareTest, AWorseStatusIsARegression) {
  using optimisers::Termination;
  struct Case {
    Termination base, cand;
    bool regression;
  };
  const Case cases[] = {
      {Termination::kConverged, Termination::kMaxEvaluations, true},
      {Termination::kXTolerance, Termination::kMaxIterations, true},
      {Termination::kConverged, Termination::kFailure, true},
      {Termination::kMaxEvaluations, Termination::kEvaluationFailed, true},
      {Termination::kXTolerance, Termination::kFTolerance, false},     // both a success
      {Termination::kMaxEvaluations, Termination::kMaxTime, false},    // both a limit
      {Termination::kMaxEvaluations, Termination::kConverged, false},  // better
  };
  for (const Case& k : cases) {
    RunRecord base = MakeRun("lfopc", 17.0, 100), cand = base;
    base.summary.status = k.base;
    cand.summary.status = k.cand;
    const Comparison c = CompareRuns({base}, {cand});
    const std::string change = std::string(optimisers::ToString(k.base)) + " -> " +
                               std::string(optimisers::ToString(k.cand));
    EXPECT_EQ(c.passed, !k.regression) << change << "\n" << c.Table();
    EXPECT_EQ(Only(c).verdict == Verdict::kWorseStatus, k.regression) << change;
    EXPECT_THAT(c.Table(), HasSubstr(change));
  }
}

TEST(CompareTest, ARunThatBecameRefusedIsReportedAsRefused) {
  const RunRecord base = MakeRun("lfopc", 17.0, 100);
  RunRecord cand = MakeRun("lfopc", std::nan(""), 0);
  cand.summary.status = optimisers::Termination::kRefused;
  cand.summary.message = "lfopc does not take equality constraints (the problem has 1)";
  const Comparison c = CompareRuns({base}, {cand});
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(Only(c).verdict, Verdict::kRefused);
  EXPECT_THAT(c.Table(), HasSubstr("| REFUSED | converged -> refused |"));
  EXPECT_THAT(c.Table(), HasSubstr("refused: lfopc does not take equality constraints"));
  EXPECT_THAT(c.Table(), ::testing::Not(HasSubstr("WORSE_F")));
  // Refused on both sides is the same run; no longer refused is an improvement.
  EXPECT_TRUE(CompareRuns({cand}, {cand}).passed);
  const Comparison back = CompareRuns({cand}, {base});
  EXPECT_TRUE(back.passed);
  EXPECT_EQ(Only(back).verdict, Verdict::kImproved);
  EXPECT_THAT(back.Table(), HasSubstr("no longer refused"));
}

TEST(CompareTest, ImprovementsAreListedWithHowToRefreshTheBaseline) {
  RunRecord base = MakeRun("lfopc", 17.0, 100, 0.5);  // infeasible at its best point
  base.summary.status = optimisers::Termination::kMaxEvaluations;
  RunRecord cand = MakeRun("lfopc", 16.0, 50);  // lower f, feasible, converged, half the cost
  Comparison c = CompareRuns({base}, {cand});
  c.baseline_name = "results/reference/ci.h5";
  c.candidate_name = "merged.h5";
  EXPECT_TRUE(c.passed) << c.Table();
  EXPECT_EQ(Only(c).verdict, Verdict::kImproved);
  EXPECT_EQ(Only(c).improvements, (std::vector<std::string>{"f_best 16 < 17", "feasible",
                                                            "status max_evaluations -> converged",
                                                            "50 evaluations < 100 / 1.1"}));
  const std::string table = c.Table();
  EXPECT_THAT(table, HasSubstr("Improvements: 1 run better than the baseline"));
  EXPECT_THAT(table, HasSubstr("`vsopt merge merged.h5 --out results/reference/ci.h5`"));
  EXPECT_THAT(table, HasSubstr("PASS: 1 runs, 0 regressions, 1 improved"));
  // Within the tolerance is no improvement: nothing listed, no refresh line.
  const Comparison same = CompareRuns({base}, {base});
  EXPECT_EQ(Only(same).verdict, Verdict::kOk);
  EXPECT_THAT(same.Table(), ::testing::Not(HasSubstr("Improvements")));
  EXPECT_THAT(same.Table(), ::testing::Not(HasSubstr("vsopt merge")));
}

}  // namespace
}  // namespace vsopt::results
