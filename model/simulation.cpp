#include "model/simulation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "model/dynamics.hpp"
#include "model/format.hpp"
#include "model/time_loops.hpp"

namespace vsopt::model {

namespace {

std::string TyreModels(const Vehicle& vehicle) {
  std::string out;
  for (const Axle& a : vehicle.axles) {
    if (!out.empty()) out += ",";
    out += a.tyre.model == TyreModel::kDisc ? "disc" : "point";
  }
  return out;
}

// One run's scalar loop over `dynamics`, which follows the road's envelopes as they are computed.
internal::ScalarLoop MakeLoop(Dynamics& dynamics, const PreparedRoad& road, const Vehicle& vehicle,
                              const internal::RunLength& length, const SimulationOptions& options) {
  internal::ScalarLoop loop;
  loop.dynamics = &dynamics;
  loop.road = road.EnvelopesComplete() ? nullptr : &road;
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
  Dynamics dynamics(vehicle, road, speed_mps, Dynamics::EnvelopeWait::kAsComputed);
  const internal::RunLength length = internal::RunLengthOf(road, speed_mps, options);
  internal::ScalarLoop loop = MakeLoop(dynamics, road, vehicle, length, options);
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
  Dynamics dynamics(vehicle, road, speed_mps, Dynamics::EnvelopeWait::kAsComputed);
  const internal::RunLength length = internal::RunLengthOf(road, speed_mps, options);
  if (plan.samples() != length.samples || plan.n_axles() != dynamics.axles() ||
      plan.output_dt_s() != options.dt_s * static_cast<double>(options.output_every)) {
    throw std::logic_error("SimulateCriteria: the criteria plan is for another run");
  }
  internal::ScalarLoop loop = MakeLoop(dynamics, road, vehicle, length, options);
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
