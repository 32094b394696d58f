#include "optimisers/stopping.hpp"

#include <cmath>
#include <string>

namespace vsopt::optimisers {

namespace {

bool Fail(std::string* why, std::string message) {
  if (why != nullptr) *why = std::move(message);
  return false;
}

bool NonNegativeFinite(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

bool StoppingCriteria::IsValid(std::string* why) const {
  if (max_evaluations < 0) {
    return Fail(why, "max_evaluations: must be >= 0, got " + std::to_string(max_evaluations));
  }
  if (max_iterations < 0) {
    return Fail(why, "max_iterations: must be >= 0, got " + std::to_string(max_iterations));
  }
  // Infinite max_time_s means "not used", like 0.
  if (std::isnan(max_time_s) || max_time_s < 0.0) {
    return Fail(why, "max_time_s: must be >= 0, got " + std::to_string(max_time_s));
  }
  if (std::isnan(f_target)) return Fail(why, "f_target: must not be NaN");
  if (!NonNegativeFinite(f_tolerance_rel)) {
    return Fail(why,
                "f_tolerance_rel: must be finite and >= 0, got " + std::to_string(f_tolerance_rel));
  }
  if (!NonNegativeFinite(x_tolerance_rel)) {
    return Fail(why,
                "x_tolerance_rel: must be finite and >= 0, got " + std::to_string(x_tolerance_rel));
  }
  if (!NonNegativeFinite(gradient_tolerance)) {
    return Fail(why, "gradient_tolerance: must be finite and >= 0, got " +
                         std::to_string(gradient_tolerance));
  }
  return true;
}

std::string_view ToString(Termination termination) {
  switch (termination) {
    case Termination::kNotRun:
      return "not_run";
    case Termination::kConverged:
      return "converged";
    case Termination::kFTolerance:
      return "f_tolerance";
    case Termination::kXTolerance:
      return "x_tolerance";
    case Termination::kGradientTolerance:
      return "gradient_tolerance";
    case Termination::kFTargetReached:
      return "f_target_reached";
    case Termination::kMaxEvaluations:
      return "max_evaluations";
    case Termination::kMaxIterations:
      return "max_iterations";
    case Termination::kMaxTime:
      return "max_time";
    case Termination::kRefused:
      return "refused";
    case Termination::kEvaluationFailed:
      return "evaluation_failed";
    case Termination::kFailure:
      return "failure";
  }
  return "unknown";
}

std::optional<Termination> ParseTermination(std::string_view text) {
  for (int i = 0; i <= static_cast<int>(Termination::kFailure); ++i) {
    const auto t = static_cast<Termination>(i);
    if (ToString(t) == text) return t;
  }
  return std::nullopt;
}

bool IsSuccess(Termination termination) {
  switch (termination) {
    case Termination::kConverged:
    case Termination::kFTolerance:
    case Termination::kXTolerance:
    case Termination::kGradientTolerance:
    case Termination::kFTargetReached:
      return true;
    default:
      return false;
  }
}

}  // namespace vsopt::optimisers
