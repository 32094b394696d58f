#pragma once
// Pieces shared by the library adapters (NLopt, Ipopt, Ceres): a cache of the last point a C
// callback asked for (NLopt and Ipopt ask for f, g and their gradients in separate callbacks at
// one x), and the RAII guard of the harness's budget mode.
#include <Eigen/Dense>
#include <cstring>
#include <exception>
#include <string>
#include <string_view>

#include "optimisers/harness.hpp"
#include "optimisers/optimiser.hpp"
#include "optimisers/options.hpp"

namespace vsopt::optimisers::adapters {

// Values (and, when asked for, gradients) at the last point, so that the objective and the
// constraint callbacks at one x cost one harness evaluation even with the harness cache off.
class PointCache {
 public:
  explicit PointCache(Harness& harness) : harness_(harness), x_(harness.dimension()) {}
  // The values at x; with `gradients`, the values and first derivatives at x.
  const PointValues& Values(const double* x, EvaluationKind kind = EvaluationKind::kValue);
  const PointGradients& Gradients(const double* x);
  const PointValues& values() const { return values_; }

 private:
  bool Same(const double* x) const {
    return valid_ && std::memcmp(x, x_.data(), sizeof(double) * x_.size()) == 0;
  }
  Harness& harness_;
  Eigen::VectorXd x_;
  PointValues values_;
  PointGradients gradients_;
  bool valid_ = false;
  bool has_gradients_ = false;
};

// Sets the harness's budget mode for one run and restores the previous one (also on a throw).
class BudgetModeScope {
 public:
  BudgetModeScope(Harness& harness, BudgetMode mode)
      : harness_(harness), previous_(harness.budget_mode()) {
    harness_.set_budget_mode(mode);
  }
  ~BudgetModeScope() { harness_.set_budget_mode(previous_); }
  BudgetModeScope(const BudgetModeScope&) = delete;
  BudgetModeScope& operator=(const BudgetModeScope&) = delete;

 private:
  Harness& harness_;
  BudgetMode previous_;
};

// The first exception thrown inside a C library's callback, kept until the library returns.
class CallbackError {
 public:
  bool has_error() const { return static_cast<bool>(error_); }
  void Capture() {
    if (!error_) error_ = std::current_exception();
  }
  void RethrowIfAny() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  std::exception_ptr error_;
};

}  // namespace vsopt::optimisers::adapters
