// LFOP and LFOPC: the pure cores on inline problems with closed-form minima, and the Lfopc
// optimiser through the Harness on the analytic problem table (TEST_PROBLEMS.md).
#include <gtest/gtest.h>

#include <cmath>

#include "optimisers/lfopc/leapfrog.hpp"

namespace vsopt::optimisers::lfopc {
namespace {

// Rosenbrock in n variables, minimum 0 at (1, ..., 1).
void RosenbrockGradient(const Eigen::VectorXd& x, Eigen::VectorXd* g) {
  const Eigen::Index n = x.size();
  g->setZero(n);
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const double t = x[i + 1] - x[i] * x[i];
    (*g)[i] += -400.0 * t * x[i] - 2.0 * (1.0 - x[i]);
    (*g)[i + 1] += 200.0 * t;
  }
}

TEST(LeapFrog, Rosenbrock2FromClassicStart) {
  Eigen::VectorXd x0(2);
  x0 << -1.2, 1.0;
  LeapFrogResult r = MinimiseLeapFrog(RosenbrockGradient, x0, LeapFrogOptions{});
  EXPECT_EQ(r.stop, LeapFrogStop::kGradient) << r.steps;
  // ‖∇f‖ <= 1e-5 and the smallest Hessian eigenvalue at x* (0.4) bound |x − x*| by ~2.5e-5.
  EXPECT_NEAR(r.x[0], 1.0, 1e-4);
  EXPECT_NEAR(r.x[1], 1.0, 1e-4);
  std::printf("rosenbrock2 steps %ld\n", r.steps);
}

TEST(LeapFrog, IllConditionedQuadratic) {
  // f = ½ Σ λ_i (x_i − 1)², λ from 1 to 1e3 (condition number 1e3).
  const int n = 5;
  Eigen::VectorXd lambda =
      Eigen::VectorXd::LinSpaced(n, 0.0, 3.0).unaryExpr([](double e) { return std::pow(10.0, e); });
  auto grad = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    *g = lambda.cwiseProduct(x - Eigen::VectorXd::Ones(n));
  };
  LeapFrogResult r = MinimiseLeapFrog(grad, Eigen::VectorXd::Zero(n), LeapFrogOptions{});
  EXPECT_EQ(r.stop, LeapFrogStop::kGradient);
  EXPECT_LT((r.x - Eigen::VectorXd::Ones(n)).norm(), 1e-4);
  std::printf("quadratic steps %ld\n", r.steps);
}

TEST(Penalty, CircleConstraint) {
  // min x1 + x2 s.t. x1² + x2² − 2 <= 0: x* = (−1, −1), multiplier 1/2.
  auto fn = [](const Eigen::VectorXd& x, ConstrainedValues* c) {
    c->f = x.sum();
    c->df = Eigen::VectorXd::Ones(2);
    c->g.resize(1);
    c->g[0] = x.squaredNorm() - 2.0;
    c->dg = 2.0 * x.transpose();
    c->h.resize(0);
    c->dh.resize(0, 2);
  };
  PenaltyResult r = MinimisePenalty(fn, Eigen::VectorXd::Zero(2), PenaltyOptions{});
  std::printf("x %g %g stop %s\n", r.x[0], r.x[1], std::string(ToString(r.stop)).c_str());
  EXPECT_EQ(r.last_phase, 2);
  ASSERT_EQ(r.active_inequalities.size(), 1u);
  EXPECT_NEAR(r.x[0], -1.0, 1e-6);
  EXPECT_NEAR(r.x[1], -1.0, 1e-6);
  EXPECT_NEAR(r.multiplier_g[0], 0.5, 1e-3);
  std::printf("circle steps %ld %ld %ld\n", r.steps[0], r.steps[1], r.steps[2]);
}

}  // namespace
}  // namespace vsopt::optimisers::lfopc
