#include "model/run_limits.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "model/format.hpp"

namespace vsopt::model {
namespace {

// Response: 6 body channels and 8 per axle, float64.
constexpr double kBodyChannels = 6.0;
constexpr double kAxleChannels = 8.0;

std::string Bytes(double bytes) {
  const char* units[] = {"B", "KB", "MB", "GB", "TB", "PB"};
  int u = 0;
  while (bytes >= 1000.0 && u < 5) {
    bytes /= 1000.0;
    ++u;
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.3g %s", bytes, units[u]);
  return text;
}

}  // namespace

RunPlan PlanRun(const RoadProfile& road, int n_axles, double speed_mps,
                const SimulationOptions& options) {
  RunPlan plan;
  // As SimulateInto: until the front axle (starting at distance 0) reaches the road's end.
  plan.duration_s =
      options.duration_s ? *options.duration_s : std::max(0.0, road.end_m()) / speed_mps;
  plan.steps = std::floor(plan.duration_s / options.dt_s + 1e-9);
  plan.samples = std::floor(plan.steps / std::max(1, options.output_every)) + 1.0;
  plan.bytes = plan.samples * (kBodyChannels + kAxleChannels * n_axles) * 8.0;
  return plan;
}

double MaxRunBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 4e9;
  return 0.5 * static_cast<double>(pages) * static_cast<double>(page);
}

std::optional<std::string> RunProblem(const RunPlan& plan, double speed_kmh, bool keeps_histories) {
  if (speed_kmh > kMaxSpeedKmh) {
    return FormatShortest(speed_kmh) + " km/h is faster than " + FormatShortest(kMaxSpeedKmh) +
           " km/h, beyond any road vehicle";
  }
  if (!(plan.samples >= static_cast<double>(kMinOutputSamples))) {
    return "the run lasts " + FormatRounded(plan.duration_s) +
           " s: " + FormatShortest(plan.samples) + " output samples, fewer than the " +
           std::to_string(kMinOutputSamples) +
           " the criteria need (a lower speed, a longer road or a longer duration)";
  }
  if (plan.steps > kMaxRunSteps) {
    return "the run lasts " + FormatRounded(plan.duration_s) + " s: " + FormatRounded(plan.steps) +
           " time steps, more than the " + FormatShortest(kMaxRunSteps) +
           " a run may take (a slip of a duration or a speed?)";
  }
  const double limit = MaxRunBytes();
  if (keeps_histories && plan.bytes > limit) {
    return "the run lasts " + FormatRounded(plan.duration_s) +
           " s: " + FormatShortest(plan.samples) +
           " output samples, whose time histories need about " + Bytes(plan.bytes) +
           " of memory, more than half this machine's (" + Bytes(limit) + ")";
  }
  return std::nullopt;
}

}  // namespace vsopt::model
