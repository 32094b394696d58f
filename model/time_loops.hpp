#pragma once
// The time loops of Vehsim2d (model internals; simulation.hpp and lockstep.hpp are the public
// calls). They are compiled once per SIMD target (Highway, time_loops.cpp) and the best one for
// the running CPU is chosen at run time; the scalar loop's arithmetic is Dynamics', the streaming
// criteria are criteria_accumulator-inl.h.
#include <array>
#include <cstddef>
#include <optional>
#include <string>

#include "model/dynamics.hpp"
#include "model/simulation.hpp"
#include "model/streaming_criteria.hpp"

namespace vsopt::model::internal {

// How long a run is: steps of dt, one output sample every `every` steps (time (j every) dt).
struct RunLength {
  long steps = 0;
  long every = 1;
  std::size_t samples = 0;
};
// Throws std::invalid_argument for a step, output interval or duration Simulate cannot take.
void CheckOptions(const SimulationOptions& options);
// The length of a run with checked options at a valid speed.
RunLength RunLengthOf(const PreparedRoad& road, double speed_mps, const SimulationOptions& options);

// Runaway bounds: far outside anything a vehicle can do, so only a blown-up run trips them.
inline constexpr double kMaxTravel = 10.0;  // m, body bounce and wheel travel
inline constexpr double kMaxPitch = 1.0;    // rad

// Why the state after the step ending at t_next_s has diverged (the message SimulationDiverged
// carries), or nullopt when it has not.
std::optional<std::string> Divergence(double t_next_s, int dofs, const DynamicState& state);

// One scalar run: Dynamics stepped over `length`, each output sample recorded into `channels`
// (when `record`) and fed to the streaming criteria (when `plan`). Throws SimulationDiverged;
// `written` then holds the samples recorded.
struct ScalarLoop {
  Dynamics* dynamics = nullptr;
  // A road whose envelopes are still being computed (PreparedRoad::Envelopes::kAlongside), awaited
  // before each stretch of kAwaitSteps steps as far as the wheels can reach by its end (with a
  // Dynamics built with EnvelopeWait::kAsComputed); null when they are complete.
  const PreparedRoad* road = nullptr;
  RunLength length;
  double dt_s = 0.0;
  double driver_x_m = 0.0;
  bool record = false;
  std::array<double*, 6> body{};  // time, driver, bounce, pitch, body and pitch accelerations
  std::array<std::array<double*, 8>, kMaxAxles> axle{};  // AxleResponse's channels, in order
  std::size_t written = 0;
  const CriteriaPlan* plan = nullptr;
  std::array<double, kMaxAxles> static_compression{};  // m, per axle, for the travel criterion
  StreamedMeasures measures;                           // out, when plan
};
void RunScalarLoop(ScalarLoop& loop);
// Steps between two waits: 0.26 s at the default 1 ms step, a few metres of road against an
// envelope stretch's 82 m, so a run waits for little more than the stretch it is on; the cost is
// one test per step.
inline constexpr long kAwaitSteps = 256;

}  // namespace vsopt::model::internal
