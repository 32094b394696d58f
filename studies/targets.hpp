#pragma once
// Target paths: how a design variable names one vehicle parameter (docs/interface.md §5). A path is
// parsed once, checked against the base vehicle once, and then applied to copies of it at every
// evaluation. Every kind of target is one row of the table in targets.cpp (its pattern, unit,
// description, what it acts on and how it changes it); `vsopt list targets`, ParseTarget,
// TargetProblem and ApplyTargets all read that table.
//
// Grammar: a vehicle parameter (`body.mass`), or `axles[A].<part>` where A is `*` (every axle) or
// a 1-based axle index (front first), and <part> is a pattern of the table without its
// `axles[*].`; a pattern ending in `[i]` takes a 1-based index (`damper.force[5]` is the fifth
// breakpoint's force).
//
// Semantics: a scale multiplies the base vehicle's forces (1 = unchanged); every other target sets
// an absolute value in SI units. When several targets touch one characteristic, the absolute ones
// are applied first and the scales after them (so `damper.force[5]` = 3000 with
// `damper.scale` = 2 gives 6000 N), and scales compose by multiplication.
//
// Shape targets (docs/interface.md §10, docs/file_formats.md#shape-targets): `<c>.slope[i]`,
// `damper.bump_slope[i]` and `damper.rebound_slope[i]` set the slope of one segment and keep the
// force at the curve's anchor (zero compression, velocity or deflection; the bump stop's contact)
// and the slope of every other segment: the points beyond the segment, counted outward from the
// anchor, move. So any slopes >= 0 give a monotone curve, and with a zero force at the anchor (as
// every shipped vehicle has) a dissipative damper and a bump stop that only pushes.
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "model/vehicle.hpp"

namespace vsopt::studies {

struct TargetKind;  // a row of the target table (targets.cpp)

struct Target {
  std::string path;                  // as written
  const TargetKind* kind = nullptr;  // set by ParseTarget
  int axle = 0;                      // 1-based axle; 0 = every axle ([*]) or not an axle parameter
  int index = 0;                     // the 1-based i of a `[i]` target, else 0

  std::string_view pattern() const;  // the row's pattern: "axles[*].damper.force[i]"
  bool is_scale() const;
  // Whether both set one parameter of one axle (they would fight, or silently multiply), or one
  // sets a breakpoint force and the other a segment slope of one curve (the order would decide).
  bool Overlaps(const Target& other) const;
};

// Parses a path; throws std::invalid_argument with the reason when it names no parameter.
Target ParseTarget(std::string_view path);

// Why the target cannot apply to this vehicle (an axle index past the last axle, a bump-stop
// target on a vehicle without bump stops, an index past the end), or nullopt.
std::optional<std::string> TargetProblem(const Target& target, const model::Vehicle& vehicle);

// Thrown by ApplyTargets when a value cannot make a vehicle at all (a breakpoint set to NaN, a
// bump-stop gap that is not finite); studies turn it into a failed evaluation.
class InvalidDesign : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A copy of base with values[k] applied through targets[k] (absolute targets first, then scales,
// see above). The targets must have passed TargetProblem for base. Does not check the result for
// physical validity: DesignProblem (design_rules.hpp) does.
model::Vehicle ApplyTargets(const model::Vehicle& base, std::span<const Target> targets,
                            std::span<const double> values);

struct TargetInfo {
  std::string pattern;      // "axles[*].damper.bump_scale"
  std::string unit;         // "1" for scales, "N", "m", "kg", ...
  std::string description;  // one line
};
// Every kind of target, for `vsopt list targets`.
std::vector<TargetInfo> TargetCatalogue();

}  // namespace vsopt::studies
