#pragma once
// Helpers of the model tests: shipped vehicles and roads, linear vehicles built in code, roads from
// samples.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "model/road_file.hpp"
#include "model/road_generators.hpp"
#include "model/road_profile.hpp"
#include "model/vehicle.hpp"
#include "model/vehicle_file.hpp"

namespace vsopt::model::testing {

inline Vehicle Shipped(const std::string& name) {
  return LoadVehicle(std::string(VSOPT_SOURCE_DIR) + "/model/vehicles/" + name + ".toml");
}
inline RoadProfile ShippedRoad(const std::string& name) {
  return LoadRoad(std::string(VSOPT_SOURCE_DIR) + "/model/roads/" + name + ".toml");
}

// A linear two-point characteristic through (0, f0) with the given slope.
// Two periods of the periodic ISO 8608 synthesis (spec.length_m each): the first absorbs the
// start transients, and the mean square over exactly the second is the discrete spectrum's
// variance, with no statistical error of a finite record (the amplitudes are deterministic).
struct TwoPeriodRoad {
  RoadProfile road;
  std::size_t period_samples;  // road samples per period
  double period_m;
};
inline TwoPeriodRoad MakeTwoPeriodIso8608(const Iso8608Spec& spec) {
  const RoadProfile one = MakeIso8608(spec);
  std::vector<double> h = one.heights_m();
  h.pop_back();  // the last sample is the first of the next period
  const std::size_t period = h.size();
  h.insert(h.end(), one.heights_m().begin(), one.heights_m().end());
  return {RoadProfile(0.0, one.spacing_m(), h, "two periods"), period,
          static_cast<double>(period) * one.spacing_m()};
}

inline Characteristic Linear(double slope, double f0 = 0.0) {
  return Characteristic({-1.0, 1.0}, {f0 - slope, f0 + slope});
}

// A vehicle with linear characteristics and point tyres at the given axle positions.
inline Vehicle LinearVehicle(double mass, double inertia, const std::vector<double>& x,
                             double k = 60e3, double c = 4e3, double kt = 500e3,
                             double unsprung = 100.0) {
  Vehicle v;
  v.name = "linear";
  v.body_mass_kg = mass;
  v.pitch_inertia_kg_m2 = inertia;
  v.driver_x_m = x.front();
  for (double xk : x) {
    Axle a;
    a.x_m = xk;
    a.unsprung_mass_kg = unsprung;
    a.spring = Linear(k);
    a.damper = Linear(c);
    a.tyre.force = Linear(kt);
    a.tyre.model = TyreModel::kPoint;
    v.axles.push_back(a);
  }
  return v;
}

// Level road with a smooth (1 - cos) bump of the given height and length starting at `at_m`.
inline RoadProfile CosineBump(double height_m, double length_m, double at_m, double total_m,
                              double spacing_m = 0.01) {
  std::vector<double> h;
  const auto n = static_cast<std::size_t>(total_m / spacing_m) + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i) * spacing_m - at_m;
    h.push_back(x > 0.0 && x < length_m
                    ? 0.5 * height_m * (1.0 - std::cos(2.0 * std::numbers::pi * x / length_m))
                    : 0.0);
  }
  return RoadProfile(0.0, spacing_m, std::move(h), "cosine bump");
}

// Level road with a half-round bump of radius r (height r) centred at `at_m`.
inline RoadProfile HalfRound(double radius_m, double at_m, double total_m,
                             double spacing_m = 0.005) {
  std::vector<double> h;
  const auto n = static_cast<std::size_t>(total_m / spacing_m) + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) * spacing_m - at_m;
    h.push_back(std::abs(u) < radius_m ? std::sqrt(radius_m * radius_m - u * u) : 0.0);
  }
  return RoadProfile(0.0, spacing_m, std::move(h), "half-round bump");
}

// A sine wave of the given amplitude and wavelength after `lead_in_m` of level road.
inline RoadProfile Sine(double amplitude_m, double wavelength_m, double lead_in_m, double total_m,
                        double spacing_m = 0.02) {
  std::vector<double> h;
  const auto n = static_cast<std::size_t>(total_m / spacing_m) + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i) * spacing_m - lead_in_m;
    h.push_back(x > 0.0 ? amplitude_m * std::sin(2.0 * std::numbers::pi * x / wavelength_m) : 0.0);
  }
  return RoadProfile(0.0, spacing_m, std::move(h), "sine");
}

inline double Rms(const std::vector<double>& v, std::size_t from = 0) {
  double s = 0.0;
  for (std::size_t i = from; i < v.size(); ++i) s += v[i] * v[i];
  return std::sqrt(s / static_cast<double>(v.size() - from));
}
inline double MaxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

}  // namespace vsopt::model::testing
