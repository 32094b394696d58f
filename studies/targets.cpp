#include "studies/targets.hpp"

#include <charconv>
#include <cmath>
#include <utility>

namespace vsopt::studies {
namespace {

using model::Axle;
using model::Characteristic;
using model::Vehicle;

struct AxleParameter {
  std::string_view suffix;  // after "axles[A]."; a trailing "[]" means "force[i]"
  TargetParameter parameter;
  std::string_view unit;
  std::string_view description;
};

constexpr AxleParameter kAxleParameters[] = {
    {"unsprung_mass", TargetParameter::kUnsprungMass, "kg", "unsprung mass of the axle"},
    {"spring.scale", TargetParameter::kSpringScale, "1", "multiplies every spring force"},
    {"spring.force[]", TargetParameter::kSpringForce, "N",
     "spring force at breakpoint i (1-based)"},
    {"damper.scale", TargetParameter::kDamperScale, "1", "multiplies every damper force"},
    {"damper.bump_scale", TargetParameter::kDamperBumpScale, "1",
     "multiplies the damper forces at positive (bump) velocities only"},
    {"damper.rebound_scale", TargetParameter::kDamperReboundScale, "1",
     "multiplies the damper forces at negative (rebound) velocities only"},
    {"damper.force[]", TargetParameter::kDamperForce, "N",
     "damper force at breakpoint i (1-based)"},
    {"bump_stop.gap", TargetParameter::kBumpStopGap, "m",
     "compression at bump-stop contact: the curve moves so that its first breakpoint is here"},
    {"bump_stop.scale", TargetParameter::kBumpStopScale, "1", "multiplies every bump-stop force"},
    {"bump_stop.force[]", TargetParameter::kBumpStopForce, "N",
     "bump-stop force at breakpoint i (1-based)"},
    {"tyre.scale", TargetParameter::kTyreScale, "1", "multiplies every tyre force"},
    {"tyre.force[]", TargetParameter::kTyreForce, "N", "tyre force at breakpoint i (1-based)"},
    {"tyre.damping", TargetParameter::kTyreDamping, "N s/m", "viscous tyre damping"},
};

struct BodyParameter {
  std::string_view path;
  TargetParameter parameter;
  std::string_view unit;
  std::string_view description;
};

constexpr BodyParameter kBodyParameters[] = {
    {"body.mass", TargetParameter::kBodyMass, "kg", "sprung mass"},
    {"body.pitch_inertia", TargetParameter::kPitchInertia, "kg m^2",
     "pitch inertia about the sprung-mass centre of gravity"},
    {"driver.x", TargetParameter::kDriverX, "m", "driver seat ahead (+) of the centre of gravity"},
};

// A positive integer written in plain decimal digits, or nullopt.
std::optional<int> ParseIndex(std::string_view text) {
  if (text.empty() || text.size() > 6) return std::nullopt;
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size() || value < 1) return std::nullopt;
  return value;
}

std::string AxleKey(int axle) {
  return "axles[" + (axle == 0 ? std::string("*") : std::to_string(axle)) + "]";
}

// The characteristic a per-axle force/scale target acts on (nullptr for scalars).
const Characteristic* CharacteristicOf(const Axle& axle, TargetParameter p) {
  switch (p) {
    case TargetParameter::kSpringScale:
    case TargetParameter::kSpringForce:
      return &axle.spring;
    case TargetParameter::kDamperScale:
    case TargetParameter::kDamperBumpScale:
    case TargetParameter::kDamperReboundScale:
    case TargetParameter::kDamperForce:
      return &axle.damper;
    case TargetParameter::kBumpStopGap:
    case TargetParameter::kBumpStopScale:
    case TargetParameter::kBumpStopForce:
      return axle.bump_stop ? &*axle.bump_stop : nullptr;
    case TargetParameter::kTyreScale:
    case TargetParameter::kTyreForce:
      return &axle.tyre.force;
    default:
      return nullptr;
  }
}

bool IsBumpStop(TargetParameter p) {
  return p == TargetParameter::kBumpStopGap || p == TargetParameter::kBumpStopScale ||
         p == TargetParameter::kBumpStopForce;
}

Characteristic Rebuild(std::vector<double> x, std::vector<double> y, const std::string& key) {
  if (auto why = Characteristic::Problem(x, y)) throw InvalidDesign(key + ": " + *why);
  return Characteristic(std::move(x), std::move(y));
}

// Multiplies the forces of the breakpoints selected by keep(x); for the bump/rebound branches a
// breakpoint at zero velocity is inserted first (when absent) so that the other branch and the
// force at zero stay exactly as they were.
template <typename Select>
Characteristic ScaleBranch(const Characteristic& c, double s, bool insert_zero, Select select,
                           const std::string& key) {
  std::vector<double> x = c.x();
  std::vector<double> y = c.y();
  if (insert_zero && x.front() < 0.0 && x.back() > 0.0) {
    std::size_t i = 0;
    while (x[i] < 0.0) ++i;
    if (x[i] != 0.0) {
      const double f0 = c(0.0);
      x.insert(x.begin() + static_cast<std::ptrdiff_t>(i), 0.0);
      y.insert(y.begin() + static_cast<std::ptrdiff_t>(i), f0);
    }
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (select(x[i])) y[i] *= s;
  }
  return Rebuild(std::move(x), std::move(y), key);
}

void ApplyToAxle(const Target& t, double v, int axle_number, Axle* a) {
  const std::string key = AxleKey(axle_number) + t.path.substr(t.path.find(']') + 1);
  auto all = [](double) { return true; };
  auto set_force = [&](const Characteristic& c) {
    std::vector<double> y = c.y();
    y[static_cast<std::size_t>(t.breakpoint - 1)] = v;
    return Rebuild(c.x(), std::move(y), key);
  };
  switch (t.parameter) {
    case TargetParameter::kUnsprungMass:
      a->unsprung_mass_kg = v;
      break;
    case TargetParameter::kSpringScale:
      a->spring = ScaleBranch(a->spring, v, false, all, key);
      break;
    case TargetParameter::kSpringForce:
      a->spring = set_force(a->spring);
      break;
    case TargetParameter::kDamperScale:
      a->damper = ScaleBranch(a->damper, v, false, all, key);
      break;
    case TargetParameter::kDamperBumpScale:
      a->damper = ScaleBranch(
          a->damper, v, true, [](double x) { return x > 0.0; }, key);
      break;
    case TargetParameter::kDamperReboundScale:
      a->damper = ScaleBranch(
          a->damper, v, true, [](double x) { return x < 0.0; }, key);
      break;
    case TargetParameter::kDamperForce:
      a->damper = set_force(a->damper);
      break;
    case TargetParameter::kBumpStopGap: {
      if (!std::isfinite(v)) throw InvalidDesign(key + ": not finite");
      std::vector<double> x = a->bump_stop->x();
      const double shift = v - x.front();
      for (double& xi : x) xi += shift;
      a->bump_stop = Rebuild(std::move(x), a->bump_stop->y(), key);
      break;
    }
    case TargetParameter::kBumpStopScale:
      a->bump_stop = ScaleBranch(*a->bump_stop, v, false, all, key);
      break;
    case TargetParameter::kBumpStopForce:
      a->bump_stop = set_force(*a->bump_stop);
      break;
    case TargetParameter::kTyreScale:
      a->tyre.force = ScaleBranch(a->tyre.force, v, false, all, key);
      break;
    case TargetParameter::kTyreForce:
      a->tyre.force = set_force(a->tyre.force);
      break;
    case TargetParameter::kTyreDamping:
      a->tyre.damping_n_s_per_m = v;
      break;
    default:
      throw std::logic_error("ApplyToAxle: not an axle target: " + t.path);
  }
}

void Apply(const Target& t, double v, Vehicle* vehicle) {
  switch (t.parameter) {
    case TargetParameter::kBodyMass:
      vehicle->body_mass_kg = v;
      return;
    case TargetParameter::kPitchInertia:
      vehicle->pitch_inertia_kg_m2 = v;
      return;
    case TargetParameter::kDriverX:
      vehicle->driver_x_m = v;
      return;
    default:
      break;
  }
  if (t.axle == 0) {
    for (std::size_t k = 0; k < vehicle->axles.size(); ++k) {
      ApplyToAxle(t, v, static_cast<int>(k + 1), &vehicle->axles[k]);
    }
  } else {
    ApplyToAxle(t, v, t.axle, &vehicle->axles[static_cast<std::size_t>(t.axle - 1)]);
  }
}

// "decreases from point 3 to point 4" (1-based), or nullopt.
std::optional<std::string> Decreasing(const Characteristic& c) {
  const auto& y = c.y();
  for (std::size_t i = 1; i < y.size(); ++i) {
    if (y[i] < y[i - 1]) {
      return "decreases from point " + std::to_string(i) + " to point " + std::to_string(i + 1) +
             " (" + std::to_string(y[i - 1]) + " N to " + std::to_string(y[i]) + " N)";
    }
  }
  return std::nullopt;
}

}  // namespace

bool Target::is_scale() const {
  switch (parameter) {
    case TargetParameter::kSpringScale:
    case TargetParameter::kDamperScale:
    case TargetParameter::kDamperBumpScale:
    case TargetParameter::kDamperReboundScale:
    case TargetParameter::kBumpStopScale:
    case TargetParameter::kTyreScale:
      return true;
    default:
      return false;
  }
}

Target ParseTarget(std::string_view path) {
  Target t;
  t.path = std::string(path);
  for (const auto& b : kBodyParameters) {
    if (path == b.path) {
      t.parameter = b.parameter;
      return t;
    }
  }
  constexpr std::string_view kAxles = "axles[";
  if (!path.starts_with(kAxles)) {
    throw std::invalid_argument("unknown target \"" + t.path +
                                "\" (expected body.*, driver.x or axles[*|N].*; see `vsopt list "
                                "targets`)");
  }
  const std::size_t close = path.find(']');
  if (close == std::string_view::npos) {
    throw std::invalid_argument("target \"" + t.path + "\": missing ']' after axles[");
  }
  const std::string_view index = path.substr(kAxles.size(), close - kAxles.size());
  if (index != "*") {
    const auto n = ParseIndex(index);
    if (!n) {
      throw std::invalid_argument("target \"" + t.path + "\": axle index \"" + std::string(index) +
                                  "\" is neither * nor a 1-based integer");
    }
    t.axle = *n;
  }
  if (close + 1 >= path.size() || path[close + 1] != '.') {
    throw std::invalid_argument("target \"" + t.path + "\": expected '.' after the axle index");
  }
  std::string_view rest = path.substr(close + 2);
  // force[i]: split off the breakpoint index.
  std::string suffix(rest);
  if (rest.ends_with(']')) {
    const std::size_t open = rest.rfind('[');
    if (open == std::string_view::npos) {
      throw std::invalid_argument("target \"" + t.path + "\": unbalanced ']'");
    }
    const auto i = ParseIndex(rest.substr(open + 1, rest.size() - open - 2));
    if (!i) {
      throw std::invalid_argument("target \"" + t.path +
                                  "\": breakpoint index must be a 1-based integer");
    }
    t.breakpoint = *i;
    suffix = std::string(rest.substr(0, open)) + "[]";
  }
  for (const auto& a : kAxleParameters) {
    if (suffix == a.suffix) {
      t.parameter = a.parameter;
      return t;
    }
  }
  throw std::invalid_argument("unknown target \"" + t.path + "\": no axle parameter \"" +
                              std::string(rest) + "\" (see `vsopt list targets`)");
}

std::optional<std::string> TargetProblem(const Target& t, const model::Vehicle& vehicle) {
  if (t.axle > static_cast<int>(vehicle.axles.size())) {
    return "target \"" + t.path + "\": the vehicle has " + std::to_string(vehicle.axles.size()) +
           " axles";
  }
  for (std::size_t k = 0; k < vehicle.axles.size(); ++k) {
    if (t.axle != 0 && static_cast<int>(k + 1) != t.axle) continue;
    const Axle& a = vehicle.axles[k];
    if (IsBumpStop(t.parameter) && !a.bump_stop) {
      return "target \"" + t.path + "\": axle " + std::to_string(k + 1) + " has no bump stop";
    }
    if (t.breakpoint > 0) {
      const Characteristic* c = CharacteristicOf(a, t.parameter);
      if (c == nullptr || t.breakpoint > static_cast<int>(c->size())) {
        return "target \"" + t.path + "\": axle " + std::to_string(k + 1) +
               "'s characteristic has " + std::to_string(c ? c->size() : 0) +
               " points (indices are 1-based)";
      }
    }
  }
  return std::nullopt;
}

model::Vehicle ApplyTargets(const model::Vehicle& base, std::span<const Target> targets,
                            std::span<const double> values) {
  if (targets.size() != values.size()) {
    throw std::logic_error("ApplyTargets: " + std::to_string(targets.size()) + " targets, " +
                           std::to_string(values.size()) + " values");
  }
  model::Vehicle vehicle = base;
  for (int pass = 0; pass < 2; ++pass) {  // absolute values first, then the scales
    for (std::size_t k = 0; k < targets.size(); ++k) {
      if (targets[k].is_scale() == (pass == 1)) Apply(targets[k], values[k], &vehicle);
    }
  }
  return vehicle;
}

std::optional<std::string> DesignProblem(const model::Vehicle& vehicle) {
  if (auto why = model::Problem(vehicle)) return why;
  for (std::size_t k = 0; k < vehicle.axles.size(); ++k) {
    const Axle& a = vehicle.axles[k];
    const std::string axle = AxleKey(static_cast<int>(k + 1));
    if (auto why = Decreasing(a.spring)) return axle + ".spring.force: " + *why;
    if (auto why = Decreasing(a.tyre.force)) return axle + ".tyre.force: " + *why;
    if (auto why = Decreasing(a.damper)) return axle + ".damper.force: " + *why;
    for (std::size_t i = 0; i < a.damper.size(); ++i) {
      const double v = a.damper.x()[i];
      const double f = a.damper.y()[i];
      if ((v > 0.0 && f < 0.0) || (v < 0.0 && f > 0.0)) {
        return axle + ".damper.force: point " + std::to_string(i + 1) +
               " pushes with the motion (" + std::to_string(f) + " N at " + std::to_string(v) +
               " m/s): not dissipative";
      }
    }
    if (a.bump_stop) {
      if (auto why = Decreasing(*a.bump_stop)) return axle + ".bump_stop.force: " + *why;
      if (a.bump_stop->y().front() < 0.0) {
        return axle + ".bump_stop.force: negative (a bump stop only pushes)";
      }
    }
    if (!(a.tyre.damping_n_s_per_m >= 0.0)) {
      return axle + ".tyre.damping: must be >= 0 (got " + std::to_string(a.tyre.damping_n_s_per_m) +
             ")";
    }
  }
  return std::nullopt;
}

std::vector<TargetInfo> TargetCatalogue() {
  std::vector<TargetInfo> out;
  for (const auto& b : kBodyParameters) {
    out.push_back({std::string(b.path), std::string(b.unit), std::string(b.description)});
  }
  for (const auto& a : kAxleParameters) {
    std::string suffix(a.suffix);
    if (suffix.ends_with("[]")) suffix.replace(suffix.size() - 2, 2, "[i]");
    out.push_back({"axles[*]." + suffix, std::string(a.unit),
                   std::string(a.description) +
                       "; axles[*] every axle, axles[N] axle N (1-based, front first)"});
  }
  return out;
}

}  // namespace vsopt::studies
