// The unconstrained classics of docs/test_problems.md: Rosenbrock in 2 and 10 variables, an
// ill-conditioned quadratic and Wood's function.
#include <cmath>
#include <type_traits>

#include "optimisers/problems/analytic.hpp"

namespace vsopt::optimisers::problems {

namespace {

constexpr double kInf = kInfinity;

// The chained Rosenbrock function sum_i 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2 (Rosenbrock,
// 1960; the n-variable form of SciPy's rosen), as its 2 (n - 1) residuals.
struct ChainedRosenbrockResiduals {
  template <class T>
  void operator()(const std::vector<T>& x, std::vector<T>& r) const {
    for (std::size_t i = 0; i + 1 < x.size(); ++i) {
      r[2 * i] = 10.0 * (x[i + 1] - x[i] * x[i]);
      r[2 * i + 1] = 1.0 - x[i];
    }
  }
};
struct ChainedRosenbrockValue {
  template <class T, class C>
  void operator()(const std::vector<T>& x, T& f, C&) const {
    f = T(0.0);
    for (std::size_t i = 0; i + 1 < x.size(); ++i) {
      const T a = x[i + 1] - x[i] * x[i];
      const T b = 1.0 - x[i];
      f += 100.0 * a * a + b * b;
    }
  }
};

ProblemEntry Rosenbrock(int n) {
  std::vector<std::array<double, 3>> v;
  for (int i = 0; i < n; ++i) v.push_back({-kInf, kInf, i % 2 == 0 ? -1.2 : 1.0});
  const std::string name = "rosenbrock" + std::to_string(n);
  return Entry(
      {name,
       "Rosenbrock's function, chained form, " + std::to_string(n) +
           " variables from (-1.2, 1, ...)",
       Vars(v),
       {},
       {0.0, std::vector<double>(static_cast<std::size_t>(n), 1.0), "Rosenbrock (1960)", {}},
       static_cast<std::size_t>(2 * (n - 1))},
      ChainedRosenbrockValue{}, ChainedRosenbrockResiduals{});
}

// f = 1/2 sum_i lambda_i (x_i - 1)^2 with lambda_i log-spaced from 1 to 1e3: the Hessian's
// condition number is exactly 1e3. Ten variables from 0.
constexpr int kQuadraticN = 10;
double QuadraticLambda(std::size_t i) {
  return std::pow(10.0, 3.0 * static_cast<double>(i) / (kQuadraticN - 1));
}
struct QuadraticValue {
  template <class T, class C>
  void operator()(const std::vector<T>& x, T& f, C&) const {
    f = T(0.0);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const T d = x[i] - 1.0;
      f += 0.5 * QuadraticLambda(i) * d * d;
    }
  }
};
struct QuadraticResiduals {
  template <class T>
  void operator()(const std::vector<T>& x, std::vector<T>& r) const {
    for (std::size_t i = 0; i < x.size(); ++i)
      r[i] = std::sqrt(0.5 * QuadraticLambda(i)) * (x[i] - 1.0);
  }
};

}  // namespace

std::vector<ProblemEntry> ClassicProblems() {
  std::vector<ProblemEntry> out;
  out.push_back(Rosenbrock(2));
  out.push_back(Rosenbrock(10));
  out.push_back(Entry({"quadratic1e3",
                       "convex quadratic, 10 variables, Hessian condition number 1e3, from 0",
                       Vars(std::vector<std::array<double, 3>>(kQuadraticN, {-kInf, kInf, 0.0})),
                       {},
                       {0.0, std::vector<double>(kQuadraticN, 1.0), "closed form", {}},
                       kQuadraticN},
                      QuadraticValue{}, QuadraticResiduals{}));
  out.push_back(WoodEntry(
      {"wood",
       "Wood's function (hs038 without bounds), 4 variables",
       Vars({{-kInf, kInf, -3.0}, {-kInf, kInf, -1.0}, {-kInf, kInf, -3.0}, {-kInf, kInf, -1.0}}),
       {},
       {0.0,
        {1.0, 1.0, 1.0, 1.0},
        "Colville (1968); More, Garbow and Hillstrom (1981), problem 14",
        {}},
       6}));
  return out;
}

}  // namespace vsopt::optimisers::problems
