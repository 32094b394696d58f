#include "studies/design_rules.hpp"

#include "model/format.hpp"
#include "model/toml_reader.hpp"

namespace vsopt::studies {
namespace {

using model::FormatShortest;

// "decreases from point 3 to point 4 (...)" (1-based), or nullopt.
std::optional<std::string> Decreasing(const model::Characteristic& c) {
  const auto& y = c.y();
  for (std::size_t i = 1; i < y.size(); ++i) {
    if (y[i] < y[i - 1]) {
      return "decreases from point " + std::to_string(i) + " to point " + std::to_string(i + 1) +
             " (" + FormatShortest(y[i - 1]) + " N to " + FormatShortest(y[i]) + " N)";
    }
  }
  return std::nullopt;
}

// "point 5 pushes with the motion (...)", or nullopt.
std::optional<std::string> Generating(const model::Characteristic& damper) {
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

}  // namespace

std::optional<std::string> DesignProblem(const model::Vehicle& vehicle) {
  if (auto why = model::Problem(vehicle)) return why;
  for (std::size_t k = 0; k < vehicle.axles.size(); ++k) {
    const model::Axle& a = vehicle.axles[k];
    const std::string axle = model::IndexedKey("axles", k);
    if (auto why = Decreasing(a.spring)) return axle + ".spring.force: " + *why;
    if (auto why = Decreasing(a.tyre.force)) return axle + ".tyre.force: " + *why;
    if (auto why = Decreasing(a.damper)) return axle + ".damper.force: " + *why;
    if (auto why = Generating(a.damper)) return axle + ".damper.force: " + *why;
    if (a.bump_stop) {
      if (auto why = Decreasing(*a.bump_stop)) return axle + ".bump_stop.force: " + *why;
      if (a.bump_stop->y().front() < 0.0) {
        return axle + ".bump_stop.force: negative (a bump stop only pushes)";
      }
    }
    if (!(a.tyre.damping_n_s_per_m >= 0.0)) {
      return axle + ".tyre.damping: must be >= 0, got " + FormatShortest(a.tyre.damping_n_s_per_m);
    }
  }
  return std::nullopt;
}

}  // namespace vsopt::studies
