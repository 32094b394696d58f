// Every optimiser family on the analytic problem table (docs/test_problems.md) through one runner
// (problem_table.hpp): the cases of each family, and the one table of expected failures.
// optimisers/README.md's tables are made from these cases' rows by problem_tables.py (CTest
// docs.optimiser_tables checks that they are).
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "tests/optimisers/problem_table.hpp"

namespace vsopt::optimisers {
namespace {

using testing::ExpectedFailure;
using testing::Miss;
using testing::TableCase;

const std::string kCrawl =
    "crawls along the curved valley of Rosenbrock's function: not solved in 5000 evaluations";
const std::string kWoodStall =
    "stalls on Wood's function, away from the optimum at 20000 evaluations";
// sga with enough mutation not to collapse (its defaults collapse on hs005).
const std::vector<std::pair<std::string, std::string>> kSgaMutating = {
    {"m", "0.2"},       {"crossover", "sbx"}, {"mutation", "gaussian"},
    {"param_m", "0.1"}, {"ftol", "0"},        {"xtol", "0"}};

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
      // pagmo (optimisers/pagmo/README.md), seed 1.
      {"pagmo:xnes", "hs005", true, Miss::kNotSolved,
       "with its default population (6 here) and sigma0 0.5 the distribution leaves the box and "
       "the clamped samples pull it to a corner (f = -1.29)"},
      {"pagmo:sga", "hs005", true, Miss::kNotSolved,
       "with pagmo's defaults (mutation 0.02 per gene) the population collapses onto one point "
       "within 5 generations (f spread 0)"},
      {"pagmo:pso", "hs038", true, Miss::kNotSolved, kWoodStall},
      {"pagmo:pso_gen", "hs038", true, Miss::kNotSolved, kWoodStall},
      {"pagmo:sga", "hs038", true, Miss::kNotSolved, kWoodStall, kSgaMutating},
      {"pagmo:bee_colony", "hs038", true, Miss::kNotSolved, kWoodStall},
      {"pagmo:ihs", "hs038", true, Miss::kNotSolved, kWoodStall},
      {"pagmo:compass_search", "hs065", true, Miss::kNotSolved,
       "stops at a feasible point on the constraint (f = 5.75) where no compass direction stays "
       "feasible and improves"},
      {"pagmo:gaco", "hs071", true, Miss::kNotSolved,
       "its oracle penalty meets the equality only to 3e-2 in 10000 evaluations"},
      {"pagmo:ihs", "hs071", true, Miss::kNotSolved,
       "meets the equality to 1e-3 but far from the optimum (f = 33.6)"},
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

// The pagmo: family (optimisers/pagmo/), one thread, seed 1. The finite-bound rows: hs005 (2
// variables) at 3000 evaluations, hs038 (Wood's function, 4) at 20000, each tolerance the order of
// magnitude above what the method reached. The constrained rows (hs065; hs071 with an equality)
// through gaco's and ihs's own handling and through pagmo's unconstrain (kuri) and
// cstrs_self_adaptive around the others; the stochastic methods meet an equality only to the
// harness's feasibility tolerance, and the f tolerance is what each reaches at the budget.
std::vector<TableCase> PagmoCases() {
  std::vector<TableCase> c;
  const auto add = [&c](const std::string& method, const std::string& problem, long budget,
                        double f_tolerance,
                        std::vector<std::pair<std::string, std::string>> options = {}) {
    c.push_back(TableCase{.optimiser = "pagmo:" + method,
                          .problem = problem,
                          .f_tolerance = f_tolerance,
                          .violation_tolerance = 1e-6,
                          .budget = budget,
                          .threads = 1,
                          .seed = 1,
                          .options = std::move(options)});
  };
  add("cmaes", "hs005", 3000, 1e-6);
  add("xnes", "hs005", 3000, 1e-6);
  add("xnes", "hs005", 3000, 1e-6, {{"population", "20"}});
  for (const char* m : {"de", "sade", "de1220"}) add(m, "hs005", 3000, 1e-6);
  for (const char* m : {"pso", "pso_gen"}) add(m, "hs005", 3000, 1e-4);
  add("sga", "hs005", 3000, 1e-2);
  add("sga", "hs005", 3000, 1e-4, kSgaMutating);
  add("gaco", "hs005", 3000, 1e-4);
  add("bee_colony", "hs005", 3000, 1e-6);
  add("simulated_annealing", "hs005", 3000, 1e-4);
  add("ihs", "hs005", 3000, 1e-6);
  add("compass_search", "hs005", 3000, 1e-3);
  for (const char* m : {"cmaes", "xnes", "de", "sade", "de1220"}) add(m, "hs038", 20000, 1e-6);
  for (const char* m : {"pso", "pso_gen"}) add(m, "hs038", 20000, 1e-2);
  add("sga", "hs038", 20000, 1e-2, kSgaMutating);
  for (const char* m : {"gaco", "bee_colony"}) add(m, "hs038", 20000, 1e-2);
  add("simulated_annealing", "hs038", 20000, 2e-2);
  add("ihs", "hs038", 20000, 1e-2);
  // From (-3, -1, -3, -1) the compass steps (0.1 of the width 20, halved) land on the optimum
  // (1, 1, 1, 1) exactly: a property of this start, not of the method.
  add("compass_search", "hs038", 20000, 1e-6);
  add("gaco", "hs065", 5000, 1e-2);
  add("ihs", "hs065", 5000, 1e-2);
  add("de", "hs065", 5000, 1e-6, {{"constraints", "self_adaptive"}});
  add("cmaes", "hs065", 5000, 1e-5, {{"constraints", "kuri"}});
  add("sade", "hs071", 10000, 1e-2, {{"constraints", "self_adaptive"}});
  add("compass_search", "hs065", 5000, 1e-2);
  add("gaco", "hs071", 10000, 1e-2);
  add("ihs", "hs071", 10000, 1e-2);
  return c;
}

std::vector<TableCase> AllCases() {
  std::vector<TableCase> all;
  for (const auto& family :
       {SnymanCases("lfopc"), SnymanCases("dynamic-q"), AdapterCases(), PagmoCases()}) {
    all.insert(all.end(), family.begin(), family.end());
  }
  return all;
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
INSTANTIATE_TEST_SUITE_P(Pagmo, ProblemTable, ::testing::ValuesIn(PagmoCases()),
                         testing::CaseParamName);

// Every expected failure is a case of the table (a row for a case that no longer runs is stale),
// and no two cases share a name (a name is a case's row file and its test).
TEST(ProblemTable, EveryExpectedFailureIsACaseAndEveryCaseHasItsOwnName) {
  const std::vector<TableCase> all = AllCases();
  for (const ExpectedFailure& e : ExpectedFailures()) {
    EXPECT_TRUE(std::any_of(all.begin(), all.end(),
                            [&](const TableCase& c) { return testing::IsCaseOf(e, c); }))
        << e.optimiser << " " << e.problem;
  }
  std::set<std::string> names;
  for (const TableCase& c : all) {
    EXPECT_TRUE(names.insert(testing::CaseName(c)).second) << testing::CaseName(c);
  }
}

}  // namespace
}  // namespace vsopt::optimisers
