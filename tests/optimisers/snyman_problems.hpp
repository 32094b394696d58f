#pragma once
// Shared by lfopc_test.cpp and dynamic_q_test.cpp: runs an optimiser on an analytic problem of
// the table (docs/test_problems.md) from its published start, with exact gradients or the harness's
// finite differences, and scores the result the NLopt/Ceres way: f re-evaluated at the returned
// x, relative error |f − f*| / max(1, |f*|), largest constraint (and bound) violation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "optimisers/harness.hpp"
#include "optimisers/problems/problems.hpp"
#include "optimisers/registry.hpp"

namespace vsopt::optimisers::testing {

// The same problem without its exact gradient, so that the harness differentiates it.
class WithoutGradient final : public Objective {
 public:
  explicit WithoutGradient(std::unique_ptr<Objective> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  const std::vector<Variable>& variables() const override { return inner_->variables(); }
  const std::vector<ConstraintInfo>& constraints() const override { return inner_->constraints(); }
  bool has_gradient() const override { return false; }
  std::size_t n_residuals() const override { return inner_->n_residuals(); }
  std::optional<KnownOptimum> known_optimum() const override { return inner_->known_optimum(); }

 protected:
  Evaluation DoEvaluate(std::span<const double> x) const override { return inner_->Evaluate(x); }

 private:
  std::unique_ptr<Objective> inner_;
};

struct Score {
  Summary summary;
  double f = NAN;  // re-evaluated at x_best
  double f_star = NAN;
  double relative_error = NAN;  // |f − f*| / max(1, |f*|)
  double violation = NAN;       // max over g > 0, |h|, bounds
};

inline Score Run(const std::string& optimiser, const std::string& problem, bool exact) {
  std::unique_ptr<Objective> objective = problems::MakeProblem(problem);
  if (!exact) objective = std::make_unique<WithoutGradient>(std::move(objective));
  Harness harness(*objective, HarnessOptions{});
  Score score;
  score.summary = MakeOptimiser(optimiser)->Minimise(harness, 0);
  const std::vector<double>& x = score.summary.x_best;
  if (x.size() != objective->dimension()) return score;
  const Evaluation e = objective->Evaluate(x);
  score.f = e.value;
  score.f_star = objective->known_optimum()->f;
  score.relative_error = std::abs(score.f - score.f_star) / std::max(1.0, std::abs(score.f_star));
  double v = 0.0;
  for (std::size_t j = 0; j < e.constraints.size(); ++j) {
    const double c = e.constraints[j];
    v = std::max(v,
                 objective->constraints()[j].kind == ConstraintKind::kEquality ? std::abs(c) : c);
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    v = std::max(
        {v, objective->variables()[i].lower - x[i], x[i] - objective->variables()[i].upper});
  }
  score.violation = v;
  return score;
}

// One row of the table test: a problem, with exact gradients or finite differences.
struct TableCase {
  std::string problem;
  bool exact = true;
};

inline std::vector<TableCase> AllTableCases() {
  std::vector<TableCase> cases;
  for (const problems::ProblemInfo& p : problems::ListProblems()) {
    // The table of docs/test_problems.md (Hock-Schittkowski, classics); the CEC 2006 set has no
    // exact gradients and is not solved to these tolerances by local methods from its box centre.
    if (p.name.starts_with("cec2006_")) continue;
    cases.push_back({p.name, true});
    cases.push_back({p.name, false});
  }
  return cases;
}

inline std::string TableCaseName(const ::testing::TestParamInfo<TableCase>& info) {
  return info.param.problem + (info.param.exact ? "_exact" : "_fd");
}

// Runs the optimiser on the case and checks the tolerances (relative error 1e-4 exact,
// 1e-3 finite differences; violation 1e-4). Prints a TABLE line for optimisers/README.md.
// A problem in `other_local_solution` is one the method, from the published start, is known to
// solve to the problem's other documented local solution (KnownOptimum::other_local_solutions,
// each checked as a KKT point in problems_test.cpp): the case then asserts that one, to the same
// tolerances, and fails if the run reaches f* instead, so that the list stays true.
inline void CheckTableCase(const std::string& optimiser, const TableCase& c,
                           const std::set<std::string>& other_local_solution) {
  const Score s = Run(optimiser, c.problem, c.exact);
  std::printf("TABLE %s %s %s evals %ld iters %ld f %.10g rel %.2e viol %.2e %s\n",
              optimiser.c_str(), c.problem.c_str(), c.exact ? "exact" : "fd",
              s.summary.n_evaluations, s.summary.n_iterations, s.f, s.relative_error, s.violation,
              s.summary.message.c_str());
  const double tolerance = c.exact ? 1e-4 : 1e-3;
  EXPECT_LE(s.violation, 1e-4) << s.summary.BriefReport();
  if (!other_local_solution.count(c.problem)) {
    EXPECT_LE(s.relative_error, tolerance) << s.summary.BriefReport();
    return;
  }
  ASSERT_GT(s.relative_error, tolerance) << "now reaches f*: remove it from the list";
  const auto known = problems::MakeProblem(c.problem)->known_optimum();
  ASSERT_TRUE(known && !known->other_local_solutions.empty());
  const LocalSolution& local = known->other_local_solutions.front();
  EXPECT_LE(std::abs(s.f - local.f) / std::max(1.0, std::abs(local.f)), tolerance)
      << s.summary.BriefReport();
  for (std::size_t i = 0; i < local.x.size(); ++i) {
    EXPECT_NEAR(s.summary.x_best[i], local.x[i], c.exact ? 1e-3 : 1e-2) << "x" << i + 1;
  }
}

}  // namespace vsopt::optimisers::testing
