// Self-consistency of the analytic test problems against docs/test_problems.md (Hock and
// Schittkowski, 1981), typed here independently of the sources: dimensions, constraint kinds, x0,
// bounds, f* = f(x*), feasibility of x*, exact gradients against central differences, residuals.
#include "optimisers/problems/problems.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>

namespace vsopt::optimisers::problems {
namespace {

constexpr double kInf = kInfinity;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Row {
  std::string name;
  int n_ineq, n_eq;
  std::vector<double> x0, lower, upper;
  double f_star;
  double f_x0;  // f at x0 worked out by hand from the formula (NaN: not checked)
};

std::vector<double> Fill(int n, double v) {
  return std::vector<double>(static_cast<std::size_t>(n), v);
}

std::vector<Row> Table() {
  const double r3 = std::sqrt(3.0), pi = std::numbers::pi;
  return {
      {"hs001", 0, 0, {-2, 1}, {-kInf, -1.5}, {kInf, kInf}, 0.0, 909.0},
      // x0 (-2, 1) projected onto x2 >= 1.5.
      {"hs002", 0, 0, {-2, 1.5}, {-kInf, 1.5}, {kInf, kInf}, 0.0504261879, kNaN},
      {"hs003", 0, 0, {10, 1}, {-kInf, 0}, {kInf, kInf}, 0.0, 1.0 + 1e-5 * 81.0},
      {"hs004", 0, 0, {1.125, 0.125}, {1, 0}, {kInf, kInf}, 8.0 / 3.0, kNaN},
      {"hs005", 0, 0, {0, 0}, {-1.5, -3}, {4, 3}, -r3 / 2.0 - pi / 3.0, 1.0},
      {"hs006", 0, 1, {-1.2, 1}, {-kInf, -kInf}, {kInf, kInf}, 0.0, 4.84},
      {"hs007", 0, 1, {2, 2}, {-kInf, -kInf}, {kInf, kInf}, -r3, std::log(5.0) - 2.0},
      {"hs010", 1, 0, {-10, 10}, {-kInf, -kInf}, {kInf, kInf}, -1.0, -20.0},
      {"hs011", 1, 0, {4.9, 0.1}, {-kInf, -kInf}, {kInf, kInf}, -8.498464223, kNaN},
      {"hs012", 1, 0, {0, 0}, {-kInf, -kInf}, {kInf, kInf}, -30.0, 0.0},
      {"hs014", 1, 1, {2, 2}, {-kInf, -kInf}, {kInf, kInf}, 9.0 - 2.875 * std::sqrt(7.0), 1.0},
      {"hs015", 2, 0, {-2, 1}, {-kInf, -kInf}, {0.5, kInf}, 306.5, 909.0},
      // x0 (-1, -1) projected onto x1 >= 2.
      {"hs021", 1, 0, {2, -1}, {2, -50}, {50, 50}, -99.96, kNaN},
      {"hs023", 5, 0, {3, 1}, Fill(2, -50), Fill(2, 50), 2.0, 10.0},
      {"hs024", 3, 0, {1, 0.5}, {0, 0}, {kInf, kInf}, -1.0, kNaN},
      {"hs026", 0, 1, {-2.6, 2, 2}, Fill(3, -kInf), Fill(3, kInf), 0.0, 21.16},
      {"hs027", 0, 1, {2, 2, 2}, Fill(3, -kInf), Fill(3, kInf), 0.04, 4.01},
      {"hs028", 0, 1, {-4, 1, 1}, Fill(3, -kInf), Fill(3, kInf), 0.0, 13.0},
      {"hs035", 1, 0, {0.5, 0.5, 0.5}, Fill(3, 0), Fill(3, kInf), 1.0 / 9.0, 2.25},
      {"hs038", 0, 0, {-3, -1, -3, -1}, Fill(4, -10), Fill(4, 10), 0.0, 19192.0},
      {"hs043", 3, 0, Fill(4, 0), Fill(4, -kInf), Fill(4, kInf), -44.0, 0.0},
      // x0 (-5, 5, 0) projected onto |x1|, |x2| <= 4.5.
      {"hs065",
       1,
       0,
       {-4.5, 4.5, 0},
       {-4.5, -4.5, -5},
       {4.5, 4.5, 5},
       0.9535288567,
       81.0 + 100.0 / 9.0 + 25.0},
      {"hs071", 1, 1, {1, 5, 5, 1}, Fill(4, 1), Fill(4, 5), 17.0140173, 16.0},
      {"hs076", 3, 0, Fill(4, 0.5), Fill(4, 0), Fill(4, kInf), -4.681818181, -1.25},
      {"hs100", 4, 0, {1, 2, 0, 4, 0, 1, 1}, Fill(7, -kInf), Fill(7, kInf), 680.6300573, 714.0},
      {"rosenbrock2", 0, 0, {-1.2, 1}, Fill(2, -kInf), Fill(2, kInf), 0.0, 24.2},
      {"rosenbrock10",
       0,
       0,
       {-1.2, 1, -1.2, 1, -1.2, 1, -1.2, 1, -1.2, 1},
       Fill(10, -kInf),
       Fill(10, kInf),
       0.0,
       5.0 * 24.2 + 4.0 * (100.0 * std::pow(-1.2 - 1.0, 2) + 0.0)},
      {"quadratic1e3", 0, 0, Fill(10, 0), Fill(10, -kInf), Fill(10, kInf), 0.0, kNaN},
      {"wood", 0, 0, {-3, -1, -3, -1}, Fill(4, -kInf), Fill(4, kInf), 0.0, 19192.0},
  };
}

int Count(const Objective& p, ConstraintKind kind) {
  int n = 0;
  for (const auto& c : p.constraints()) n += c.kind == kind;
  return n;
}

double Violation(const Evaluation& e, const Objective& p) {
  double v = 0.0;
  for (std::size_t j = 0; j < e.constraints.size(); ++j) {
    const double c = e.constraints[j];
    v = std::max(v, p.constraints()[j].kind == ConstraintKind::kInequality ? c : std::abs(c));
  }
  return v;
}

TEST(Problems, ListMatchesTheTableAndNamesAreUnique) {
  const auto list = ListProblems();
  std::set<std::string> names;
  for (const auto& p : list) {
    EXPECT_TRUE(names.insert(p.name).second) << p.name;
    EXPECT_FALSE(p.description.empty()) << p.name;
  }
  std::set<std::string> expected;
  for (const Row& r : Table()) expected.insert(r.name);
  for (int k = 1; k <= 24; ++k)
    expected.insert(std::string(k < 10 ? "cec2006_g0" : "cec2006_g") + std::to_string(k));
  for (const char* zdt : {"zdt1", "zdt2", "zdt3"}) expected.insert(zdt);
  EXPECT_EQ(names, expected);
}

// The CEC 2006 set against the report (Liang et al. 2006, Table 1), typed here: variables,
// inequalities, equalities and f(x*); pagmo's best-known x* must give the published f* and be
// feasible to the session's equality tolerance 1e-4 (g20's best known point is not: no feasible
// point of g20 is known).
TEST(Problems, Cec2006AsPublished) {
  struct CecRow {
    int n, n_ineq, n_eq;
    double f_star;
  };
  const CecRow rows[24] = {{13, 9, 0, -15.0},          {20, 2, 0, -0.8036191042},
                           {10, 0, 1, -1.0005001},     {5, 6, 0, -30665.5386717834},
                           {4, 2, 3, 5126.4967140071}, {2, 2, 0, -6961.8138755802},
                           {10, 8, 0, 24.3062090681},  {2, 2, 0, -0.0958250415},
                           {7, 4, 0, 680.6300573745},  {8, 6, 0, 7049.2480205286},
                           {2, 0, 1, 0.7499},          {3, 1, 0, -1.0},
                           {5, 0, 3, 0.053941514},     {10, 0, 3, -47.7648884595},
                           {3, 0, 2, 961.7150222899},  {5, 38, 0, -1.9051552586},
                           {6, 0, 4, 8853.5396748064}, {9, 13, 0, -0.8660254038},
                           {15, 5, 0, 32.6555929502},  {24, 6, 14, 0.2049794002},
                           {7, 1, 5, 193.7245100697},  {22, 1, 19, 236.4309755040},
                           {9, 2, 4, -400.0551},       {2, 2, 0, -5.5080132716}};
  for (int k = 1; k <= 24; ++k) {
    const std::string name = std::string(k < 10 ? "cec2006_g0" : "cec2006_g") + std::to_string(k);
    SCOPED_TRACE(name);
    const CecRow& r = rows[k - 1];
    const auto p = MakeProblem(name);
    ASSERT_EQ(static_cast<int>(p->dimension()), r.n);
    EXPECT_EQ(Count(*p, ConstraintKind::kInequality), r.n_ineq);
    EXPECT_EQ(Count(*p, ConstraintKind::kEquality), r.n_eq);
    const auto known = p->known_optimum();
    ASSERT_TRUE(known.has_value());
    EXPECT_EQ(known->f, r.f_star);
    ASSERT_EQ(static_cast<int>(known->x.size()), r.n);
    const Evaluation e = p->Evaluate(known->x);
    std::printf("[cec2006] %s f(x*) = %.10g published %.10g relerr %.2e violation %.2e\n",
                name.c_str(), e.value, r.f_star,
                std::abs(e.value - r.f_star) / std::max(1.0, std::abs(r.f_star)), Violation(e, *p));
    EXPECT_LE(std::abs(e.value - r.f_star), 1e-4 * std::max(1.0, std::abs(r.f_star)));
    // The report's x* meet the equalities to its tolerance 1e-4 only (hence g03's f* < -1).
    if (k != 20) {
      EXPECT_LE(Violation(e, *p), 1e-4 * (1.0 + 1e-6));
    }
    for (std::size_t i = 0; i < known->x.size(); ++i) {
      EXPECT_GE(known->x[i], p->variables()[i].lower);
      EXPECT_LE(known->x[i], p->variables()[i].upper);
    }
  }
}

TEST(Problems, UnknownNameListsTheKnownOnes) {
  try {
    MakeProblem("hs999");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("hs999"), std::string::npos) << what;
    EXPECT_NE(what.find("hs071"), std::string::npos) << what;
    EXPECT_NE(what.find("rosenbrock10"), std::string::npos) << what;
  }
}

TEST(Problems, DimensionsConstraintsStartAndBoundsAsPublished) {
  for (const Row& r : Table()) {
    SCOPED_TRACE(r.name);
    const auto p = MakeProblem(r.name);
    ASSERT_EQ(p->dimension(), r.x0.size());
    EXPECT_EQ(p->name(), r.name);
    EXPECT_EQ(Count(*p, ConstraintKind::kInequality), r.n_ineq);
    EXPECT_EQ(Count(*p, ConstraintKind::kEquality), r.n_eq);
    EXPECT_TRUE(p->has_gradient());
    EXPECT_EQ(p->thread_safety(), ThreadSafety::kConcurrent);
    for (std::size_t i = 0; i < r.x0.size(); ++i) {
      EXPECT_EQ(p->variables()[i].initial, r.x0[i]) << i;
      EXPECT_EQ(p->variables()[i].lower, r.lower[i]) << i;
      EXPECT_EQ(p->variables()[i].upper, r.upper[i]) << i;
    }
    if (!std::isnan(r.f_x0)) {
      EXPECT_NEAR(p->Evaluate(r.x0).value, r.f_x0, 1e-12 * std::max(1.0, std::abs(r.f_x0)));
    }
  }
}

TEST(Problems, PublishedOptimumIsConsistent) {
  for (const Row& r : Table()) {
    SCOPED_TRACE(r.name);
    const auto p = MakeProblem(r.name);
    const auto opt = p->known_optimum();
    ASSERT_TRUE(opt.has_value());
    EXPECT_FALSE(opt->source.empty());
    // f* as typed from docs/test_problems.md, to its published digits.
    EXPECT_NEAR(opt->f, r.f_star, 1e-9 * std::max(1.0, std::abs(r.f_star)));
    ASSERT_EQ(opt->x.size(), p->dimension());
    const Evaluation e = p->Evaluate(opt->x);
    ASSERT_TRUE(e.ok);
    // x* is published to about 7 significant digits (hs071, hs100), so f(x*) agrees with f*
    // to about 1e-7 relative and the constraints hold to about 1e-6.
    EXPECT_NEAR(e.value, r.f_star, 2e-7 * std::max(1.0, std::abs(r.f_star)));
    EXPECT_LE(Violation(e, *p), 5e-6);
    for (std::size_t i = 0; i < opt->x.size(); ++i) {
      EXPECT_GE(opt->x[i], r.lower[i]);
      EXPECT_LE(opt->x[i], r.upper[i]);
    }
  }
}

// Central differences with h = 1e-5 max(1, |x|): truncation O(h^2 f''') plus rounding
// O(eps |f| / h), far below the tolerance for these smooth functions at moderate points.
void ExpectGradientMatches(const Objective& p, const std::vector<double>& x) {
  const Gradient g = p.EvaluateGradient(x);
  const Evaluation e0 = p.Evaluate(x);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double h = 1e-5 * std::max(1.0, std::abs(x[i]));
    std::vector<double> xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    const Evaluation ep = p.Evaluate(xp), em = p.Evaluate(xm);
    auto check = [&](double exact, double plus, double minus, double scale, const char* what) {
      const double fd = (plus - minus) / (2.0 * h);
      EXPECT_NEAR(exact, fd, 1e-6 * std::max(1.0, std::abs(scale)) + 1e-6 * std::abs(exact))
          << what << " d/dx" << i + 1;
    };
    check(g.value[i], ep.value, em.value, e0.value, "f");
    for (std::size_t j = 0; j < e0.constraints.size(); ++j) {
      check(g.constraints[j][i], ep.constraints[j], em.constraints[j], e0.constraints[j], "c");
    }
    for (std::size_t k = 0; k < e0.residuals.size(); ++k) {
      ASSERT_EQ(g.residuals.size(), e0.residuals.size());
      check(g.residuals[k][i], ep.residuals[k], em.residuals[k], e0.residuals[k], "r");
    }
  }
}

TEST(Problems, ExactGradientsMatchCentralDifferences) {
  for (const Row& r : Table()) {
    SCOPED_TRACE(r.name);
    const auto p = MakeProblem(r.name);
    ExpectGradientMatches(*p, r.x0);
    // A second, generic point (no zero coordinates, no symmetry), kept inside the bounds.
    std::vector<double> x = r.x0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      x[i] = std::clamp(x[i] + 0.3 + 0.17 * static_cast<double>(i), r.lower[i], r.upper[i]);
    }
    ExpectGradientMatches(*p, x);
  }
}

TEST(Problems, ResidualsSquareSumToTheObjective) {
  int with_residuals = 0;
  for (const Row& r : Table()) {
    SCOPED_TRACE(r.name);
    const auto p = MakeProblem(r.name);
    if (p->n_residuals() == 0) continue;
    ++with_residuals;
    for (double shift : {0.0, 0.37}) {
      std::vector<double> x = r.x0;
      for (double& xi : x) xi += shift;
      const Evaluation e = p->Evaluate(x);
      ASSERT_EQ(e.residuals.size(), p->n_residuals());
      double sum = 0.0;
      for (double ri : e.residuals) sum += ri * ri;
      EXPECT_NEAR(sum, e.value, 1e-12 * std::max(1.0, std::abs(e.value)));
    }
  }
  // Rosenbrock (3), hs001, hs002, hs015, wood, hs038, hs006, hs027, hs028, hs065, quadratic.
  EXPECT_GE(with_residuals, 12);
}

// hs002's other local solution: on the bound x2 = 1.5, df/dx1 = 400 x1^3 - 598 x1 - 2 (worked
// out by hand from 100 (x2 - x1^2)^2 + (1 - x1)^2); its negative root, found here by bisection
// independently of the trigonometric form in the source, is a KKT point with multiplier
// df/dx2 = 200 (1.5 - x1^2) > 0. Other HS 2 test sets give f = 4.9412294 at x1 = -1.22103.
TEST(Problems, Hs002OtherLocalSolutionIsAKktPoint) {
  const auto p = MakeProblem("hs002");
  const auto known = p->known_optimum();
  ASSERT_TRUE(known);
  ASSERT_EQ(known->other_local_solutions.size(), 1u);
  const LocalSolution& local = known->other_local_solutions[0];
  ASSERT_EQ(local.x.size(), 2u);

  auto slope = [](double x1) { return 400.0 * x1 * x1 * x1 - 598.0 * x1 - 2.0; };
  double lo = -1.5, hi = -1.0;  // slope(-1.5) < 0 < slope(-1.0)
  ASSERT_LT(slope(lo), 0.0);
  ASSERT_GT(slope(hi), 0.0);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (slope(mid) < 0.0 ? lo : hi) = mid;
  }
  EXPECT_NEAR(local.x[0], lo, 1e-12);
  EXPECT_EQ(local.x[1], 1.5);
  EXPECT_NEAR(local.x[0], -1.22103, 1e-5);
  EXPECT_NEAR(local.f, 4.9412294, 1e-7);

  const Evaluation e = p->Evaluate(local.x);
  EXPECT_NEAR(e.value, local.f, 1e-12);
  const Gradient g = p->EvaluateGradient(local.x);
  EXPECT_NEAR(g.value[0], 0.0, 1e-9);  // stationary along the bound
  EXPECT_NEAR(g.value[1], 200.0 * (1.5 - local.x[0] * local.x[0]), 1e-9);  // the multiplier
  EXPECT_GT(g.value[1], 1.0);
  // A minimum along the bound, not the ridge: d2f/dx1^2 = 1200 x1^2 - 598 > 0.
  EXPECT_GT(1200.0 * local.x[0] * local.x[0] - 598.0, 0.0);
}

}  // namespace
}  // namespace vsopt::optimisers::problems
