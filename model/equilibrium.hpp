#pragma once
// Static equilibrium of a vehicle at rest on level ground (docs/model.md, "Checks it passes"), also
// for the statically indeterminate 3- and 4-axle vehicles.
//
// (ours) The zero-force lengths are taken consistent with a level body: with every spring and
// tyre at its zero-force length the body is level, and loading it moves the body point above
// axle k down by D_k = -(z0 + x_k theta0) = s_k + d_k (suspension compression plus tyre
// deflection) for one common bounce z0 (m, up) and pitch theta0 (rad, nose up). Per axle the
// wheel balance spring(s_k) + m_u g = tyre(D_k - s_k) fixes s_k (a monotone 1-D solve); the body
// balance sum F_k = M g, sum x_k F_k = 0 fixes (z0, theta0) (safeguarded Newton).
#include <stdexcept>
#include <string>
#include <vector>

#include "model/vehicle.hpp"

namespace vsopt::model {

struct StaticEquilibrium {
  std::vector<double> suspension_compression;  // m, s0_k from the zero-force length
  std::vector<double> tyre_deflection;         // m, d0_k from the unloaded radius
  std::vector<double> suspension_force;        // N, on the body (the sprung axle load)
  std::vector<double> tyre_force;              // N, on the ground (axle load)
  double body_bounce_m = 0.0;                  // z0: from the free (unloaded) position, up
  double body_pitch_rad = 0.0;                 // theta0: from the free position, nose up
};

// The suspension force at rest: spring + bump stop + damper(0) (a damper curve that does not
// pass through zero acts as a preload), N at compression s in m.
double StaticSuspensionForce(const Axle& axle, double compression_m);

// No static equilibrium: axle() is the 0-based axle whose wheel cannot balance, or -1 when the
// body as a whole does not.
class StaticEquilibriumError : public std::invalid_argument {
 public:
  StaticEquilibriumError(int axle, const std::string& what)
      : std::invalid_argument(what), axle_(axle) {}
  int axle() const { return axle_; }

 private:
  int axle_;
};

// Throws std::invalid_argument when the vehicle is invalid (Problem), StaticEquilibriumError when
// no equilibrium is found (for example a spring or tyre curve that does not rise).
StaticEquilibrium SolveStaticEquilibrium(const Vehicle& vehicle);

}  // namespace vsopt::model
