#pragma once
// Shared by the library-adapter tests, which run the analytic problems of
// optimisers/problems/ (problems::MakeProblem): a recording wrapper around any objective (an
// independent evaluation counter, every x it sees, an exception on the k-th call) and a scorer
// that re-evaluates f at the returned x (problem_table.hpp's ScoreAt, docs/test_problems.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "optimisers/harness.hpp"
#include "optimisers/objective.hpp"
#include "optimisers/optimiser.hpp"
#include "optimisers/problems/problems.hpp"
#include "tests/optimisers/problem_table.hpp"

namespace vsopt::optimisers::testing {

// Wraps an objective: counts every call (independently of the harness), records every x, and
// throws std::runtime_error on the throw_at-th call (1-based; 0: never); also the size of every
// batch the harness passes it (Objective::EvaluateBatch; a single Evaluate is a batch of 1).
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
  const std::vector<std::size_t>& batch_sizes() const { return batch_sizes_; }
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
  std::vector<Evaluation> DoEvaluateBatch(std::span<const std::vector<double>> xs) const override {
    batch_sizes_.push_back(xs.size());
    return Objective::DoEvaluateBatch(xs);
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
  mutable std::vector<std::size_t> batch_sizes_;
};

inline HarnessOptions OptionsWithBudget(long budget) {
  HarnessOptions o;
  o.stopping.max_evaluations = budget;
  o.threads = 1;
  return o;
}

}  // namespace vsopt::optimisers::testing
