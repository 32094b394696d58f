#include "model/simulation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "model/dynamics.hpp"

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
  for (long b0 = 0; b0 < m; b0 += kBlock) {
    const long b1 = std::min(m, b0 + kBlock);
    double lowest = std::numeric_limits<double>::infinity();
    for (long i = b0; i < b1; ++i) {
      lowest = std::min(lowest, padded[static_cast<std::size_t>(i + w)]);
    }
    for (long j = -w; j <= w; ++j) {
      const double l = lift[static_cast<std::size_t>(j + w)];
      // The row covers padded[b0 + w + j .. b1 - 1 + w + j], fewer than kBlock samples.
      const auto first = static_cast<std::size_t>((b0 + w + j) / kBlock);
      const auto last = static_cast<std::size_t>((b1 - 1 + w + j) / kBlock);
      const double highest = std::max(block_max[first], block_max[last]);
      if (j != 0 && highest + l < lowest) continue;
      const double* row = padded.data() + (w + j);
      for (long i = b0; i < b1; ++i) {
        const double candidate = row[i] + l;
        e[i] = candidate > e[i] ? candidate : e[i];
      }
    }
  }
  for (long j = 0; j + 1 < n; ++j) {
    const double slope = (h[j + 1] - h[j]) / dx;
    if (slope == 0.0) continue;
    const double root = std::sqrt(1.0 + slope * slope);
    const double q = radius_m * slope / root;  // touch point ahead of x
    const long k = static_cast<long>(std::ceil(-q / dx));
    const long i = j + k + extra;
    if (i < 0 || i >= m) continue;
    const double candidate = h[j] + slope * static_cast<double>(k) * dx + radius_m * (root - 1.0);
    if (candidate > e[i]) e[i] = candidate;
  }
  return RoadProfile(road.start_m() - static_cast<double>(extra) * dx, dx, std::move(envelope),
                     road.description() + ", disc envelope R = " + std::to_string(radius_m) + " m");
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
                              std::to_string(radius_m) +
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

// Runaway bounds: far outside anything a vehicle can do, so only a blown-up run trips them.
constexpr double kMaxTravel = 10.0;  // m, body bounce and wheel travel
constexpr double kMaxPitch = 1.0;    // rad

}  // namespace

Response Simulate(const Vehicle& vehicle, const PreparedRoad& road, double speed_mps,
                  const SimulationOptions& options) {
  Response r;
  SimulateInto(vehicle, road, speed_mps, options, r);
  return r;
}

void SimulateInto(const Vehicle& vehicle, const PreparedRoad& road, double speed_mps,
                  const SimulationOptions& options, Response& r) {
  if (!(options.dt_s > 0.0) || !std::isfinite(options.dt_s)) {
    throw std::invalid_argument("Simulate: dt must be positive and finite");
  }
  if (options.output_every < 1) throw std::invalid_argument("Simulate: output_every must be >= 1");
  if (options.duration_s &&
      (!(*options.duration_s >= 0.0) || !std::isfinite(*options.duration_s))) {
    throw std::invalid_argument("Simulate: duration must be zero or positive and finite");
  }
  Dynamics dynamics(vehicle, road, speed_mps);
  const int n = dynamics.axles();
  const double dt = options.dt_s;
  const double duration =
      options.duration_s ? *options.duration_s : std::max(0.0, road.profile().end_m()) / speed_mps;
  const long steps = static_cast<long>(std::floor(duration / dt + 1e-9));
  const long every = options.output_every;
  const auto samples = static_cast<std::size_t>(steps / every + 1);

  r.dt_s = dt;
  r.output_dt_s = dt * static_cast<double>(every);
  r.speed_mps = speed_mps;
  r.tyre_models = TyreModels(vehicle);
  const StaticEquilibrium& eq = dynamics.equilibrium();
  r.static_tyre_force = eq.tyre_force;
  r.static_suspension_deflection = eq.suspension_compression;
  r.static_suspension_force = eq.suspension_force;
  // Every channel is sized once and written by index: a reused Response (same length) is not
  // touched before the loop, and the loop does no capacity checks. A run that diverges is cut
  // back to the samples it wrote.
  std::vector<double>* const body_channels[] = {
      &r.time,       &r.driver_acceleration, &r.body_displacement,
      &r.body_pitch, &r.body_acceleration,   &r.pitch_acceleration};
  r.axles.resize(static_cast<std::size_t>(n));
  constexpr int kAxleChannels = 8;
  auto axle_channels = [&](AxleResponse& a) {
    return std::array<std::vector<double>*, kAxleChannels>{
        &a.tyre_force,       &a.tyre_deflection, &a.suspension_deflection, &a.suspension_velocity,
        &a.suspension_force, &a.bump_stop_force, &a.wheel_travel,          &a.road_height};
  };
  std::array<double*, 6> body{};
  for (std::size_t c = 0; c < body.size(); ++c) {
    body_channels[c]->resize(samples);
    body[c] = body_channels[c]->data();
  }
  std::array<std::array<double*, kAxleChannels>, kMaxAxles> axle{};
  for (int k = 0; k < n; ++k) {
    const auto channels = axle_channels(r.axles[static_cast<std::size_t>(k)]);
    for (int c = 0; c < kAxleChannels; ++c) {
      channels[c]->resize(samples);
      axle[k][c] = channels[c]->data();
    }
  }
  std::size_t written = 0;
  auto cut_back = [&] {
    for (std::vector<double>* v : body_channels) v->resize(written);
    for (AxleResponse& a : r.axles) {
      for (std::vector<double>* v : axle_channels(a)) v->resize(written);
    }
  };

  // The time loop: no allocation (everything sized above), no virtual calls.
  const double driver_x = vehicle.driver_x_m;
  DynamicState state;  // static equilibrium: all zero
  std::array<double, kMaxDofs> a{};
  std::array<AxleState, kMaxAxles> axle_states{};
  auto record = [&](double t, const DynamicState& at) {
    const std::size_t i = written++;
    body[0][i] = t;
    body[1][i] = a[0] + driver_x * a[1];
    body[2][i] = at.q[0];
    body[3][i] = at.q[1];
    body[4][i] = a[0];
    body[5][i] = a[1];
    for (int k = 0; k < n; ++k) {
      const AxleState& s = axle_states[static_cast<std::size_t>(k)];
      double* const* out = axle[k].data();
      out[0][i] = s.tyre_force;
      out[1][i] = s.tyre_deflection;
      out[2][i] = s.compression;
      out[3][i] = s.compression_rate;
      out[4][i] = s.suspension_force;
      out[5][i] = s.bump_stop_force;
      out[6][i] = at.q[2 + k];
      out[7][i] = s.road_height;
    }
  };
  const int dofs = dynamics.dofs();
  for (long i = 0;; ++i) {
    const double t = static_cast<double>(i) * dt;
    const bool output = i % every == 0;
    if (i == steps) {
      if (output) {
        dynamics.Accelerations(t, state, a, &axle_states);
        record(t, state);
      }
      break;
    }
    // The first RK4 stage is the state at t: it doubles as the output sample.
    if (output) {
      const DynamicState at = state;
      dynamics.Step(t, dt, state, &a, &axle_states);
      record(t, at);
    } else {
      dynamics.Step(t, dt, state, nullptr, nullptr);
    }
    // One test for the usual case (NaN fails every comparison); the detailed one names the
    // failure.
    bool ok = true;
    for (int j = 0; j < dofs; ++j) {
      ok &= std::abs(state.q[j]) <= (j == 1 ? kMaxPitch : kMaxTravel);
      ok &= std::abs(state.v[j]) <= std::numeric_limits<double>::max();
    }
    if (ok) continue;
    for (int j = 0; j < dofs; ++j) {
      const double q = state.q[j], v = state.v[j];
      if (!std::isfinite(q) || !std::isfinite(v)) {
        cut_back();
        throw SimulationDiverged("simulation diverged at t = " + std::to_string(t + dt) +
                                 " s: a state is not finite");
      }
      const double bound = j == 1 ? kMaxPitch : kMaxTravel;
      if (std::abs(q) > bound) {
        cut_back();
        throw SimulationDiverged("simulation diverged at t = " + std::to_string(t + dt) + " s: " +
                                 (j == 0   ? std::string("body bounce")
                                  : j == 1 ? std::string("body pitch")
                                           : "wheel " + std::to_string(j - 1) + " travel") +
                                 " beyond its runaway bound");
      }
    }
  }
  if (written != samples) throw std::logic_error("Simulate: sample count mismatch");
}

Response Simulate(const Vehicle& vehicle, const RoadProfile& road, double speed_mps,
                  const SimulationOptions& options) {
  return Simulate(vehicle, PreparedRoad(road, vehicle), speed_mps, options);
}

}  // namespace vsopt::model
