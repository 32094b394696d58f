// Ipopt adapter specifics: options passed through to Ipopt and validated by it, bounds never
// left (bound_relax_factor = 0), failed evaluations, one solve at a time.
#include <gtest/gtest.h>

#include <thread>

#include "optimisers/registry.hpp"
#include "tests/optimisers/library_test_support.hpp"
#include "tests/optimisers/problem_table.hpp"

namespace vsopt::optimisers {
namespace {

using problems::MakeProblem;
using testing::OptionsWithBudget;
using testing::RecordingObserver;

TEST(Ipopt, EveryIpoptOptionIsPassedThroughAndValidatedByIpopt) {
  const std::unique_ptr<Optimiser> o = MakeOptimiser("ipopt");
  EXPECT_NO_THROW(o->SetOption("tol", "1e-6"));              // numeric
  EXPECT_NO_THROW(o->SetOption("max_iter", "50"));           // integer
  EXPECT_NO_THROW(o->SetOption("mu_strategy", "adaptive"));  // string
  EXPECT_THROW(o->SetOption("no_such_option", "1"), OptionError);
  EXPECT_THROW(o->SetOption("tol", "abc"), OptionError);
  EXPECT_THROW(o->SetOption("tol", "-1"), OptionError);  // Ipopt: tol > 0
  EXPECT_THROW(o->SetOption("max_iter", "1.5"), OptionError);
  EXPECT_THROW(o->SetOption("mu_strategy", "bogus"), OptionError);
  bool listed = false;
  for (const OptionInfo& i : o->Options()) listed = listed || (i.key == "tol" && i.value == "1e-6");
  EXPECT_TRUE(listed);
}

TEST(Ipopt, MaxIterOptionStopsIt) {
  const std::unique_ptr<Objective> p = MakeProblem("hs071");
  Harness h(*p, OptionsWithBudget(0));
  const std::unique_ptr<Optimiser> o = MakeOptimiser("ipopt");
  o->SetOption("max_iter", "2");
  const Summary s = o->Minimise(h, 1);
  EXPECT_EQ(s.status, Termination::kMaxIterations) << s.message;
}

TEST(Ipopt, NeverEvaluatesOutsideTheBoundsFromAStartOnThem) {
  // hs071 starts at (1, 5, 5, 1), every coordinate on a bound; hs004's optimum is a corner.
  for (const char* name : {"hs071", "hs004"}) {
    const std::unique_ptr<Objective> p = MakeProblem(name, problems::Gradients::kNone);
    RecordingObserver recorder;
    Harness h(*p, OptionsWithBudget(2000));
    h.AddObserver(recorder);
    const Summary s = MakeOptimiser("ipopt")->Minimise(h, 1);
    EXPECT_TRUE(s.succeeded()) << s.message;
    EXPECT_EQ(recorder.MaxBoundViolation(), 0.0) << name;
  }
}

// hs005 with evaluations that fail where x1 + x2 > 1.5 (away from x0 and the optimum).
class FailingRegion final : public Objective {
 public:
  explicit FailingRegion(const Objective& inner) : inner_(inner) {}
  std::string name() const override { return "hs005-failing"; }
  const std::vector<Variable>& variables() const override { return inner_.variables(); }
  std::optional<KnownOptimum> known_optimum() const override { return inner_.known_optimum(); }

 protected:
  Evaluation DoEvaluate(std::span<const double> x) const override {
    if (x[0] - x[1] > 2.5) return Evaluation::Failed("diverged");
    return inner_.Evaluate(x);
  }

 private:
  const Objective& inner_;
};

TEST(Ipopt, FailedEvaluationsAreEvaluationErrorsNotCrashes) {
  const std::unique_ptr<Objective> p = MakeProblem("hs005");
  FailingRegion failing(*p);
  HarnessOptions options = OptionsWithBudget(2000);
  Harness h(failing, options);
  const std::unique_ptr<Optimiser> o = MakeOptimiser("ipopt");
  const Summary s = o->Minimise(h, 1);
  // The optimum (-0.547, -1.547) has x1 - x2 = 1: still reachable around the failing region.
  ASSERT_FALSE(s.x_best.empty());
  EXPECT_NEAR(testing::ScoreAt(*p, s.x_best).relative_error, 0.0, 1e-6) << s.message;
}

TEST(Ipopt, ConcurrentSolvesAreSerialisedAndAgree) {
  const std::unique_ptr<Objective> p = MakeProblem("hs071");
  Summary a, b;
  auto run = [&](Summary* out) {
    Harness h(*p, OptionsWithBudget(2000));
    *out = MakeOptimiser("ipopt")->Minimise(h, 1);
  };
  std::thread t1(run, &a), t2(run, &b);
  t1.join();
  t2.join();
  EXPECT_TRUE(a.succeeded()) << a.message;
  EXPECT_EQ(a.x_best, b.x_best);
  EXPECT_EQ(a.n_evaluations, b.n_evaluations);
}

}  // namespace
}  // namespace vsopt::optimisers
