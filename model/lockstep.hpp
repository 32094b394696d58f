#pragma once
// Lockstep simulation: many designs of one vehicle structure over one road at one speed in one
// time loop, one design per SIMD lane (structure of arrays, vectorised across designs). The RK4
// stages of one design are serially dependent, so one simulation is bound by its dependency chain
// (bench/README.md); designs side by side are independent chains and fill the core's vector width
// instead. Compiled per SIMD target (Highway) and dispatched at run time on the CPU's features.
//
// Every lane runs the scalar Dynamics' IEEE operations in the same order (no fused multiply-add,
// the same look-ups), so a design's criteria equal SimulateCriteria's bit for bit, whatever the
// batch, its order, the SIMD target or the lane count (docs/interface.md §9).
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "model/criteria.hpp"
#include "model/simulation.hpp"
#include "model/streaming_criteria.hpp"
#include "model/vehicle.hpp"

namespace vsopt::model {

// One design's outcome.
struct LockstepResult {
  enum class Status {
    kOk,
    kDiverged,  // SimulateCriteria would throw SimulationDiverged with `message`
    kInvalid,   // SimulateCriteria would throw std::invalid_argument with `message` (the vehicle
                // is invalid or has no static equilibrium)
  };
  Status status = Status::kOk;
  std::string message;
  double diverged_at_s = 0.0;  // kDiverged: the time in the message
  Criteria criteria;           // kOk only
};

// Simulates every vehicle over `road` at speed_mps with `options` and streams the criteria of
// `plan` (PlanCriteria for this road, speed and options). Vehicles of one structure (axle count,
// tyre models and radii, trailing arms, bump stops) run together; a design that diverges or has no
// equilibrium drops out without disturbing the others. Results in the order given. Throws
// std::invalid_argument for bad options or speed and std::logic_error for a plan of another run,
// as SimulateCriteria.
std::vector<LockstepResult> SimulateLockstep(std::span<const Vehicle* const> vehicles,
                                             const PreparedRoad& road, double speed_mps,
                                             const SimulationOptions& options,
                                             const CriteriaPlan& plan);

// Designs per SIMD vector on this CPU (8 doubles with AVX-512) and the Highway target's name.
std::size_t LockstepLanes();
std::string LockstepTarget();

}  // namespace vsopt::model
