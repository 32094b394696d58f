// The pagmo: family (optimisers/pagmo/) on the bound-constrained rows of the problem table with
// finite bounds (hs005, hs038; docs/test_problems.md), scored at Summary.x_best against the
// published optima; then, for every method: the harness's count against pagmo's own fevals
// counter, the same history for the same seed, the budget (overshoot below one generation, or
// none for the methods run under the strict budget), refusals with their reasons, and
// constrained rows through pagmo's constraint handling.
#include <gtest/gtest.h>

#include <atomic>
#include <cctype>
#include <cstdio>

#include "optimisers/pagmo/pagmo_optimiser.hpp"
#include "optimisers/registry.hpp"
#include "tests/optimisers/library_test_support.hpp"
#include "tests/optimisers/problem_table.hpp"

namespace vsopt::optimisers {
namespace {

using problems::MakeProblem;
using testing::OptionsWithBudget;
using testing::RecordingObserver;
using testing::ScoreAt;

bool IsWholeRun(const std::string& name) {
  return name == "pagmo:pso" || name == "pagmo:pso_gen" || name == "pagmo:bee_colony" ||
         name == "pagmo:simulated_annealing" || name == "pagmo:ihs" ||
         name == "pagmo:compass_search";
}

std::string Sanitised(std::string s) {
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return s;
}

struct Case {
  std::string optimiser;
  std::string problem;
  long budget;
  double f_tolerance;  // on the relative error |f - f*| / max(1, |f*|)
  double violation_tolerance = 1e-6;
  std::vector<std::pair<std::string, std::string>> options = {};
  std::string expected_failure = {};  // checked still to fail, with its reason
};

void PrintTo(const Case& k, std::ostream* os) {
  *os << k.optimiser << " on " << k.problem << ", budget " << k.budget;
}

// What each method reaches on the finite-bound rows (seed 1) within a stated relative error,
// hs005 (2 variables) at 3000 evaluations, hs038 (Wood's function, 4) at 20000; each tolerance is
// the order of magnitude above what the method reached (optimisers/README.md has the numbers).
// Known failures are listed with their reason and checked still to fail.
std::vector<Case> Cases() {
  const std::string wood_stall =
      "stalls on Wood's function, away from the optimum at 20000 evaluations";
  const std::vector<std::pair<std::string, std::string>> sga_mutating = {
      {"m", "0.2"},       {"crossover", "sbx"}, {"mutation", "gaussian"},
      {"param_m", "0.1"}, {"ftol", "0"},        {"xtol", "0"}};
  std::vector<Case> c = {
      {"pagmo:cmaes", "hs005", 3000, 1e-6},
      {"pagmo:xnes",
       "hs005",
       3000,
       1e-6,
       1e-6,
       {},
       "with its default population (6 here) and sigma0 0.5 the distribution leaves the box and "
       "the clamped samples pull it to a corner (f = -1.29)"},
      {"pagmo:xnes", "hs005", 3000, 1e-6, 1e-6, {{"population", "20"}}},
      {"pagmo:de", "hs005", 3000, 1e-6},
      {"pagmo:sade", "hs005", 3000, 1e-6},
      {"pagmo:de1220", "hs005", 3000, 1e-6},
      {"pagmo:pso", "hs005", 3000, 1e-4},
      {"pagmo:pso_gen", "hs005", 3000, 1e-4},
      {"pagmo:sga",
       "hs005",
       3000,
       1e-2,
       1e-6,
       {},
       "with pagmo's defaults (mutation 0.02 per gene) the population collapses onto one point "
       "within 5 generations (f spread 0)"},
      {"pagmo:sga", "hs005", 3000, 1e-4, 1e-6, sga_mutating},
      {"pagmo:gaco", "hs005", 3000, 1e-4},
      {"pagmo:bee_colony", "hs005", 3000, 1e-6},
      {"pagmo:simulated_annealing", "hs005", 3000, 1e-4},
      {"pagmo:ihs", "hs005", 3000, 1e-6},
      {"pagmo:compass_search", "hs005", 3000, 1e-3},
      {"pagmo:cmaes", "hs038", 20000, 1e-6},
      {"pagmo:xnes", "hs038", 20000, 1e-6},
      {"pagmo:de", "hs038", 20000, 1e-6},
      {"pagmo:sade", "hs038", 20000, 1e-6},
      {"pagmo:de1220", "hs038", 20000, 1e-6},
      {"pagmo:pso", "hs038", 20000, 1e-2, 1e-6, {}, wood_stall},
      {"pagmo:pso_gen", "hs038", 20000, 1e-2, 1e-6, {}, wood_stall},
      {"pagmo:sga", "hs038", 20000, 1e-2, 1e-6, sga_mutating, wood_stall},
      {"pagmo:gaco", "hs038", 20000, 1e-2},
      {"pagmo:bee_colony", "hs038", 20000, 1e-2, 1e-6, {}, wood_stall},
      {"pagmo:simulated_annealing", "hs038", 20000, 2e-2},
      {"pagmo:ihs", "hs038", 20000, 1e-2, 1e-6, {}, wood_stall},
      // From (-3, -1, -3, -1) the compass steps (0.1 of the width 20, halved) land on the optimum
      // (1, 1, 1, 1) exactly: a property of this start, not of the method.
      {"pagmo:compass_search", "hs038", 20000, 1e-6},
  };
  return c;
}

class PagmoTable : public ::testing::TestWithParam<Case> {};

TEST_P(PagmoTable, ReachesThePublishedOptimum) {
  const Case& k = GetParam();
  const std::unique_ptr<Objective> problem = MakeProblem(k.problem);
  Harness harness(*problem, OptionsWithBudget(k.budget));
  const std::unique_ptr<Optimiser> optimiser = MakeOptimiser(k.optimiser);
  for (const auto& [key, value] : k.options) optimiser->SetOption(key, value);
  const Summary s = optimiser->Minimise(harness, /*seed=*/1);
  ASSERT_NE(s.status, Termination::kRefused) << s.message;
  ASSERT_FALSE(s.x_best.empty()) << s.BriefReport();
  const testing::Score score = ScoreAt(*problem, s.x_best);
  std::printf("[pagmo-table] %-26s %-6s f=%-14.10g relerr=%-9.2e viol=%-9.2e evals=%-6ld %s\n",
              k.optimiser.c_str(), k.problem.c_str(), score.f, score.relative_error,
              score.violation, s.n_evaluations, std::string(ToString(s.status)).c_str());
  if (!k.expected_failure.empty()) {
    ASSERT_FALSE(score.relative_error <= k.f_tolerance && score.violation <= k.violation_tolerance)
        << "expected failure now solved: remove it from the table";
    GTEST_SKIP() << "expected failure: " << k.expected_failure;
  }
  EXPECT_LE(score.relative_error, k.f_tolerance) << s.BriefReport() << " " << s.message;
  EXPECT_LE(score.violation, k.violation_tolerance) << s.BriefReport();
}

std::string CaseName(const ::testing::TestParamInfo<Case>& p) {
  std::string options;
  for (const auto& kv : p.param.options) options += "_" + kv.first;
  return Sanitised(p.param.optimiser + "__" + p.param.problem + options);
}
INSTANTIATE_TEST_SUITE_P(Pagmo, PagmoTable, ::testing::ValuesIn(Cases()), CaseName);

class EveryPagmoMethod : public ::testing::TestWithParam<std::string> {};

// Ends by its own length (not the budget), so that pagmo's population survives the run and its
// counter can be read.
void SetShortLength(Optimiser& o) {
  const std::string name = o.name();
  if (name == "pagmo:compass_search") {
    o.SetOption("max_fevals", "150");
  } else if (name == "pagmo:simulated_annealing") {
    o.SetOption("bin_size", "5");
  } else {
    o.SetOption("generations", name == "pagmo:ihs" ? "150" : "6");
  }
}

TEST_P(EveryPagmoMethod, HarnessCountEqualsPagmosFevalsAndNoPointLeavesTheBounds) {
  auto optimiser = std::make_unique<PagmoOptimiser>(GetParam().substr(6));
  SetShortLength(*optimiser);
  problems::CallRecord record;  // the problem's own count
  const std::unique_ptr<Objective> problem = MakeProblem("hs038", {.record = &record});
  RecordingObserver recorder;
  HarnessOptions options = OptionsWithBudget(100000);
  options.cache = false;  // every fitness call pagmo makes is then one objective call
  Harness harness(*problem, options);
  harness.AddObserver(recorder);
  const Summary s = optimiser->Minimise(harness, 11);
  ASSERT_NE(s.status, Termination::kRefused) << s.message;
  ASSERT_NE(s.status, Termination::kFailure) << s.message;
  ASSERT_GT(optimiser->pagmo_fevals(), 10);
  // Minimise evaluates the start point once before the method does.
  EXPECT_EQ(harness.n_evaluations(), optimiser->pagmo_fevals() + 1);
  EXPECT_EQ(record.evaluations.load(), harness.n_evaluations());
  EXPECT_EQ(recorder.calls(), harness.n_evaluations());
  EXPECT_EQ(recorder.MaxBoundViolation(), 0.0) << "evaluated outside the bounds";
}

TEST_P(EveryPagmoMethod, SameSeedSameHistoryAndOtherSeedOtherHistory) {
  const std::unique_ptr<Objective> problem = MakeProblem("hs005");
  auto run = [&](std::uint64_t seed) {
    Harness harness(*problem, OptionsWithBudget(400));
    return MakeOptimiser(GetParam())->Minimise(harness, seed);
  };
  const Summary a = run(5), b = run(5), c = run(6);
  ASSERT_EQ(a.history.rows.size(), b.history.rows.size());
  for (std::size_t i = 0; i < a.history.rows.size(); ++i) {
    ASSERT_EQ(a.history.rows[i].x, b.history.rows[i].x) << "row " << i;
    ASSERT_EQ(a.history.rows[i].f, b.history.rows[i].f) << "row " << i;
  }
  bool differs = a.history.rows.size() != c.history.rows.size();
  for (std::size_t i = 0; !differs && i < a.history.rows.size(); ++i) {
    differs = a.history.rows[i].x != c.history.rows[i].x;
  }
  EXPECT_EQ(differs, MakeOptimiser(GetParam())->capabilities().stochastic);
}

TEST_P(EveryPagmoMethod, StopsWithinOneGenerationOfTheBudgetWithTheOvershootRecorded) {
  auto optimiser = std::make_unique<PagmoOptimiser>(GetParam().substr(6));
  // Not stopped by convergence first (sga collapses, compass search shrinks its range).
  if (IsWholeRun(GetParam())) {
    if (GetParam() == "pagmo:compass_search") optimiser->SetOption("stop_range", "1e-15");
  } else {
    optimiser->SetOption("ftol", "0");
    optimiser->SetOption("xtol", "0");
  }
  problems::CallRecord record;
  const std::unique_ptr<Objective> problem = MakeProblem("hs038", {.record = &record});
  constexpr long kBudget = 250;
  Harness harness(*problem, OptionsWithBudget(kBudget));
  const Summary s = optimiser->Minimise(harness, 3);
  EXPECT_EQ(s.status, Termination::kMaxEvaluations) << s.message;
  EXPECT_EQ(s.n_evaluations, record.evaluations.load());
  EXPECT_EQ(s.budget_overshoot, std::max(0L, s.n_evaluations - kBudget));
  if (IsWholeRun(GetParam())) {
    EXPECT_EQ(s.n_evaluations, kBudget);  // under the strict budget
  } else {
    // pso_gen, gaco: one batch of `population` per generation; the others at most that (cmaes,
    // xnes: lambda; de: one trial per member).
    const long generation = optimiser->DefaultPopulation(harness.dimension());
    EXPECT_GE(s.n_evaluations, kBudget);
    EXPECT_LT(s.budget_overshoot, generation);
  }
}

std::vector<std::string> AllPagmo() {
  std::vector<std::string> names;
  for (const std::string& n : PagmoOptimiserNames()) {
    // The multi-objective methods: pagmo_multi_objective_test.cpp, on zdt1-3.
    if (!MakeOptimiser(n)->capabilities().multi_objective) names.push_back(n);
  }
  return names;
}

std::string MethodName(const ::testing::TestParamInfo<std::string>& p) {
  return Sanitised(p.param);
}
INSTANTIATE_TEST_SUITE_P(Pagmo, EveryPagmoMethod, ::testing::ValuesIn(AllPagmo()), MethodName);

// pso_gen and gaco evaluate each generation through pagmo's batch fitness evaluator (member_bfe),
// and every method its first population: each of those is one Harness::EvaluateBatch, so one
// Objective::EvaluateBatch of the whole population (one thread), counted as pagmo counts it.
TEST(Pagmo, PopulationsAreEvaluatedAsOneBatchEach) {
  for (const std::string name : {"pagmo:pso_gen", "pagmo:gaco", "pagmo:de"}) {
    SCOPED_TRACE(name);
    problems::CallRecord record;
    const std::unique_ptr<Objective> problem = MakeProblem("hs038", {.record = &record});
    HarnessOptions options = OptionsWithBudget(100000);
    options.cache = false;
    Harness harness(*problem, options);
    const std::unique_ptr<Optimiser> o = MakeOptimiser(name);
    o->SetOption("population", "10");
    o->SetOption("generations", "4");
    const Summary s = o->Minimise(harness, 2);
    ASSERT_NE(s.status, Termination::kFailure) << s.message;
    const std::vector<std::size_t>& sizes = record.batch_sizes;
    ASSERT_GE(sizes.size(), 2u);
    EXPECT_EQ(sizes[0], 1u);   // Minimise's start point
    EXPECT_EQ(sizes[1], 10u);  // the first population, the start point again (no cache)
    if (name == "pagmo:de") {
      // pagmo's de evaluates each trial alone (no bfe in pagmo 2.18): 10 per generation.
      EXPECT_EQ(sizes.size(), 2u + 4u * 10u);
    } else {
      std::vector<std::size_t> expected(2u + 4u, 10u);  // then one batch per generation
      expected[0] = 1u;
      EXPECT_EQ(sizes, expected) << "one batch of the population per generation";
    }
    const auto& p = dynamic_cast<const PagmoOptimiser&>(*o);
    EXPECT_EQ(harness.n_evaluations(), p.pagmo_fevals() + 1);
  }
}

// A batch is split over the harness's threads (a kConcurrent objective); the history is the
// same whatever the number of threads.
TEST(Pagmo, BatchedHistoryDoesNotDependOnTheThreads) {
  const std::unique_ptr<Objective> problem = MakeProblem("hs038");
  ASSERT_EQ(problem->thread_safety(), ThreadSafety::kConcurrent);
  for (const std::string name : {"pagmo:pso_gen", "pagmo:gaco"}) {
    auto run = [&](int threads) {
      HarnessOptions options = OptionsWithBudget(600);
      options.threads = threads;
      Harness harness(*problem, options);
      return MakeOptimiser(name)->Minimise(harness, 9);
    };
    const Summary a = run(1), b = run(3);
    ASSERT_EQ(a.history.rows.size(), b.history.rows.size()) << name;
    for (std::size_t i = 0; i < a.history.rows.size(); ++i) {
      ASSERT_EQ(a.history.rows[i].x, b.history.rows[i].x) << name << " row " << i;
      ASSERT_EQ(a.history.rows[i].f, b.history.rows[i].f) << name << " row " << i;
    }
  }
}

TEST(Pagmo, RefusesUnboundedVariablesAndConstraintsWithTheReason) {
  const std::unique_ptr<Objective> hs001 = MakeProblem("hs001");  // x1 free
  Harness h1(*hs001, OptionsWithBudget(100));
  Summary s = MakeOptimiser("pagmo:de")->Minimise(h1, 1);
  EXPECT_EQ(s.status, Termination::kRefused);
  EXPECT_NE(s.message.find("finite bounds"), std::string::npos) << s.message;
  EXPECT_EQ(s.n_evaluations, 0);

  const std::unique_ptr<Objective> hs071 = MakeProblem("hs071");
  Harness h2(*hs071, OptionsWithBudget(100));
  s = MakeOptimiser("pagmo:cmaes")->Minimise(h2, 1);
  EXPECT_EQ(s.status, Termination::kRefused);
  EXPECT_NE(s.message.find("constraints"), std::string::npos) << s.message;

  const std::unique_ptr<Objective> hs038 = MakeProblem("hs038");
  Harness h3(*hs038, HarnessOptions{});  // no budget, no generations
  s = MakeOptimiser("pagmo:sga")->Minimise(h3, 1);
  EXPECT_EQ(s.status, Termination::kRefused);
  EXPECT_NE(s.message.find("budget"), std::string::npos) << s.message;
}

TEST(Pagmo, OptionsAreValidatedAndListed) {
  const std::unique_ptr<Optimiser> o = MakeOptimiser("pagmo:de");
  EXPECT_THROW(o->SetOption("no_such_key", "1"), OptionError);
  EXPECT_THROW(o->SetOption("CR", "1.5"), OptionError);
  EXPECT_THROW(o->SetOption("constraints", "native"), OptionError);  // de has none of its own
  o->SetOption("CR", "0.5");
  bool listed = false;
  for (const OptionInfo& i : o->Options()) listed |= i.key == "CR" && i.value == "0.5";
  EXPECT_TRUE(listed);
  EXPECT_THROW(MakeOptimiser("pagmo:no_such_method"), OptionError);
  EXPECT_FALSE(MakeOptimiser("pagmo:compass_search")->capabilities().stochastic);
  EXPECT_TRUE(MakeOptimiser("pagmo:gaco")->capabilities().inequality_constraints);
}

// Constrained rows with finite bounds (hs071: an equality and an inequality; hs065), through
// gaco's and ihs's own handling, and through pagmo's unconstrain and cstrs_self_adaptive around
// the others. Stochastic methods meet an equality only to the harness's feasibility tolerance;
// the f tolerance is what each reaches at the budget.
struct ConstrainedCase {
  std::string optimiser;
  std::string problem;
  std::string constraints;  // the option; "" keeps the method's default
  long budget;
  double f_tolerance;
  double violation_tolerance;
  std::string expected_failure = {};
};

std::string ConstrainedName(const ::testing::TestParamInfo<ConstrainedCase>& p) {
  return Sanitised(p.param.optimiser + "__" + p.param.problem + "__" + p.param.constraints);
}

class PagmoConstrained : public ::testing::TestWithParam<ConstrainedCase> {};

TEST_P(PagmoConstrained, ReachesTheOptimumFeasibly) {
  const ConstrainedCase& k = GetParam();
  const std::unique_ptr<Objective> problem = MakeProblem(k.problem);
  Harness harness(*problem, OptionsWithBudget(k.budget));
  const std::unique_ptr<Optimiser> optimiser = MakeOptimiser(k.optimiser);
  if (!k.constraints.empty()) optimiser->SetOption("constraints", k.constraints);
  const Summary s = optimiser->Minimise(harness, 1);
  ASSERT_NE(s.status, Termination::kRefused) << s.message;
  ASSERT_NE(s.status, Termination::kFailure) << s.message;
  ASSERT_FALSE(s.x_best.empty());
  const testing::Score score = ScoreAt(*problem, s.x_best);
  std::printf(
      "[pagmo-constrained] %-22s %-14s %-6s f=%-14.10g relerr=%-9.2e viol=%-9.2e evals=%ld\n",
      k.optimiser.c_str(), k.constraints.c_str(), k.problem.c_str(), score.f, score.relative_error,
      score.violation, s.n_evaluations);
  if (!k.expected_failure.empty()) {
    ASSERT_FALSE(score.relative_error <= k.f_tolerance && score.violation <= k.violation_tolerance)
        << "expected failure now solved: remove it from the table";
    GTEST_SKIP() << "expected failure: " << k.expected_failure;
  }
  EXPECT_LE(score.relative_error, k.f_tolerance) << s.BriefReport();
  EXPECT_LE(score.violation, k.violation_tolerance) << s.BriefReport();
}

INSTANTIATE_TEST_SUITE_P(
    Pagmo, PagmoConstrained,
    ::testing::Values(
        ConstrainedCase{"pagmo:gaco", "hs065", "", 5000, 1e-2, 1e-6},
        ConstrainedCase{"pagmo:ihs", "hs065", "", 5000, 1e-2, 1e-6},
        ConstrainedCase{"pagmo:de", "hs065", "self_adaptive", 5000, 1e-6, 1e-6},
        ConstrainedCase{"pagmo:cmaes", "hs065", "kuri", 5000, 1e-5, 1e-6},
        ConstrainedCase{"pagmo:sade", "hs071", "self_adaptive", 10000, 1e-2, 1e-6},
        ConstrainedCase{"pagmo:compass_search", "hs065", "", 5000, 1e-2, 1e-6,
                        "stops at a feasible point on the constraint (f = 5.75) where no compass "
                        "direction stays feasible and improves"},
        ConstrainedCase{"pagmo:gaco", "hs071", "", 10000, 1e-2, 1e-6,
                        "its oracle penalty meets the equality only to 3e-2 in 10000 evaluations"},
        ConstrainedCase{"pagmo:ihs", "hs071", "", 10000, 1e-2, 1e-6,
                        "meets the equality to 1e-3 but far from the optimum (f = 33.6)"}),
    ConstrainedName);

}  // namespace
}  // namespace vsopt::optimisers
