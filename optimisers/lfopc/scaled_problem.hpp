#pragma once
// The problem as LFOPC and Dynamic-Q see it: scaled variables z = x / s, where s_i is the box
// width when both bounds are finite and 1 otherwise (the step δ and the move limit ρ are in z),
// bounds turned into ordinary inequality constraints (l_i − x_i)/s_i <= 0, (x_i − u_i)/s_i <= 0,
// and the thesis's bound rule as a hold region (docs/algorithms.md, README.md).
#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <vector>

#include "optimisers/harness.hpp"
#include "optimisers/lfopc/leapfrog.hpp"

namespace vsopt::optimisers::lfopc {

struct BoundConstraint {
  int variable = 0;
  bool lower = true;  // (l − x)/s <= 0, else (x − u)/s <= 0
};

class ScaledProblem {
 public:
  ScaledProblem(Harness& harness, bool box_scaling, bool bound_rule)
      : harness_(harness), n_(harness.dimension()) {
    scale_ = Eigen::VectorXd::Ones(n_);
    for (int i = 0; i < n_; ++i) {
      const double width = harness.upper()[i] - harness.lower()[i];
      if (box_scaling && std::isfinite(width) && width > 0.0) scale_[i] = width;
      if (std::isfinite(harness.lower()[i])) bounds_.push_back({i, true});
      if (std::isfinite(harness.upper()[i])) bounds_.push_back({i, false});
    }
    if (bound_rule) {
      // No iterate goes further outside a bound than twice the variable's finite-difference
      // step there (Els' thesis, p. 4-6: no negative spring stiffness is ever simulated).
      hold_.lower.resize(n_);
      hold_.upper.resize(n_);
      for (int i = 0; i < n_; ++i) {
        const double l = harness.lower()[i], u = harness.upper()[i];
        hold_.lower[i] = std::isfinite(l)
                             ? (l - 2.0 * harness.FiniteDifferenceStep(i, l)) / scale_[i]
                             : -kInfinity;
        hold_.upper[i] = std::isfinite(u)
                             ? (u + 2.0 * harness.FiniteDifferenceStep(i, u)) / scale_[i]
                             : kInfinity;
      }
    }
  }

  int dimension() const { return n_; }
  int n_inequality() const { return harness_.n_inequality() + static_cast<int>(bounds_.size()); }
  int n_equality() const { return harness_.n_equality(); }
  const Eigen::VectorXd& scale() const { return scale_; }
  const HoldRegion& hold() const { return hold_; }
  const std::vector<BoundConstraint>& bounds() const { return bounds_; }
  Eigen::VectorXd ToScaled(const Eigen::VectorXd& x) const { return x.cwiseQuotient(scale_); }
  Eigen::VectorXd ToOriginal(const Eigen::VectorXd& z) const { return z.cwiseProduct(scale_); }

  // True values and gradients at z (one harness evaluation with gradient), in scaled variables;
  // the bound constraints follow the problem's inequalities.
  void Evaluate(const Eigen::VectorXd& z, ConstrainedValues* out) {
    x_ = ToOriginal(z);
    last_ = harness_.EvaluateWithGradient(x_, &gradients_);
    const int ni = harness_.n_inequality();
    out->f = last_.f;
    out->df = gradients_.df.cwiseProduct(scale_);
    out->g.resize(n_inequality());
    out->dg.setZero(n_inequality(), n_);
    if (ni > 0) {
      out->g.head(ni) = last_.g;
      out->dg.topRows(ni) = gradients_.dg * scale_.asDiagonal();
    }
    for (std::size_t b = 0; b < bounds_.size(); ++b) {
      const int i = bounds_[b].variable;
      const int row = ni + static_cast<int>(b);
      if (bounds_[b].lower) {
        out->g[row] = (harness_.lower()[i] - x_[i]) / scale_[i];
        out->dg(row, i) = -1.0;
      } else {
        out->g[row] = (x_[i] - harness_.upper()[i]) / scale_[i];
        out->dg(row, i) = 1.0;
      }
    }
    out->h = last_.h;
    out->dh = gradients_.dh * scale_.asDiagonal();
    if (out->h.size() == 0) out->dh.resize(0, n_);
  }
  // The harness's values at the last point evaluated.
  const PointValues& last() const { return last_; }

 private:
  Harness& harness_;
  int n_;
  Eigen::VectorXd scale_;
  std::vector<BoundConstraint> bounds_;
  HoldRegion hold_;
  Eigen::VectorXd x_;
  PointValues last_;
  PointGradients gradients_;
};

}  // namespace vsopt::optimisers::lfopc
