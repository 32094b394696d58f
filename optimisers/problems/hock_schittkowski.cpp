// Hock and Schittkowski, "Test examples for nonlinear programming codes", Lecture Notes in
// Economics and Mathematical Systems 187, Springer (1981): the rows of docs/test_problems.md.
// HS constraints g(x) >= 0 are entered as -g(x) <= 0. Where the published x0 lies outside the
// bounds (hs002, hs021, hs065) it is projected onto them, since the harness needs a start inside.
#include <cmath>
#include <numbers>
#include <type_traits>

#include "optimisers/problems/analytic.hpp"

namespace vsopt::optimisers::problems {

namespace {

constexpr double kInf = kInfinity;
constexpr auto kIneq = ConstraintKind::kInequality;
constexpr auto kEq = ConstraintKind::kEquality;

template <class T>
T Sq(const T& t) {
  return t * t;
}

KnownOptimum Hs(int number, double f, std::vector<double> x) {
  return {f, std::move(x), "Hock and Schittkowski (1981), problem " + std::to_string(number), {}};
}

// 100 (x2 - x1^2)^2 + (1 - x1)^2 as residuals.
struct RosenbrockResiduals {
  template <class T>
  void operator()(const std::vector<T>& x, std::vector<T>& r) const {
    r[0] = 10.0 * (x[1] - x[0] * x[0]);
    r[1] = 1.0 - x[0];
  }
};
struct RosenbrockValue {
  template <class T, class C>
  void operator()(const std::vector<T>& x, T& f, C&) const {
    f = 100.0 * Sq<T>(x[1] - x[0] * x[0]) + Sq<T>(1.0 - x[0]);
  }
};

// Wood's function (hs038): residuals of More, Garbow and Hillstrom (1981), problem 14.
struct WoodResiduals {
  template <class T>
  void operator()(const std::vector<T>& x, std::vector<T>& r) const {
    r[0] = 10.0 * (x[1] - x[0] * x[0]);
    r[1] = 1.0 - x[0];
    r[2] = std::sqrt(90.0) * (x[3] - x[2] * x[2]);
    r[3] = 1.0 - x[2];
    r[4] = std::sqrt(10.0) * (x[1] + x[3] - 2.0);
    r[5] = (x[1] - x[3]) / std::sqrt(10.0);
  }
};

}  // namespace

struct WoodValue {
  template <class T, class C>
  void operator()(const std::vector<T>& x, T& f, C&) const {
    f = 100.0 * Sq<T>(x[1] - x[0] * x[0]) + Sq<T>(1.0 - x[0]) + 90.0 * Sq<T>(x[3] - x[2] * x[2]) +
        Sq<T>(1.0 - x[2]) + 10.1 * (Sq<T>(x[1] - 1.0) + Sq<T>(x[3] - 1.0)) +
        19.8 * (x[1] - 1.0) * (x[3] - 1.0);
  }
};
ProblemEntry WoodEntry(ProblemSpec spec) {
  return Entry(std::move(spec), WoodValue{}, WoodResiduals{});
}

std::vector<ProblemEntry> HockSchittkowskiProblems() {
  using std::numbers::pi;
  const double r3 = std::sqrt(3.0);
  std::vector<ProblemEntry> out;

  out.push_back(Entry({"hs001",
                       "HS 1: Rosenbrock, 2 variables, x2 >= -1.5",
                       Vars({{-kInf, kInf, -2.0}, {-1.5, kInf, 1.0}}),
                       {},
                       Hs(1, 0.0, {1.0, 1.0}),
                       2},
                      RosenbrockValue{}, RosenbrockResiduals{}));
  {
    // x* = (2a cos(arccos(1/b)/3), 1.5), a = sqrt(598/1200), b = 400 a^3 (HS 1981, p. 25): the
    // largest root of df/dx1 = 0 on the bound x2 = 1.5, i.e. of 400 x1^3 - 598 x1 - 2 = 0.
    // Its smallest root, 2a cos((arccos(1/b) + 2 pi)/3) = -1.2210, is the other local solution:
    // a KKT point with multiplier df/dx2 = 200 (1.5 - x1^2) = 1.8 > 0, behind a ridge of f = 226 at
    // x1 = 0 on the bound. Local methods from the published start (-2, 1) reach either one.
    const double a = std::sqrt(598.0 / 1200.0), b = 400.0 * a * a * a;
    const double theta = std::acos(1.0 / b);
    KnownOptimum optimum = Hs(2, 0.0504261879, {2.0 * a * std::cos(theta / 3.0), 1.5});
    const double x1_local = 2.0 * a * std::cos((theta + 2.0 * std::numbers::pi) / 3.0);
    optimum.other_local_solutions.push_back(
        {100.0 * Sq(1.5 - x1_local * x1_local) + Sq(1.0 - x1_local),
         {x1_local, 1.5},
         "a KKT point on the bound x2 = 1.5 (multiplier 1.8), behind a ridge of f = 226 at x1 = "
         "0"});
    out.push_back(Entry({"hs002",
                         "HS 2: Rosenbrock, 2 variables, x2 >= 1.5 (active)",
                         Vars({{-kInf, kInf, -2.0}, {1.5, kInf, 1.5}}),
                         {},
                         std::move(optimum),
                         2},
                        RosenbrockValue{}, RosenbrockResiduals{}));
  }
  out.push_back(Entry({"hs003",
                       "HS 3: 2 variables, badly scaled, x2 >= 0",
                       Vars({{-kInf, kInf, 10.0}, {0.0, kInf, 1.0}}),
                       {},
                       Hs(3, 0.0, {0.0, 0.0})},
                      [](const auto& x, auto& f, auto&) {
                        using T = std::decay_t<decltype(f)>;
                        f = x[1] + 1e-5 * Sq<T>(x[1] - x[0]);
                      }));
  out.push_back(Entry({"hs004",
                       "HS 4: 2 variables, cubic, bounds active",
                       Vars({{1.0, kInf, 1.125}, {0.0, kInf, 0.125}}),
                       {},
                       Hs(4, 8.0 / 3.0, {1.0, 0.0})},
                      [](const auto& x, auto& f, auto&) {
                        using T = std::decay_t<decltype(f)>;
                        const T s = x[0] + 1.0;
                        f = s * s * s / 3.0 + x[1];
                      }));
  out.push_back(Entry({"hs005",
                       "HS 5: 2 variables, trigonometric, bounds",
                       Vars({{-1.5, 4.0, 0.0}, {-3.0, 3.0, 0.0}}),
                       {},
                       Hs(5, -r3 / 2.0 - pi / 3.0, {0.5 - pi / 3.0, -0.5 - pi / 3.0})},
                      [](const auto& x, auto& f, auto&) {
                        using T = std::decay_t<decltype(f)>;
                        using std::sin;
                        f = sin(T(x[0] + x[1])) + Sq<T>(x[0] - x[1]) - 1.5 * x[0] + 2.5 * x[1] +
                            1.0;
                      }));
  out.push_back(Entry(
      {"hs006", "HS 6: 2 variables, 1 equality", Vars({{-kInf, kInf, -1.2}, {-kInf, kInf, 1.0}}),
       Cons({kEq}), Hs(6, 0.0, {1.0, 1.0}), 1},
      [](const auto& x, auto& f, auto& c) {
        using T = std::decay_t<decltype(f)>;
        f = Sq<T>(1.0 - x[0]);
        c[0] = 10.0 * (x[1] - x[0] * x[0]);
      },
      [](const auto& x, auto& r) { r[0] = 1.0 - x[0]; }));
  out.push_back(
      Entry({"hs007", "HS 7: 2 variables, 1 equality, logarithmic",
             Vars({{-kInf, kInf, 2.0}, {-kInf, kInf, 2.0}}), Cons({kEq}), Hs(7, -r3, {0.0, r3})},
            [](const auto& x, auto& f, auto& c) {
              using T = std::decay_t<decltype(f)>;
              using std::log;
              const T q = 1.0 + x[0] * x[0];
              f = log(q) - x[1];
              c[0] = q * q + x[1] * x[1] - 4.0;
            }));
  out.push_back(Entry(
      {"hs010", "HS 10: 2 variables, linear objective, 1 inequality",
       Vars({{-kInf, kInf, -10.0}, {-kInf, kInf, 10.0}}), Cons({kIneq}), Hs(10, -1.0, {0.0, 1.0})},
      [](const auto& x, auto& f, auto& c) {
        f = x[0] - x[1];
        c[0] = 3.0 * x[0] * x[0] - 2.0 * x[0] * x[1] + x[1] * x[1] - 1.0;
      }));
  {
    // x* from HS (1981), problem 11: a = (7.5 sqrt(6) + sqrt(338.5))^(1/3).
    const double a = std::cbrt(7.5 * std::sqrt(6.0) + std::sqrt(338.5));
    out.push_back(Entry({"hs011", "HS 11: 2 variables, 1 inequality",
                         Vars({{-kInf, kInf, 4.9}, {-kInf, kInf, 0.1}}), Cons({kIneq}),
                         Hs(11, -8.498464223,
                            {(a - 1.0 / a) / std::sqrt(6.0), (a * a - 2.0 + 1.0 / (a * a)) / 6.0})},
                        [](const auto& x, auto& f, auto& c) {
                          using T = std::decay_t<decltype(f)>;
                          f = Sq<T>(x[0] - 5.0) + x[1] * x[1] - 25.0;
                          c[0] = x[0] * x[0] - x[1];
                        }));
  }
  out.push_back(Entry(
      {"hs012", "HS 12: 2 variables, quadratic, 1 inequality (ellipse)",
       Vars({{-kInf, kInf, 0.0}, {-kInf, kInf, 0.0}}), Cons({kIneq}), Hs(12, -30.0, {2.0, 3.0})},
      [](const auto& x, auto& f, auto& c) {
        f = 0.5 * x[0] * x[0] + x[1] * x[1] - x[0] * x[1] - 7.0 * x[0] - 7.0 * x[1];
        c[0] = 4.0 * x[0] * x[0] + x[1] * x[1] - 25.0;
      }));
  {
    const double r7 = std::sqrt(7.0);
    out.push_back(Entry({"hs014", "HS 14: 2 variables, 1 equality, 1 inequality",
                         Vars({{-kInf, kInf, 2.0}, {-kInf, kInf, 2.0}}), Cons({kEq, kIneq}),
                         Hs(14, 9.0 - 2.875 * r7, {0.5 * (r7 - 1.0), 0.25 * (r7 + 1.0)})},
                        [](const auto& x, auto& f, auto& c) {
                          using T = std::decay_t<decltype(f)>;
                          f = Sq<T>(x[0] - 2.0) + Sq<T>(x[1] - 1.0);
                          c[0] = x[0] - 2.0 * x[1] + 1.0;
                          c[1] = 0.25 * x[0] * x[0] + x[1] * x[1] - 1.0;
                        }));
  }
  out.push_back(Entry(
      {"hs015", "HS 15: Rosenbrock, 2 inequalities, x1 <= 0.5",
       Vars({{-kInf, 0.5, -2.0}, {-kInf, kInf, 1.0}}), Cons({kIneq, kIneq}),
       Hs(15, 306.5, {0.5, 2.0}), 2},
      [](const auto& x, auto& f, auto& c) {
        RosenbrockValue{}(x, f, c);
        c[0] = 1.0 - x[0] * x[1];
        c[1] = -x[0] - x[1] * x[1];
      },
      RosenbrockResiduals{}));
  out.push_back(Entry(
      {"hs021", "HS 21: 2 variables, quadratic, 1 linear inequality, bounds",
       Vars({{2.0, 50.0, 2.0}, {-50.0, 50.0, -1.0}}), Cons({kIneq}), Hs(21, -99.96, {2.0, 0.0})},
      [](const auto& x, auto& f, auto& c) {
        f = 0.01 * x[0] * x[0] + x[1] * x[1] - 100.0;
        c[0] = -10.0 * x[0] + x[1] + 10.0;
      }));
  out.push_back(Entry({"hs023", "HS 23: 2 variables, 5 inequalities, bounds",
                       Vars({{-50.0, 50.0, 3.0}, {-50.0, 50.0, 1.0}}),
                       Cons({kIneq, kIneq, kIneq, kIneq, kIneq}), Hs(23, 2.0, {1.0, 1.0})},
                      [](const auto& x, auto& f, auto& c) {
                        f = x[0] * x[0] + x[1] * x[1];
                        c[0] = -(x[0] + x[1] - 1.0);
                        c[1] = -(x[0] * x[0] + x[1] * x[1] - 1.0);
                        c[2] = -(9.0 * x[0] * x[0] + x[1] * x[1] - 9.0);
                        c[3] = -(x[0] * x[0] - x[1]);
                        c[4] = -(x[1] * x[1] - x[0]);
                      }));
  out.push_back(Entry({"hs024", "HS 24: 2 variables, 3 linear inequalities, x >= 0",
                       Vars({{0.0, kInf, 1.0}, {0.0, kInf, 0.5}}), Cons({kIneq, kIneq, kIneq}),
                       Hs(24, -1.0, {3.0, r3})},
                      [](const auto& x, auto& f, auto& c) {
                        using T = std::decay_t<decltype(f)>;
                        const double s3 = std::sqrt(3.0);
                        f = (Sq<T>(x[0] - 3.0) - 9.0) * x[1] * x[1] * x[1] / (27.0 * s3);
                        c[0] = -(x[0] / s3 - x[1]);
                        c[1] = -(x[0] + s3 * x[1]);
                        c[2] = -(6.0 - x[0] - s3 * x[1]);
                      }));
  out.push_back(Entry({"hs026", "HS 26: 3 variables, 1 equality",
                       Vars({{-kInf, kInf, -2.6}, {-kInf, kInf, 2.0}, {-kInf, kInf, 2.0}}),
                       Cons({kEq}), Hs(26, 0.0, {1.0, 1.0, 1.0})},
                      [](const auto& x, auto& f, auto& c) {
                        using T = std::decay_t<decltype(f)>;
                        f = Sq<T>(x[0] - x[1]) + Sq<T>(Sq<T>(x[1] - x[2]));
                        c[0] = (1.0 + x[1] * x[1]) * x[0] + Sq<T>(Sq<T>(x[2])) - 3.0;
                      }));
  out.push_back(Entry(
      {"hs027", "HS 27: 3 variables, 1 equality",
       Vars({{-kInf, kInf, 2.0}, {-kInf, kInf, 2.0}, {-kInf, kInf, 2.0}}), Cons({kEq}),
       Hs(27, 0.04, {-1.0, 1.0, 0.0}), 2},
      [](const auto& x, auto& f, auto& c) {
        using T = std::decay_t<decltype(f)>;
        f = 0.01 * Sq<T>(x[0] - 1.0) + Sq<T>(x[1] - x[0] * x[0]);
        c[0] = x[0] + x[2] * x[2] + 1.0;
      },
      [](const auto& x, auto& r) {
        r[0] = 0.1 * (x[0] - 1.0);
        r[1] = x[1] - x[0] * x[0];
      }));
  out.push_back(Entry(
      {"hs028", "HS 28: 3 variables, 1 linear equality",
       Vars({{-kInf, kInf, -4.0}, {-kInf, kInf, 1.0}, {-kInf, kInf, 1.0}}), Cons({kEq}),
       Hs(28, 0.0, {0.5, -0.5, 0.5}), 2},
      [](const auto& x, auto& f, auto& c) {
        using T = std::decay_t<decltype(f)>;
        f = Sq<T>(x[0] + x[1]) + Sq<T>(x[1] + x[2]);
        c[0] = x[0] + 2.0 * x[1] + 3.0 * x[2] - 1.0;
      },
      [](const auto& x, auto& r) {
        r[0] = x[0] + x[1];
        r[1] = x[1] + x[2];
      }));
  out.push_back(Entry({"hs035", "HS 35: 3 variables, quadratic, 1 linear inequality, x >= 0",
                       Vars({{0.0, kInf, 0.5}, {0.0, kInf, 0.5}, {0.0, kInf, 0.5}}), Cons({kIneq}),
                       Hs(35, 1.0 / 9.0, {4.0 / 3.0, 7.0 / 9.0, 4.0 / 9.0})},
                      [](const auto& x, auto& f, auto& c) {
                        f = 9.0 - 8.0 * x[0] - 6.0 * x[1] - 4.0 * x[2] + 2.0 * x[0] * x[0] +
                            2.0 * x[1] * x[1] + x[2] * x[2] + 2.0 * x[0] * x[1] + 2.0 * x[0] * x[2];
                        c[0] = x[0] + x[1] + 2.0 * x[2] - 3.0;
                      }));
  out.push_back(WoodEntry(
      {"hs038",
       "HS 38: Wood's function, 4 variables, -10 <= x <= 10",
       Vars({{-10.0, 10.0, -3.0}, {-10.0, 10.0, -1.0}, {-10.0, 10.0, -3.0}, {-10.0, 10.0, -1.0}}),
       {},
       Hs(38, 0.0, {1.0, 1.0, 1.0, 1.0}),
       6}));
  out.push_back(Entry(
      {"hs043", "HS 43: Rosen-Suzuki, 4 variables, 3 inequalities",
       Vars({{-kInf, kInf, 0.0}, {-kInf, kInf, 0.0}, {-kInf, kInf, 0.0}, {-kInf, kInf, 0.0}}),
       Cons({kIneq, kIneq, kIneq}), Hs(43, -44.0, {0.0, 1.0, 2.0, -1.0})},
      [](const auto& x, auto& f, auto& c) {
        f = x[0] * x[0] + x[1] * x[1] + 2.0 * x[2] * x[2] + x[3] * x[3] - 5.0 * x[0] - 5.0 * x[1] -
            21.0 * x[2] + 7.0 * x[3];
        c[0] = -(8.0 - x[0] * x[0] - x[1] * x[1] - x[2] * x[2] - x[3] * x[3] - x[0] + x[1] - x[2] +
                 x[3]);
        c[1] = -(10.0 - x[0] * x[0] - 2.0 * x[1] * x[1] - x[2] * x[2] - 2.0 * x[3] * x[3] + x[0] +
                 x[3]);
        c[2] = -(5.0 - 2.0 * x[0] * x[0] - x[1] * x[1] - x[2] * x[2] - 2.0 * x[0] + x[1] + x[3]);
      }));
  out.push_back(Entry(
      {"hs065", "HS 65: 3 variables, 1 inequality (sphere), bounds",
       Vars({{-4.5, 4.5, -4.5}, {-4.5, 4.5, 4.5}, {-5.0, 5.0, 0.0}}), Cons({kIneq}),
       Hs(65, 0.9535288567, {3.650461821, 3.650461821, 4.620417557}), 3},
      [](const auto& x, auto& f, auto& c) {
        using T = std::decay_t<decltype(f)>;
        f = Sq<T>(x[0] - x[1]) + Sq<T>(x[0] + x[1] - 10.0) / 9.0 + Sq<T>(x[2] - 5.0);
        c[0] = -(48.0 - x[0] * x[0] - x[1] * x[1] - x[2] * x[2]);
      },
      [](const auto& x, auto& r) {
        r[0] = x[0] - x[1];
        r[1] = (x[0] + x[1] - 10.0) / 3.0;
        r[2] = x[2] - 5.0;
      }));
  out.push_back(
      Entry({"hs071", "HS 71: 4 variables, 1 inequality, 1 equality, 1 <= x <= 5",
             Vars({{1.0, 5.0, 1.0}, {1.0, 5.0, 5.0}, {1.0, 5.0, 5.0}, {1.0, 5.0, 1.0}}),
             Cons({kIneq, kEq}), Hs(71, 17.0140173, {1.0, 4.7429994, 3.8211503, 1.3794082})},
            [](const auto& x, auto& f, auto& c) {
              f = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
              c[0] = -(x[0] * x[1] * x[2] * x[3] - 25.0);
              c[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] - 40.0;
            }));
  // The exact optimum (3/11, 23/11, 0, 6/11), f* = -103/22, agrees with the published digits.
  out.push_back(
      Entry({"hs076", "HS 76: 4 variables, quadratic, 3 linear inequalities, x >= 0",
             Vars({{0.0, kInf, 0.5}, {0.0, kInf, 0.5}, {0.0, kInf, 0.5}, {0.0, kInf, 0.5}}),
             Cons({kIneq, kIneq, kIneq}),
             Hs(76, -4.681818181, {3.0 / 11.0, 23.0 / 11.0, 0.0, 6.0 / 11.0})},
            [](const auto& x, auto& f, auto& c) {
              f = x[0] * x[0] + 0.5 * x[1] * x[1] + x[2] * x[2] + 0.5 * x[3] * x[3] - x[0] * x[2] +
                  x[2] * x[3] - x[0] - 3.0 * x[1] + x[2] - x[3];
              c[0] = -(5.0 - x[0] - 2.0 * x[1] - x[2] - x[3]);
              c[1] = -(4.0 - 3.0 * x[0] - x[1] - 2.0 * x[2] + x[3]);
              c[2] = -(x[1] + 4.0 * x[2] - 1.5);
            }));
  out.push_back(
      Entry({"hs100", "HS 100: 7 variables, 4 inequalities",
             Vars({{-kInf, kInf, 1.0},
                   {-kInf, kInf, 2.0},
                   {-kInf, kInf, 0.0},
                   {-kInf, kInf, 4.0},
                   {-kInf, kInf, 0.0},
                   {-kInf, kInf, 1.0},
                   {-kInf, kInf, 1.0}}),
             Cons({kIneq, kIneq, kIneq, kIneq}),
             Hs(100, 680.6300573,
                {2.330499, 1.951372, -0.4775414, 4.365726, -0.6244870, 1.038131, 1.594227})},
            [](const auto& x, auto& f, auto& c) {
              using T = std::decay_t<decltype(f)>;
              const T x3sq = x[2] * x[2], x5cube = x[4] * x[4] * x[4];
              f = Sq<T>(x[0] - 10.0) + 5.0 * Sq<T>(x[1] - 12.0) + x3sq * x3sq +
                  3.0 * Sq<T>(x[3] - 11.0) + 10.0 * x5cube * x5cube + 7.0 * x[5] * x[5] +
                  Sq<T>(x[6] * x[6]) - 4.0 * x[5] * x[6] - 10.0 * x[5] - 8.0 * x[6];
              c[0] = -(127.0 - 2.0 * x[0] * x[0] - 3.0 * Sq<T>(x[1] * x[1]) - x[2] -
                       4.0 * x[3] * x[3] - 5.0 * x[4]);
              c[1] = -(282.0 - 7.0 * x[0] - 3.0 * x[1] - 10.0 * x3sq - x[3] + x[4]);
              c[2] = -(196.0 - 23.0 * x[0] - x[1] * x[1] - 6.0 * x[5] * x[5] + 8.0 * x[6]);
              c[3] = -(-4.0 * x[0] * x[0] - x[1] * x[1] + 3.0 * x[0] * x[1] - 2.0 * x3sq -
                       5.0 * x[5] + 11.0 * x[6]);
            }));
  return out;
}

}  // namespace vsopt::optimisers::problems
