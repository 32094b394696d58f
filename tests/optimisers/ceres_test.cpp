// Ceres adapter specifics: residual forms, bounds never left, options.
#include <gtest/gtest.h>

#include "optimisers/registry.hpp"
#include "tests/optimisers/library_test_support.hpp"
#include "tests/optimisers/problem_table.hpp"

namespace vsopt::optimisers {
namespace {

using problems::MakeProblem;
using testing::OptionsWithBudget;
using testing::RecordingObserver;

TEST(Ceres, WithoutResidualsAndNegativeFItAsksForALowerBound) {
  const std::unique_ptr<Objective> p = MakeProblem("hs005");  // f(x0) = 1 > 0, f* < 0
  Harness h(*p, OptionsWithBudget(1000));
  const Summary s = MakeOptimiser("ceres")->Minimise(h, 1);
  EXPECT_EQ(s.status, Termination::kFailure);
  EXPECT_NE(s.message.find("ceres.f_lower"), std::string::npos) << s.message;
  EXPECT_GT(s.n_evaluations, 0);  // the run and its best point are kept
  EXPECT_LE(s.f_best, s.f_initial);
}

TEST(Ceres, StaysInsideTheBoundsWithTheOptimumOnACorner) {
  // hs004: f >= 0 on the box, no residuals (r = sqrt(f)); the optimum is the corner (1, 0).
  for (const char* name : {"ceres:lm", "ceres:dogleg"}) {
    const std::unique_ptr<Objective> p = MakeProblem("hs004", problems::Gradients::kNone);
    RecordingObserver recorder;
    Harness h(*p, OptionsWithBudget(1000));
    h.AddObserver(recorder);
    const Summary s = MakeOptimiser(name)->Minimise(h, 1);
    EXPECT_EQ(recorder.MaxBoundViolation(), 0.0) << name;
    EXPECT_LE(testing::ScoreAt(*p, s.x_best).relative_error, 1e-6) << name << " " << s.message;
  }
}

TEST(Ceres, OptionsAreValidated) {
  const std::unique_ptr<Optimiser> o = MakeOptimiser("ceres");
  o->SetOption("trust_region_strategy", "dogleg");
  EXPECT_THROW(o->SetOption("trust_region_strategy", "line_search"), OptionError);
  EXPECT_THROW(o->SetOption("max_num_iterations", "0"), OptionError);
  EXPECT_THROW(o->SetOption("f_lower", "inf"), OptionError);
  EXPECT_THROW(o->SetOption("function_tolerance", "-1"), OptionError);
}

TEST(Ceres, MaxIterationsIsReported) {
  const std::unique_ptr<Objective> p = MakeProblem("hs038");
  Harness h(*p, OptionsWithBudget(0));
  const std::unique_ptr<Optimiser> o = MakeOptimiser("ceres");
  o->SetOption("max_num_iterations", "3");
  const Summary s = o->Minimise(h, 1);
  EXPECT_EQ(s.status, Termination::kMaxIterations) << s.message;
}

}  // namespace
}  // namespace vsopt::optimisers
