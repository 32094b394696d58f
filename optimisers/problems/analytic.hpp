#pragma once
// An Objective defined by one generic function, evaluated in double for values and with forward
// automatic differentiation (Eigen's AutoDiffScalar) for exact first derivatives, so that no
// derivative is written by hand.
#include <Eigen/Dense>
#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "optimisers/objective.hpp"
#include "optimisers/problems/problems.hpp"

namespace vsopt::optimisers::problems {

using AutoDiff = Eigen::AutoDiffScalar<Eigen::VectorXd>;

struct ProblemSpec {
  std::string name;
  std::string description;
  std::vector<Variable> variables;
  std::vector<ConstraintInfo> constraints;  // the harness's convention: g <= 0, h == 0
  KnownOptimum optimum;
  std::size_t n_residuals = 0;
};

// For problems that are not a sum of squares.
struct NoResiduals {
  template <class T>
  void operator()(const std::vector<T>&, std::vector<T>&) const {}
};

// The base of every built-in problem: keeps its CallRecord (MakeOptions::record), counting each
// batch it is given here and each evaluation where the problem calls CountEvaluation.
class RecordedProblem : public Objective {
 public:
  explicit RecordedProblem(CallRecord* record) : record_(record) {}

 protected:
  void CountEvaluation() const {
    if (record_ != nullptr) record_->evaluations.fetch_add(1, std::memory_order_relaxed);
  }
  std::vector<Evaluation> DoEvaluateBatch(std::span<const std::vector<double>> xs) const override {
    if (record_ != nullptr) {
      const std::lock_guard lock(record_->mutex);
      record_->batch_sizes.push_back(xs.size());
    }
    return Objective::DoEvaluateBatch(xs);
  }

 private:
  CallRecord* record_;
};

// Fn: fn(x, f, c) sets f and every c[j] (c arrives sized); Res: res(x, r) sets every r[k].
template <class Fn, class Res>
class AnalyticProblem final : public RecordedProblem {
 public:
  AnalyticProblem(ProblemSpec spec, Fn fn, Res res, const MakeOptions& options)
      : RecordedProblem(options.record),
        spec_(std::move(spec)),
        fn_(std::move(fn)),
        res_(std::move(res)),
        exact_gradient_(options.gradients == Gradients::kExact) {}

  std::string name() const override { return spec_.name; }
  const std::vector<Variable>& variables() const override { return spec_.variables; }
  const std::vector<ConstraintInfo>& constraints() const override { return spec_.constraints; }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConcurrent; }
  bool has_gradient() const override { return exact_gradient_; }
  std::optional<KnownOptimum> known_optimum() const override { return spec_.optimum; }
  std::size_t n_residuals() const override { return spec_.n_residuals; }

 protected:
  Evaluation DoEvaluate(std::span<const double> x) const override {
    CountEvaluation();
    const std::vector<double> xv(x.begin(), x.end());
    Evaluation e;
    double f = 0.0;
    e.constraints.assign(spec_.constraints.size(), 0.0);
    fn_(xv, f, e.constraints);
    e.value = f;
    if (spec_.n_residuals > 0) {
      e.residuals.assign(spec_.n_residuals, 0.0);
      res_(xv, e.residuals);
    }
    return e;
  }

  Gradient DoEvaluateGradient(std::span<const double> x) const override {
    const auto n = static_cast<Eigen::Index>(x.size());
    std::vector<AutoDiff> xa;
    xa.reserve(x.size());
    for (Eigen::Index i = 0; i < n; ++i) {
      xa.emplace_back(x[static_cast<std::size_t>(i)], n, i);
    }
    AutoDiff f(0.0);
    std::vector<AutoDiff> c(spec_.constraints.size(), AutoDiff(0.0));
    fn_(xa, f, c);
    Gradient g;
    g.value = Derivatives(f, n);
    for (const AutoDiff& cj : c) g.constraints.push_back(Derivatives(cj, n));
    if (spec_.n_residuals > 0) {
      std::vector<AutoDiff> r(spec_.n_residuals, AutoDiff(0.0));
      res_(xa, r);
      for (const AutoDiff& rk : r) g.residuals.push_back(Derivatives(rk, n));
    }
    return g;
  }

 private:
  // A value that does not depend on x carries no derivative vector (size 0).
  static std::vector<double> Derivatives(const AutoDiff& v, Eigen::Index n) {
    std::vector<double> d(static_cast<std::size_t>(n), 0.0);
    if (v.derivatives().size() == n) {
      for (Eigen::Index i = 0; i < n; ++i) d[static_cast<std::size_t>(i)] = v.derivatives()(i);
    }
    return d;
  }

  ProblemSpec spec_;
  Fn fn_;
  Res res_;
  bool exact_gradient_;
};

struct ProblemEntry {
  ProblemInfo info;
  std::function<std::unique_ptr<Objective>(const MakeOptions&)> make;
};

template <class Fn, class Res = NoResiduals>
ProblemEntry Entry(ProblemSpec spec, Fn fn, Res res = {}) {
  ProblemInfo info{spec.name, spec.description};
  return {
      std::move(info),
      [spec = std::move(spec), fn, res](const MakeOptions& options) -> std::unique_ptr<Objective> {
        return std::make_unique<AnalyticProblem<Fn, Res>>(spec, fn, res, options);
      }};
}

// Variables x1..xn from {lower, upper, initial} triples.
std::vector<Variable> Vars(const std::vector<std::array<double, 3>>& lower_upper_initial);
// Constraints named g1.. (inequalities) and h1.. (equalities), in the given order.
std::vector<ConstraintInfo> Cons(const std::vector<ConstraintKind>& kinds);

std::vector<ProblemEntry> HockSchittkowskiProblems();
// Wood's function (hs038 and, without bounds, "wood") with the given variables and optimum.
ProblemEntry WoodEntry(ProblemSpec spec);
std::vector<ProblemEntry> ClassicProblems();
// cec2006_g01 .. cec2006_g24 (pagmo2's implementation; no exact gradients).
// In the pagmo plug-in (optimisers/family_plugins.hpp): call it through Plugin(Family::kPagmo).
std::vector<ProblemEntry> Cec2006Problems();
// zdt1, zdt2, zdt3 (30 variables, 2 objectives, known fronts; Zitzler, Deb and Thiele 2000).
std::vector<ProblemEntry> ZdtProblems();
// The hypervolume of ZDTk's front against its reference point by the midpoint rule on `pieces`
// pieces (zdt3's known_front uses it; the tests check it on the closed forms of zdt1 and zdt2).
double ZdtEnvelopeHypervolume(int k, long pieces);

}  // namespace vsopt::optimisers::problems
