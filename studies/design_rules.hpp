#pragma once
// The rules a valid design obeys: what a study refuses as its base vehicle and initial design, and
// what makes any other design a failed evaluation (StudyObjective).
#include <optional>
#include <string>

#include "model/vehicle.hpp"

namespace vsopt::studies {

// The first reason the vehicle is not a valid design, as "key: reason": model::Problem, then the
// rules a passive suspension obeys (model::PassiveProblem: forces that never fall, dissipative
// dampers, bump stops that only push, tyre damping >= 0), which a design can break even when the
// vehicle file could not. The plausible ranges of a vehicle file (model::PlausibilityProblem) are
// not applied to designs: a bound of a study variable is the study's to choose.
std::optional<std::string> DesignProblem(const model::Vehicle& vehicle);

}  // namespace vsopt::studies
