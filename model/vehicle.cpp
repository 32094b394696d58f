#include "model/vehicle.hpp"

#include <cmath>

namespace vsopt::model {
namespace {

bool PositiveFinite(double v) { return std::isfinite(v) && v > 0.0; }

std::optional<std::string> CharacteristicProblem(const Characteristic& c, const std::string& key,
                                                 const char* coordinate) {
  if (c.empty()) return key + ": missing";
  if (auto p = Characteristic::Problem(c.x(), c.y())) {
    return key + "." + coordinate + ": " + *p;
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> Problem(const Vehicle& vehicle) {
  if (!PositiveFinite(vehicle.body_mass_kg)) return std::string("body.mass: must be positive");
  if (!PositiveFinite(vehicle.pitch_inertia_kg_m2)) {
    return std::string("body.pitch_inertia: must be positive");
  }
  if (!std::isfinite(vehicle.driver_x_m)) return std::string("driver.x: not finite");
  if (!PositiveFinite(vehicle.gravity_m_per_s2)) return std::string("gravity: must be positive");
  const auto n = vehicle.axles.size();
  if (n < 1 || n > static_cast<std::size_t>(kMaxAxles)) {
    return "axles: " + std::to_string(n) + " axles, expected 1 to " + std::to_string(kMaxAxles);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const Axle& a = vehicle.axles[k];
    const std::string key = "axles[" + std::to_string(k + 1) + "]";
    if (!std::isfinite(a.x_m)) return key + ".x: not finite";
    // Front first; two axles at one position would make the pitch equation singular.
    if (k > 0 && !(a.x_m < vehicle.axles[k - 1].x_m)) {
      return key + ".x: must be behind axle " + std::to_string(k) + " (front first)";
    }
    if (!PositiveFinite(a.unsprung_mass_kg)) return key + ".unsprung_mass: must be positive";
    if (auto p = CharacteristicProblem(a.spring, key + ".spring", "compression")) return p;
    if (auto p = CharacteristicProblem(a.damper, key + ".damper", "velocity")) return p;
    if (a.bump_stop) {
      if (auto p = CharacteristicProblem(*a.bump_stop, key + ".bump_stop", "compression")) return p;
    }
    if (auto p = CharacteristicProblem(a.tyre.force, key + ".tyre", "deflection")) return p;
    if (a.tyre.model == TyreModel::kDisc && !PositiveFinite(a.tyre.radius_m)) {
      return key + ".tyre.radius: must be positive for the disc model";
    }
    if (!std::isfinite(a.tyre.radius_m) || a.tyre.radius_m < 0.0) {
      return key + ".tyre.radius: must be positive";
    }
    if (!std::isfinite(a.tyre.damping_n_s_per_m) || a.tyre.damping_n_s_per_m < 0.0) {
      return key + ".tyre.damping: must be zero or positive";
    }
    if (a.arm) {
      if (!PositiveFinite(a.arm->length_m)) return key + ".arm.length: must be positive";
      if (!std::isfinite(a.arm->pivot_height_m) ||
          !(std::abs(a.arm->pivot_height_m) < a.arm->length_m)) {
        return key + ".arm.pivot_height: must be smaller in size than the arm length";
      }
    }
  }
  if (n > 1 && !(vehicle.axles.front().x_m > 0.0 && vehicle.axles.back().x_m < 0.0)) {
    // Otherwise no static equilibrium carries the body level: the centre of gravity must lie
    // between the front and the rear axle.
    return std::string("axles: the centre of gravity must lie between the front and rear axles");
  }
  return std::nullopt;
}

}  // namespace vsopt::model
