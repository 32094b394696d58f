#include "model/vehicle_rules.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "model/format.hpp"

namespace vsopt::model {
namespace {

std::string AxleKey(std::size_t k) { return "axles[" + std::to_string(k + 1) + "]"; }

std::string Range(const PlausibleRange& r) {
  std::string text(1, '[');
  text += FormatShortest(r.min);
  text += ", ";
  text += FormatShortest(r.max);
  text += ']';
  return text;
}

bool In(double v, const PlausibleRange& r) { return v >= r.min && v <= r.max; }

// "decreases from point 3 to point 4 (5000 N to 4000 N)" (1-based), or nullopt.
std::optional<std::string> Decreasing(const Characteristic& c,
                                      const char* meaning = "a negative stiffness") {
  const auto& y = c.y();
  for (std::size_t i = 1; i < y.size(); ++i) {
    if (y[i] < y[i - 1]) {
      return "decreases from point " + std::to_string(i) + " to point " + std::to_string(i + 1) +
             " (" + FormatShortest(y[i - 1]) + " N to " + FormatShortest(y[i]) + " N): " + meaning;
    }
  }
  return std::nullopt;
}

// A spring or tyre table must end rising: it is extrapolated with its last segment.
std::optional<std::string> FlatEnd(const Characteristic& c) {
  const auto& y = c.y();
  if (y[y.size() - 1] > y[y.size() - 2]) return std::nullopt;
  return "does not rise on its last segment (" + FormatShortest(y[y.size() - 2]) + " N to " +
         FormatShortest(y[y.size() - 1]) + " N): past the table the force would carry no more load";
}

// A damper force against the velocity at a breakpoint: it would give energy.
std::optional<std::string> PushesWithTheMotion(const Characteristic& damper) {
  for (std::size_t i = 0; i < damper.size(); ++i) {
    const double v = damper.x()[i];
    const double f = damper.y()[i];
    if ((v > 0.0 && f < 0.0) || (v < 0.0 && f > 0.0)) {
      return "point " + std::to_string(i + 1) + " pushes with the motion (" + FormatShortest(f) +
             " N at " + FormatShortest(v) + " m/s): not dissipative";
    }
  }
  return std::nullopt;
}

// A damper force at rest (0 m/s, interpolated or extrapolated) beyond round-off.
std::optional<std::string> PushesAtRest(const Characteristic& damper) {
  double largest = 0.0;
  for (double f : damper.y()) largest = std::max(largest, std::abs(f));
  const double at_rest = damper(0.0);
  if (std::abs(at_rest) <= 1e-9 * largest) return std::nullopt;
  return "is " + FormatShortest(at_rest) +
         " N at 0 m/s: a damper pushes only while it moves (not dissipative; a preload belongs "
         "in the spring curve)";
}

// Breakpoints and forces of a table within the plausible magnitudes.
std::optional<std::string> TableProblem(const Characteristic& c, const std::string& key,
                                        const char* coordinate, double max_coordinate,
                                        const char* unit) {
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (std::abs(c.x()[i]) > max_coordinate) {
      return key + "." + coordinate + ": point " + std::to_string(i + 1) + " is " +
             FormatShortest(c.x()[i]) + " " + unit + ", outside +-" +
             FormatShortest(max_coordinate) + " " + unit + " (a unit slip?)";
    }
    if (std::abs(c.y()[i]) > kMaxForceN) {
      return key + ".force: point " + std::to_string(i + 1) + " is " + FormatShortest(c.y()[i]) +
             " N, outside +-" + FormatShortest(kMaxForceN) +
             " N (the weight of 10 000 t; a unit slip?)";
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> PassiveProblem(const Vehicle& vehicle) {
  for (std::size_t k = 0; k < vehicle.axles.size(); ++k) {
    const Axle& a = vehicle.axles[k];
    const std::string axle = AxleKey(k);
    if (auto why = Decreasing(a.spring)) return axle + ".spring.force: " + *why;
    if (auto why = Decreasing(a.tyre.force)) return axle + ".tyre.force: " + *why;
    if (auto why = Decreasing(a.damper, "a negative damping rate")) {
      return axle + ".damper.force: " + *why;
    }
    if (auto why = PushesWithTheMotion(a.damper)) return axle + ".damper.force: " + *why;
    if (a.bump_stop) {
      if (auto why = Decreasing(*a.bump_stop)) return axle + ".bump_stop.force: " + *why;
      if (a.bump_stop->y().front() < 0.0) {
        return axle + ".bump_stop.force: " + FormatShortest(a.bump_stop->y().front()) +
               " N at point 1: negative (a bump stop only pushes)";
      }
    }
    if (!(a.tyre.damping_n_s_per_m >= 0.0)) {
      return axle + ".tyre.damping: must be >= 0, got " + FormatShortest(a.tyre.damping_n_s_per_m);
    }
  }
  return std::nullopt;
}

std::optional<std::string> PlausibilityProblem(const Vehicle& vehicle) {
  const double m = vehicle.body_mass_kg;
  if (!In(m, kBodyMassKg)) {
    return "body.mass: " + FormatShortest(m) + " kg is outside " + Range(kBodyMassKg) +
           " kg (a quarter of a light car to a 200 t heavy-haul vehicle; a unit slip?)";
  }
  const double radius = std::sqrt(vehicle.pitch_inertia_kg_m2 / m);
  if (!In(radius, kPitchRadiusM)) {
    return "body.pitch_inertia: " + FormatShortest(vehicle.pitch_inertia_kg_m2) +
           " kg m^2 gives a radius of gyration sqrt(pitch_inertia / mass) of " +
           FormatRounded(radius) + " m, outside " + Range(kPitchRadiusM) +
           " m (a fraction of a 2 to 25 m long body)";
  }
  double front = -kMaxAxleDistanceM, rear = kMaxAxleDistanceM;
  for (std::size_t k = 0; k < vehicle.axles.size(); ++k) {
    const Axle& a = vehicle.axles[k];
    const std::string axle = AxleKey(k);
    if (auto why = FlatEnd(a.spring)) return axle + ".spring.force: " + *why;
    if (auto why = FlatEnd(a.tyre.force)) return axle + ".tyre.force: " + *why;
    if (auto why = PushesAtRest(a.damper)) return axle + ".damper.force: " + *why;
    if (std::abs(a.x_m) > kMaxAxleDistanceM) {
      return axle + ".x: " + FormatShortest(a.x_m) + " m from the centre of gravity, more than " +
             FormatShortest(kMaxAxleDistanceM) + " m (road vehicles' wheelbases are under 15 m)";
    }
    front = std::max(front, a.x_m);
    rear = std::min(rear, a.x_m);
    if (!In(a.unsprung_mass_kg, kUnsprungMassKg)) {
      return axle + ".unsprung_mass: " + FormatShortest(a.unsprung_mass_kg) + " kg is outside " +
             Range(kUnsprungMassKg) + " kg (both wheels of an axle; a unit slip?)";
    }
    const bool radius_given = a.tyre.model == TyreModel::kDisc || a.tyre.radius_m > 0.0;
    if (radius_given && !In(a.tyre.radius_m, kTyreRadiusM)) {
      return axle + ".tyre.radius: " + FormatShortest(a.tyre.radius_m) + " m is outside " +
             Range(kTyreRadiusM) + " m (a small wheel to an earth-mover's)";
    }
    if (a.arm && a.arm->length_m > kMaxArmLengthM) {
      return axle + ".arm.length: " + FormatShortest(a.arm->length_m) + " m, more than " +
             FormatShortest(kMaxArmLengthM) + " m";
    }
    if (auto why = TableProblem(a.spring, axle + ".spring", "compression", kMaxTravelM, "m")) {
      return why;
    }
    if (a.bump_stop) {
      if (auto why =
              TableProblem(*a.bump_stop, axle + ".bump_stop", "compression", kMaxTravelM, "m")) {
        return why;
      }
    }
    if (auto why = TableProblem(a.damper, axle + ".damper", "velocity", kMaxVelocityMps, "m/s")) {
      return why;
    }
    if (auto why = TableProblem(a.tyre.force, axle + ".tyre", "deflection", kMaxTravelM, "m")) {
      return why;
    }
  }
  const double x = vehicle.driver_x_m;
  if (x > front + kMaxDriverOverhangM || x < rear - kMaxDriverOverhangM) {
    return "driver.x: " + FormatShortest(x) + " m is more than " +
           FormatShortest(kMaxDriverOverhangM) + " m outside the axles (" + FormatShortest(rear) +
           " m to " + FormatShortest(front) +
           " m; the longest front overhangs of road vehicles are about 3 m)";
  }
  return std::nullopt;
}

}  // namespace vsopt::model
