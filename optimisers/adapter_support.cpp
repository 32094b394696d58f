#include "optimisers/adapter_support.hpp"

#include <string>

namespace vsopt::optimisers::adapters {

const PointValues& PointCache::Values(const double* x, EvaluationKind kind) {
  if (Same(x)) return values_;
  std::memcpy(x_.data(), x, sizeof(double) * x_.size());
  valid_ = false;  // stays invalid if the evaluation throws
  has_gradients_ = false;
  values_ = harness_.Evaluate(x_, kind);
  valid_ = true;
  return values_;
}

const PointGradients& PointCache::Gradients(const double* x) {
  if (Same(x) && has_gradients_) return gradients_;
  std::memcpy(x_.data(), x, sizeof(double) * x_.size());
  valid_ = false;
  has_gradients_ = false;
  values_ = harness_.EvaluateWithGradient(x_, &gradients_);
  valid_ = true;
  has_gradients_ = true;
  return gradients_;
}

}  // namespace vsopt::optimisers::adapters
