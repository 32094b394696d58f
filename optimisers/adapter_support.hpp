#pragma once
// Pieces shared by the library adapters (NLopt, Ipopt, Ceres): the variables as the library sees
// them (scaled or not), a cache of the last point a C callback asked for (NLopt and Ipopt ask for
// f, g and their gradients in separate callbacks at one x), and the RAII guard of the harness's
// budget mode.
#include <Eigen/Dense>
#include <cstring>
#include <exception>
#include <string>
#include <string_view>

#include "optimisers/enum_names.hpp"
#include "optimisers/harness.hpp"
#include "optimisers/optimiser.hpp"
#include "optimisers/options.hpp"

namespace vsopt::optimisers::adapters {

// How an adapter presents the variables to its library (option x_scaling of nlopt: and ipopt).
// kX0: each x_i divided by s_i, the power of two nearest |x0_i| (nearest the box width where x0_i
// is 0, else 1), so that the library works on values of order 1. A quasi-Newton method that
// starts from the identity (NLopt's SLSQP, Ipopt's L-BFGS) otherwise takes steps of the size of
// the gradient, which on the shape studies (slopes of 1e3 to 1e6 N s/m or N/m, gradients of
// 1e-7 to 1e-4 per unit) move x by 1e-8 relative and stop on the x tolerance
// (optimisers/README.md#the-hard-suite-on-two-cores). Powers of two make x = s y and y = x / s
// exact, so the library's x0 and bounds are the harness's to the bit and its points are
// evaluated where it asked.
enum class XScaling { kNone, kX0 };
inline constexpr EnumName<XScaling> kXScalingNames[] = {{XScaling::kNone, "none"},
                                                        {XScaling::kX0, "x0"}};

class VariableScale {
 public:
  VariableScale(const Harness& harness, XScaling mode);
  bool identity() const { return identity_; }
  // x = s y, one factor per variable (all 1 when identity()).
  const Eigen::VectorXd& factors() const { return s_; }
  // y of x (bounds, x0): exact division by powers of two; infinite bounds stay infinite.
  Eigen::VectorXd ToLibrary(const Eigen::VectorXd& x) const { return x.cwiseQuotient(s_); }

 private:
  Eigen::VectorXd s_;
  bool identity_ = true;
};

// Values (and, when asked for, gradients) at the last point, so that the objective and the
// constraint callbacks at one x cost one harness evaluation even with the harness cache off. The
// points and derivatives are the library's: with a scale, a point y is evaluated at x = s y and
// the derivatives are with respect to y (df/dy_i = s_i df/dx_i, the Jacobians' columns alike).
class PointCache {
 public:
  explicit PointCache(Harness& harness, const VariableScale* scale = nullptr)
      : harness_(harness),
        scale_(scale != nullptr && !scale->identity() ? scale : nullptr),
        y_(harness.dimension()),
        x_(harness.dimension()) {}
  // The values at y; with `gradients`, the values and first derivatives at y.
  const PointValues& Values(const double* y, EvaluationKind kind = EvaluationKind::kValue);
  const PointGradients& Gradients(const double* y);
  const PointValues& values() const { return values_; }

 private:
  bool Same(const double* y) const {
    return valid_ && std::memcmp(y, y_.data(), sizeof(double) * y_.size()) == 0;
  }
  void SetPoint(const double* y);
  Harness& harness_;
  const VariableScale* scale_;  // null: the library's variables are x
  Eigen::VectorXd y_, x_;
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
