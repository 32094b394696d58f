// Every library adapter (NLopt, Ipopt, Ceres): the harness's count equals an independent counter
// in the objective, the budget holds (overshoot recorded for the optimisers stopped at iteration
// boundaries), exceptions from the objective propagate with their message, and constrained
// problems are refused where they must be. (The adapters on the analytic problems:
// problem_table_test.cpp.)
#include <gtest/gtest.h>

#include <atomic>
#include <cctype>

#include "optimisers/library_adapters.hpp"
#include "optimisers/library_versions.hpp"
#include "optimisers/registry.hpp"
#include "tests/optimisers/library_test_support.hpp"

namespace vsopt::optimisers {
namespace {

using problems::MakeProblem;
using testing::OptionsWithBudget;
using testing::RecordingObserver;

// One problem per adapter that it takes: bound-only for the bound-only methods, hs071 otherwise.
std::string ProblemFor(const Optimiser& optimiser) {
  if (optimiser.name().starts_with("ceres")) return "hs038";  // with least-squares residuals
  const Capabilities c = optimiser.capabilities();
  return c.inequality_constraints && c.equality_constraints && !c.needs_finite_bounds ? "hs071"
                                                                                      : "hs005";
}

class EveryAdapter : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryAdapter, HarnessCountEqualsObjectiveCountAndNoPointLeavesTheBounds) {
  const std::unique_ptr<Optimiser> optimiser = MakeOptimiser(GetParam());
  // No exact gradient: every finite-difference probe is an evaluation of the objective, which
  // counts them itself (record.evaluations), independently of the harness.
  problems::CallRecord record;
  const std::unique_ptr<Objective> problem = MakeProblem(
      ProblemFor(*optimiser), {.gradients = problems::Gradients::kNone, .record = &record});
  RecordingObserver recorder;
  Harness harness(*problem, OptionsWithBudget(400));
  harness.AddObserver(recorder);
  const Summary s = optimiser->Minimise(harness, 7);
  ASSERT_NE(s.status, Termination::kRefused) << s.message;
  EXPECT_GT(record.evaluations.load(), 1);
  EXPECT_EQ(harness.n_evaluations(), record.evaluations.load());
  EXPECT_EQ(s.n_evaluations, record.evaluations.load());
  EXPECT_EQ(static_cast<long>(s.history.rows.size()), record.evaluations.load());
  EXPECT_EQ(recorder.calls(), record.evaluations.load());
  if (optimiser->capabilities().respects_bounds) {
    EXPECT_EQ(recorder.MaxBoundViolation(), 0.0) << "evaluated outside the bounds";
  }
}

TEST_P(EveryAdapter, BudgetHoldsOrOvershootIsRecorded) {
  const std::unique_ptr<Optimiser> optimiser = MakeOptimiser(GetParam());
  problems::CallRecord record;
  const std::unique_ptr<Objective> problem = MakeProblem(
      ProblemFor(*optimiser), {.gradients = problems::Gradients::kNone, .record = &record});
  constexpr long kBudget = 23;  // far too few for any of them to converge
  Harness harness(*problem, OptionsWithBudget(kBudget));
  const Summary s = optimiser->Minimise(harness, 3);
  EXPECT_EQ(s.n_evaluations, record.evaluations.load());
  EXPECT_EQ(s.status, Termination::kMaxEvaluations) << s.message;
  const std::string name = GetParam();
  if (name.starts_with("nlopt:")) {
    // Strict budget: never exceeded; it stops short only by less than one gradient (n + 1
    // evaluations, refused as a whole by the harness).
    EXPECT_LE(s.n_evaluations, kBudget);
    EXPECT_GT(s.n_evaluations, kBudget - (harness.dimension() + 1));
    EXPECT_EQ(s.budget_overshoot, 0);
  } else {
    // Ipopt and Ceres stop at the next iteration boundary: the overshoot is recorded.
    EXPECT_GE(s.n_evaluations, kBudget);
    EXPECT_EQ(s.budget_overshoot, s.n_evaluations - kBudget);
  }
}

// An exception thrown inside an adapter's callback (here by the observer, at the 6th counted
// evaluation, as a failing objective or a full disk would) reaches the caller with its message.
TEST_P(EveryAdapter, ExceptionInAnEvaluationPropagatesWithItsMessage) {
  const std::unique_ptr<Optimiser> optimiser = MakeOptimiser(GetParam());
  problems::CallRecord record;
  const std::unique_ptr<Objective> problem = MakeProblem(
      ProblemFor(*optimiser), {.gradients = problems::Gradients::kNone, .record = &record});
  RecordingObserver recorder(/*throw_at=*/6);
  Harness harness(*problem, OptionsWithBudget(1000));
  harness.AddObserver(recorder);
  try {
    optimiser->Minimise(harness, 1);
    ADD_FAILURE() << GetParam() << ": no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "objective exploded at call 6");
  }
  // Nothing was evaluated after the exception (a batch evaluates whole, one thread here: the
  // objective's own count may include the rest of the 6th evaluation's batch).
  EXPECT_EQ(recorder.calls(), 6);
  EXPECT_GE(record.evaluations.load(), 6);
  EXPECT_LE(record.evaluations.load(), 6 + 2 * harness.dimension());
}

TEST_P(EveryAdapter, DescribesItselfAndListsItsOptions) {
  const std::unique_ptr<Optimiser> optimiser = MakeOptimiser(GetParam());
  EXPECT_EQ(optimiser->name(), GetParam());
  EXPECT_FALSE(optimiser->description().empty());
  EXPECT_EQ(optimiser->description().find('\n'), std::string::npos);
  // Its options round-trip as every optimiser's do (optimiser_test: EveryListedOptionRoundTrips).
  EXPECT_FALSE(optimiser->Options().empty());
}

std::string AdapterName(const ::testing::TestParamInfo<std::string>& param) {
  std::string s = param.param;
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return s;
}

INSTANTIATE_TEST_SUITE_P(Adapters, EveryAdapter, ::testing::ValuesIn(LibraryOptimiserNames()),
                         AdapterName);

TEST(LibraryAdapters, RefuseConstrainedProblemsTheyCannotTake) {
  for (const char* name : {"ceres", "ceres:dogleg", "nlopt:LN_BOBYQA", "nlopt:LD_LBFGS"}) {
    problems::CallRecord record;
    const std::unique_ptr<Objective> problem = MakeProblem("hs071", {.record = &record});
    Harness harness(*problem, OptionsWithBudget(100));
    const Summary s = MakeOptimiser(name)->Minimise(harness, 1);
    EXPECT_EQ(s.status, Termination::kRefused) << name;
    EXPECT_NE(s.message.find("constraints"), std::string::npos) << s.message;
    EXPECT_EQ(s.n_evaluations, 0) << name;
    EXPECT_EQ(record.evaluations.load(), 0) << name;
  }
  // MMA takes inequalities only: hs071 has an equality.
  const std::unique_ptr<Objective> problem = MakeProblem("hs071");
  Harness harness(*problem, OptionsWithBudget(100));
  const Summary s = MakeOptimiser("nlopt:LD_MMA")->Minimise(harness, 1);
  EXPECT_EQ(s.status, Termination::kRefused);
  EXPECT_NE(s.message.find("equality"), std::string::npos) << s.message;
}

TEST(LibraryAdapters, GlobalMethodsRefuseInfiniteBoundsAndMissingBudgets) {
  const std::unique_ptr<Objective> hs001 = MakeProblem("hs001");  // x1 free
  Harness h1(*hs001, OptionsWithBudget(100));
  const Summary s1 = MakeOptimiser("nlopt:GN_DIRECT_L")->Minimise(h1, 1);
  EXPECT_EQ(s1.status, Termination::kRefused);
  EXPECT_NE(s1.message.find("finite bounds"), std::string::npos) << s1.message;

  const std::unique_ptr<Objective> hs005 = MakeProblem("hs005");
  Harness h2(*hs005, OptionsWithBudget(0));  // no budget, no time limit
  const Summary s2 = MakeOptimiser("nlopt:GN_ESCH")->Minimise(h2, 1);
  EXPECT_EQ(s2.status, Termination::kRefused);
  EXPECT_NE(s2.message.find("budget"), std::string::npos) << s2.message;
}

TEST(LibraryAdapters, RegistryKnowsEveryName) {
  const std::vector<std::string> all = OptimiserNames();
  for (const std::string& name : LibraryOptimiserNames()) {
    EXPECT_NE(std::find(all.begin(), all.end(), name), all.end()) << name;
    EXPECT_EQ(MakeOptimiser(name)->name(), name);
  }
  EXPECT_EQ(MakeOptimiser("nlopt:AUGLAG")->name(), "nlopt:AUGLAG:LN_BOBYQA");
  EXPECT_THROW(MakeOptimiser("nlopt:LN_NO_SUCH"), OptionError);
  EXPECT_THROW(MakeOptimiser("nlopt:AUGLAG:GN_ESCH"), OptionError);
  EXPECT_THROW(MakeOptimiser("ceres:no_such"), OptionError);
}

TEST(LibraryAdapters, StochasticMethodsAreDeterministicForOneSeed) {
  for (const char* name :
       {"nlopt:GN_CRS2_LM", "nlopt:GN_ISRES", "nlopt:GN_ESCH", "nlopt:LN_PRAXIS"}) {
    const std::unique_ptr<Optimiser> optimiser = MakeOptimiser(name);
    EXPECT_TRUE(optimiser->capabilities().stochastic) << name;
    const std::unique_ptr<Objective> problem = MakeProblem("hs005");
    Harness a(*problem, OptionsWithBudget(200)), b(*problem, OptionsWithBudget(200)),
        c(*problem, OptionsWithBudget(200));
    const Summary sa = optimiser->Minimise(a, 11);
    const Summary sb = optimiser->Minimise(b, 11);
    const Summary sc = optimiser->Minimise(c, 12);
    EXPECT_EQ(sa.x_best, sb.x_best) << name;
    ASSERT_EQ(sa.history.rows.size(), sb.history.rows.size()) << name;
    bool differ = sa.history.rows.size() != sc.history.rows.size();
    for (std::size_t i = 0; i < std::min(sa.history.rows.size(), sc.history.rows.size()); ++i) {
      differ = differ || sa.history.rows[i].x != sc.history.rows[i].x;
    }
    EXPECT_TRUE(differ) << name << ": another seed gave the same points";
  }
}

TEST(LibraryAdapters, ReportsTheLibraryVersions) {
  const auto versions = LibraryVersions();
  std::vector<std::string> names;
  for (const auto& [name, version] : versions) {
    names.push_back(name);
    int a = -1, b = -1, c = -1;
    EXPECT_EQ(std::sscanf(version.c_str(), "%d.%d.%d", &a, &b, &c), 3) << name << " " << version;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"nlopt", "ipopt", "ceres", "eigen"}));
  // Debian 12's versions (docs/development.md), those the plug-ins are built against.
  EXPECT_EQ(versions[0].second.substr(0, 4), "2.7.");
  EXPECT_EQ(versions[1].second, "3.11.9");
}

}  // namespace
}  // namespace vsopt::optimisers
