#include "model/simulation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "model/dynamics.hpp"
#include "model/envelope_kernel.hpp"
#include "model/format.hpp"
#include "model/time_loops.hpp"

namespace vsopt::model {

// The rigid-disc envelope: the height of the lowest point of a disc of the unloaded radius R
// rolled over the road, on the road's grid extended by R (+ one sample) at both ends so that it
// is exact where the disc starts to feel the road. The tyre characteristic then acts on the
// deflection from this envelope (docs/model.md, "Tyre contact"; a 200 mm half-round bump gives a
// finite slope, so a bounded force rate).
// Exact at the grid points for the piecewise-linear road: the maximum of h(s) + sqrt(R^2 -
// (s - x)^2) is either at a sample (first pass, O(N R/spacing), vectorised over x) or inside a
// segment of slope m at s - x = R m / sqrt(1 + m^2), which for a uniform grid happens for one
// grid x per segment (second pass, O(N)).
RoadProfile DiscEnvelope(const RoadProfile& road, double radius_m) {
  if (!(radius_m > 0.0) || !std::isfinite(radius_m)) {
    throw std::invalid_argument("DiscEnvelope: radius must be positive and finite");
  }
  const std::vector<double>& h = road.heights_m();
  const double dx = road.spacing_m();
  const long n = static_cast<long>(h.size());
  const long w = static_cast<long>(std::floor(radius_m / dx));  // samples within R of x
  const long extra = w + 1;
  const long m = n + 2 * extra;
  // padded[i + w + j] is the road at output point i plus j samples (j in [-w, w]).
  const long offset = 2 * w + 1;
  std::vector<double> padded(static_cast<std::size_t>(m + 2 * w));
  for (long p = 0; p < m + 2 * w; ++p) {
    padded[static_cast<std::size_t>(p)] =
        h[static_cast<std::size_t>(std::clamp(p - offset, 0L, n - 1))];
  }
  std::vector<double> envelope(static_cast<std::size_t>(m),
                               -std::numeric_limits<double>::infinity());
  double* e = envelope.data();
  std::vector<double> lift(static_cast<std::size_t>(2 * w + 1));
  for (long j = -w; j <= w; ++j) {
    const double u = static_cast<double>(j) * dx;
    lift[static_cast<std::size_t>(j + w)] =
        std::sqrt(std::max(0.0, radius_m * radius_m - u * u)) - radius_m;
  }
  // In blocks of output points: e[i] >= road[i] (offset 0, lift 0), so an offset whose best
  // candidate over the block (the highest road sample its row reaches there, plus the lift) is
  // below the block's lowest road[i] cannot be the maximum anywhere in it and is skipped. Exact
  // (the same maxima). The highest sample of a row segment is bounded by the maxima of the (at
  // most two) aligned blocks of the padded road it spans.
  constexpr long kBlock = 64;
  const long padded_size = m + 2 * w;
  std::vector<double> block_max(static_cast<std::size_t>(padded_size / kBlock + 1),
                                -std::numeric_limits<double>::infinity());
  for (long p = 0; p < padded_size; ++p) {
    double& top = block_max[static_cast<std::size_t>(p / kBlock)];
    top = std::max(top, padded[static_cast<std::size_t>(p)]);
  }
  internal::EnvelopeMaxima({.padded = padded.data(),
                            .lift = lift.data(),
                            .block_max = block_max.data(),
                            .envelope = e,
                            .points = m,
                            .half_width = w,
                            .block = kBlock});  // SIMD, per target (envelope_kernel.cpp)
  // Where the disc rests on one interval's line between two samples (its touch point ahead of
  // or behind x): a candidate the row maxima miss on a steep interval.
  internal::EnvelopeTouchMaxima({.heights = h.data(),
                                 .envelope = e,
                                 .samples = n,
                                 .points = m,
                                 .extra = extra,
                                 .spacing = dx,
                                 .radius = radius_m});  // SIMD, per target
  return RoadProfile(road.start_m() - static_cast<double>(extra) * dx, dx, std::move(envelope),
                     road.description() + ", disc envelope R = " + FormatShortest(radius_m) + " m");
}

PreparedRoad::PreparedRoad(RoadProfile road, const Vehicle& vehicle) : road_(std::move(road)) {
  for (const Axle& axle : vehicle.axles) {
    if (axle.tyre.model != TyreModel::kDisc) continue;
    const double r = axle.tyre.radius_m;
    const bool have = std::any_of(envelopes_.begin(), envelopes_.end(),
                                  [r](const auto& e) { return e.first == r; });
    if (!have) envelopes_.emplace_back(r, DiscEnvelope(road_, r));
  }
}

const RoadProfile& PreparedRoad::ForTyre(TyreModel model, double radius_m) const {
  if (model == TyreModel::kPoint) return road_;
  for (const auto& [r, envelope] : envelopes_) {
    if (r == radius_m) return envelope;
  }
  throw std::invalid_argument("PreparedRoad: no disc envelope for radius " +
                              FormatShortest(radius_m) +
                              " m (prepare the road with the vehicle it is used for)");
}

namespace {

std::string TyreModels(const Vehicle& vehicle) {
  std::string out;
  for (const Axle& a : vehicle.axles) {
    if (!out.empty()) out += ",";
    out += a.tyre.model == TyreModel::kDisc ? "disc" : "point";
  }
  return out;
}

// One run's scalar loop over `dynamics`; records into `r` when given.
internal::ScalarLoop MakeLoop(Dynamics& dynamics, const Vehicle& vehicle,
                              const internal::RunLength& length, const SimulationOptions& options) {
  internal::ScalarLoop loop;
  loop.dynamics = &dynamics;
  loop.length = length;
  loop.dt_s = options.dt_s;
  loop.driver_x_m = vehicle.driver_x_m;
  const StaticEquilibrium& eq = dynamics.equilibrium();
  for (int k = 0; k < dynamics.axles(); ++k) {
    loop.static_compression[static_cast<std::size_t>(k)] = eq.suspension_compression[k];
  }
  return loop;
}

constexpr int kAxleChannels = 8;

std::array<std::vector<double>*, kAxleChannels> AxleChannels(AxleResponse& a) {
  return {&a.tyre_force,       &a.tyre_deflection, &a.suspension_deflection, &a.suspension_velocity,
          &a.suspension_force, &a.bump_stop_force, &a.wheel_travel,          &a.road_height};
}

std::array<std::vector<double>*, 6> BodyChannels(Response& r) {
  return {&r.time,       &r.driver_acceleration, &r.body_displacement,
          &r.body_pitch, &r.body_acceleration,   &r.pitch_acceleration};
}

// Sizes every channel of r once (a reused Response of the same length is not touched before the
// loop, and the loop does no capacity checks) and points the loop at them.
void PrepareRecording(const Vehicle& vehicle, const Dynamics& dynamics, double dt_s,
                      double speed_mps, const internal::RunLength& length, Response& r,
                      internal::ScalarLoop& loop) {
  const int n = dynamics.axles();
  r.dt_s = dt_s;
  r.output_dt_s = dt_s * static_cast<double>(length.every);
  r.speed_mps = speed_mps;
  r.tyre_models = TyreModels(vehicle);
  const StaticEquilibrium& eq = dynamics.equilibrium();
  r.static_tyre_force = eq.tyre_force;
  r.static_suspension_deflection = eq.suspension_compression;
  r.static_suspension_force = eq.suspension_force;
  r.axles.resize(static_cast<std::size_t>(n));
  const auto body = BodyChannels(r);
  for (std::size_t c = 0; c < body.size(); ++c) {
    body[c]->resize(length.samples);
    loop.body[c] = body[c]->data();
  }
  for (int k = 0; k < n; ++k) {
    const auto channels = AxleChannels(r.axles[static_cast<std::size_t>(k)]);
    for (int c = 0; c < kAxleChannels; ++c) {
      channels[c]->resize(length.samples);
      loop.axle[k][c] = channels[c]->data();
    }
  }
  loop.record = true;
}

// Runs the loop; a run that diverges leaves r cut back to the samples it wrote.
void Run(internal::ScalarLoop& loop, Response* r) {
  try {
    internal::RunScalarLoop(loop);
  } catch (const SimulationDiverged&) {
    if (r != nullptr) {
      for (std::vector<double>* v : BodyChannels(*r)) v->resize(loop.written);
      for (AxleResponse& a : r->axles) {
        for (std::vector<double>* v : AxleChannels(a)) v->resize(loop.written);
      }
    }
    throw;
  }
}

}  // namespace

namespace internal {

void CheckOptions(const SimulationOptions& options) {
  if (!(options.dt_s > 0.0) || !std::isfinite(options.dt_s)) {
    throw std::invalid_argument("Simulate: dt must be positive and finite");
  }
  if (options.output_every < 1) throw std::invalid_argument("Simulate: output_every must be >= 1");
  if (options.duration_s &&
      (!(*options.duration_s >= 0.0) || !std::isfinite(*options.duration_s))) {
    throw std::invalid_argument("Simulate: duration must be zero or positive and finite");
  }
}

RunLength RunLengthOf(const PreparedRoad& road, double speed_mps,
                      const SimulationOptions& options) {
  RunLength length;
  const double duration =
      options.duration_s ? *options.duration_s : std::max(0.0, road.profile().end_m()) / speed_mps;
  length.steps = static_cast<long>(std::floor(duration / options.dt_s + 1e-9));
  length.every = options.output_every;
  length.samples = static_cast<std::size_t>(length.steps / length.every + 1);
  return length;
}

std::optional<std::string> Divergence(double t_next_s, int dofs, const DynamicState& state) {
  for (int j = 0; j < dofs; ++j) {
    const double q = state.q[j], v = state.v[j];
    if (!std::isfinite(q) || !std::isfinite(v)) {
      return "simulation diverged at t = " + FormatShortest(t_next_s) + " s: a state is not finite";
    }
    const double bound = j == 1 ? kMaxPitch : kMaxTravel;
    if (std::abs(q) > bound) {
      return "simulation diverged at t = " + FormatShortest(t_next_s) + " s: " +
             (j == 0   ? std::string("body bounce")
              : j == 1 ? std::string("body pitch")
                       : "wheel " + std::to_string(j - 1) + " travel") +
             " beyond its runaway bound";
    }
  }
  return std::nullopt;
}

}  // namespace internal

double SimulatedDuration(const PreparedRoad& road, double speed_mps,
                         const SimulationOptions& options) {
  internal::CheckOptions(options);
  if (!(speed_mps > 0.0) || !std::isfinite(speed_mps)) {
    throw std::invalid_argument("Simulate: speed must be positive and finite");
  }
  return static_cast<double>(internal::RunLengthOf(road, speed_mps, options).steps) * options.dt_s;
}

Response Simulate(const Vehicle& vehicle, const PreparedRoad& road, double speed_mps,
                  const SimulationOptions& options) {
  Response r;
  SimulateInto(vehicle, road, speed_mps, options, r);
  return r;
}

void SimulateInto(const Vehicle& vehicle, const PreparedRoad& road, double speed_mps,
                  const SimulationOptions& options, Response& r) {
  internal::CheckOptions(options);
  Dynamics dynamics(vehicle, road, speed_mps);
  const internal::RunLength length = internal::RunLengthOf(road, speed_mps, options);
  internal::ScalarLoop loop = MakeLoop(dynamics, vehicle, length, options);
  PrepareRecording(vehicle, dynamics, options.dt_s, speed_mps, length, r, loop);
  Run(loop, &r);
}

Criteria SimulateCriteria(const Vehicle& vehicle, const PreparedRoad& road, double speed_mps,
                          const SimulationOptions& options, const CriteriaRequest& request,
                          Response* history) {
  // The criteria's own errors (window, sample rate) come before any step.
  const CriteriaPlan plan =
      PlanCriteria(static_cast<int>(vehicle.axles.size()), road, speed_mps, options, request);
  return SimulateCriteria(vehicle, road, speed_mps, options, plan, history);
}

CriteriaPlan PlanCriteria(int n_axles, const PreparedRoad& road, double speed_mps,
                          const SimulationOptions& options, const CriteriaRequest& request) {
  internal::CheckOptions(options);
  if (!(speed_mps > 0.0) || !std::isfinite(speed_mps)) {
    throw std::invalid_argument("Simulate: speed must be positive and finite");
  }
  const internal::RunLength length = internal::RunLengthOf(road, speed_mps, options);
  return CriteriaPlan(n_axles, options.dt_s, options.output_every, length.samples, request);
}

Criteria SimulateCriteria(const Vehicle& vehicle, const PreparedRoad& road, double speed_mps,
                          const SimulationOptions& options, const CriteriaPlan& plan,
                          Response* history) {
  internal::CheckOptions(options);
  Dynamics dynamics(vehicle, road, speed_mps);
  const internal::RunLength length = internal::RunLengthOf(road, speed_mps, options);
  if (plan.samples() != length.samples || plan.n_axles() != dynamics.axles() ||
      plan.output_dt_s() != options.dt_s * static_cast<double>(options.output_every)) {
    throw std::logic_error("SimulateCriteria: the criteria plan is for another run");
  }
  internal::ScalarLoop loop = MakeLoop(dynamics, vehicle, length, options);
  loop.plan = &plan;
  if (history != nullptr) {
    PrepareRecording(vehicle, dynamics, options.dt_s, speed_mps, length, *history, loop);
  }
  Run(loop, history);
  return FinishCriteria(plan, loop.measures);
}

Response Simulate(const Vehicle& vehicle, const RoadProfile& road, double speed_mps,
                  const SimulationOptions& options) {
  return Simulate(vehicle, PreparedRoad(road, vehicle), speed_mps, options);
}

}  // namespace vsopt::model
