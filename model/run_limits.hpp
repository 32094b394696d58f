#pragma once
// What a simulation run may be, checked before it starts (docs/file_formats.md, "What a run must
// be"): a speed a road vehicle can have, enough output samples for the criteria, a number of
// steps a run can take, and, when the time histories are kept (simulate --out), histories that
// fit in memory. Both the command line (simulate) and the study reader use these.
#include <cstddef>
#include <optional>
#include <string>

#include "model/road_profile.hpp"
#include "model/simulation.hpp"

namespace vsopt::model {

// The fastest road vehicles reach about 490 km/h; the model (a pitch-plane vehicle on a road
// profile, no aerodynamics) says nothing useful beyond.
inline constexpr double kMaxSpeedKmh = 500.0;
// The fewest output samples of a run: the comfort criteria filter and integrate the run (a
// 1 kHz output step needs 0.1 s).
inline constexpr std::size_t kMinOutputSamples = 100;
// The most RK4 steps of one run: 10^9 is 11.6 simulated days at the default 1 ms step, far beyond
// any road case; a longer run is a slip of a duration or a speed, and would compute for hours
// (the criteria stream, so no memory would stop it).
inline constexpr double kMaxRunSteps = 1e9;

// The run a simulation over `road` at `speed_mps` with `options` makes.
struct RunPlan {
  double duration_s = 0.0;  // simulated time
  double steps = 0.0;       // RK4 steps
  double samples = 0.0;     // output samples (a double: a hostile duration overflows integers)
  double bytes = 0.0;       // memory of the time histories (every channel of Response)
};
RunPlan PlanRun(const RoadProfile& road, int n_axles, double speed_mps,
                const SimulationOptions& options);

// The memory a run may take: half the machine's physical memory.
double MaxRunBytes();

// Why the run is not one the model represents (a speed above kMaxSpeedKmh, fewer than
// kMinOutputSamples samples, more than kMaxRunSteps steps, and with `keeps_histories` time
// histories larger than MaxRunBytes, with the estimate), or nullopt. The reason names the
// numbers, not the key (the caller knows which key set them).
std::optional<std::string> RunProblem(const RunPlan& plan, double speed_kmh,
                                      bool keeps_histories = false);

}  // namespace vsopt::model
