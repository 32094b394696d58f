// Finite-difference gradients in the harness against the closed-form derivatives of the test
// objective. Tolerances from the step theory (Nocedal and Wright, 2006, section 8.1): forward,
// h = sqrt(eps) max(1, |x|), error ~ h |f''| / 2 + 2 eps |f| / h ~ 1e-8 here; central,
// h = cbrt(eps) max(1, |x|), error ~ h^2 |f'''| / 6 + eps |f| / h ~ 1e-10 here.
#include <gtest/gtest.h>

#include "harness_test_objective.hpp"
#include "optimisers/harness.hpp"

namespace vsopt::optimisers {
namespace {

using testing::TestObjective;

constexpr double kForwardTol = 1e-6;
constexpr double kCentralTol = 1e-8;

HarnessOptions Scheme(FiniteDifferenceScheme s, int threads = 1) {
  HarnessOptions o;
  o.fd_scheme = s;
  o.threads = threads;
  return o;
}

void ExpectNear(const Eigen::VectorXd& a, const std::vector<double>& b, double tol,
                const char* what) {
  ASSERT_EQ(a.size(), static_cast<Eigen::Index>(b.size()));
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a(i), b[static_cast<std::size_t>(i)], tol) << what << " component " << i;
  }
}

void ExpectAllSeenInside(const TestObjective& obj, double lower, double upper) {
  for (const auto& x : obj.seen()) {
    for (double xi : x) {
      EXPECT_GE(xi, lower);
      EXPECT_LE(xi, upper);
    }
  }
}

TEST(FiniteDifference, ForwardMatchesExactGradientsOfFConstraintsAndResiduals) {
  TestObjective obj({.n = 3, .constraints = true, .residuals = true});
  Harness h(obj, Scheme(FiniteDifferenceScheme::kForward));
  const std::vector<double> x = {0.7, -1.3, 2.1};
  PointGradients g;
  const PointValues pv = h.EvaluateWithGradient(Eigen::Map<const Eigen::VectorXd>(x.data(), 3), &g);
  EXPECT_DOUBLE_EQ(pv.f, TestObjective::F(x));
  ExpectNear(g.df, TestObjective::DF(x), kForwardTol, "df");
  ASSERT_EQ(g.dg.rows(), 1);
  ASSERT_EQ(g.dh.rows(), 1);
  ExpectNear(g.dg.row(0).transpose(), TestObjective::DG(x), kForwardTol, "dg");
  ExpectNear(g.dh.row(0).transpose(), TestObjective::DH(x), kForwardTol, "dh");
  ASSERT_EQ(g.dr.rows(), 2);
  const auto dr = TestObjective::DR(x);
  ExpectNear(g.dr.row(0).transpose(), dr[0], kForwardTol, "dr0");
  ExpectNear(g.dr.row(1).transpose(), dr[1], kForwardTol, "dr1");
  // One base point and one probe per variable, each counted and logged.
  EXPECT_EQ(obj.count(), 4);
  EXPECT_EQ(h.n_evaluations(), 4);
  EXPECT_EQ(h.n_gradient_evaluations(), 1);
  EXPECT_EQ(h.history().rows[0].kind, EvaluationKind::kGradientBase);
  for (int k = 1; k < 4; ++k) EXPECT_EQ(h.history().rows[k].kind, EvaluationKind::kGradientProbe);
  // The forward probe steps by sqrt(eps) max(1, |x_i|).
  const double h2 = h.history().rows[3].x[2] - x[2];
  EXPECT_NEAR(h2, std::sqrt(std::numeric_limits<double>::epsilon()) * 2.1, 1e-15);
}

TEST(FiniteDifference, CentralIsMoreAccurate) {
  TestObjective obj({.n = 3, .constraints = true});
  Harness h(obj, Scheme(FiniteDifferenceScheme::kCentral));
  const std::vector<double> x = {0.7, -1.3, 2.1};
  PointGradients g;
  h.EvaluateWithGradient(Eigen::Map<const Eigen::VectorXd>(x.data(), 3), &g);
  ExpectNear(g.df, TestObjective::DF(x), kCentralTol, "df");
  ExpectNear(g.dg.row(0).transpose(), TestObjective::DG(x), kCentralTol, "dg");
  EXPECT_EQ(h.n_evaluations(), 1 + 6);
}

TEST(FiniteDifference, BaseReusesTheCache) {
  TestObjective obj({.n = 3});
  Harness h(obj, {});
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(3, 0.2);
  h.Evaluate(x);
  PointGradients g;
  h.EvaluateWithGradient(x, &g);
  EXPECT_EQ(h.n_evaluations(), 4);
  EXPECT_EQ(obj.count(), 4);
  EXPECT_EQ(h.n_cache_hits(), 1);
  h.EvaluateWithGradient(x, &g);  // all probes cached too
  EXPECT_EQ(obj.count(), 4);
  EXPECT_EQ(h.n_gradient_evaluations(), 2);
}

TEST(FiniteDifference, ExactGradientCostsOneValueEvaluation) {
  TestObjective obj({.n = 3, .constraints = true, .residuals = true, .exact_gradient = true});
  Harness h(obj, {});
  const std::vector<double> x = {0.7, -1.3, 2.1};
  PointGradients g;
  h.EvaluateWithGradient(Eigen::Map<const Eigen::VectorXd>(x.data(), 3), &g);
  ExpectNear(g.df, TestObjective::DF(x), 0.0, "df");
  ExpectNear(g.dh.row(0).transpose(), TestObjective::DH(x), 0.0, "dh");
  ExpectNear(g.dr.row(1).transpose(), TestObjective::DR(x)[1], 0.0, "dr");
  EXPECT_EQ(h.n_evaluations(), 1);
  EXPECT_EQ(h.n_gradient_evaluations(), 1);
}

// At and next to the bounds every probe stays inside [lower, upper] and the derivative keeps its
// accuracy (one-sided forward; second-order one-sided for the central scheme).
TEST(FiniteDifference, OneSidedAtBoundsAndNoProbeOutside) {
  for (auto scheme : {FiniteDifferenceScheme::kForward, FiniteDifferenceScheme::kCentral}) {
    SCOPED_TRACE(scheme == FiniteDifferenceScheme::kForward ? "forward" : "central");
    const double tol = scheme == FiniteDifferenceScheme::kForward ? kForwardTol : 1e-8;
    TestObjective obj({.n = 3, .lower = -1.0, .upper = 2.0, .initial = 0.0, .constraints = true});
    Harness h(obj, Scheme(scheme));
    for (const std::vector<double>& x : {std::vector<double>{2.0, -1.0, 2.0 - 1e-9},
                                         std::vector<double>{-1.0 + 1e-9, 2.0, -1.0}}) {
      PointGradients g;
      h.EvaluateWithGradient(Eigen::Map<const Eigen::VectorXd>(x.data(), 3), &g);
      ExpectNear(g.df, TestObjective::DF(x), tol, "df");
      ExpectNear(g.dg.row(0).transpose(), TestObjective::DG(x), tol, "dg");
    }
    ExpectAllSeenInside(obj, -1.0, 2.0);
  }
}

TEST(FiniteDifference, BoxNarrowerThanTheStep) {
  for (auto scheme : {FiniteDifferenceScheme::kForward, FiniteDifferenceScheme::kCentral}) {
    const double lo = 0.5, hi = 0.5 + 1e-9;  // narrower than either default step
    TestObjective obj({.n = 2, .lower = lo, .upper = hi, .initial = lo});
    Harness h(obj, Scheme(scheme));
    PointGradients g;
    const std::vector<double> x = {lo, hi};
    h.EvaluateWithGradient(Eigen::Map<const Eigen::VectorXd>(x.data(), 2), &g);
    ExpectNear(g.df, TestObjective::DF(x), 1e-5, "df");
    ExpectAllSeenInside(obj, lo, hi);
  }
  // A fixed variable (lower == upper) has no probe and a zero derivative.
  TestObjective fixed({.n = 2, .lower = 1.0, .upper = 1.0, .initial = 1.0});
  Harness h(fixed, {});
  PointGradients g;
  h.EvaluateWithGradient(Eigen::VectorXd::Constant(2, 1.0), &g);
  EXPECT_EQ(fixed.count(), 1);
  EXPECT_EQ(g.df(0), 0.0);
}

TEST(FiniteDifference, VariableStepIsUsed) {
  TestObjective obj({.n = 2, .fd_step = {1e-3, 2e-4}});
  Harness h(obj, {});
  EXPECT_EQ(h.FiniteDifferenceStep(0, 100.0), 1e-3);
  EXPECT_EQ(h.FiniteDifferenceStep(1, 0.0), 2e-4);
  PointGradients g;
  h.EvaluateWithGradient(Eigen::VectorXd::Constant(2, 0.25), &g);
  EXPECT_NEAR(h.history().rows[1].x[0] - 0.25, 1e-3, 1e-15);
  EXPECT_NEAR(h.history().rows[2].x[1] - 0.25, 2e-4, 1e-15);
}

TEST(FiniteDifference, DefaultSteps) {
  TestObjective obj({.n = 1});
  Harness forward(obj, Scheme(FiniteDifferenceScheme::kForward));
  Harness central(obj, Scheme(FiniteDifferenceScheme::kCentral));
  const double eps = std::numeric_limits<double>::epsilon();
  EXPECT_DOUBLE_EQ(forward.FiniteDifferenceStep(0, 0.1), std::sqrt(eps));
  EXPECT_DOUBLE_EQ(forward.FiniteDifferenceStep(0, -4.0), 4.0 * std::sqrt(eps));
  EXPECT_DOUBLE_EQ(central.FiniteDifferenceStep(0, 3.0), 3.0 * std::cbrt(eps));
}

TEST(FiniteDifference, BoundAllowanceIsTwoSteps) {
  TestObjective obj({.n = 2, .lower = 0.0, .upper = 1.0, .fd_step = {0.01, 0.02}});
  Harness h(obj, {});
  const Eigen::VectorXd y = h.ClampToBoundAllowance(Eigen::Vector2d(-1.0, 0.5));
  EXPECT_DOUBLE_EQ(y(0), -0.02);
  EXPECT_DOUBLE_EQ(y(1), 0.5);
  EXPECT_DOUBLE_EQ(h.ClampToBoundAllowance(Eigen::Vector2d(3.0, 1.03))(0), 1.02);
  EXPECT_DOUBLE_EQ(h.ClampToBoundAllowance(Eigen::Vector2d(3.0, 1.03))(1), 1.03);
  // From a point below the lower bound the probes go inward.
  PointGradients g;
  h.EvaluateWithGradient(Eigen::Vector2d(-0.02, 0.5), &g);
  EXPECT_GT(h.history().rows[1].x[0], -0.02);
}

TEST(FiniteDifference, SameGradientsAndHistoryWithOneAndTwoThreads) {
  for (auto scheme : {FiniteDifferenceScheme::kForward, FiniteDifferenceScheme::kCentral}) {
    std::vector<PointGradients> grads;
    std::vector<History> histories;
    for (int threads : {1, 2}) {
      TestObjective obj({.n = 5, .constraints = true, .residuals = true, .concurrent = true});
      Harness h(obj, Scheme(scheme, threads));
      PointGradients g;
      h.EvaluateWithGradient(Eigen::VectorXd::LinSpaced(5, -1.0, 1.5), &g);
      h.EvaluateWithGradient(Eigen::VectorXd::LinSpaced(5, 0.3, 0.9), &g);
      grads.push_back(g);
      histories.push_back(h.history());
      EXPECT_EQ(obj.count(), h.n_evaluations());
    }
    EXPECT_EQ(grads[0].df, grads[1].df);
    EXPECT_EQ(grads[0].dg, grads[1].dg);
    EXPECT_EQ(grads[0].dh, grads[1].dh);
    EXPECT_EQ(grads[0].dr, grads[1].dr);
    ASSERT_EQ(histories[0].rows.size(), histories[1].rows.size());
    for (std::size_t k = 0; k < histories[0].rows.size(); ++k) {
      const HistoryRow &a = histories[0].rows[k], &b = histories[1].rows[k];
      EXPECT_EQ(a.index, b.index);
      EXPECT_EQ(a.x, b.x);
      EXPECT_EQ(a.f, b.f);
      EXPECT_EQ(a.constraint_violation, b.constraint_violation);
      EXPECT_EQ(a.kind, b.kind);
      EXPECT_EQ(a.criteria, b.criteria);
    }
  }
}

TEST(FiniteDifference, StrictBudgetRefusesAGradientThatDoesNotFit) {
  TestObjective obj({.n = 3});
  HarnessOptions o;
  o.stopping.max_evaluations = 5;
  Harness h(obj, o);
  h.Evaluate(Eigen::VectorXd::Constant(3, 0.1));
  h.Evaluate(Eigen::VectorXd::Constant(3, 0.2));
  PointGradients g;
  // Base cached, 3 probes needed, 3 left: fits.
  h.EvaluateWithGradient(Eigen::VectorXd::Constant(3, 0.1), &g);
  EXPECT_EQ(h.n_evaluations(), 5);
  // Base cached, 3 probes needed, none left: nothing is evaluated.
  EXPECT_THROW(h.EvaluateWithGradient(Eigen::VectorXd::Constant(3, 0.2), &g), BudgetExhausted);
  EXPECT_EQ(obj.count(), 5);
  EXPECT_EQ(h.n_evaluations(), 5);
}

TEST(FiniteDifference, StrictBudgetCountsTheBaseToo) {
  TestObjective obj({.n = 3});
  HarnessOptions o;
  o.stopping.max_evaluations = 3;  // base + 3 probes = 4 > 3
  Harness h(obj, o);
  PointGradients g;
  EXPECT_THROW(h.EvaluateWithGradient(Eigen::VectorXd::Constant(3, 0.1), &g), BudgetExhausted);
  EXPECT_EQ(obj.count(), 0);
}

TEST(FiniteDifference, IterationBoundaryModeEvaluatesEveryProbe) {
  TestObjective obj({.n = 3});
  HarnessOptions o;
  o.stopping.max_evaluations = 2;
  Harness h(obj, o);
  h.set_budget_mode(BudgetMode::kIterationBoundary);
  PointGradients g;
  h.EvaluateWithGradient(Eigen::VectorXd::Constant(3, 0.1), &g);
  EXPECT_EQ(h.n_evaluations(), 4);
  EXPECT_EQ(h.budget_overshoot(), 2);
  EXPECT_TRUE(h.ShouldStop());
}

TEST(FiniteDifference, FailedProbeUnderAbortIsRecordedThenThrows) {
  TestObjective obj({.n = 2, .fail_above = 1.0});
  HarnessOptions o;
  o.failure_policy = FailurePolicy::kAbort;
  Harness h(obj, o);
  PointGradients g;
  EXPECT_THROW(h.EvaluateWithGradient(Eigen::Vector2d(1.0, 0.0), &g), EvaluationAborted);
  EXPECT_EQ(obj.count(), 3);
  EXPECT_EQ(h.n_evaluations(), 3);
  EXPECT_EQ(h.n_failed_evaluations(), 1);
}

}  // namespace
}  // namespace vsopt::optimisers
