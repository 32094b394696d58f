#pragma once
// The problem-table runner shared by every optimiser family (Drake's shared solver examples): a
// case is an optimiser on an analytic problem of optimisers/problems/ (docs/test_problems.md) from
// its published start, with exact gradients or the harness's finite differences; one scorer
// (the NLopt/Ceres way: f re-evaluated at Summary.x_best, relative error |f − f*| / max(1, |f*|),
// largest constraint and bound violation) and one check against the case's tolerances or its
// row in the table of expected failures (problem_table_test.cpp). Each case prints one TABLE
// line, and writes it to $VSOPT_TABLE_ROWS/<case>.row when that is set (CTest sets it), from
// which tests/optimisers/problem_tables.py makes the tables of optimisers/README.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "optimisers/harness.hpp"
#include "optimisers/problems/problems.hpp"
#include "optimisers/registry.hpp"

namespace vsopt::optimisers::testing {

struct TableCase {
  std::string optimiser;
  std::string problem;
  bool exact = true;                  // false: the harness's finite differences
  double f_tolerance = 1e-4;          // on the relative error of f
  double violation_tolerance = 1e-4;  // on the largest constraint (and bound) violation
  long budget = 0;                    // 0: none
  int threads = 0;                    // HarnessOptions::threads
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, std::string>> options = {};  // set in this order
};

// "nlopt:LN_BOBYQA" on hs038 with exact gradients -> "nlopt_LN_BOBYQA__hs038_exact", and the keys
// of the options set: "pagmo_xnes__hs005_exact_population" (gtest names take [A-Za-z0-9_]).
inline std::string CaseName(const TableCase& c) {
  std::string s = c.optimiser + "__" + c.problem + (c.exact ? "_exact" : "_fd");
  for (const auto& option : c.options) s += "_" + option.first;
  for (char& ch : s) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return s;
}
inline std::string CaseParamName(const ::testing::TestParamInfo<TableCase>& info) {
  return CaseName(info.param);
}
// What gtest prints for GetParam() instead of a byte dump.
inline void PrintTo(const TableCase& c, std::ostream* os) {
  *os << c.optimiser << " on " << c.problem << (c.exact ? " (exact)" : " (fd)");
  for (const auto& [key, value] : c.options) *os << " " << key << "=" << value;
}
// "m=0.2,crossover=sbx": the options of a case as its TABLE line gives them ("" for none).
inline std::string OptionText(const TableCase& c) {
  std::string s;
  for (const auto& [key, value] : c.options) s += (s.empty() ? "" : ",") + key + "=" + value;
  return s;
}

struct Score {
  double f = NAN;               // re-evaluated at x_best
  double relative_error = NAN;  // |f − f*| / max(1, |f*|)
  double violation = NAN;       // max over g > 0, |h|, bounds
};

// The one scorer: the objective re-evaluated at x (the optimiser's word is not taken for it).
inline Score ScoreAt(const Objective& objective, const std::vector<double>& x) {
  const Evaluation e = objective.Evaluate(x);
  const double f_star = objective.known_optimum()->f;
  Score s;
  s.f = e.value;
  s.relative_error = std::abs(e.value - f_star) / std::max(1.0, std::abs(f_star));
  s.violation = 0.0;
  for (std::size_t j = 0; j < e.constraints.size(); ++j) {
    const double c = e.constraints[j];
    s.violation =
        std::max(s.violation,
                 objective.constraints()[j].kind == ConstraintKind::kEquality ? std::abs(c) : c);
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    s.violation = std::max({s.violation, objective.variables()[i].lower - x[i],
                            x[i] - objective.variables()[i].upper});
  }
  return s;
}

struct CaseResult {
  Summary summary;
  Score score;  // NaN when there is no best point
};

// The one runner: the harness with the case's budget and threads, the optimiser with its options.
inline CaseResult RunCase(const TableCase& c) {
  const std::unique_ptr<Objective> objective = problems::MakeProblem(
      c.problem, c.exact ? problems::Gradients::kExact : problems::Gradients::kNone);
  HarnessOptions options;
  options.stopping.max_evaluations = c.budget;
  options.threads = c.threads;
  Harness harness(*objective, options);
  const std::unique_ptr<Optimiser> optimiser = MakeOptimiser(c.optimiser);
  for (const auto& [key, value] : c.options) optimiser->SetOption(key, value);
  CaseResult r;
  r.summary = optimiser->Minimise(harness, c.seed);
  if (r.summary.x_best.size() == objective->dimension()) {
    r.score = ScoreAt(*objective, r.summary.x_best);
  }
  return r;
}

// Where a case is known to miss the published optimum, and what it does instead.
enum class Miss {
  kOtherLocalSolution,  // ends at the problem's other documented local solution: asserted
  kNotSolved,           // outside the tolerances: checked to run and to fail, then skipped
};
// A case is known by its optimiser, problem, gradients and options (TableCase::options, in order).
struct ExpectedFailure {
  std::string optimiser;
  std::string problem;
  bool exact;
  Miss miss;
  std::string reason;
  std::vector<std::pair<std::string, std::string>> options = {};
};
inline bool IsCaseOf(const ExpectedFailure& e, const TableCase& c) {
  return e.optimiser == c.optimiser && e.problem == c.problem && e.exact == c.exact &&
         e.options == c.options;
}

// The TABLE line of a case: key=value fields that problem_tables.py reads.
inline std::string TableLine(const TableCase& c, const CaseResult& r, const ExpectedFailure* e) {
  const Summary& s = r.summary;
  char numbers[200];
  std::snprintf(numbers, sizeof numbers, "f=%.17g relative_error=%.17g violation=%.17g", r.score.f,
                r.score.relative_error, r.score.violation);
  const char* expected = e == nullptr                           ? "none"
                         : e->miss == Miss::kOtherLocalSolution ? "other_local_solution"
                                                                : "not_solved";
  const std::vector<problems::ProblemInfo> all = problems::ListProblems();
  const auto index =
      std::find_if(all.begin(), all.end(),
                   [&](const problems::ProblemInfo& p) { return p.name == c.problem; }) -
      all.begin();
  return "TABLE optimiser=" + c.optimiser + " problem=" + c.problem +
         " problem_index=" + std::to_string(index) + " gradient=" + (c.exact ? "exact" : "fd") +
         " options=" + OptionText(c) + " evaluations=" + std::to_string(s.n_evaluations) +
         " iterations=" + std::to_string(s.n_iterations) + " " + numbers +
         " status=" + std::string(ToString(s.status)) + " expected=" + expected;
}

inline void WriteRow(const TableCase& c, const std::string& line) {
  std::printf("%s\n", line.c_str());
  if (const char* dir = std::getenv("VSOPT_TABLE_ROWS")) {
    std::filesystem::create_directories(dir);
    std::ofstream(std::filesystem::path(dir) / (CaseName(c) + ".row")) << line << "\n";
  }
}

// Runs the case, writes its row and checks it: within its tolerances (and the budget), or, for
// an expected failure, not within them (a listed case that starts to pass fails, so that the
// table stays true) and, for kOtherLocalSolution, at that solution to the same tolerances.
inline void CheckCase(const TableCase& c, const std::vector<ExpectedFailure>& failures) {
  const auto it = std::find_if(failures.begin(), failures.end(),
                               [&](const ExpectedFailure& e) { return IsCaseOf(e, c); });
  const ExpectedFailure* expected = it == failures.end() ? nullptr : &*it;
  const CaseResult r = RunCase(c);
  WriteRow(c, TableLine(c, r, expected));
  const Summary& s = r.summary;
  ASSERT_NE(s.status, Termination::kRefused) << s.message;
  ASSERT_FALSE(s.x_best.empty()) << s.BriefReport();
  if (c.budget > 0) {
    EXPECT_LE(s.n_evaluations, c.budget + s.budget_overshoot);
  }
  const bool solved =
      r.score.relative_error <= c.f_tolerance && r.score.violation <= c.violation_tolerance;
  if (expected == nullptr) {
    EXPECT_LE(r.score.relative_error, c.f_tolerance) << s.BriefReport() << " " << s.message;
    EXPECT_LE(r.score.violation, c.violation_tolerance) << s.BriefReport() << " " << s.message;
    return;
  }
  ASSERT_FALSE(solved) << "expected failure now solved: remove it from the table";
  if (expected->miss == Miss::kNotSolved) GTEST_SKIP() << "expected failure: " << expected->reason;
  EXPECT_LE(r.score.violation, c.violation_tolerance) << s.BriefReport();
  const auto known = problems::MakeProblem(c.problem)->known_optimum();
  ASSERT_TRUE(known && !known->other_local_solutions.empty());
  const LocalSolution& local = known->other_local_solutions.front();
  EXPECT_LE(std::abs(r.score.f - local.f) / std::max(1.0, std::abs(local.f)), c.f_tolerance)
      << s.BriefReport();
  for (std::size_t i = 0; i < local.x.size(); ++i) {
    EXPECT_NEAR(s.x_best[i], local.x[i], c.exact ? 1e-3 : 1e-2) << "x" << i + 1;
  }
}

}  // namespace vsopt::optimisers::testing
