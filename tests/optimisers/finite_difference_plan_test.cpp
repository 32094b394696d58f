// FiniteDifferencePlan on its own: which probes, their steps, and the assembled derivatives
// against closed forms. The one-sided second-order formula and the central difference are exact
// for quadratics, the forward difference for linear functions, up to rounding (Nocedal and
// Wright, 2006, section 8.1).
#include "optimisers/finite_difference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace vsopt::optimisers {
namespace {

Eigen::VectorXd V(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double d : v) x(i++) = d;
  return x;
}

Eigen::VectorXd Unit(int n, int i) { return Eigen::VectorXd::Unit(n, i); }

TEST(FiniteDifferencePlan, ForwardProbesEachVariableOnceUpwardInside) {
  const Eigen::VectorXd x = V({0.5, -1.0, 2.0});
  const Eigen::VectorXd steps = V({1e-3, 2e-3, 4e-3});
  const FiniteDifferencePlan plan(x, V({-5, -5, -5}), V({5, 5, 5}), steps,
                                  FiniteDifferenceScheme::kForward);
  ASSERT_EQ(plan.probes().size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_EQ(plan.probes()[k], x + steps(i) * Unit(3, i));
    EXPECT_EQ(plan.columns()[k].p1, i);
    EXPECT_EQ(plan.columns()[k].p2, -1);
    // The step actually taken, in floating point: (x_i + h) - x_i.
    EXPECT_EQ(plan.columns()[k].h, (x(i) + steps(i)) - x(i));
  }
}

TEST(FiniteDifferencePlan, ForwardAtTheUpperBoundProbesDownward) {
  const FiniteDifferencePlan plan(V({1.0}), V({0.0}), V({1.0}), V({1e-3}),
                                  FiniteDifferenceScheme::kForward);
  ASSERT_EQ(plan.probes().size(), 1u);
  EXPECT_EQ(plan.probes()[0](0), 1.0 - 1e-3);
  const FiniteDifferencePlan::Column& c = plan.columns()[0];
  // (v(x) - v(x - h)) / h
  EXPECT_EQ(c.c0, 1.0);
  EXPECT_EQ(c.c1, -1.0);
  EXPECT_GT(c.h, 0.0);
}

TEST(FiniteDifferencePlan, ABoxNarrowerThanTheStepShortensItAndAFixedVariableGetsNoProbe) {
  // Variable 0: [0, 1e-4] at 3e-5, step 1e-3: the larger side, up to the upper bound.
  // Variable 1: fixed (lower == upper == x).
  const FiniteDifferencePlan plan(V({3e-5, 2.0}), V({0.0, 2.0}), V({1e-4, 2.0}), V({1e-3, 1e-3}),
                                  FiniteDifferenceScheme::kForward);
  ASSERT_EQ(plan.probes().size(), 1u);
  EXPECT_DOUBLE_EQ(plan.probes()[0](0), 1e-4);
  EXPECT_EQ(plan.columns()[1].p1, -1);
}

TEST(FiniteDifferencePlan, CentralInsideAndOneSidedSecondOrderAtABound) {
  const FiniteDifferencePlan plan(V({0.0, 1.0}), V({-1.0, 0.0}), V({1.0, 1.0}), V({0.1, 0.1}),
                                  FiniteDifferenceScheme::kCentral);
  ASSERT_EQ(plan.probes().size(), 4u);
  EXPECT_EQ(plan.probes()[0](0), 0.1);
  EXPECT_EQ(plan.probes()[1](0), -0.1);
  // Variable 1 at its upper bound: x - h and x - 2h, both inside.
  EXPECT_DOUBLE_EQ(plan.probes()[2](1), 0.9);
  EXPECT_DOUBLE_EQ(plan.probes()[3](1), 0.8);
  const FiniteDifferencePlan::Column& c = plan.columns()[1];
  EXPECT_EQ(c.c0 + c.c1 + c.c2, 0.0) << "a constant has zero derivative";
}

// f = 3 x0 - x1 + 0.5 (2 x0^2 + 5 x1^2) + x0 x1, g = x0 x1 (an inequality), r = (x0^2, 7 x1).
PointValues ValuesAt(const Eigen::VectorXd& x) {
  PointValues v;
  v.f = 3.0 * x(0) - x(1) + 0.5 * (2.0 * x(0) * x(0) + 5.0 * x(1) * x(1)) + x(0) * x(1);
  v.g = V({x(0) * x(1)});
  v.h.resize(0);
  v.residuals = V({x(0) * x(0), 7.0 * x(1)});
  return v;
}

PointGradients Assembled(const FiniteDifferencePlan& plan, const Eigen::VectorXd& x) {
  std::vector<PointValues> at_probes;
  for (const Eigen::VectorXd& p : plan.probes()) at_probes.push_back(ValuesAt(p));
  PointGradients g;
  g.df.setZero(2);
  g.dg.setZero(1, 2);
  g.dh.setZero(0, 2);
  g.dr.setZero(2, 2);
  plan.Assemble(ValuesAt(x), at_probes, true, true, &g);
  return g;
}

TEST(FiniteDifferencePlan, CentralAndOneSidedSecondOrderAreExactForQuadratics) {
  for (const Eigen::VectorXd& x : {V({0.3, -0.2}), V({1.0, 1.0})}) {  // inside; on two bounds
    const FiniteDifferencePlan plan(x, V({-1.0, -1.0}), V({1.0, 1.0}), V({1e-3, 1e-3}),
                                    FiniteDifferenceScheme::kCentral);
    const PointGradients g = Assembled(plan, x);
    EXPECT_NEAR(g.df(0), 3.0 + 2.0 * x(0) + x(1), 1e-9);
    EXPECT_NEAR(g.df(1), -1.0 + 5.0 * x(1) + x(0), 1e-9);
    EXPECT_NEAR(g.dg(0, 0), x(1), 1e-9);
    EXPECT_NEAR(g.dg(0, 1), x(0), 1e-9);
    EXPECT_NEAR(g.dr(0, 0), 2.0 * x(0), 1e-9);
    EXPECT_NEAR(g.dr(0, 1), 0.0, 1e-9);
    EXPECT_NEAR(g.dr(1, 1), 7.0, 1e-9);
  }
}

TEST(FiniteDifferencePlan, ForwardErrorIsHalfTheStepTimesTheCurvature) {
  // d/dx0 of f by forward differences: f'(x) + h f''(x) / 2 exactly for a quadratic.
  const Eigen::VectorXd x = V({0.3, -0.2});
  const double h = 1e-3;
  const FiniteDifferencePlan plan(x, V({-1.0, -1.0}), V({1.0, 1.0}), V({h, h}),
                                  FiniteDifferenceScheme::kForward);
  const PointGradients g = Assembled(plan, x);
  EXPECT_NEAR(g.df(0), 3.0 + 2.0 * x(0) + x(1) + 0.5 * h * 2.0, 1e-9);
  EXPECT_NEAR(g.df(1), -1.0 + 5.0 * x(1) + x(0) + 0.5 * h * 5.0, 1e-9);
  EXPECT_NEAR(g.dr(1, 1), 7.0, 1e-9);  // linear: exact
}

TEST(FiniteDifferencePlan, AssembleLeavesWhatItIsNotAskedFor) {
  const Eigen::VectorXd x = V({0.3, -0.2});
  const FiniteDifferencePlan plan(x, V({-1.0, -1.0}), V({1.0, 1.0}), V({1e-3, 1e-3}),
                                  FiniteDifferenceScheme::kForward);
  std::vector<PointValues> at_probes;
  for (const Eigen::VectorXd& p : plan.probes()) at_probes.push_back(ValuesAt(p));
  PointGradients g;
  g.df = V({42.0, 42.0});  // an exact gradient, say
  g.dg.setZero(1, 2);
  g.dh.setZero(0, 2);
  g.dr.setZero(2, 2);
  plan.Assemble(ValuesAt(x), at_probes, /*values=*/false, /*residuals=*/true, &g);
  EXPECT_EQ(g.df, V({42.0, 42.0}));
  EXPECT_NEAR(g.dr(1, 1), 7.0, 1e-9);
  at_probes.pop_back();
  EXPECT_THROW(plan.Assemble(ValuesAt(x), at_probes, true, true, &g), std::logic_error);
}

}  // namespace
}  // namespace vsopt::optimisers
