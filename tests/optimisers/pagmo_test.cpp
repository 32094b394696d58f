// The pagmo: family (optimisers/pagmo/), for every method: the harness's count against pagmo's
// own fevals counter, the same history for the same seed, the budget (overshoot below one
// generation, or none for the methods run under the strict budget), refusals with their reasons.
// What each method reaches on the problem table is problem_table_test.cpp's (PagmoCases).
#include <gtest/gtest.h>

#include <atomic>
#include <cctype>

#include "optimisers/pagmo/pagmo_optimiser.hpp"
#include "optimisers/registry.hpp"
#include "tests/optimisers/library_test_support.hpp"

namespace vsopt::optimisers {
namespace {

using problems::MakeProblem;
using testing::OptionsWithBudget;
using testing::RecordingObserver;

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

}  // namespace
}  // namespace vsopt::optimisers
