#pragma once
// The rules a valid design obeys: what a study refuses as its base vehicle and initial design, and
// what makes any other design a failed evaluation (StudyObjective).
#include <optional>
#include <string>

#include "model/vehicle.hpp"

namespace vsopt::studies {

// The first reason the vehicle is not a valid design, as "key: reason": model::Problem, then the
// rules a passive suspension obeys, which a design can break even when the vehicle file could not:
//  - spring, tyre and bump-stop forces never decrease with compression/deflection (a falling
//    force is a negative stiffness, statically unstable), and bump-stop forces are >= 0;
//  - damper forces never decrease with velocity and have the sign of the velocity (bump >= 0,
//    rebound <= 0): a damper that pushes with the motion generates energy;
//  - tyre damping >= 0.
std::optional<std::string> DesignProblem(const model::Vehicle& vehicle);

}  // namespace vsopt::studies
