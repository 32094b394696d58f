#include "model/dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/simulation.hpp"

namespace vsopt::model {

SegmentCursor::SegmentCursor(const Characteristic& c)
    : x_(c.x().data()), y_(c.y().data()), last_(static_cast<int>(c.size()) - 2) {
  slope_.resize(c.size() - 1);
  for (std::size_t i = 0; i + 1 < c.size(); ++i) {
    slope_[i] = (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]);
  }
}

Dynamics::Dynamics(const Vehicle& vehicle, const PreparedRoad& road, double speed_mps)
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
    d.road = &road.ForTyre(a.tyre.model, a.tyre.radius_m);
    d.road_heights = d.road->heights_m().data();
    d.road_samples = d.road->heights_m().size();
    d.road_last = static_cast<double>(d.road_samples - 1);
    d.road_start = d.road->start_m();
    d.road_inverse_spacing = 1.0 / d.road->spacing_m();
    d.disc = a.tyre.model == TyreModel::kDisc;
    d.x0 = a.x_m;
    d.s0 = equilibrium_.suspension_compression[k];
    d.d0 = equilibrium_.tyre_deflection[k];
    d.inverse_mass = 1.0 / a.unsprung_mass_kg;
    d.tyre_damping = a.tyre.damping_n_s_per_m;
    d.has_arm = a.arm.has_value();
    if (d.has_arm) {
      d.arm_length = a.arm->length_m;
      d.sin_beta0 = a.arm->pivot_height_m / a.arm->length_m;
      d.cos_beta0 = std::sqrt(1.0 - d.sin_beta0 * d.sin_beta0);
    }
  }
}

void Dynamics::Accelerations(double t, const DynamicState& state, std::array<double, kMaxDofs>& a,
                             std::array<AxleState, kMaxAxles>* axle_states) {
  const double z = state.q[0], theta = state.q[1];
  const double z_dot = state.v[0], theta_dot = state.v[1];
  double body_force = 0.0, body_moment = 0.0;
  for (int k = 0; k < n_; ++k) {
    AxleData& d = axle_[k];
    const double w = state.q[2 + k], w_dot = state.v[2 + k];
    const double base = d.s0 + w - z;  // s without the pitch term
    double x = d.x0, tan_beta = 0.0;
    double s = base - x * theta;
    if (d.has_arm) {
      // x_k(s) at s evaluated with x_k0 in the pitch term: x and tan(beta) then differ from the
      // exact fixed point by tan(beta) (x - x0) theta, about 1e-6 m, far below the small-angle
      // model's own error (ours). sin(beta) is clamped short of +-1: the arm cannot pass
      // vertical (a runaway state anyway).
      const double sin_beta = std::clamp(d.sin_beta0 - (s - d.s0) / d.arm_length, -0.999, 0.999);
      const double cos_beta = std::sqrt(1.0 - sin_beta * sin_beta);
      x = d.x0 - d.arm_length * (cos_beta - d.cos_beta0);
      tan_beta = sin_beta / cos_beta;
      s = base - x * theta;
    }
    // s = s0 + w - z - x(s) theta  =>  s_dot (1 - tan(beta) theta) = w_dot - z_dot - x theta_dot.
    const double s_dot = (w_dot - z_dot - x * theta_dot) / (1.0 - tan_beta * theta);
    const double x_dot = -tan_beta * s_dot;
    const double position = speed_ * t + (x - front_x0_);
    // The road (or envelope) height and slope in one look-up, as RoadProfile::Height/Slope.
    double r, slope;
    {
      const double u = (position - d.road_start) * d.road_inverse_spacing;
      if (u <= 0.0) {
        r = d.road_heights[0];
        slope = 0.0;
      } else if (u >= d.road_last) {
        r = d.road_heights[d.road_samples - 1];
        slope = 0.0;
      } else {
        const auto i = static_cast<std::size_t>(u);
        const double h0 = d.road_heights[i], h1 = d.road_heights[i + 1];
        slope = (h1 - h0) * d.road_inverse_spacing;
        r = h0 + (u - static_cast<double>(i)) * (h1 - h0);
      }
    }
    const double deflection = d.d0 + r - w;
    double tyre_force = 0.0;
    if (deflection > 0.0) {
      const double deflection_dot = slope * (speed_ + x_dot) - w_dot;
      tyre_force = std::max(0.0, d.tyre(deflection) + d.tyre_damping * deflection_dot);
    }
    const double spring = d.spring(s);
    const double damper = d.damper(s_dot);
    const double bump = (d.has_bump_stop && s > d.bump_stop_start) ? d.bump_stop(s) : 0.0;
    const double suspension = spring + damper + bump;
    const double horizontal = d.disc ? -tyre_force * slope : 0.0;
    const double transmitted = suspension + horizontal * tan_beta;
    body_force += transmitted;
    body_moment += x * transmitted;
    a[2 + k] = (tyre_force - transmitted) * d.inverse_mass - g_;
    if (axle_states != nullptr) {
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
      out.road_height = r;
      out.road_position = position;
      out.x = x;
    }
  }
  a[0] = body_force * inverse_body_mass_ - g_;
  a[1] = body_moment * inverse_inertia_;
}

void Dynamics::Step(double t, double dt, DynamicState& state, std::array<double, kMaxDofs>* a0,
                    std::array<AxleState, kMaxAxles>* axle_states) {
  const int m = dofs();
  std::array<double, kMaxDofs> k1{}, k2{}, k3{}, k4{};
  DynamicState y;
  Accelerations(t, state, k1, axle_states);
  if (a0 != nullptr) *a0 = k1;
  const double h = 0.5 * dt;
  for (int i = 0; i < m; ++i) {
    y.q[i] = state.q[i] + h * state.v[i];
    y.v[i] = state.v[i] + h * k1[i];
  }
  Accelerations(t + h, y, k2, nullptr);
  DynamicState y2;
  for (int i = 0; i < m; ++i) {
    y2.q[i] = state.q[i] + h * y.v[i];
    y2.v[i] = state.v[i] + h * k2[i];
  }
  Accelerations(t + h, y2, k3, nullptr);
  DynamicState y3;
  for (int i = 0; i < m; ++i) {
    y3.q[i] = state.q[i] + dt * y2.v[i];
    y3.v[i] = state.v[i] + dt * k3[i];
  }
  Accelerations(t + dt, y3, k4, nullptr);
  const double sixth = dt / 6.0;
  for (int i = 0; i < m; ++i) {
    // Position rates are the stage velocities: v, y.v, y2.v, y3.v.
    state.q[i] += sixth * (state.v[i] + 2.0 * y.v[i] + 2.0 * y2.v[i] + y3.v[i]);
    state.v[i] += sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
}

}  // namespace vsopt::model
