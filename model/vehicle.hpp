#pragma once
// The vehicle of Vehsim2d (docs/model.md, docs/interface.md §2): one body and 1 to 4 axles in the
// pitch plane. Immutable during a simulation and shared between simulations; studies make modified
// copies. Positions are from the sprung-mass centre of gravity, x forward; characteristics are
// totals at the wheel for the whole axle (both sides together).
#include <optional>
#include <string>
#include <vector>

#include "model/characteristic.hpp"

namespace vsopt::model {

inline constexpr double kStandardGravity = 9.80665;  // m/s^2
inline constexpr int kMaxAxles = 4;

enum class TyreModel {
  kPoint,  // the road height under the wheel centre
  kDisc,   // a rigid disc of the unloaded radius rolled over the road (enveloping)
};

struct Tyre {
  Characteristic force;  // N vs deflection (m) from the unloaded radius; no force below zero
  TyreModel model = TyreModel::kPoint;
  double radius_m = 0.0;           // unloaded radius; needed by kDisc
  double damping_n_s_per_m = 0.0;  // optional viscous tyre damping (never pulls the wheel down)
};

// The equivalent trailing arm: a rigid link pivoted on the body, carrying the wheel centre.
// Geometry at static equilibrium: the pivot is length_m from the wheel centre (ahead of it for a
// trailing arm) and pivot_height_m above it.
struct TrailingArm {
  double length_m = 0.0;
  double pivot_height_m = 0.0;
};

struct Axle {
  double x_m = 0.0;  // wheel centre ahead (+) of the centre of gravity, at static
  double unsprung_mass_kg = 0.0;
  Characteristic spring;                    // N vs compression (m) from the zero-force length
  Characteristic damper;                    // N vs compression velocity (m/s), bump +, rebound -
  std::optional<Characteristic> bump_stop;  // N vs compression (m); zero below its first point
  Tyre tyre;
  std::optional<TrailingArm> arm;  // absent: the wheel moves straight up and down
};

struct Vehicle {
  std::string name;
  std::string description;
  double body_mass_kg = 0.0;         // sprung mass
  double pitch_inertia_kg_m2 = 0.0;  // about the sprung-mass centre of gravity
  double driver_x_m = 0.0;           // driver seat ahead (+) of the centre of gravity
  std::vector<Axle> axles;           // front first, 1 to kMaxAxles
  double gravity_m_per_s2 = kStandardGravity;
};

// The first problem found, as "key: reason" with the key in file form
// ("axles[2].spring.force: not finite at point 3", "body.mass: must be positive"), or nullopt.
// Studies use it to turn an invalid design into a failed evaluation.
std::optional<std::string> Problem(const Vehicle& vehicle);

}  // namespace vsopt::model
