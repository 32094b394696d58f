#include "model/modes.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "model/equilibrium.hpp"

namespace vsopt::model {

std::vector<Mode> LinearModes(const Vehicle& vehicle) {
  const StaticEquilibrium eq = SolveStaticEquilibrium(vehicle);  // validates
  const int n = static_cast<int>(vehicle.axles.size());
  const bool pitch = n > 1;
  const int body = pitch ? 2 : 1;
  const int dofs = body + n;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(dofs, dofs);
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(dofs, dofs);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(dofs, dofs);
  m(0, 0) = vehicle.body_mass_kg;
  if (pitch) m(1, 1) = vehicle.pitch_inertia_kg_m2;
  for (int a = 0; a < n; ++a) {
    const Axle& axle = vehicle.axles[a];
    const int wheel = body + a;
    m(wheel, wheel) = axle.unsprung_mass_kg;
    const double s0 = eq.suspension_compression[a];
    double ks = axle.spring.Slope(s0);
    if (axle.bump_stop && s0 > axle.bump_stop->x().front()) ks += axle.bump_stop->Slope(s0);
    const double eps = 1e-9;  // m/s: the segments either side of zero velocity
    const double cs = 0.5 * (axle.damper.Slope(eps) + axle.damper.Slope(-eps));
    const double kt =
        eq.tyre_deflection[a] > 0.0 ? axle.tyre.force.Slope(eq.tyre_deflection[a]) : 0.0;
    // s = w - z - x theta: gradient g, contribution k g g'.
    Eigen::VectorXd g = Eigen::VectorXd::Zero(dofs);
    g(0) = -1.0;
    if (pitch) g(1) = -axle.x_m;
    g(wheel) = 1.0;
    k += ks * g * g.transpose();
    c += cs * g * g.transpose();
    k(wheel, wheel) += kt;
    c(wheel, wheel) += axle.tyre.damping_n_s_per_m;
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(k, m);
  if (solver.info() != Eigen::Success) {
    throw std::invalid_argument("LinearModes: eigenvalue problem failed");
  }
  // Reference length for comparing pitch with bounce: the radius of gyration.
  const double gyration = std::sqrt(vehicle.pitch_inertia_kg_m2 / vehicle.body_mass_kg);
  std::vector<Mode> modes;
  for (int i = 0; i < dofs; ++i) {
    const double lambda = std::max(0.0, solver.eigenvalues()(i));
    const Eigen::VectorXd v = solver.eigenvectors().col(i);
    Mode mode;
    const double omega = std::sqrt(lambda);
    mode.frequency_hz = omega / (2.0 * std::numbers::pi);
    const double mass = v.dot(m * v);
    mode.damping_ratio = omega > 0.0 ? v.dot(c * v) / (2.0 * omega * mass) : 0.0;
    // Kinetic-energy shares: body vs each wheel.
    Eigen::VectorXd energy = (v.array() * (m * v).array()).matrix();
    const double body_energy = energy.head(body).sum();
    int best_wheel = 0;
    for (int a = 1; a < n; ++a) {
      if (energy(body + a) > energy(body + best_wheel)) best_wheel = a;
    }
    if (body_energy >= energy(body + best_wheel)) {
      const bool is_pitch = pitch && std::abs(v(1)) * gyration > std::abs(v(0));
      mode.name = is_pitch ? "body pitch" : "body bounce";
    } else {
      mode.name = "wheel hop axle " + std::to_string(best_wheel + 1);
    }
    const double scale = v.cwiseAbs().maxCoeff();
    mode.shape.resize(static_cast<std::size_t>(2 + n), 0.0);
    mode.shape[0] = v(0) / scale;
    if (pitch) mode.shape[1] = v(1) / scale;
    for (int a = 0; a < n; ++a) mode.shape[2 + a] = v(body + a) / scale;
    modes.push_back(std::move(mode));
  }
  return modes;
}

}  // namespace vsopt::model
