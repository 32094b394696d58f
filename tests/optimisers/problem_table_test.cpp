// Every optimiser family on the analytic problem table (docs/test_problems.md) through one runner
// (problem_table.hpp): the cases of each family, and the one table of expected failures.
// optimisers/README.md's tables are made from these cases' rows by problem_tables.py (CTest
// docs.optimiser_tables checks that they are).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/optimisers/problem_table.hpp"

namespace vsopt::optimisers {
namespace {

using testing::ExpectedFailure;
using testing::Miss;
using testing::TableCase;

const std::string kCrawl =
    "crawls along the curved valley of Rosenbrock's function: not solved in 5000 evaluations";

// Each with its reason; a listed case that reaches the optimum fails, so the list stays true.
const std::vector<ExpectedFailure>& ExpectedFailures() {
  static const std::vector<ExpectedFailure> failures = {
      // hs002 (optimisers/README.md): from the published start (−2, 1), projected onto
      // x2 >= 1.5, LFOPC's trajectory falls into the near valley and ends at the problem's
      // other local solution (−1.2210, 1.5), f = 4.9412293 (multiplier 1.8), behind a ridge of
      // f = 226 at x1 = 0 on the bound.
      {"lfopc", "hs002", true, Miss::kOtherLocalSolution, "the near valley of hs002"},
      {"lfopc", "hs002", false, Miss::kOtherLocalSolution, "the near valley of hs002"},
      // Rosenbrock-like valleys (hs001, hs038) defeat COBYLA's linear models within the budget:
      // it crawls along the valley (relative error 5.6e-4, 6.9e-4 after 5000 evaluations), a
      // property of the method. MMA and CCSAQ crawl too but get there (1e-8 .. 3e-10 in
      // 4750-5000).
      {"nlopt:LN_COBYLA", "hs001", true, Miss::kNotSolved, kCrawl},
      {"nlopt:LN_COBYLA", "hs038", true, Miss::kNotSolved, kCrawl},
      {"nlopt:LN_SBPLX", "hs038", true, Miss::kNotSolved,
       "Subplex stalls on Wood's function (f = 0.147 at the budget)"},
      // With hs071's equality ISRES's stochastic ranking does not reach the feasible manifold
      // within the budget (on inequalities only, hs065, it does).
      {"nlopt:GN_ISRES", "hs071", true, Miss::kNotSolved,
       "stochastic ranking does not reach hs071's equality within 5000 evaluations"},
  };
  return failures;
}

// LFOPC and Dynamic-Q: every problem, exact and finite-difference gradients, default options
// (published values plus ours: lfopc/README.md, dynamic_q/README.md), no budget; relative error
// 1e-4 exact, 1e-3 FD, violation 1e-4.
std::vector<TableCase> SnymanCases(const std::string& optimiser) {
  std::vector<TableCase> cases;
  for (const problems::ProblemInfo& p : problems::ListProblems()) {
    // The table of docs/test_problems.md (Hock-Schittkowski, classics); the CEC 2006 set has no
    // exact gradients and is not solved to these tolerances by local methods from its box centre.
    if (p.name.starts_with("cec2006_")) continue;
    if (problems::MakeProblem(p.name)->multi_objective()) continue;  // zdt1-3: fronts, not optima
    for (const bool exact : {true, false}) {
      cases.push_back({.optimiser = optimiser,
                       .problem = p.name,
                       .exact = exact,
                       .f_tolerance = exact ? 1e-4 : 1e-3,
                       .violation_tolerance = 1e-4});
    }
  }
  return cases;
}

// The library adapters (NLopt, Ipopt, Ceres) on the Hock-Schittkowski rows their capabilities
// allow, exact gradients and residual Jacobians, one thread, seed 1. Tolerances (relative error of
// f, violation) and why:
// - gradient methods with exact gradients: 1e-6 / 1e-6 (they converge to tight tolerances);
// - derivative-free local methods: 1e-4 / 1e-5 (model- or simplex-based, stopped by xtol_rel
//   1e-8 of the shared stopping criteria, reach 4+ digits);
// - global methods within a small budget: 1e-2 (ESCH, CRS2, ISRES are stochastic samplers; a
//   budget of a few thousand evaluations buys 2-3 digits on these 2-4 variable problems).
std::vector<TableCase> AdapterCases() {
  std::vector<TableCase> c;
  const auto add = [&c](const std::string& optimiser, const std::string& problem, long budget,
                        double f_tolerance, double violation_tolerance) -> TableCase& {
    return c.emplace_back(TableCase{.optimiser = optimiser,
                                    .problem = problem,
                                    .f_tolerance = f_tolerance,
                                    .violation_tolerance = violation_tolerance,
                                    .budget = budget,
                                    .threads = 1,
                                    .seed = 1});
  };
  const std::vector<std::string> bound_only = {"hs001", "hs004", "hs005", "hs038"};
  for (const char* o : {"nlopt:LD_SLSQP", "nlopt:LD_LBFGS", "nlopt:LD_TNEWTON_PRECOND_RESTART",
                        "ipopt", "ceres", "ceres:dogleg", "nlopt:LD_MMA", "nlopt:LD_CCSAQ"}) {
    const std::string name = o;
    for (const std::string& p : bound_only) {
      TableCase& k = add(o, p, 5000, 1e-6, 1e-6);
      // hs005 has no residuals and f < 0: Ceres minimises r = sqrt(f - f_lower) with the a-priori
      // bound f >= -1 - 1.5*4 - 2.5*3 + 1 = -13.5 over the box (sin >= -1, square >= 0).
      if (name.starts_with("ceres") && p == "hs005") k.options = {{"f_lower", "-13.5"}};
    }
  }
  // NLopt gives PRAXIS bounds by returning +inf outside them; at hs004's corner optimum it stops
  // with a relative error of 9.8e-5, just inside the tolerance.
  for (const char* o : {"nlopt:LN_BOBYQA", "nlopt:LN_COBYLA", "nlopt:LN_NELDERMEAD",
                        "nlopt:LN_SBPLX", "nlopt:LN_PRAXIS"}) {
    for (const std::string& p : bound_only) add(o, p, 5000, 1e-4, 1e-5);
  }
  add("nlopt:GN_DIRECT_L", "hs038", 3000, 1e-2, 1e-5);  // relative error 1.2e-4
  for (const char* o :
       {"nlopt:GN_DIRECT_L", "nlopt:GN_CRS2_LM", "nlopt:GN_ISRES", "nlopt:GN_ESCH"}) {
    add(o, "hs005", 3000, 1e-2, 1e-5);
  }
  const std::vector<std::string> constrained = {"hs006", "hs035", "hs071", "hs076"};
  for (const char* o : {"nlopt:LD_SLSQP", "ipopt"}) {
    for (const std::string& p : constrained) add(o, p, 5000, 1e-6, 1e-6);
  }
  for (const std::string& p : constrained) add("nlopt:LN_COBYLA", p, 5000, 1e-4, 1e-5);
  for (const char* o : {"nlopt:AUGLAG:LN_BOBYQA", "nlopt:AUGLAG:LD_LBFGS"}) {
    for (const std::string& p : constrained) add(o, p, 20000, 1e-4, 1e-5);
  }
  for (const char* o : {"nlopt:LD_MMA", "nlopt:LD_CCSAQ"}) {
    for (const char* p : {"hs035", "hs076"}) add(o, p, 5000, 1e-6, 1e-6);
  }
  add("nlopt:GN_ISRES", "hs065", 10000, 1e-2, 1e-4);
  add("nlopt:GN_ISRES", "hs071", 5000, 1e-2, 1e-4);
  return c;
}

class ProblemTable : public ::testing::TestWithParam<TableCase> {};

TEST_P(ProblemTable, SolvesOrFailsAsExpected) {
  testing::CheckCase(GetParam(), ExpectedFailures());
}

INSTANTIATE_TEST_SUITE_P(Lfopc, ProblemTable, ::testing::ValuesIn(SnymanCases("lfopc")),
                         testing::CaseParamName);
INSTANTIATE_TEST_SUITE_P(DynamicQ, ProblemTable, ::testing::ValuesIn(SnymanCases("dynamic-q")),
                         testing::CaseParamName);
INSTANTIATE_TEST_SUITE_P(Adapters, ProblemTable, ::testing::ValuesIn(AdapterCases()),
                         testing::CaseParamName);

// Every expected failure is a case of the table (a row for a case that no longer runs is stale).
TEST(ProblemTable, EveryExpectedFailureIsACase) {
  std::vector<TableCase> all = SnymanCases("lfopc");
  for (auto family : {SnymanCases("dynamic-q"), AdapterCases()}) {
    all.insert(all.end(), family.begin(), family.end());
  }
  for (const ExpectedFailure& e : ExpectedFailures()) {
    EXPECT_TRUE(std::any_of(all.begin(), all.end(),
                            [&](const TableCase& c) {
                              return c.optimiser == e.optimiser && c.problem == e.problem &&
                                     c.exact == e.exact;
                            }))
        << e.optimiser << " " << e.problem;
  }
}

}  // namespace
}  // namespace vsopt::optimisers
