// The library adapters' variable scaling (x_scaling = x0 of nlopt: and ipopt, adapter_support.hpp):
// the factors are the powers of two nearest |x0_i|, the library's x0 and bounds are the
// harness's to the bit, and SLSQP and Ipopt solve a problem whose variables are in units 1e3 and
// 1e6 apart to its closed-form optimum.
#include <gtest/gtest.h>

#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "optimisers/adapter_support.hpp"
#include "optimisers/harness.hpp"
#include "optimisers/objective.hpp"
#include "optimisers/registry.hpp"

namespace vsopt::optimisers {
namespace {

// min (u - 1)^2 + 4 (v - 0.5)^2 s.t. u + v <= 1.2, with u = x0 / 1e3 and v = x1 / 1e6 (a damper
// slope in N s/m beside a spring slope in N/m). On u + v = 1.2 the Lagrange conditions
// 2 (u - 1) = 8 (v - 0.5) = lambda give u = 4 v - 1, so v* = 0.44, u* = 0.76 and
// f* = 0.24^2 + 4 * 0.06^2 = 0.072, at x* = (760, 440000).
class BadlyScaled final : public Objective {
 public:
  static constexpr double kU = 1e3, kV = 1e6;
  BadlyScaled() {
    variables_ = {{"damper_slope", 0.1 * kU, 3.0 * kU, 2.5 * kU},
                  {"spring_slope", 0.1 * kV, 3.0 * kV, 2.5 * kV}};
    for (Variable& v : variables_) v.fd_step = 0.0;  // exact gradients below
  }
  std::string name() const override { return "badly_scaled"; }
  const std::vector<Variable>& variables() const override { return variables_; }
  const std::vector<ConstraintInfo>& constraints() const override { return constraints_; }
  bool has_gradient() const override { return true; }

 protected:
  Evaluation DoEvaluate(std::span<const double> x) const override {
    const double u = x[0] / kU, v = x[1] / kV;
    Evaluation e;
    e.value = (u - 1.0) * (u - 1.0) + 4.0 * (v - 0.5) * (v - 0.5);
    e.constraints = {u + v - 1.2};
    return e;
  }
  Gradient DoEvaluateGradient(std::span<const double> x) const override {
    const double u = x[0] / kU, v = x[1] / kV;
    Gradient g;
    g.value = {2.0 * (u - 1.0) / kU, 8.0 * (v - 0.5) / kV};
    g.constraints = {{1.0 / kU, 1.0 / kV}};
    return g;
  }

 private:
  std::vector<Variable> variables_;
  std::vector<ConstraintInfo> constraints_ = {{"u_plus_v", ConstraintKind::kInequality}};
};

HarnessOptions Budget(long n) {
  HarnessOptions o;
  o.stopping.max_evaluations = n;
  o.threads = 1;
  return o;
}

TEST(VariableScaling, FactorsArePowersOfTwoNearestTheInitialMagnitude) {
  const BadlyScaled problem;
  const Harness harness(problem, Budget(10));
  const adapters::VariableScale none(harness, adapters::XScaling::kNone);
  EXPECT_TRUE(none.identity());
  EXPECT_EQ(none.factors(), Eigen::Vector2d(1.0, 1.0));
  const adapters::VariableScale scale(harness, adapters::XScaling::kX0);
  EXPECT_FALSE(scale.identity());
  // log2(2500) = 11.29 -> 2^11; log2(2.5e6) = 21.25 -> 2^21.
  EXPECT_EQ(scale.factors(), Eigen::Vector2d(2048.0, 2097152.0));
  // The library's x0 and bounds times the factors are the harness's, to the bit.
  for (const Eigen::VectorXd& x : {harness.initial(), harness.lower(), harness.upper()}) {
    EXPECT_EQ(Eigen::VectorXd(scale.ToLibrary(x).cwiseProduct(scale.factors())), x);
  }
}

TEST(VariableScaling, ZeroStartsUseTheBoxAndInfiniteOnesStayOne) {
  class Boxes final : public Objective {
   public:
    std::string name() const override { return "boxes"; }
    const std::vector<Variable>& variables() const override { return variables_; }

   protected:
    Evaluation DoEvaluate(std::span<const double> x) const override {
      Evaluation e;
      e.value = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
      return e;
    }

   private:
    std::vector<Variable> variables_ = {{"zero_in_box", -8.0, 8.0, 0.0},
                                        {"zero_free", -kInfinity, kInfinity, 0.0},
                                        {"small", -1.0, 1.0, -0.3}};
  } problem;
  const Harness harness(problem, Budget(10));
  const adapters::VariableScale scale(harness, adapters::XScaling::kX0);
  // Box width 16 -> 16; no finite width -> 1; log2(0.3) = -1.74 -> 2^-2.
  EXPECT_EQ(scale.factors(), Eigen::Vector3d(16.0, 1.0, 0.25));
  EXPECT_TRUE(std::isinf(scale.ToLibrary(harness.lower())[1]));
}

// SLSQP and Ipopt on the scaled problem: the closed-form optimum, every point inside the box,
// the first evaluation at x0 itself, and the counting unchanged (one history row per evaluation).
TEST(VariableScaling, SlsqpAndIpoptReachTheOptimumOfABadlyScaledProblem) {
  for (const std::string name : {"nlopt:LD_SLSQP", "ipopt"}) {
    SCOPED_TRACE(name);
    const BadlyScaled problem;
    Harness harness(problem, Budget(300));
    auto optimiser = MakeOptimiser(name);
    optimiser->SetOption("x_scaling", "x0");
    const Summary s = optimiser->Minimise(harness, 1);
    EXPECT_NEAR(s.f_best, 0.072, 1e-7);
    EXPECT_LE(s.max_constraint_violation, 1e-6);
    ASSERT_EQ(s.x_best.size(), 2u);
    EXPECT_NEAR(s.x_best[0] / 760.0, 1.0, 1e-4);
    EXPECT_NEAR(s.x_best[1] / 440000.0, 1.0, 1e-4);
    ASSERT_FALSE(s.history.rows.empty());
    EXPECT_EQ(s.history.rows.front().x, (std::vector<double>{2500.0, 2.5e6}));
    for (const HistoryRow& row : s.history.rows) {
      EXPECT_GE(row.x[0], 100.0);
      EXPECT_LE(row.x[0], 3000.0);
      EXPECT_GE(row.x[1], 1e5);
      EXPECT_LE(row.x[1], 3e6);
    }
    EXPECT_EQ(static_cast<long>(s.history.rows.size()), s.n_evaluations);
  }
}

}  // namespace
}  // namespace vsopt::optimisers
