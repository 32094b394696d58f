#pragma once
// Undamped natural frequencies and modal damping ratios of the vehicle linearised at static
// equilibrium: the character checks of docs/vehicles.md, and printed by `vsopt simulate`.
#include <string>
#include <vector>

#include "model/vehicle.hpp"

namespace vsopt::model {

struct Mode {
  std::string name;            // "body bounce", "body pitch", "wheel hop axle 2"
  double frequency_hz = 0.0;   // undamped natural frequency
  double damping_ratio = 0.0;  // v'Cv / (2 omega v'Mv) of the undamped mode shape v
  std::vector<double> shape;   // [z, theta, w_1..w_n], largest |component| scaled to 1
};

// Linearisation (ours): spring and bump stop by their slopes at the static compression, tyres
// by their slopes at the static deflection, each damper by the mean of its bump and rebound
// slopes at zero velocity, the arm's geometry to first order (it only shifts the wheel
// fore-aft, a second-order effect on vertical forces). Modes are named by where their kinetic
// energy lies: mostly in the body (bounce or pitch, by which of z or x_ref theta dominates)
// or in one wheel. A single-axle vehicle has no pitch mode. Ascending frequency.
// Throws std::invalid_argument like SolveStaticEquilibrium.
std::vector<Mode> LinearModes(const Vehicle& vehicle);

}  // namespace vsopt::model
