// LFOP and LFOPC: the pure cores on inline problems with closed-form minima, and the Lfopc
// optimiser through the Harness on the analytic problem table (docs/test_problems.md).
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

#include "optimisers/dynamic_q/dynamic_q.hpp"
#include "optimisers/lfopc/lfopc.hpp"
#include "optimisers/registry.hpp"

namespace vsopt::optimisers {
namespace {

// f = (x + 1)² with x >= 0 and an fd step of 1e-3: the optimum of f lies below the bound, the
// constrained optimum is x = 0 (f = 1).
class BelowBound final : public Objective {
 public:
  std::string name() const override { return "below_bound"; }
  const std::vector<Variable>& variables() const override { return variables_; }

 protected:
  Evaluation DoEvaluate(std::span<const double> x) const override {
    Evaluation e;
    e.value = (x[0] + 1.0) * (x[0] + 1.0);
    return e;
  }

 private:
  std::vector<Variable> variables_{{"x", 0.0, kInfinity, 2.0, 1e-3}};
};

class BoundRule : public ::testing::TestWithParam<std::string> {};

TEST_P(BoundRule, NoEvaluationBelowTwiceTheStepAndResultOnTheBound) {
  BelowBound objective;
  Harness harness(objective, HarnessOptions{});
  Summary s = MakeOptimiser(GetParam())->Minimise(harness, 0);
  EXPECT_TRUE(s.succeeded()) << s.FullReport();
  for (const HistoryRow& row : s.history.rows) {
    ASSERT_GE(row.x[0], -2e-3 * (1.0 + 1e-12)) << "evaluation " << row.index;
  }
  // The final iterate (the last point evaluated that is not a probe) sits on the bound. The
  // harness's best point does not count bound violations as infeasible, so Summary.x_best is a
  // held point 2e-3 below the bound with a lower f: reported to the harness owner.
  const HistoryRow* last = nullptr;
  for (const HistoryRow& row : s.history.rows) {
    if (row.kind != EvaluationKind::kGradientProbe) last = &row;
  }
  ASSERT_NE(last, nullptr);
  EXPECT_NEAR(last->x[0], 0.0, 1e-6);
  EXPECT_NEAR(last->f, 1.0, 2e-6);
}

// Without the rule LFOPC's trajectory does go further below (so the test above can fail; the
// Dynamic-Q subproblem treats the bound exactly and needs no rule here).
TEST(BoundRuleOff, LfopcGoesFurtherBelow) {
  BelowBound objective;
  Harness harness(objective, HarnessOptions{});
  auto optimiser = MakeOptimiser("lfopc");
  optimiser->SetOption("bound_rule", "false");
  Summary s = optimiser->Minimise(harness, 0);
  double lowest = 0.0;
  for (const HistoryRow& row : s.history.rows) lowest = std::min(lowest, row.x[0]);
  EXPECT_LT(lowest, -2e-3);
}

INSTANTIATE_TEST_SUITE_P(Both, BoundRule, ::testing::Values("lfopc", "dynamic-q"),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           return p.param == "lfopc" ? std::string("lfopc")
                                                     : std::string("dynamic_q");
                         });

}  // namespace
}  // namespace vsopt::optimisers

#include "optimisers/harness.hpp"
#include "optimisers/problems/problems.hpp"

namespace vsopt::optimisers {
namespace {

// The shared tolerances end LFOPC's phases: looser ones stop it sooner, on them. (At their
// defaults the problem table passes: problem_table_test.cpp, optimisers/README.md.)
TEST(Lfopc, SharedTolerancesEndThePhasesSooner) {
  const auto problem = problems::MakeProblem("hs035");
  HarnessOptions loose;
  loose.stopping.x_tolerance_rel = 1e-2;
  loose.stopping.f_tolerance_rel = 1e-3;
  Harness harness(*problem, loose);
  const Summary s = MakeOptimiser("lfopc")->Minimise(harness, 0);
  EXPECT_EQ(s.status, Termination::kXTolerance) << s.BriefReport();
  EXPECT_NE(s.message.find("stopped on relative tolerances"), std::string::npos) << s.message;
  Harness plain_harness(*problem, HarnessOptions{});
  const Summary plain = MakeOptimiser("lfopc")->Minimise(plain_harness, 0);
  EXPECT_LT(s.n_evaluations, plain.n_evaluations);
  EXPECT_NEAR(s.f_best, 1.0 / 9.0, 1e-2);  // HS 35: f* = 1/9
}

// A run stopped by the budget says so (it once reported the f target, whatever stopped it).
class StoppedByTheBudget : public ::testing::TestWithParam<std::string> {};

TEST_P(StoppedByTheBudget, ReportsMaxEvaluations) {
  const auto problem = problems::MakeProblem("rosenbrock10");
  HarnessOptions options;
  options.stopping.max_evaluations = 15;
  Harness harness(*problem, options);
  const Summary s = MakeOptimiser(GetParam())->Minimise(harness, 0);
  EXPECT_EQ(s.status, Termination::kMaxEvaluations) << s.BriefReport();
  EXPECT_LE(s.n_evaluations, 15);
}

INSTANTIATE_TEST_SUITE_P(Both, StoppedByTheBudget, ::testing::Values("lfopc", "dynamic-q"),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           return p.param == "lfopc" ? std::string("lfopc")
                                                     : std::string("dynamic_q");
                         });

}  // namespace
}  // namespace vsopt::optimisers
