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
  kWorseStatus,      // the status got worse: a success became a limit (converged ->
                     // max_evaluations), a success or a limit a failure (failure,
                     // evaluation_failed)
  kRefused,          // the candidate refused the run, the baseline did not: a regression
  // Not compared, and a failure of the gate: the runs did not run the same thing.
  kDifferentInputs,    // an input file differs (its SHA-256), or only one side read it
  kDifferentSettings,  // the budget, an optimiser option or a harness/stop setting differs
  kImproved,           // better f_best, status or feasibility, or fewer evaluations: passes
};
std::string_view VerdictName(Verdict verdict);

struct RunComparison {
  std::string run_id;
  Verdict verdict = Verdict::kOk;
  double f_baseline = 0.0, f_candidate = 0.0;
  long n_baseline = -1, n_candidate = -1;
  std::string status_baseline, status_candidate;  // termination names ("" when absent)
  std::string detail;                             // why, for people
  // What differs (kDifferentInputs, kDifferentSettings: "budget: 100 -> 200"), what improved
  // (kImproved), and what one side does not record, so was not compared (a baseline written
  // before the provenance existed: "input files (not recorded in the baseline)").
  std::vector<std::string> differences, improvements, unknown;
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
  bool passed = true;  // no regression and every run compared (ok, new or improved)
  // The files or folders compared, for the line on refreshing the baseline ("" : not known).
  std::string baseline_name, candidate_name;
  // Markdown: one row per compared run (and group); the runs not compared (inputs or settings
  // differ), each with what differs; the improvements with how to refresh the baseline; what was
  // not recorded on one side (unknown, not differing); then the verdict.
  std::string Table() const;
};

// Runs are matched by run id. A pair whose inputs (role and file name, SHA-256; the suite file
// aside: it lists every task) or settings (budget, options, harness./stop. settings but
// harness.threads, which does not change a run) differ is not compared; what one side does not
// record is unknown, not a difference.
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
