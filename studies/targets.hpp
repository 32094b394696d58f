#pragma once
// Target paths: how a design variable names one vehicle parameter (docs/interface.md §5). A path is
// parsed once, checked against the base vehicle once, and then applied to copies of it at every
// evaluation.
//
// Grammar: `body.mass`, `body.pitch_inertia`, `driver.x`, or `axles[A].<part>` where A is `*`
// (every axle) or a 1-based axle index (front first), and <part> is one of
//   unsprung_mass, spring.scale, spring.force[i], damper.scale, damper.bump_scale,
//   damper.rebound_scale, damper.force[i], bump_stop.gap, bump_stop.scale, bump_stop.force[i],
//   tyre.scale, tyre.force[i], tyre.damping.
// Breakpoint indices i are 1-based, like the axle indices (force[1] is the first point).
//
// Semantics: a scale multiplies the base vehicle's forces (1 = unchanged); every other target sets
// an absolute value in SI units. When several targets touch one characteristic, the absolute ones
// are applied first and the scales after them (so `damper.force[5]` = 3000 with
// `damper.scale` = 2 gives 6000 N), and scales compose by multiplication.
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "model/vehicle.hpp"

namespace vsopt::studies {

enum class TargetParameter {
  kBodyMass,
  kPitchInertia,
  kDriverX,
  kUnsprungMass,
  kSpringScale,
  kSpringForce,
  kDamperScale,
  kDamperBumpScale,
  kDamperReboundScale,
  kDamperForce,
  kBumpStopGap,
  kBumpStopScale,
  kBumpStopForce,
  kTyreScale,
  kTyreForce,
  kTyreDamping,
};

struct Target {
  std::string path;  // as written
  TargetParameter parameter = TargetParameter::kBodyMass;
  int axle = 0;        // 1-based axle; 0 = every axle ([*]) or not an axle parameter
  int breakpoint = 0;  // 1-based breakpoint of a force[i] target, else 0
  bool is_scale() const;
};

// Parses a path; throws std::invalid_argument with the reason when it names no parameter.
Target ParseTarget(std::string_view path);

// Why the target cannot apply to this vehicle (an axle index past the last axle, a bump-stop
// target on a vehicle without bump stops, a breakpoint past the end), or nullopt.
std::optional<std::string> TargetProblem(const Target& target, const model::Vehicle& vehicle);

// Thrown by ApplyTargets when a value cannot make a vehicle at all (a breakpoint set to NaN, a
// bump-stop gap that is not finite); studies turn it into a failed evaluation.
class InvalidDesign : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A copy of base with values[k] applied through targets[k] (absolute targets first, then scales,
// see above). The targets must have passed TargetProblem for base. Does not check the result for
// physical validity: DesignProblem does.
model::Vehicle ApplyTargets(const model::Vehicle& base, std::span<const Target> targets,
                            std::span<const double> values);

// The first reason the vehicle is not a valid design, as "key: reason": model::Problem, then the
// rules a passive suspension obeys, which a design can break even when the vehicle file could not:
//  - spring, tyre and bump-stop forces never decrease with compression/deflection (a falling
//    force is a negative stiffness, statically unstable), and bump-stop forces are >= 0;
//  - damper forces never decrease with velocity and have the sign of the velocity (bump >= 0,
//    rebound <= 0): a damper that pushes with the motion generates energy;
//  - tyre damping >= 0.
std::optional<std::string> DesignProblem(const model::Vehicle& vehicle);

struct TargetInfo {
  std::string pattern;      // "axles[*].damper.bump_scale"
  std::string unit;         // "1" for scales, "N", "m", "kg", ...
  std::string description;  // one line
};
// Every kind of target, for `vsopt list targets`.
std::vector<TargetInfo> TargetCatalogue();

}  // namespace vsopt::studies
