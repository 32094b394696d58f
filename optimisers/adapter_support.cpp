#include "optimisers/adapter_support.hpp"

#include <cmath>
#include <string>

namespace vsopt::optimisers::adapters {

namespace {

// The power of two nearest a > 0 (in the log), 1 for anything else.
double NearestPowerOfTwo(double a) {
  if (!(std::isfinite(a) && a > 0.0)) return 1.0;
  return std::ldexp(1.0, static_cast<int>(std::lround(std::log2(a))));
}

}  // namespace

VariableScale::VariableScale(const Harness& harness, XScaling mode)
    : s_(Eigen::VectorXd::Ones(harness.dimension())) {
  if (mode == XScaling::kNone) return;
  for (int i = 0; i < harness.dimension(); ++i) {
    const double x0 = std::abs(harness.initial()[i]);
    const double width = harness.upper()[i] - harness.lower()[i];
    s_[i] = NearestPowerOfTwo(x0 > 0.0 ? x0 : width);
  }
  identity_ = (s_.array() == 1.0).all();
}

void PointCache::SetPoint(const double* y) {
  std::memcpy(y_.data(), y, sizeof(double) * y_.size());
  x_ = y_;
  if (scale_ != nullptr) x_.array() *= scale_->factors().array();
}

const PointValues& PointCache::Values(const double* y, EvaluationKind kind) {
  if (Same(y)) return values_;
  SetPoint(y);
  valid_ = false;  // stays invalid if the evaluation throws
  has_gradients_ = false;
  values_ = harness_.Evaluate(x_, kind);
  valid_ = true;
  return values_;
}

const PointGradients& PointCache::Gradients(const double* y) {
  if (Same(y) && has_gradients_) return gradients_;
  SetPoint(y);
  valid_ = false;
  has_gradients_ = false;
  values_ = harness_.EvaluateWithGradient(x_, &gradients_);
  if (scale_ != nullptr) {  // d/dy = d/dx diag(s)
    const Eigen::VectorXd& s = scale_->factors();
    gradients_.df = gradients_.df.cwiseProduct(s);
    if (gradients_.dg.size() > 0) gradients_.dg = gradients_.dg * s.asDiagonal();
    if (gradients_.dh.size() > 0) gradients_.dh = gradients_.dh * s.asDiagonal();
    if (gradients_.dr.size() > 0) gradients_.dr = gradients_.dr * s.asDiagonal();
  }
  valid_ = true;
  has_gradients_ = true;
  return gradients_;
}

}  // namespace vsopt::optimisers::adapters
