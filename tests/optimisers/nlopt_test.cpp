// NLopt adapter specifics: AUGLAG's local method, options, stopping-criteria mapping.
#include <gtest/gtest.h>

#include "optimisers/registry.hpp"
#include "tests/optimisers/library_test_support.hpp"

namespace vsopt::optimisers {
namespace {

using problems::MakeProblem;
using testing::OptionsWithBudget;

TEST(Nlopt, AuglagLocalMethodSetsNameAndCapabilities) {
  const std::unique_ptr<Optimiser> o = MakeOptimiser("nlopt:AUGLAG");
  EXPECT_FALSE(o->capabilities().needs_gradient);  // LN_BOBYQA inside
  EXPECT_TRUE(o->capabilities().equality_constraints);
  o->SetOption("local", "LD_SLSQP");
  EXPECT_EQ(o->name(), "nlopt:AUGLAG:LD_SLSQP");
  EXPECT_TRUE(o->capabilities().needs_gradient);
  EXPECT_THROW(o->SetOption("local", "GN_ISRES"), OptionError);  // global: not a local method
  EXPECT_THROW(MakeOptimiser("nlopt:LN_BOBYQA")->SetOption("local", "LD_SLSQP"), OptionError);
}

TEST(Nlopt, OptionValuesAreValidatedAndListed) {
  const std::unique_ptr<Optimiser> o = MakeOptimiser("nlopt:LN_BOBYQA");
  o->SetOption("ftol_rel", "1e-6");
  EXPECT_THROW(o->SetOption("ftol_rel", "-1"), OptionError);
  EXPECT_THROW(o->SetOption("ftol_rel", "abc"), OptionError);
  EXPECT_THROW(o->SetOption("population", "2.5"), OptionError);
  bool listed = false;
  for (const OptionInfo& i : o->Options())
    listed = listed || (i.key == "ftol_rel" && i.value == "1e-06");
  EXPECT_TRUE(listed);
}

TEST(Nlopt, FTargetStopsTheRunAsStopval) {
  const std::unique_ptr<Objective> p = MakeProblem("hs038");
  HarnessOptions options = OptionsWithBudget(5000);
  options.stopping.f_target = 1.0;  // f(x0) = 19192; f* = 0
  Harness h(*p, options);
  const Summary s = MakeOptimiser("nlopt:LN_BOBYQA")->Minimise(h, 1);
  EXPECT_EQ(s.status, Termination::kFTargetReached) << s.message;
  EXPECT_LE(s.f_best, 1.0);
  EXPECT_GT(s.f_best, 0.0);  // stopped early, not at the optimum
}

TEST(Nlopt, MaxIterationsLimitsObjectiveCalls) {
  const std::unique_ptr<Objective> p = MakeProblem("hs038");
  HarnessOptions options = OptionsWithBudget(0);
  options.stopping.max_iterations = 40;  // NLopt's maxeval: objective calls
  Harness h(*p, options);
  const Summary s = MakeOptimiser("nlopt:LN_NELDERMEAD")->Minimise(h, 1);
  EXPECT_EQ(s.status, Termination::kMaxIterations) << s.message;
  EXPECT_LE(s.n_evaluations, 40 + 1);  // + the harness's own evaluation of x0
}

}  // namespace
}  // namespace vsopt::optimisers
