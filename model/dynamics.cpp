#include "model/dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "model/simulation.hpp"

namespace vsopt::model {

SegmentCursor::SegmentCursor(const Characteristic& c) {
  const std::vector<double>& x = c.x();
  const std::vector<double>& y = c.y();
  const std::size_t n = c.size();
  segments_.resize(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    Segment& s = segments_[i];
    s.lo = i == 0 ? std::numeric_limits<double>::quiet_NaN() : x[i];
    s.hi = i + 2 == n ? std::numeric_limits<double>::quiet_NaN() : x[i + 1];
    s.x = x[i];
    s.y = y[i];
    s.slope = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
  }
  current_ = segments_.data();
}

Dynamics::Dynamics(const Vehicle& vehicle, const PreparedRoad& road, double speed_mps,
                   EnvelopeWait wait)
    : equilibrium_(SolveStaticEquilibrium(vehicle)) {  // validates the vehicle
  if (!(speed_mps > 0.0) || !std::isfinite(speed_mps)) {
    throw std::invalid_argument("Simulate: speed must be positive and finite");
  }
  n_ = static_cast<int>(vehicle.axles.size());
  speed_ = speed_mps;
  g_ = vehicle.gravity_m_per_s2;
  inverse_body_mass_ = 1.0 / vehicle.body_mass_kg;
  inverse_inertia_ = n_ > 1 ? 1.0 / vehicle.pitch_inertia_kg_m2 : 0.0;  // quarter car: no pitch
  front_x0_ = vehicle.axles.front().x_m;
  for (int k = 0; k < n_; ++k) {
    const Axle& a = vehicle.axles[k];
    AxleData& d = axle_[k];
    d.spring = SegmentCursor(a.spring);
    d.damper = SegmentCursor(a.damper);
    d.tyre = SegmentCursor(a.tyre.force);
    d.has_bump_stop = a.bump_stop.has_value();
    if (d.has_bump_stop) {
      d.bump_stop = SegmentCursor(*a.bump_stop);
      d.bump_stop_start = a.bump_stop->x().front();
    }
    if (wait == EnvelopeWait::kWhole) road.ForTyre(a.tyre.model, a.tyre.radius_m);
    const PreparedRoad::RoadView profile = road.ForTyreAsComputed(a.tyre.model, a.tyre.radius_m);
    d.road_heights = profile.heights;
    d.road_samples = profile.samples;
    d.road_last = static_cast<double>(d.road_samples - 1);
    d.road_start = profile.start_m;
    d.road_inverse_spacing = 1.0 / profile.spacing_m;
    d.disc = a.tyre.model == TyreModel::kDisc;
    d.x0 = a.x_m;
    d.s0 = equilibrium_.suspension_compression[k];
    d.d0 = equilibrium_.tyre_deflection[k];
    d.inverse_mass = 1.0 / a.unsprung_mass_kg;
    d.tyre_damping = a.tyre.damping_n_s_per_m;
    d.has_arm = a.arm.has_value();
    if (d.has_arm) {
      d.arm_length = a.arm->length_m;
      d.inverse_arm_length = 1.0 / a.arm->length_m;
      d.sin_beta0 = a.arm->pivot_height_m / a.arm->length_m;
      d.cos_beta0 = std::sqrt(1.0 - d.sin_beta0 * d.sin_beta0);
      d.x_pivot = d.x0 + d.arm_length * d.cos_beta0;
      d.x_pivot_in_samples = d.x_pivot * d.road_inverse_spacing;
      d.arm_length_in_samples = d.arm_length * d.road_inverse_spacing;
    }
    reach_ = std::max(reach_, d.has_arm ? std::max(d.x0, d.x_pivot) : d.x0);
  }
}

// Inlined into StepN: the stages then pass state and accelerations in registers, not through
// memory (store-to-load forwarding is on the critical path).
template <int N, bool kRecord>
[[gnu::always_inline]] inline void Dynamics::Evaluate(
    double t, const DynamicState& state, std::array<double, kMaxDofs>& a,
    std::array<AxleState, kMaxAxles>* axle_states) {
  const double z = state.q[0], theta = state.q[1];
  const double z_dot = state.v[0], theta_dot = state.v[1];
  const double travelled = speed_ * t - front_x0_;  // road position of the CG's x = 0, m
  double body_force = 0.0, body_moment = 0.0;
  double wheel_acceleration[N];
  for (int k = 0; k < N; ++k) {
    AxleData& d = axle_[k];
    const double w = state.q[2 + k], w_dot = state.v[2 + k];
    // The sums below are arranged for a short dependency chain (the stages of RK4 are serial,
    // so latency, not instruction count, bounds the loop): everything that does not depend on
    // the arm angle is formed alongside the square root.
    const double relative = w - z, relative_rate = w_dot - z_dot;
    double x, s, s_dot, tan_beta = 0.0;
    double x_in_samples;  // x / road spacing
    if (d.has_arm) {
      // x_k(s) at s evaluated with x_k0 in the pitch term: x and tan(beta) then differ from the
      // exact fixed point by tan(beta) (x - x0) theta, about 1e-6 m, far below the small-angle
      // model's own error (ours). sin(beta) is clamped short of +-1: the arm cannot pass
      // vertical (a runaway state anyway).
      const double sin_beta =
          std::clamp(d.sin_beta0 - (relative - d.x0 * theta) * d.inverse_arm_length, -0.999, 0.999);
      const double cos_beta = std::sqrt(1.0 - sin_beta * sin_beta);
      // x = x0 - l (cos - cos0) = x_pivot - l cos, x_pivot = x0 + l cos0.
      x = d.x_pivot - d.arm_length * cos_beta;
      x_in_samples = d.x_pivot_in_samples - d.arm_length_in_samples * cos_beta;
      s = (d.s0 + relative - d.x_pivot * theta) + (d.arm_length * theta) * cos_beta;
      // s = s0 + w - z - x(s) theta  =>  s_dot (1 - tan(beta) theta) = w_dot - z_dot - x
      // theta_dot, i.e. s_dot = (w_dot - z_dot - x theta_dot) cos / (cos - sin theta).
      const double rate = (relative_rate - d.x_pivot * theta_dot) +
                          (d.arm_length * theta_dot) * cos_beta;  // w_dot - z_dot - x theta_dot
      s_dot = rate * cos_beta / (cos_beta - sin_beta * theta);
      tan_beta = sin_beta / cos_beta;
    } else {
      x = d.x0;
      x_in_samples = d.x0 * d.road_inverse_spacing;
      s = d.s0 + relative - x * theta;
      s_dot = relative_rate - x * theta_dot;
    }
    const double x_dot = -tan_beta * s_dot;
    // The road (or envelope) height and slope in one look-up, as RoadProfile::Height/Slope, at
    // the road position travelled + x.
    double road, slope;
    {
      const double u = (travelled - d.road_start) * d.road_inverse_spacing + x_in_samples;
      if (u <= 0.0) {
        road = d.road_heights[0];
        slope = 0.0;
      } else if (u >= d.road_last) {
        road = d.road_heights[d.road_samples - 1];
        slope = 0.0;
      } else {
        const auto i = static_cast<std::size_t>(u);
        const double h0 = d.road_heights[i], h1 = d.road_heights[i + 1];
        slope = (h1 - h0) * d.road_inverse_spacing;
        road = h0 + (u - static_cast<double>(i)) * (h1 - h0);
      }
    }
    const double deflection = (d.d0 - w) + road;
    double tyre_force = 0.0;
    if (deflection > 0.0) {
      double force = d.tyre(deflection);
      // Skipped when zero (the usual case): keeps s_dot, through x_dot, off the tyre's chain.
      if (d.tyre_damping != 0.0) {
        const double deflection_dot = slope * (speed_ + x_dot) - w_dot;
        force += d.tyre_damping * deflection_dot;
      }
      tyre_force = std::max(0.0, force);
    }
    const double spring = d.spring(s);
    const double bump = (d.has_bump_stop && s > d.bump_stop_start) ? d.bump_stop(s) : 0.0;
    const double damper = d.damper(s_dot);
    const double suspension = (spring + bump) + damper;  // the damper comes last in the chain
    // The disc's horizontal force -F_t slope, transmitted through the arm with tan(beta).
    const double horizontal_gain = d.disc ? slope * tan_beta : 0.0;
    const double transmitted = suspension - tyre_force * horizontal_gain;
    body_force += transmitted;
    body_moment += x * transmitted;
    wheel_acceleration[k] =
        (tyre_force * (1.0 + horizontal_gain) - suspension) * d.inverse_mass - g_;
    if constexpr (kRecord) {
      AxleState& out = (*axle_states)[k];
      out.compression = s;
      out.compression_rate = s_dot;
      out.spring_force = spring;
      out.damper_force = damper;
      out.bump_stop_force = bump;
      out.suspension_force = suspension;
      out.transmitted_force = transmitted;
      out.tyre_deflection = deflection;
      out.tyre_force = tyre_force;
      out.road_height = road;
      out.road_position = travelled + x;
      out.x = x;
    }
  }
  a[0] = body_force * inverse_body_mass_ - g_;
  a[1] = body_moment * inverse_inertia_;
  for (int k = 0; k < N; ++k) a[2 + k] = wheel_acceleration[k];
}

void Dynamics::Accelerations(double t, const DynamicState& state, std::array<double, kMaxDofs>& a,
                             std::array<AxleState, kMaxAxles>* axle_states) {
  static_assert(kMaxAxles == 4, "Accelerations dispatches on 1 to 4 axles");
  if (axle_states != nullptr) {
    switch (n_) {
      case 1:
        return Evaluate<1, true>(t, state, a, axle_states);
      case 2:
        return Evaluate<2, true>(t, state, a, axle_states);
      case 3:
        return Evaluate<3, true>(t, state, a, axle_states);
      default:
        return Evaluate<4, true>(t, state, a, axle_states);
    }
  }
  switch (n_) {
    case 1:
      return Evaluate<1, false>(t, state, a, nullptr);
    case 2:
      return Evaluate<2, false>(t, state, a, nullptr);
    case 3:
      return Evaluate<3, false>(t, state, a, nullptr);
    default:
      return Evaluate<4, false>(t, state, a, nullptr);
  }
}

template <int N>
void Dynamics::StepN(double t, double dt, DynamicState& state, std::array<double, kMaxDofs>* a0,
                     std::array<AxleState, kMaxAxles>* axle_states) {
  constexpr int m = 2 + N;
  std::array<double, kMaxDofs> k1, k2, k3, k4;
  DynamicState y, y2, y3;
  if (axle_states != nullptr) {
    Evaluate<N, true>(t, state, k1, axle_states);
  } else {
    Evaluate<N, false>(t, state, k1, nullptr);
  }
  if (a0 != nullptr) *a0 = k1;
  const double h = 0.5 * dt;
  for (int i = 0; i < m; ++i) {
    y.q[i] = state.q[i] + h * state.v[i];
    y.v[i] = state.v[i] + h * k1[i];
  }
  Evaluate<N, false>(t + h, y, k2, nullptr);
  for (int i = 0; i < m; ++i) {
    y2.q[i] = state.q[i] + h * y.v[i];
    y2.v[i] = state.v[i] + h * k2[i];
  }
  Evaluate<N, false>(t + h, y2, k3, nullptr);
  for (int i = 0; i < m; ++i) {
    y3.q[i] = state.q[i] + dt * y2.v[i];
    y3.v[i] = state.v[i] + dt * k3[i];
  }
  Evaluate<N, false>(t + dt, y3, k4, nullptr);
  const double sixth = dt / 6.0;
  for (int i = 0; i < m; ++i) {
    // Position rates are the stage velocities: v, y.v, y2.v, y3.v.
    state.q[i] += sixth * (state.v[i] + 2.0 * y.v[i] + 2.0 * y2.v[i] + y3.v[i]);
    state.v[i] += sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
}

void Dynamics::Step(double t, double dt, DynamicState& state, std::array<double, kMaxDofs>* a0,
                    std::array<AxleState, kMaxAxles>* axle_states) {
  switch (n_) {
    case 1:
      return StepN<1>(t, dt, state, a0, axle_states);
    case 2:
      return StepN<2>(t, dt, state, a0, axle_states);
    case 3:
      return StepN<3>(t, dt, state, a0, axle_states);
    default:
      return StepN<4>(t, dt, state, a0, axle_states);
  }
}

}  // namespace vsopt::model
