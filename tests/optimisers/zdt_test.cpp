// zdt1, zdt2, zdt3 (optimisers/problems/zdt.cpp) against pagmo2's independent implementation
// (pagmo::zdt, the same paper: Zitzler, Deb and Thiele 2000), their known fronts against the
// closed forms of the paper's g = 1, and the harness's record of several objectives.
#include <gtest/gtest.h>

#include <cmath>
#include <pagmo/problems/zdt.hpp>
#include <pagmo/utils/hypervolume.hpp>
#include <random>

#include "optimisers/harness.hpp"
#include "optimisers/problems/analytic.hpp"
#include "optimisers/problems/problems.hpp"

namespace vsopt::optimisers {
namespace {

using problems::MakeProblem;

TEST(Zdt, ObjectivesAreThoseOfPagmosImplementation) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (unsigned k = 1; k <= 3; ++k) {
    SCOPED_TRACE("zdt" + std::to_string(k));
    const std::unique_ptr<Objective> p = MakeProblem("zdt" + std::to_string(k));
    const pagmo::zdt reference(k, 30);
    ASSERT_EQ(p->dimension(), 30u);
    ASSERT_TRUE(p->multi_objective());
    EXPECT_EQ(p->objective_names(), (std::vector<std::string>{"f1", "f2"}));
    EXPECT_TRUE(p->constraints().empty());
    const auto [lower, upper] = reference.get_bounds();
    for (std::size_t i = 0; i < 30; ++i) {
      EXPECT_EQ(p->variables()[i].lower, lower[i]);
      EXPECT_EQ(p->variables()[i].upper, upper[i]);
    }
    for (int trial = 0; trial < 50; ++trial) {
      std::vector<double> x(30);
      for (double& xi : x) xi = unit(rng);
      if (trial == 0) std::fill(x.begin() + 1, x.end(), 0.0);  // on the front
      const Evaluation e = p->Evaluate(x);
      const pagmo::vector_double f = reference.fitness(x);
      ASSERT_EQ(e.objectives.size(), 2u);
      EXPECT_NEAR(e.objectives[0], f[0], 1e-15);
      EXPECT_NEAR(e.objectives[1], f[1], 1e-13 * std::max(1.0, std::abs(f[1])));
      EXPECT_EQ(e.value, e.objectives[0]);
    }
  }
}

// The front: g = 1 (x2..x30 = 0), f2 = h(f1, 1); ZDT1 1 - sqrt(f1), ZDT2 1 - f1^2. The
// hypervolume against (1.1, 1.1) is r2 - 1/3 + 0.11 and r2 - 2/3 + 0.11 in closed form; the
// integral that gives zdt3's agrees with those to 1e-6 and with itself at twice the pieces.
TEST(Zdt, KnownFrontsAndTheirHypervolumes) {
  const double closed[2] = {1.1 - 1.0 / 3.0 + 0.11, 1.1 - 2.0 / 3.0 + 0.11};
  for (int k = 1; k <= 3; ++k) {
    SCOPED_TRACE("zdt" + std::to_string(k));
    const std::unique_ptr<Objective> p = MakeProblem("zdt" + std::to_string(k));
    const std::optional<KnownFront> front = p->known_front();
    ASSERT_TRUE(front.has_value());
    EXPECT_EQ(front->reference_point, (std::vector<double>{1.1, 1.1}));
    EXPECT_EQ(p->reference_point(), front->reference_point);
    ASSERT_GT(front->points.size(), 100u);
    for (const std::vector<double>& point : front->points) {
      std::vector<double> x(30, 0.0);
      x[0] = point[0];
      const Evaluation e = p->Evaluate(x);
      EXPECT_NEAR(e.objectives[1], point[1], 1e-15);
      if (k == 1) {
        EXPECT_NEAR(point[1], 1.0 - std::sqrt(point[0]), 1e-15);
      }
      if (k == 2) {
        EXPECT_NEAR(point[1], 1.0 - point[0] * point[0], 1e-15);
      }
    }
    // Non-dominated: each point's f2 below every point's to its left.
    for (std::size_t i = 1; i < front->points.size(); ++i) {
      EXPECT_GT(front->points[i][0], front->points[i - 1][0]);
      EXPECT_LT(front->points[i][1], front->points[i - 1][1]);
    }
    if (k <= 2) {
      EXPECT_NEAR(front->hypervolume, closed[k - 1], 1e-15);
      EXPECT_NEAR(problems::ZdtEnvelopeHypervolume(k, 2'000'000), closed[k - 1], 1e-6);
    } else {
      EXPECT_NEAR(front->hypervolume, problems::ZdtEnvelopeHypervolume(k, 4'000'000), 1e-6);
      EXPECT_NEAR(front->hypervolume, 1.331763, 1e-6);  // docs/test_problems.md
    }
    // The 1001-point sample's hypervolume (pagmo's) is below the front's, by less than 2e-3.
    const double sampled = pagmo::hypervolume(front->points).compute({1.1, 1.1});
    EXPECT_LE(sampled, front->hypervolume + 1e-12);
    EXPECT_GT(sampled, front->hypervolume - 2e-3);
  }
}

TEST(Zdt, TheHarnessRecordsEveryObjective) {
  const std::unique_ptr<Objective> p = MakeProblem("zdt1");
  HarnessOptions options;
  options.threads = 1;
  Harness harness(*p, options);
  std::vector<double> x(30, 0.0);
  x[0] = 0.25;
  const PointValues v =
      harness.Evaluate(Eigen::Map<const Eigen::VectorXd>(x.data(), 30), EvaluationKind::kValue);
  ASSERT_EQ(v.objectives.size(), 2);
  EXPECT_EQ(v.objectives(0), 0.25);
  EXPECT_EQ(v.objectives(1), 0.5);  // 1 - sqrt(0.25)
  EXPECT_EQ(v.f, 0.25);
  const HistoryRow& row = harness.history().rows.at(0);
  EXPECT_EQ(row.objectives, (std::vector<double>{0.25, 0.5}));
  EXPECT_EQ(row.f, 0.25);
}

}  // namespace
}  // namespace vsopt::optimisers
