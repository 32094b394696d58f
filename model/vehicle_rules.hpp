#pragma once
// What a vehicle file must describe beyond well-formed numbers: a passive suspension on a road
// vehicle of plausible size that stands at rest (docs/file_formats.md, "What a vehicle must be").
// The vehicle reader refuses a vehicle that breaks a rule, naming the file and the key; the
// ranges are deliberately wide (a quarter car of a small car to a heavy-haul truck), so that they
// catch slips of units and signs (a mass in g, a force in kN, a seat at 500 m), not designs.
#include <optional>
#include <string>

#include "model/vehicle.hpp"

namespace vsopt::model {

// The plausible ranges (closed) and why.
struct PlausibleRange {
  double min;
  double max;
};
// Sprung mass, kg: from a quarter of a light car (about 200 kg) or a motorcycle with margin, to
// the heaviest road-going heavy-haul vehicles (about 200 t).
inline constexpr PlausibleRange kBodyMassKg{10.0, 200e3};
// Unsprung mass per axle (both wheels), kg: a bicycle-size wheel to a heavy twin-tyred axle.
inline constexpr PlausibleRange kUnsprungMassKg{1.0, 10e3};
// Pitch radius of gyration sqrt(pitch_inertia / mass), m: a fraction of a body's length; road
// vehicles are 2 to 25 m long.
inline constexpr PlausibleRange kPitchRadiusM{0.1, 10.0};
// Axle position from the centre of gravity, m: the longest road vehicles' wheelbases are ~15 m.
inline constexpr double kMaxAxleDistanceM = 15.0;
// How far the driver seat may be ahead of the front axle or behind the rear one, m: the longest
// front overhangs (cab-over trucks, buses) are about 3 m.
inline constexpr double kMaxDriverOverhangM = 3.0;
// Tyre radius, m (a disc tyre's, or a point tyre's when given): a small wheel to an earth-mover's.
inline constexpr PlausibleRange kTyreRadiusM{0.05, 2.5};
// Trailing-arm length, m.
inline constexpr double kMaxArmLengthM = 5.0;
// Characteristic tables: |compression| or |deflection| in m, |velocity| in m/s, |force| in N
// (1e8 N is the weight of 10 000 t).
inline constexpr double kMaxTravelM = 10.0;
inline constexpr double kMaxVelocityMps = 100.0;
inline constexpr double kMaxForceN = 1e8;
// At rest, no road vehicle sits more than 1 m down on its springs or its tyres (a curve in kN
// where N was meant, or the reverse, would).
inline constexpr double kMaxStaticTravelM = 1.0;

// The first rule of a passive suspension the vehicle breaks, as "key: reason" (key in file form,
// "axles[2].damper.force"), or nullopt. Every design of a study obeys these too (DesignProblem):
//  - spring, bump-stop and tyre forces never decrease with compression or deflection (a falling
//    force is a negative stiffness: statically unstable);
//  - bump-stop forces are >= 0 (a bump stop only pushes);
//  - damper forces never decrease with velocity and have the sign of the velocity at every
//    point: a damper that pushes with the motion gives energy;
//  - tyre damping is >= 0.
std::optional<std::string> PassiveProblem(const Vehicle& vehicle);

// What a vehicle file must be beyond PassiveProblem, as "key: reason" naming the range and why,
// or nullopt: every value within the plausible ranges above, spring and tyre forces that still
// rise on their last segment (the table is extrapolated with it: a flat end carries no more
// load) and a damper force of 0 at 0 m/s (pushing while still gives energy too).
std::optional<std::string> PlausibilityProblem(const Vehicle& vehicle);

}  // namespace vsopt::model
