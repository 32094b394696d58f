#include "optimisers/harness.hpp"

#include <gtest/gtest.h>

#include "harness_test_objective.hpp"

namespace vsopt::optimisers {
namespace {

using testing::TestObjective;

Eigen::VectorXd X(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double d : v) x(i++) = d;
  return x;
}

HarnessOptions Budget(long n, BudgetMode = BudgetMode::kStrict) {
  HarnessOptions o;
  o.stopping.max_evaluations = n;
  return o;
}

TEST(Harness, CountsAgreeWithTheObjectivesOwnCounterAndCacheHitsAreFree) {
  TestObjective obj({.n = 3, .constraints = true});
  Harness h(obj, {});
  h.Evaluate(X({0.1, 0.2, 0.3}));
  h.Evaluate(X({0.4, 0.2, 0.3}));
  h.Evaluate(X({0.1, 0.2, 0.3}));  // repeat: cache hit
  PointGradients g;
  h.EvaluateWithGradient(X({0.4, 0.2, 0.3}), &g);  // base cached, 3 forward probes
  h.Evaluate(X({0.1, 0.2, 0.3}));
  EXPECT_EQ(obj.count(), 5);
  EXPECT_EQ(h.n_evaluations(), 5);
  EXPECT_EQ(static_cast<long>(h.history().rows.size()), 5);
  EXPECT_EQ(h.n_cache_hits(), 3);
  EXPECT_EQ(h.n_gradient_evaluations(), 1);
  for (std::size_t k = 0; k < h.history().rows.size(); ++k) {
    EXPECT_EQ(h.history().rows[k].index, static_cast<long>(k));
  }
}

// Records what it is told, and what the harness says at that moment.
class Recorder final : public HarnessObserver {
 public:
  void OnEvaluation(const Harness& harness, const HistoryRow& row) override {
    indices.push_back(row.index);
    counts.push_back(harness.n_evaluations());
    best.push_back(harness.best().index);
  }
  std::vector<long> indices, counts, best;
};

TEST(Harness, ObserversSeeEveryCountedEvaluationInHistoryOrder) {
  TestObjective obj({.n = 3, .concurrent = true});
  HarnessOptions o;
  o.threads = 2;
  Harness h(obj, o);
  Recorder first, second;
  h.AddObserver(first);
  h.AddObserver(second);
  h.Evaluate(X({1.0, 0.2, 0.3}));
  h.Evaluate(X({1.0, 0.2, 0.3}));  // a cache hit: not counted, not observed
  PointGradients g;
  h.EvaluateWithGradient(X({-1.0, 0.2, 0.3}), &g);  // the base and 3 probes
  ASSERT_EQ(first.indices, (std::vector<long>{0, 1, 2, 3, 4}));
  EXPECT_EQ(first.counts, (std::vector<long>{1, 2, 3, 4, 5}));
  for (std::size_t k = 0; k < first.best.size(); ++k) {
    // The best point as the history up to row k makes it (lowest f, all feasible).
    long expected = 0;
    for (std::size_t j = 0; j <= k; ++j) {
      if (h.history().rows[j].f < h.history().rows[static_cast<std::size_t>(expected)].f) {
        expected = static_cast<long>(j);
      }
    }
    EXPECT_EQ(first.best[k], expected) << "row " << k;
  }
  EXPECT_EQ(second.indices, first.indices);
}

TEST(Harness, CacheOffCountsRepeats) {
  TestObjective obj({});
  HarnessOptions o;
  o.cache = false;
  Harness h(obj, o);
  for (int k = 0; k < 3; ++k) h.Evaluate(X({0.1, 0.2, 0.3}));
  EXPECT_EQ(obj.count(), 3);
  EXPECT_EQ(h.n_evaluations(), 3);
  EXPECT_EQ(h.n_cache_hits(), 0);
}

TEST(Harness, HistoryRowHoldsWhatWasEvaluated) {
  TestObjective obj({.n = 3, .constraints = true});
  Harness h(obj, {});
  const Eigen::VectorXd x = X({0.5, -0.25, 1.0});
  const PointValues pv = h.Evaluate(x, EvaluationKind::kLineSearch);
  h.EndIteration({});
  h.Evaluate(X({2.0, 1.0, 0.0}));
  const auto& rows = h.history().rows;
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].x, (std::vector<double>{0.5, -0.25, 1.0}));
  EXPECT_DOUBLE_EQ(rows[0].f, TestObjective::F(rows[0].x));
  EXPECT_EQ(rows[0].kind, EvaluationKind::kLineSearch);
  EXPECT_EQ(rows[0].iteration, 0);
  EXPECT_EQ(rows[1].iteration, 1);
  EXPECT_TRUE(rows[0].ok);
  EXPECT_EQ(rows[0].criteria, (std::vector<double>{1.25}));
  // g = 0.25 - 0.25 - 1 = -1 (feasible), h = 0.75: violation = max(0, g, |h|) = 0.75.
  ASSERT_EQ(pv.g.size(), 1);
  ASSERT_EQ(pv.h.size(), 1);
  EXPECT_DOUBLE_EQ(pv.g(0), -1.0);
  EXPECT_DOUBLE_EQ(pv.h(0), 0.75);
  EXPECT_DOUBLE_EQ(rows[0].constraint_violation, 0.75);
  EXPECT_DOUBLE_EQ(pv.violation_without_bounds, 0.75);
  // g = 4 + 1 - 1 = 4, h = 1: violation 4.
  EXPECT_DOUBLE_EQ(rows[1].constraint_violation, 4.0);
  ASSERT_EQ(h.iterations().size(), 1u);
  EXPECT_EQ(h.iterations()[0].iteration, 0);
  EXPECT_EQ(h.iterations()[0].evaluations, 1);
  EXPECT_EQ(h.iteration(), 1);
}

TEST(Harness, ResidualsArePassedThrough) {
  TestObjective obj({.n = 2, .residuals = true});
  Harness h(obj, {});
  const PointValues pv = h.Evaluate(X({0.3, 2.0}));
  ASSERT_EQ(pv.residuals.size(), 2);
  EXPECT_DOUBLE_EQ(pv.residuals(0), std::sin(0.3));
  EXPECT_DOUBLE_EQ(pv.residuals(1), 0.6);
}

TEST(Harness, StrictBudgetIsNeverExceeded) {
  TestObjective obj({});
  Harness h(obj, Budget(4));
  EXPECT_EQ(h.evaluations_left(), 4);
  int made = 0;
  try {
    for (int k = 0; k < 10; ++k) {
      h.Evaluate(X({0.1 * k, 0.0, 0.0}));
      ++made;
    }
  } catch (const BudgetExhausted&) {
  }
  EXPECT_EQ(made, 4);
  EXPECT_EQ(obj.count(), 4);
  EXPECT_EQ(h.n_evaluations(), 4);
  EXPECT_EQ(h.evaluations_left(), 0);
  EXPECT_EQ(h.budget_overshoot(), 0);
  EXPECT_TRUE(h.ShouldStop());
  EXPECT_EQ(h.StopReason(), Termination::kMaxEvaluations);
  // A cached point is still available: it costs nothing.
  EXPECT_NO_THROW(h.Evaluate(X({0.1, 0.0, 0.0})));
  EXPECT_EQ(obj.count(), 4);
}

TEST(Harness, IterationBoundaryModeRecordsTheOvershoot) {
  TestObjective obj({});
  Harness h(obj, Budget(3));
  h.set_budget_mode(BudgetMode::kIterationBoundary);
  for (int k = 0; k < 3; ++k) h.Evaluate(X({0.1 * k, 0.0, 0.0}));
  EXPECT_TRUE(h.ShouldStop());
  EXPECT_NO_THROW(h.Evaluate(X({1.0, 0.0, 0.0})));
  EXPECT_NO_THROW(h.Evaluate(X({2.0, 0.0, 0.0})));
  EXPECT_EQ(obj.count(), 5);
  EXPECT_EQ(h.n_evaluations(), 5);
  EXPECT_EQ(h.budget_overshoot(), 2);
  EXPECT_EQ(h.evaluations_left(), 0);
}

TEST(Harness, StrictTimeLimitThrowsTimeLimitReached) {
  TestObjective obj({});
  HarnessOptions o;
  o.stopping.max_time_s = 1e-12;  // already over when the first evaluation is asked for
  Harness h(obj, o);
  EXPECT_THROW(h.Evaluate(X({0.0, 0.0, 0.0})), TimeLimitReached);
  EXPECT_EQ(obj.count(), 0);
  EXPECT_TRUE(h.ShouldStop());
  EXPECT_EQ(h.StopReason(), Termination::kMaxTime);
}

TEST(Harness, FTargetStops) {
  TestObjective obj({});
  HarnessOptions o;
  const Eigen::VectorXd x = X({-1.0, 0.0, 0.0});
  o.stopping.f_target = TestObjective::F(std::vector<double>{-1.0, 0.0, 0.0}) + 1e-9;
  Harness h(obj, o);
  h.Evaluate(X({1.0, 0.0, 0.0}));
  EXPECT_FALSE(h.ShouldStop());
  EXPECT_EQ(h.StopReason(), Termination::kNotRun);
  h.Evaluate(x);
  EXPECT_TRUE(h.ShouldStop());
  EXPECT_EQ(h.StopReason(), Termination::kFTargetReached);
}

TEST(Harness, BestPointRule) {
  TestObjective obj({.n = 2, .constraints = true, .fail_above = 4.0});
  Harness h(obj, {});
  EXPECT_FALSE(h.has_best());
  EXPECT_THROW(h.best(), std::logic_error);
  h.Evaluate(X({4.5, 4.5}));  // failed: never the best
  EXPECT_FALSE(h.has_best());
  h.Evaluate(X({2.0, 0.0}));  // infeasible: g = 3, |h| = 2: violation 3
  EXPECT_EQ(h.best().index, 1);
  h.Evaluate(X({1.0, 0.5}));  // infeasible, violation max(0.5, 0.5) = 0.5: better
  EXPECT_EQ(h.best().index, 2);
  h.Evaluate(X({0.3, 0.3}));  // feasible (g = -0.61, h = 0): beats any infeasible point
  EXPECT_EQ(h.best().index, 3);
  h.Evaluate(X({-3.0, -3.0}));  // infeasible (g = 5) though f is lower: not better
  EXPECT_EQ(h.best().index, 3);
  h.Evaluate(X({-0.5, -0.5}));  // feasible and f lower than at (0.3, 0.3)
  ASSERT_LT(TestObjective::F(std::vector<double>{-0.5, -0.5}),
            TestObjective::F(std::vector<double>{0.3, 0.3}));
  EXPECT_EQ(h.best().index, 5);
}

TEST(Harness, BoundViolationCountsInTheBestPointRule) {
  // f = exp(0.1 x) + sin(x) on [-1, 1]: f'(-1) = 0.1 exp(-0.1) + cos(1) = 0.63 > 0, so points
  // just below the lower bound have lower f than the bound itself (the thesis bound rule lets
  // LFOPC step there).
  TestObjective obj({.n = 1, .lower = -1.0, .upper = 1.0, .initial = 0.0});
  Harness h(obj, {});
  h.Evaluate(X({-1.0}));    // feasible, on the bound
  h.Evaluate(X({-1.001}));  // 1e-3 below the bound, f lower: must not be the best
  h.Evaluate(X({-1.01}));   // further out, f lower still
  ASSERT_LT(TestObjective::F(std::vector<double>{-1.01}),
            TestObjective::F(std::vector<double>{-1.0}));
  const auto& rows = h.history().rows;
  EXPECT_EQ(rows[0].constraint_violation, 0.0);
  EXPECT_NEAR(rows[1].constraint_violation, 1e-3, 1e-15);
  EXPECT_NEAR(rows[2].constraint_violation, 1e-2, 1e-15);
  EXPECT_EQ(h.best().index, 0);
  EXPECT_FALSE(h.ShouldStop());

  // Among infeasible points the smaller bound violation wins although f is higher; the upper
  // bound counts the same way.
  TestObjective obj2({.n = 1, .lower = -1.0, .upper = 1.0, .initial = 0.0});
  Harness h2(obj2, {});
  h2.Evaluate(X({-1.01}));   // violation 1e-2
  h2.Evaluate(X({-1.002}));  // violation 2e-3, f higher: better (both infeasible)
  EXPECT_EQ(h2.best().index, 1);
  h2.Evaluate(X({1.05}));  // above the upper bound: violation 5e-2, worse
  EXPECT_NEAR(h2.history().rows[2].constraint_violation, 5e-2, 1e-15);
  EXPECT_EQ(h2.best().index, 1);
  h2.Evaluate(X({0.9}));  // inside: beats them all
  EXPECT_EQ(h2.best().index, 3);

  // Bound and constraint violations combine by max; PointValues keeps the constraints only.
  TestObjective obj3({.n = 2, .lower = -1.0, .upper = 1.0, .initial = 0.0, .constraints = true});
  Harness h3(obj3, {});
  const PointValues a = h3.Evaluate(X({-1.5, -1.5}));  // g = -0.25, h = 0; 0.5 below the bound
  EXPECT_EQ(a.violation_without_bounds, 0.0);
  EXPECT_DOUBLE_EQ(h3.history().rows[0].constraint_violation, 0.5);
  const PointValues b = h3.Evaluate(X({1.2, 1.2}));  // g = 1.64, h = 0; 0.2 above the bound
  EXPECT_DOUBLE_EQ(b.violation_without_bounds, 1.64);
  EXPECT_DOUBLE_EQ(h3.history().rows[1].constraint_violation, 1.64);
}

TEST(Harness, PenaltyPolicyRecordsTheFailureAndGoesOn) {
  TestObjective obj({.n = 2, .constraints = true, .fail_above = 1.0});
  HarnessOptions o;
  o.failure_penalty = 1e8;
  Harness h(obj, o);
  const PointValues pv = h.Evaluate(X({2.0, 0.0}));
  EXPECT_FALSE(pv.ok);
  EXPECT_EQ(pv.f, 1e8);
  EXPECT_EQ(pv.g(0), 1e8);
  EXPECT_EQ(pv.h(0), 1e8);
  h.Evaluate(X({0.0, 0.0}));
  EXPECT_EQ(h.n_evaluations(), 2);
  EXPECT_EQ(h.n_failed_evaluations(), 1);
  const HistoryRow& row = h.history().rows[0];
  EXPECT_FALSE(row.ok);
  EXPECT_EQ(row.failure_reason, "diverged");
  EXPECT_EQ(row.f, 1e8);
  ASSERT_EQ(row.criteria.size(), 1u);  // one column per criterion, NaN when failed
  EXPECT_TRUE(std::isnan(row.criteria[0]));
  // A cached failure stays a failure and is not counted again.
  EXPECT_FALSE(h.Evaluate(X({2.0, 0.0})).ok);
  EXPECT_EQ(obj.count(), 2);
}

TEST(Harness, NonFiniteValueIsAFailure) {
  TestObjective obj({.n = 2, .nan_above = 1.0});
  Harness h(obj, {});
  EXPECT_FALSE(h.Evaluate(X({2.0, 0.0})).ok);
  EXPECT_EQ(h.n_failed_evaluations(), 1);
  EXPECT_FALSE(h.has_best());
}

TEST(Harness, AbortPolicyRecordsThenThrows) {
  TestObjective obj({.n = 2, .fail_above = 1.0});
  HarnessOptions o;
  o.failure_policy = FailurePolicy::kAbort;
  Harness h(obj, o);
  h.Evaluate(X({0.0, 0.0}));
  try {
    h.Evaluate(X({2.0, 0.0}));
    FAIL() << "no exception";
  } catch (const EvaluationAborted& e) {
    EXPECT_STREQ(e.what(), "diverged");
  }
  EXPECT_EQ(h.n_evaluations(), 2);
  EXPECT_EQ(h.history().rows.size(), 2u);
  EXPECT_FALSE(h.history().rows[1].ok);
}

TEST(Harness, ExceptionFromTheObjectivePropagatesAndChangesNothing) {
  TestObjective obj({.n = 2, .throw_above = 1.0});
  Harness h(obj, {});
  h.Evaluate(X({0.0, 0.0}));
  EXPECT_THROW(h.Evaluate(X({2.0, 0.0})), std::runtime_error);
  EXPECT_EQ(h.n_evaluations(), 1);
  EXPECT_EQ(h.history().rows.size(), 1u);
  EXPECT_EQ(h.best().index, 0);
  EXPECT_THROW(h.Evaluate(X({2.0, 0.0})), std::runtime_error);  // not cached either
  EXPECT_EQ(obj.count(), 3);
}

TEST(Harness, ValidatesOptionsAndVariables) {
  TestObjective outside({.lower = 0.0, .upper = 1.0, .initial = 2.0});
  EXPECT_THROW(Harness(outside, {}), std::invalid_argument);
  TestObjective ok({});
  HarnessOptions bad;
  bad.failure_penalty = -1.0;
  EXPECT_THROW(Harness(ok, bad), std::invalid_argument);
  bad = {};
  bad.stopping.max_evaluations = -2;
  try {
    Harness h(ok, bad);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_evaluations"), std::string::npos) << e.what();
  }
  Harness h(ok, {});
  EXPECT_THROW(h.Evaluate(X({1.0})), std::logic_error);
}

TEST(Harness, OptionsValidity) {
  std::string why;
  EXPECT_TRUE(HarnessOptions{}.IsValid(&why));
  HarnessOptions o;
  o.threads = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "harness: threads: must be >= 0, got -1");
  StoppingCriteria s;
  EXPECT_TRUE(s.IsValid(&why));
  s.x_tolerance_rel = -1.0;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_EQ(why, "stop: x_tolerance_rel: must be >= 0, got -1");
  s.x_tolerance_rel = 1e-3;
  EXPECT_TRUE(s.IsValid(&why));
  s.gradient_tolerance = kInfinity;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_EQ(why, "stop: gradient_tolerance: must be finite, got inf");
  s = {};
  s.f_target = std::nan("");
  EXPECT_FALSE(s.IsValid(nullptr));
}

// The tables behind --set harness.KEY and stop.KEY (and a study's [stop]): every default listed
// reads back, and a bad value is refused with "<table>: <key>: <reason>".
TEST(Harness, SettingsTablesRoundTripAndRefuseBadValues) {
  HarnessOptions o;
  for (const OptionInfo& i : HarnessTable().List(o)) HarnessTable().Set(o, i.key, i.value);
  for (const OptionInfo& i : StoppingTable().List(o.stopping)) {
    StoppingTable().Set(o.stopping, i.key, i.value);
  }
  EXPECT_EQ(StoppingTable().Get(o.stopping, "f_target"), "-inf");
  EXPECT_TRUE(o.IsValid(nullptr));
  HarnessTable().Set(o, "fd_scheme", "central");
  EXPECT_EQ(o.fd_scheme, FiniteDifferenceScheme::kCentral);
  try {
    HarnessTable().Set(o, "failure_penalty", "-1");
    FAIL() << "no exception";
  } catch (const OptionError& e) {
    EXPECT_STREQ(e.what(), "harness: failure_penalty: must be > 0, got -1");
  }
  try {
    StoppingTable().Set(o.stopping, "max_evaluations", "10");  // the budget: --budget
    FAIL() << "no exception";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.reason(),
              "unknown option (known: max_iterations, max_time_s, f_target, f_tolerance_rel, "
              "x_tolerance_rel, gradient_tolerance)");
  }
}

TEST(Harness, EnumNamesRoundTrip) {
  for (auto k :
       {EvaluationKind::kValue, EvaluationKind::kGradientProbe, EvaluationKind::kGradientBase,
        EvaluationKind::kLineSearch, EvaluationKind::kSubproblem}) {
    EXPECT_EQ(ParseEvaluationKind(ToString(k)), k);
  }
  EXPECT_EQ(ToString(EvaluationKind::kGradientProbe), "gradient_probe");
  EXPECT_FALSE(ParseEvaluationKind("nonsense").has_value());
}

}  // namespace
}  // namespace vsopt::optimisers
