#pragma once
// Shared by the library-adapter tests: a recording wrapper around any objective (an independent
// evaluation counter, every x it sees, an exception on the k-th call), a scorer that re-evaluates
// f at the returned x (TEST_PROBLEMS.md), and a few Hock-Schittkowski rows with exact gradients.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "optimisers/harness.hpp"
#include "optimisers/objective.hpp"
#include "optimisers/optimiser.hpp"

namespace vsopt::optimisers::testing {

// An analytic problem given by lambdas; HS constraints g(x) >= 0 are entered already negated.
struct ProblemSpec {
  std::string name;
  std::vector<Variable> variables;
  std::vector<ConstraintInfo> constraints;
  std::function<double(const double*)> f;
  std::function<void(const double*, double*)> df;                            // n
  std::function<void(const double*, double*)> c;                             // m
  std::function<void(const double*, std::vector<std::vector<double>>*)> dc;  // m x n
  std::function<void(const double*, std::vector<double>*)> residuals;        // squares sum to f
  std::size_t n_residuals = 0;
  double f_star = 0.0;
};

class SpecObjective final : public Objective {
 public:
  explicit SpecObjective(ProblemSpec spec) : spec_(std::move(spec)) {}
  std::string name() const override { return spec_.name; }
  const std::vector<Variable>& variables() const override { return spec_.variables; }
  const std::vector<ConstraintInfo>& constraints() const override { return spec_.constraints; }
  bool has_gradient() const override { return true; }
  std::size_t n_residuals() const override { return spec_.n_residuals; }
  std::optional<KnownOptimum> known_optimum() const override {
    KnownOptimum k;
    k.f = spec_.f_star;
    k.source = "Hock and Schittkowski (1981), " + spec_.name;
    return k;
  }

 protected:
  Evaluation DoEvaluate(std::span<const double> x) const override {
    Evaluation e;
    e.value = spec_.f(x.data());
    e.constraints.resize(spec_.constraints.size());
    if (!e.constraints.empty()) spec_.c(x.data(), e.constraints.data());
    if (spec_.n_residuals > 0) spec_.residuals(x.data(), &e.residuals);
    return e;
  }
  Gradient DoEvaluateGradient(std::span<const double> x) const override {
    Gradient g;
    g.value.resize(x.size());
    spec_.df(x.data(), g.value.data());
    g.constraints.assign(spec_.constraints.size(), std::vector<double>(x.size()));
    if (!g.constraints.empty()) spec_.dc(x.data(), &g.constraints);
    return g;
  }

 private:
  ProblemSpec spec_;
};

inline Variable Var(std::string name, double lower, double upper, double initial) {
  Variable v;
  v.name = std::move(name);
  v.lower = lower;
  v.upper = upper;
  v.initial = initial;
  return v;
}

// Rows of TEST_PROBLEMS.md (Hock and Schittkowski 1981), with exact gradients.
inline std::unique_ptr<Objective> MakeTestProblem(const std::string& name) {
  const double inf = kInfinity;
  ProblemSpec p;
  p.name = name;
  if (name == "hs001") {
    p.variables = {Var("x1", -inf, inf, -2), Var("x2", -1.5, inf, 1)};
    p.f = [](const double* x) {
      return 100 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1 - x[0], 2);
    };
    p.df = [](const double* x, double* g) {
      g[0] = -400 * x[0] * (x[1] - x[0] * x[0]) - 2 * (1 - x[0]);
      g[1] = 200 * (x[1] - x[0] * x[0]);
    };
    p.n_residuals = 2;
    p.residuals = [](const double* x, std::vector<double>* r) {
      *r = {10 * (x[1] - x[0] * x[0]), 1 - x[0]};
    };
    p.f_star = 0.0;
  } else if (name == "hs004") {
    p.variables = {Var("x1", 1, inf, 1.125), Var("x2", 0, inf, 0.125)};
    p.f = [](const double* x) { return std::pow(x[0] + 1, 3) / 3 + x[1]; };
    p.df = [](const double* x, double* g) {
      g[0] = std::pow(x[0] + 1, 2);
      g[1] = 1;
    };
    p.f_star = 8.0 / 3.0;  // at the corner (1, 0) of the bounds
  } else if (name == "hs005") {
    p.variables = {Var("x1", -1.5, 4, 0), Var("x2", -3, 3, 0)};
    p.f = [](const double* x) {
      return std::sin(x[0] + x[1]) + std::pow(x[0] - x[1], 2) - 1.5 * x[0] + 2.5 * x[1] + 1;
    };
    p.df = [](const double* x, double* g) {
      g[0] = std::cos(x[0] + x[1]) + 2 * (x[0] - x[1]) - 1.5;
      g[1] = std::cos(x[0] + x[1]) - 2 * (x[0] - x[1]) + 2.5;
    };
    p.f_star = -std::sqrt(3.0) / 2 - M_PI / 3;
  } else if (name == "hs038") {
    p.variables = {Var("x1", -10, 10, -3), Var("x2", -10, 10, -1), Var("x3", -10, 10, -3),
                   Var("x4", -10, 10, -1)};
    p.f = [](const double* x) {
      return 100 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1 - x[0], 2) +
             90 * std::pow(x[3] - x[2] * x[2], 2) + std::pow(1 - x[2], 2) +
             10.1 * (std::pow(x[1] - 1, 2) + std::pow(x[3] - 1, 2)) +
             19.8 * (x[1] - 1) * (x[3] - 1);
    };
    p.df = [](const double* x, double* g) {
      g[0] = -400 * x[0] * (x[1] - x[0] * x[0]) - 2 * (1 - x[0]);
      g[1] = 200 * (x[1] - x[0] * x[0]) + 20.2 * (x[1] - 1) + 19.8 * (x[3] - 1);
      g[2] = -360 * x[2] * (x[3] - x[2] * x[2]) - 2 * (1 - x[2]);
      g[3] = 180 * (x[3] - x[2] * x[2]) + 20.2 * (x[3] - 1) + 19.8 * (x[1] - 1);
    };
    // 10.1(a^2 + b^2) + 19.8ab = 9.9(a + b)^2 + 0.2a^2 + 0.2b^2, so f is a sum of 7 squares.
    p.n_residuals = 7;
    p.residuals = [](const double* x, std::vector<double>* r) {
      const double a = x[1] - 1, b = x[3] - 1;
      *r = {10 * (x[1] - x[0] * x[0]),
            1 - x[0],
            std::sqrt(90.0) * (x[3] - x[2] * x[2]),
            1 - x[2],
            std::sqrt(9.9) * (a + b),
            std::sqrt(0.2) * a,
            std::sqrt(0.2) * b};
    };
    p.f_star = 0.0;
  } else if (name == "hs035") {
    p.variables = {Var("x1", 0, inf, 0.5), Var("x2", 0, inf, 0.5), Var("x3", 0, inf, 0.5)};
    p.constraints = {{"c1", ConstraintKind::kInequality}};
    p.f = [](const double* x) {
      return 9 - 8 * x[0] - 6 * x[1] - 4 * x[2] + 2 * x[0] * x[0] + 2 * x[1] * x[1] + x[2] * x[2] +
             2 * x[0] * x[1] + 2 * x[0] * x[2];
    };
    p.df = [](const double* x, double* g) {
      g[0] = -8 + 4 * x[0] + 2 * x[1] + 2 * x[2];
      g[1] = -6 + 4 * x[1] + 2 * x[0];
      g[2] = -4 + 2 * x[2] + 2 * x[0];
    };
    p.c = [](const double* x, double* c) { c[0] = -(3 - x[0] - x[1] - 2 * x[2]); };
    p.dc = [](const double*, std::vector<std::vector<double>>* d) { (*d)[0] = {1, 1, 2}; };
    p.f_star = 1.0 / 9.0;
  } else if (name == "hs006") {
    p.variables = {Var("x1", -inf, inf, -1.2), Var("x2", -inf, inf, 1)};
    p.constraints = {{"h1", ConstraintKind::kEquality}};
    p.f = [](const double* x) { return std::pow(1 - x[0], 2); };
    p.df = [](const double* x, double* g) {
      g[0] = -2 * (1 - x[0]);
      g[1] = 0;
    };
    p.c = [](const double* x, double* c) { c[0] = 10 * (x[1] - x[0] * x[0]); };
    p.dc = [](const double* x, std::vector<std::vector<double>>* d) { (*d)[0] = {-20 * x[0], 10}; };
    p.f_star = 0.0;
  } else if (name == "hs065") {
    // HS's x0 = (-5, 5, 0) lies outside the bounds; the harness needs it inside: clamped.
    p.variables = {Var("x1", -4.5, 4.5, -4.5), Var("x2", -4.5, 4.5, 4.5), Var("x3", -5, 5, 0)};
    p.constraints = {{"ball", ConstraintKind::kInequality}};
    p.f = [](const double* x) {
      return std::pow(x[0] - x[1], 2) + std::pow(x[0] + x[1] - 10, 2) / 9 + std::pow(x[2] - 5, 2);
    };
    p.df = [](const double* x, double* g) {
      g[0] = 2 * (x[0] - x[1]) + 2 * (x[0] + x[1] - 10) / 9;
      g[1] = -2 * (x[0] - x[1]) + 2 * (x[0] + x[1] - 10) / 9;
      g[2] = 2 * (x[2] - 5);
    };
    p.c = [](const double* x, double* c) {
      c[0] = -(48 - x[0] * x[0] - x[1] * x[1] - x[2] * x[2]);
    };
    p.dc = [](const double* x, std::vector<std::vector<double>>* d) {
      (*d)[0] = {2 * x[0], 2 * x[1], 2 * x[2]};
    };
    p.f_star = 0.9535288567;
  } else if (name == "hs071") {
    p.variables = {Var("x1", 1, 5, 1), Var("x2", 1, 5, 5), Var("x3", 1, 5, 5), Var("x4", 1, 5, 1)};
    p.constraints = {{"product", ConstraintKind::kInequality},
                     {"sphere", ConstraintKind::kEquality}};
    p.f = [](const double* x) { return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]; };
    p.df = [](const double* x, double* g) {
      g[0] = x[3] * (2 * x[0] + x[1] + x[2]);
      g[1] = x[0] * x[3];
      g[2] = x[0] * x[3] + 1;
      g[3] = x[0] * (x[0] + x[1] + x[2]);
    };
    p.c = [](const double* x, double* c) {
      c[0] = -(x[0] * x[1] * x[2] * x[3] - 25);
      c[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] - 40;
    };
    p.dc = [](const double* x, std::vector<std::vector<double>>* d) {
      (*d)[0] = {-x[1] * x[2] * x[3], -x[0] * x[2] * x[3], -x[0] * x[1] * x[3],
                 -x[0] * x[1] * x[2]};
      (*d)[1] = {2 * x[0], 2 * x[1], 2 * x[2], 2 * x[3]};
    };
    p.f_star = 17.0140173;
  } else if (name == "hs076") {
    p.variables = {Var("x1", 0, inf, 0.5), Var("x2", 0, inf, 0.5), Var("x3", 0, inf, 0.5),
                   Var("x4", 0, inf, 0.5)};
    p.constraints = {{"c1", ConstraintKind::kInequality},
                     {"c2", ConstraintKind::kInequality},
                     {"c3", ConstraintKind::kInequality}};
    p.f = [](const double* x) {
      return x[0] * x[0] + 0.5 * x[1] * x[1] + x[2] * x[2] + 0.5 * x[3] * x[3] - x[0] * x[2] +
             x[2] * x[3] - x[0] - 3 * x[1] + x[2] - x[3];
    };
    p.df = [](const double* x, double* g) {
      g[0] = 2 * x[0] - x[2] - 1;
      g[1] = x[1] - 3;
      g[2] = 2 * x[2] - x[0] + x[3] + 1;
      g[3] = x[3] + x[2] - 1;
    };
    p.c = [](const double* x, double* c) {
      c[0] = -(5 - x[0] - 2 * x[1] - x[2] - x[3]);
      c[1] = -(4 - 3 * x[0] - x[1] - 2 * x[2] + x[3]);
      c[2] = -(x[1] + 4 * x[2] - 1.5);
    };
    p.dc = [](const double*, std::vector<std::vector<double>>* d) {
      (*d)[0] = {1, 2, 1, 1};
      (*d)[1] = {3, 1, 2, -1};
      (*d)[2] = {0, -1, -4, 0};
    };
    p.f_star = -4.681818181;
  } else {
    throw std::invalid_argument("no test problem " + name);
  }
  return std::make_unique<SpecObjective>(std::move(p));
}

// Wraps an objective: counts every call (independently of the harness), records every x, and
// throws std::runtime_error on the throw_at-th call (1-based; 0: never).
class RecordingObjective final : public Objective {
 public:
  // hide_gradient: the harness must use finite differences (as for a simulation).
  explicit RecordingObjective(const Objective& inner, long throw_at = 0, bool hide_gradient = false)
      : inner_(inner), throw_at_(throw_at), hide_gradient_(hide_gradient) {}
  std::string name() const override { return inner_.name(); }
  const std::vector<Variable>& variables() const override { return inner_.variables(); }
  const std::vector<ConstraintInfo>& constraints() const override { return inner_.constraints(); }
  bool has_gradient() const override { return !hide_gradient_ && inner_.has_gradient(); }
  std::size_t n_residuals() const override { return inner_.n_residuals(); }
  std::optional<KnownOptimum> known_optimum() const override { return inner_.known_optimum(); }

  long calls() const { return calls_; }
  long gradient_calls() const { return gradient_calls_; }
  const std::vector<std::vector<double>>& points() const { return points_; }
  // Largest distance outside [lower, upper] of any point seen (0: none outside).
  double MaxBoundViolation() const {
    double worst = 0.0;
    for (const std::vector<double>& x : points_) {
      for (std::size_t i = 0; i < x.size(); ++i) {
        worst = std::max({worst, variables()[i].lower - x[i], x[i] - variables()[i].upper});
      }
    }
    return worst;
  }

 protected:
  Evaluation DoEvaluate(std::span<const double> x) const override {
    ++calls_;
    points_.emplace_back(x.begin(), x.end());
    if (throw_at_ > 0 && calls_ == throw_at_) {
      throw std::runtime_error("objective exploded at call " + std::to_string(calls_));
    }
    return inner_.Evaluate(x);
  }
  Gradient DoEvaluateGradient(std::span<const double> x) const override {
    ++gradient_calls_;
    points_.emplace_back(x.begin(), x.end());
    return inner_.EvaluateGradient(x);
  }

 private:
  const Objective& inner_;
  long throw_at_;
  bool hide_gradient_;
  mutable long calls_ = 0;
  mutable long gradient_calls_ = 0;
  mutable std::vector<std::vector<double>> points_;
};

struct Score {
  double f = 0.0;               // re-evaluated at x_best
  double relative_error = 0.0;  // |f - f*| / max(1, |f*|)
  double violation = 0.0;       // largest constraint violation at x_best (bounds included)
};

inline Score ScoreAt(const Objective& objective, const std::vector<double>& x) {
  const Evaluation e = objective.Evaluate(x);
  Score s;
  s.f = e.value;
  const double f_star = objective.known_optimum()->f;
  s.relative_error = std::abs(e.value - f_star) / std::max(1.0, std::abs(f_star));
  for (std::size_t j = 0; j < e.constraints.size(); ++j) {
    const double c = e.constraints[j];
    s.violation = std::max(s.violation, objective.constraints()[j].kind == ConstraintKind::kEquality
                                            ? std::abs(c)
                                            : std::max(0.0, c));
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    s.violation = std::max({s.violation, objective.variables()[i].lower - x[i],
                            x[i] - objective.variables()[i].upper});
  }
  return s;
}

inline HarnessOptions OptionsWithBudget(long budget) {
  HarnessOptions o;
  o.stopping.max_evaluations = budget;
  o.threads = 1;
  return o;
}

}  // namespace vsopt::optimisers::testing
