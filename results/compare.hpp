#pragma once
// The CI gate (`vsopt compare`) and the markdown report (`vsopt report`) over result files
// (docs/results_schema.md).
#include <filesystem>
#include <string>
#include <vector>

#include "results/run_file.hpp"

namespace vsopt::results {

struct CompareTolerances {
  // f_best may exceed the baseline's by f_relative * |f_base| + f_absolute (the absolute part
  // serves optima at f = 0).
  double f_relative = 1e-6;
  double f_absolute = 1e-9;
  // n_evaluations may be at most evaluations_factor times the baseline's.
  double evaluations_factor = 1.10;
  // A candidate whose best point violates the constraints by more than this, where the
  // baseline's did not, is a regression.
  double feasibility_tolerance = 1e-6;
  // The gate on stochastic optimisers, off at 0: the runs of one (study, case, optimiser,
  // instance) over at least min_seeds seeds in both files are judged as samples instead of run
  // by run. Their f_best is a regression when a one-sided Wilcoxon rank-sum test (candidate
  // larger) rejects at this level after Holm's adjustment over every group tested; their
  // n_evaluations when the candidate's median exceeds evaluations_factor times the baseline's;
  // their feasibility when fewer of the candidate's best points are feasible. A run missing from
  // the candidate stays a regression.
  double rank_sum_level = 0.0;
  int min_seeds = 3;
};

enum class Verdict {
  kOk,
  kNew,              // only in the candidate: reported, not a regression
  kMissing,          // only in the baseline: a regression
  kWorseF,           // f_best worse than the tolerance allows (or NaN where the baseline had one)
  kMoreEvaluations,  // n_evaluations above the factor
  kInfeasible,       // the best point became infeasible
};
std::string_view VerdictName(Verdict verdict);

struct RunComparison {
  std::string run_id;
  Verdict verdict = Verdict::kOk;
  double f_baseline = 0.0, f_candidate = 0.0;
  long n_baseline = -1, n_candidate = -1;
  std::string detail;  // why, for people
};

// One group of the stochastic gate: a (study, case, optimiser, instance) over seeds.
struct GroupComparison {
  std::string group;  // the run id without its seed ("problem:hs071__nlopt:GN_ISRES")
  Verdict verdict = Verdict::kOk;
  std::size_t n_baseline = 0, n_candidate = 0;
  double median_f_baseline = 0.0, median_f_candidate = 0.0;
  double u = 0.0, p = 1.0, p_holm = 1.0;  // rank-sum test of f_best, candidate larger
  std::string detail;
};

struct Comparison {
  std::vector<RunComparison> runs;      // in run-id order
  std::vector<GroupComparison> groups;  // the stochastic gate's groups, in key order
  double rank_sum_level = 0.0;          // 0: no stochastic gate
  bool passed = true;                   // no regression
  std::string Table() const;            // markdown, one row per run (and group), then the verdict
};

Comparison CompareRuns(const std::vector<RunRecord>& baseline,
                       const std::vector<RunRecord>& candidate,
                       const CompareTolerances& tolerances = {});
Comparison CompareRuns(const std::filesystem::path& baseline,
                       const std::filesystem::path& candidate,
                       const CompareTolerances& tolerances = {});

// Markdown: the file's metadata, then one table per (study, case) with a row per run sorted by
// f_best (NaN last).
std::string ReportRuns(const std::filesystem::path& path);

}  // namespace vsopt::results
