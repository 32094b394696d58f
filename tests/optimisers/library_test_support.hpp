#pragma once
// Shared by the library-adapter tests, which run the analytic problems of
// optimisers/problems/ (problems::MakeProblem, whose MakeOptions::calls is the problem's own count
// of its evaluations): an observer of the harness that records what was evaluated (a counter, the
// bounds, an exception on the k-th evaluation). The scorer is problem_table.hpp's ScoreAt.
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

namespace vsopt::optimisers::testing {

// Sees every evaluation the harness counts (a HarnessObserver): counts them, keeps the largest
// distance of any outside [lower, upper], and throws std::runtime_error at the throw_at-th
// (1-based; 0: never), as an objective failing inside an adapter's callback would.
class RecordingObserver final : public HarnessObserver {
 public:
  explicit RecordingObserver(long throw_at = 0) : throw_at_(throw_at) {}
  long calls() const { return calls_; }
  // Largest distance outside [lower, upper] of any point seen (0: none outside).
  double MaxBoundViolation() const { return worst_; }

  void OnEvaluation(const Harness& harness, const HistoryRow& row) override {
    ++calls_;
    for (int i = 0; i < harness.dimension(); ++i) {
      const double xi = row.x[static_cast<std::size_t>(i)];
      worst_ = std::max({worst_, harness.lower()(i) - xi, xi - harness.upper()(i)});
    }
    if (throw_at_ > 0 && calls_ == throw_at_) {
      throw std::runtime_error("objective exploded at call " + std::to_string(calls_));
    }
  }

 private:
  long throw_at_;
  long calls_ = 0;
  double worst_ = 0.0;
};

inline HarnessOptions OptionsWithBudget(long budget) {
  HarnessOptions o;
  o.stopping.max_evaluations = budget;
  o.threads = 1;
  return o;
}

}  // namespace vsopt::optimisers::testing
