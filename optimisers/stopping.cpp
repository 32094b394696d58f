#include "optimisers/stopping.hpp"

#include <cmath>
#include <string>

namespace vsopt::optimisers {

const OptionTable<StoppingCriteria>& StoppingTable() {
  using S = StoppingCriteria;
  static const auto table =
      OptionTable<S>("stop")
          .Add("max_iterations", &S::max_iterations, "iterations (0: no limit)", Range::AtLeast(0))
          .Add("max_time_s", &S::max_time_s, "s of wall time (0: no limit)", Range::NonNegative())
          .Add("f_target", &S::f_target, "stop when a feasible f <= f_target")
          .Add("f_tolerance_rel", &S::f_tolerance_rel, "relative change of f between iterations",
               Range::NonNegative().AndFinite())
          .Add("x_tolerance_rel", &S::x_tolerance_rel, "relative change of x between iterations",
               Range::NonNegative().AndFinite())
          .Add("gradient_tolerance", &S::gradient_tolerance,
               "norm of the (projected) gradient, where an optimiser uses it",
               Range::NonNegative().AndFinite());
  return table;
}

bool StoppingCriteria::IsValid(std::string* why) const {
  std::optional<std::string> problem;
  if (max_evaluations < 0) {
    problem = "stop: max_evaluations: must be >= 0, got " + std::to_string(max_evaluations);
  } else {
    problem = StoppingTable().Check(*this);
  }
  if (problem && why != nullptr) *why = *problem;
  return !problem;
}

std::string_view ToString(Termination termination) {
  return NameOf(kTerminationNames, termination);
}

std::optional<Termination> ParseTermination(std::string_view text) {
  return ValueOf(kTerminationNames, text);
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
