#include "studies/targets.hpp"

#include <charconv>
#include <cmath>
#include <utility>

#include "model/toml_reader.hpp"

namespace vsopt::studies {

using model::Axle;
using model::Characteristic;
using model::Vehicle;

namespace {

// --- What a target acts on ----------------------------------------------------------------------

// Where a slope target anchors a characteristic (docs/file_formats.md#shape-targets): the point
// whose force every slope target keeps, from which the curve is rebuilt outward.
enum class Anchor {
  kZero,   // coordinate 0 (zero compression, velocity, deflection), split into a point if needed
  kFirst,  // the first point (the bump stop's contact, at its gap)
};

// A characteristic of an axle, by name ("bump stop" in messages); nullptr when the axle has none.
struct AxleCurve {
  std::string_view name;
  Characteristic* (*of)(Axle& axle);
  Anchor anchor;
};

constexpr AxleCurve kSpring{"spring", [](Axle& a) { return &a.spring; }, Anchor::kZero};
constexpr AxleCurve kDamper{"damper", [](Axle& a) { return &a.damper; }, Anchor::kZero};
constexpr AxleCurve kBumpStop{
    "bump stop", [](Axle& a) -> Characteristic* { return a.bump_stop ? &*a.bump_stop : nullptr; },
    Anchor::kFirst};
constexpr AxleCurve kTyre{"tyre", [](Axle& a) { return &a.tyre.force; }, Anchor::kZero};

// --- How a target changes a characteristic ------------------------------------------------------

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

Characteristic ScaleAll(const Characteristic& c, int, double v, const std::string& key) {
  return ScaleBranch(
      c, v, false, [](double) { return true; }, key);
}
Characteristic ScaleBump(const Characteristic& c, int, double v, const std::string& key) {
  return ScaleBranch(
      c, v, true, [](double x) { return x > 0.0; }, key);
}
Characteristic ScaleRebound(const Characteristic& c, int, double v, const std::string& key) {
  return ScaleBranch(
      c, v, true, [](double x) { return x < 0.0; }, key);
}
Characteristic SetForce(const Characteristic& c, int i, double v, const std::string& key) {
  std::vector<double> y = c.y();
  y[static_cast<std::size_t>(i - 1)] = v;
  return Rebuild(c.x(), std::move(y), key);
}
// Moves the curve along its coordinate so that its first breakpoint is at v, same shape.
Characteristic MoveStart(const Characteristic& c, int, double v, const std::string& key) {
  if (!std::isfinite(v)) throw InvalidDesign(key + ": not finite");
  std::vector<double> x = c.x();
  const double shift = v - x.front();
  for (double& xi : x) xi += shift;
  return Rebuild(std::move(x), c.y(), key);
}

// The points of a characteristic as the slope targets see it, and the index of its anchor.
// Anchor::kZero: the point at coordinate 0; when 0 lies inside a segment, a point is inserted there
// with the curve's force at 0 (so the curve is unchanged), and when the curve lies wholly on one
// side of 0, its end nearest 0. Anchor::kFirst: the first point.
struct Anchored {
  std::vector<double> x, y;
  std::size_t anchor = 0;
};
Anchored WithAnchor(const Characteristic& c, Anchor anchor) {
  Anchored a{c.x(), c.y(), 0};
  if (anchor == Anchor::kFirst || a.x.front() >= 0.0) return a;
  if (a.x.back() <= 0.0) {
    a.anchor = a.x.size() - 1;
    return a;
  }
  while (a.x[a.anchor] < 0.0) ++a.anchor;
  if (a.x[a.anchor] != 0.0) {
    const auto at = static_cast<std::ptrdiff_t>(a.anchor);
    a.y.insert(a.y.begin() + at, c(0.0));
    a.x.insert(a.x.begin() + at, 0.0);
  }
  return a;
}

// Sets the slope of segment j (0-based, points j and j + 1) of an anchored curve to s, keeping the
// anchor's force and every other segment's slope: the points beyond the segment, counted outward
// from the anchor, move by the change of force across it.
void SetSegmentSlope(Anchored& a, std::size_t j, double s) {
  const double dx = a.x[j + 1] - a.x[j];
  if (j >= a.anchor) {  // right of the anchor: y[j] stays, y[j+1] and every point after it move
    const double change = (a.y[j] + s * dx) - a.y[j + 1];
    for (std::size_t k = j + 1; k < a.y.size(); ++k) a.y[k] += change;
  } else {  // left of it: y[j+1] stays, y[j] and every point before it move
    const double change = (a.y[j + 1] - s * dx) - a.y[j];
    for (std::size_t k = 0; k <= j; ++k) a.y[k] += change;
  }
}

Characteristic SetSlopeOf(const Characteristic& c, Anchor anchor, std::size_t j, double s,
                          const std::string& key) {
  if (!std::isfinite(s)) throw InvalidDesign(key + ": not finite");
  Anchored a = WithAnchor(c, anchor);
  SetSegmentSlope(a, j, s);
  return Rebuild(std::move(a.x), std::move(a.y), key);
}

// slope[i]: segment i in the order of the points (1-based), the anchor's force kept.
template <Anchor kAnchor>
Characteristic SetSlope(const Characteristic& c, int i, double s, const std::string& key) {
  return SetSlopeOf(c, kAnchor, static_cast<std::size_t>(i - 1), s, key);
}
// bump_slope[i], rebound_slope[i]: segment i counted outward from v = 0 on that branch.
Characteristic SetBumpSlope(const Characteristic& c, int i, double s, const std::string& key) {
  const std::size_t zero = WithAnchor(c, Anchor::kZero).anchor;
  return SetSlopeOf(c, Anchor::kZero, zero + static_cast<std::size_t>(i - 1), s, key);
}
Characteristic SetReboundSlope(const Characteristic& c, int i, double s, const std::string& key) {
  const std::size_t zero = WithAnchor(c, Anchor::kZero).anchor;
  return SetSlopeOf(c, Anchor::kZero, zero - static_cast<std::size_t>(i), s, key);
}

std::size_t Points(const Characteristic& c) { return c.size(); }
template <Anchor kAnchor>
std::size_t Segments(const Characteristic& c) {
  return WithAnchor(c, kAnchor).x.size() - 1;
}
std::size_t BumpSegments(const Characteristic& c) {
  const Anchored a = WithAnchor(c, Anchor::kZero);
  return a.x.size() - 1 - a.anchor;
}
std::size_t ReboundSegments(const Characteristic& c) { return WithAnchor(c, Anchor::kZero).anchor; }

// What a change does to a characteristic.
enum class Effect {
  kScale,   // multiplies the base forces: applied after every absolute target
  kForces,  // sets breakpoint forces (force[i]): overlaps a slope target of the same curve
  kSlope,   // sets one segment's slope (slope[i]): overlaps a force[i] of the same curve
  kOther,   // moves the curve (gap)
};

struct CurveChange {
  Effect effect;
  // The indices i a `[i]` target may take are 1..count(c), counted in `noun` ("points");
  // count is nullptr when the target takes no index.
  std::size_t (*count)(const Characteristic& c);
  std::string_view noun;
  Characteristic (*apply)(const Characteristic& c, int index, double value, const std::string& key);
};

constexpr CurveChange kScaleAll{Effect::kScale, nullptr, "", ScaleAll};
constexpr CurveChange kScaleBump{Effect::kScale, nullptr, "", ScaleBump};
constexpr CurveChange kScaleRebound{Effect::kScale, nullptr, "", ScaleRebound};
constexpr CurveChange kSetForce{Effect::kForces, Points, "points", SetForce};
constexpr CurveChange kMoveStart{Effect::kOther, nullptr, "", MoveStart};
constexpr CurveChange kSlopeFromZero{Effect::kSlope, Segments<Anchor::kZero>, "segments",
                                     SetSlope<Anchor::kZero>};
constexpr CurveChange kSlopeFromFirst{Effect::kSlope, Segments<Anchor::kFirst>, "segments",
                                      SetSlope<Anchor::kFirst>};
constexpr CurveChange kBumpSlope{Effect::kSlope, BumpSegments, "bump segments", SetBumpSlope};
constexpr CurveChange kReboundSlope{Effect::kSlope, ReboundSegments, "rebound segments",
                                    SetReboundSlope};

}  // namespace

// --- The table ----------------------------------------------------------------------------------

// One kind of target. Exactly one of vehicle_value, axle_value and curve is set; a pattern that
// starts with "axles[*]." applies per axle.
struct TargetKind {
  std::string_view pattern;
  std::string_view unit;
  std::string_view description;
  double* (*vehicle_value)(Vehicle& vehicle) = nullptr;
  double* (*axle_value)(Axle& axle) = nullptr;
  const AxleCurve* curve = nullptr;
  const CurveChange* change = nullptr;
};

namespace {

constexpr TargetKind VehicleValue(std::string_view pattern, std::string_view unit,
                                  std::string_view description, double* (*value)(Vehicle&)) {
  return {pattern, unit, description, value, nullptr, nullptr, nullptr};
}
constexpr TargetKind AxleValue(std::string_view pattern, std::string_view unit,
                               std::string_view description, double* (*value)(Axle&)) {
  return {pattern, unit, description, nullptr, value, nullptr, nullptr};
}
constexpr TargetKind Curve(std::string_view pattern, std::string_view unit,
                           std::string_view description, const AxleCurve& curve,
                           const CurveChange& change) {
  return {pattern, unit, description, nullptr, nullptr, &curve, &change};
}

constexpr std::string_view kEveryAxle = "axles[*].";
constexpr std::string_view kIndexed = "[i]";

// Every target: a new one is a row (and, for a new way of changing a curve, a CurveChange above).
constexpr TargetKind kTargets[] = {
    VehicleValue("body.mass", "kg", "sprung mass", [](Vehicle& v) { return &v.body_mass_kg; }),
    VehicleValue("body.pitch_inertia", "kg m^2",
                 "pitch inertia about the sprung-mass centre of gravity",
                 [](Vehicle& v) { return &v.pitch_inertia_kg_m2; }),
    VehicleValue("driver.x", "m", "driver seat ahead (+) of the centre of gravity",
                 [](Vehicle& v) { return &v.driver_x_m; }),
    AxleValue("axles[*].unsprung_mass", "kg", "unsprung mass of the axle",
              [](Axle& a) { return &a.unsprung_mass_kg; }),
    Curve("axles[*].spring.scale", "1", "multiplies every spring force", kSpring, kScaleAll),
    Curve("axles[*].spring.force[i]", "N", "spring force at breakpoint i (1-based)", kSpring,
          kSetForce),
    Curve("axles[*].spring.slope[i]", "N/m",
          "spring rate of segment i (1-based, in the order of the points); the force at zero "
          "compression stays",
          kSpring, kSlopeFromZero),
    Curve("axles[*].damper.scale", "1", "multiplies every damper force", kDamper, kScaleAll),
    Curve("axles[*].damper.bump_scale", "1",
          "multiplies the damper forces at positive (bump) velocities only", kDamper, kScaleBump),
    Curve("axles[*].damper.rebound_scale", "1",
          "multiplies the damper forces at negative (rebound) velocities only", kDamper,
          kScaleRebound),
    Curve("axles[*].damper.force[i]", "N", "damper force at breakpoint i (1-based)", kDamper,
          kSetForce),
    Curve("axles[*].damper.bump_slope[i]", "N s/m",
          "damping rate of bump segment i, counted outward from v = 0 (1 starts at 0); the force "
          "at v = 0 stays",
          kDamper, kBumpSlope),
    Curve("axles[*].damper.rebound_slope[i]", "N s/m",
          "damping rate of rebound segment i, counted outward from v = 0 (1 ends at 0); the force "
          "at v = 0 stays",
          kDamper, kReboundSlope),
    Curve("axles[*].bump_stop.gap", "m",
          "compression at bump-stop contact: the curve moves so that its first breakpoint is here",
          kBumpStop, kMoveStart),
    Curve("axles[*].bump_stop.scale", "1", "multiplies every bump-stop force", kBumpStop,
          kScaleAll),
    Curve("axles[*].bump_stop.force[i]", "N", "bump-stop force at breakpoint i (1-based)",
          kBumpStop, kSetForce),
    Curve("axles[*].bump_stop.slope[i]", "N/m",
          "bump-stop rate of segment i (1-based, from the contact); the force at contact stays",
          kBumpStop, kSlopeFromFirst),
    Curve("axles[*].tyre.scale", "1", "multiplies every tyre force", kTyre, kScaleAll),
    Curve("axles[*].tyre.force[i]", "N", "tyre force at breakpoint i (1-based)", kTyre, kSetForce),
    Curve("axles[*].tyre.slope[i]", "N/m",
          "tyre rate of segment i (1-based, in the order of the points); the force at zero "
          "deflection stays",
          kTyre, kSlopeFromZero),
    AxleValue("axles[*].tyre.damping", "N s/m", "viscous tyre damping",
              [](Axle& a) { return &a.tyre.damping_n_s_per_m; }),
};

// Each row acts on one thing; per-axle rows are the axle and curve ones; a curve row takes an
// index exactly when its pattern ends in [i].
constexpr bool WellFormed(const TargetKind& k) {
  const int set = (k.vehicle_value != nullptr) + (k.axle_value != nullptr) + (k.curve != nullptr);
  const bool per_axle = k.pattern.starts_with(kEveryAxle);
  const bool indexed = k.pattern.ends_with(kIndexed);
  return set == 1 && per_axle == (k.vehicle_value == nullptr) &&
         (k.curve == nullptr ? !indexed && k.change == nullptr
                             : k.change != nullptr && indexed == (k.change->count != nullptr));
}
constexpr bool WellFormedTable() {
  for (const TargetKind& k : kTargets) {
    if (!WellFormed(k)) return false;
  }
  return true;
}
static_assert(WellFormedTable(), "a row of kTargets is not well formed (see WellFormed)");

bool PerAxle(const TargetKind& kind) { return kind.pattern.starts_with(kEveryAxle); }

const TargetKind* FindKind(std::string_view pattern) {
  for (const TargetKind& kind : kTargets) {
    if (kind.pattern == pattern) return &kind;
  }
  return nullptr;
}

// A positive integer written in plain decimal digits, or nullopt.
std::optional<int> ParseIndex(std::string_view text) {
  if (text.empty() || text.size() > 6) return std::nullopt;
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size() || value < 1) return std::nullopt;
  return value;
}

// The axles a target applies to, 1-based.
std::vector<int> AxlesOf(const Target& t, const Vehicle& vehicle) {
  if (t.axle != 0) return {t.axle};
  std::vector<int> axles;
  for (std::size_t k = 0; k < vehicle.axles.size(); ++k) axles.push_back(static_cast<int>(k + 1));
  return axles;
}

void Apply(const Target& t, double v, Vehicle* vehicle) {
  const TargetKind& kind = *t.kind;
  if (kind.vehicle_value != nullptr) {
    *kind.vehicle_value(*vehicle) = v;
    return;
  }
  for (const int n : AxlesOf(t, *vehicle)) {
    Axle& axle = vehicle->axles[static_cast<std::size_t>(n - 1)];
    if (kind.axle_value != nullptr) {
      *kind.axle_value(axle) = v;
    } else {
      Characteristic& c = *kind.curve->of(axle);
      const std::string key = model::IndexedKey("axles", static_cast<std::size_t>(n - 1)) +
                              t.path.substr(t.path.find(']') + 1);
      c = kind.change->apply(c, t.index, v, key);
    }
  }
}

}  // namespace

std::string_view Target::pattern() const { return kind->pattern; }

bool Target::is_scale() const {
  return kind->change != nullptr && kind->change->effect == Effect::kScale;
}

bool Target::Overlaps(const Target& other) const {
  const bool same_axle = axle == 0 || other.axle == 0 || axle == other.axle;
  if (!same_axle) return false;
  if (kind == other.kind && index == other.index) return true;
  // A breakpoint's force and a segment's slope of one curve: which one wins depends on the order.
  if (kind->curve == nullptr || kind->curve != other.kind->curve) return false;
  const Effect a = kind->change->effect;
  const Effect b = other.kind->change->effect;
  return (a == Effect::kForces && b == Effect::kSlope) ||
         (a == Effect::kSlope && b == Effect::kForces);
}

namespace {

[[noreturn]] void Refuse(const Target& t, const std::string& reason) {
  throw std::invalid_argument("target \"" + t.path + "\": " + reason);
}

// The part after `axles[A].`: the pattern of its row, with the index of a [i] target split off
// into t.index ("damper.force[5]" -> "axles[*].damper.force[i]", 5).
std::string AxlePattern(std::string_view part, Target& t) {
  if (!part.ends_with(']')) return std::string(kEveryAxle) + std::string(part);
  const std::size_t open = part.rfind('[');
  if (open == std::string_view::npos) Refuse(t, "unbalanced ']'");
  const auto i = ParseIndex(part.substr(open + 1, part.size() - open - 2));
  if (!i) Refuse(t, "the index must be a 1-based integer");
  t.index = *i;
  return std::string(kEveryAxle) + std::string(part.substr(0, open)) + std::string(kIndexed);
}

}  // namespace

Target ParseTarget(std::string_view path) {
  Target t;
  t.path = std::string(path);
  constexpr std::string_view kAxles = "axles[";
  if (!path.starts_with(kAxles)) {
    t.kind = FindKind(path);
    if (t.kind == nullptr || PerAxle(*t.kind)) {
      throw std::invalid_argument("unknown target \"" + t.path +
                                  "\" (expected body.*, driver.x or axles[*|N].*; see `vsopt "
                                  "list targets`)");
    }
    return t;
  }
  const std::size_t close = path.find(']');
  if (close == std::string_view::npos) Refuse(t, "missing ']' after axles[");
  const std::string_view axle = path.substr(kAxles.size(), close - kAxles.size());
  if (axle != "*") {
    const auto n = ParseIndex(axle);
    if (!n)
      Refuse(t, "axle index \"" + std::string(axle) + "\" is neither * nor a 1-based integer");
    t.axle = *n;
  }
  if (close + 1 >= path.size() || path[close + 1] != '.') {
    Refuse(t, "expected '.' after the axle index");
  }
  const std::string_view part = path.substr(close + 2);
  t.kind = FindKind(AxlePattern(part, t));
  if (t.kind == nullptr || !PerAxle(*t.kind)) {
    throw std::invalid_argument("unknown target \"" + t.path + "\": no axle parameter \"" +
                                std::string(part) + "\" (see `vsopt list targets`)");
  }
  return t;
}

std::optional<std::string> TargetProblem(const Target& t, const model::Vehicle& vehicle) {
  if (t.axle > static_cast<int>(vehicle.axles.size())) {
    return "target \"" + t.path + "\": the vehicle has " + std::to_string(vehicle.axles.size()) +
           " axles";
  }
  if (t.kind->curve == nullptr) return std::nullopt;
  for (const int n : AxlesOf(t, vehicle)) {
    Axle axle =
        vehicle.axles[static_cast<std::size_t>(n - 1)];  // a copy: `of` takes a mutable axle
    const Characteristic* c = t.kind->curve->of(axle);
    if (c == nullptr) {
      return "target \"" + t.path + "\": axle " + std::to_string(n) + " has no " +
             std::string(t.kind->curve->name);
    }
    const CurveChange& change = *t.kind->change;
    if (change.count != nullptr && t.index > static_cast<int>(change.count(*c))) {
      return "target \"" + t.path + "\": axle " + std::to_string(n) + "'s characteristic has " +
             std::to_string(change.count(*c)) + " " + std::string(change.noun) +
             " (indices are 1-based)";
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

std::vector<TargetInfo> TargetCatalogue() {
  std::vector<TargetInfo> out;
  for (const TargetKind& kind : kTargets) {
    std::string description(kind.description);
    if (PerAxle(kind))
      description += "; axles[*] every axle, axles[N] axle N (1-based, front first)";
    out.push_back({std::string(kind.pattern), std::string(kind.unit), std::move(description)});
  }
  return out;
}

}  // namespace vsopt::studies
