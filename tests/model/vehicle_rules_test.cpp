// The rules a vehicle file obeys beyond its form (model/vehicle_rules.hpp): every shipped vehicle
// keeps them, each range is closed at its documented ends, and the reader names the key.
#include "model/vehicle_rules.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "model_test_util.hpp"

namespace vsopt::model {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

const char* const kShipped[] = {"apc6x6", "utility4x4", "truck8x8", "car", "linear_2axle"};

TEST(VehicleRules, EveryShippedVehicleKeepsThem) {
  for (const char* name : kShipped) {
    const Vehicle v = testing::Shipped(name);
    EXPECT_FALSE(PassiveProblem(v).has_value()) << name << ": " << *PassiveProblem(v);
    EXPECT_FALSE(PlausibilityProblem(v).has_value()) << name << ": " << *PlausibilityProblem(v);
  }
}

// A range holds at its ends and fails just beyond them.
TEST(VehicleRules, RangesAreClosedAtTheirDocumentedEnds) {
  Vehicle v = testing::Shipped("car");  // 1340 kg, I = 1930 kg m^2, axles at 1.10 and -1.60 m
  const auto with_mass = [&](double m) {
    Vehicle w = v;
    w.body_mass_kg = m;
    w.pitch_inertia_kg_m2 = m * 1.0;  // a radius of gyration of 1 m
    return PlausibilityProblem(w);
  };
  EXPECT_FALSE(with_mass(10.0));
  EXPECT_FALSE(with_mass(200e3));
  EXPECT_THAT(with_mass(9.99).value_or(""),
              StartsWith("body.mass: 9.99 kg is outside [10, 2e+05]"));
  EXPECT_TRUE(with_mass(200.1e3));

  const auto with_driver = [&](double x) {
    Vehicle w = v;
    w.driver_x_m = x;
    return PlausibilityProblem(w);
  };
  EXPECT_FALSE(with_driver(1.10 + 3.0));
  EXPECT_FALSE(with_driver(-1.60 - 3.0));
  EXPECT_THAT(with_driver(1.10 + 3.01).value_or(""), StartsWith("driver.x: "));
  EXPECT_THAT(with_driver(-1.60 - 3.01).value_or(""), StartsWith("driver.x: "));

  const auto with_radius = [&](double r) {  // sqrt(I / m)
    Vehicle w = v;
    w.pitch_inertia_kg_m2 = r * r * w.body_mass_kg;
    return PlausibilityProblem(w);
  };
  EXPECT_FALSE(with_radius(0.1 * (1 + 1e-12)));
  EXPECT_FALSE(with_radius(10.0 * (1 - 1e-12)));
  EXPECT_THAT(with_radius(10.5).value_or(""), HasSubstr("radius of gyration"));

  Vehicle w = v;
  w.axles[1].unsprung_mass_kg = 10e3;
  EXPECT_FALSE(PlausibilityProblem(w));
  w.axles[1].unsprung_mass_kg = 10.01e3;
  EXPECT_THAT(PlausibilityProblem(w).value_or(""), StartsWith("axles[2].unsprung_mass: "));
}

TEST(VehicleRules, DampersMustBeDissipative) {
  Vehicle v = testing::Shipped("linear_2axle");
  // Asymmetric breakpoints whose line passes through 0 at 0 m/s: dissipative (the interpolated
  // zero is not exact in floating point; the test tolerates round-off, not a preload).
  v.axles[0].damper = Characteristic({-1.0, 2.0}, {-3000.0, 6000.0});
  EXPECT_FALSE(PassiveProblem(v)) << *PassiveProblem(v);
  v.axles[0].damper =
      Characteristic({-1.0, 2.0}, {-2999.0, 6001.0});  // F(0) = -2999 + 9000 / 3 = +1 N
  // A force at rest is a vehicle-file rule (a design's scaled damper keeps its zero).
  EXPECT_FALSE(PassiveProblem(v));
  EXPECT_THAT(PlausibilityProblem(v).value_or(""),
              StartsWith("axles[1].damper.force: is 1 N at 0 m/s"));
  // Every breakpoint positive: the extrapolation to v < 0 pushes with the motion.
  v.axles[0].damper = Characteristic({0.1, 1.0}, {500.0, 3000.0});
  EXPECT_THAT(PlausibilityProblem(v).value_or(""), HasSubstr("at 0 m/s"));
  v.axles[0].damper = Characteristic({-1.0, 0.0, 1.0}, {-3000.0, 0.0, -100.0});
  EXPECT_THAT(PassiveProblem(v).value_or(""), HasSubstr("negative damping rate"));
}

TEST(VehicleRules, SpringsAndTyresMustRiseToTheirEnd) {
  Vehicle v = testing::Shipped("linear_2axle");
  v.axles[1].spring = Characteristic({0.0, 0.1, 0.2}, {0.0, 3000.0, 3000.0});
  EXPECT_FALSE(PassiveProblem(v));  // flat is not falling: a vehicle-file rule only
  EXPECT_THAT(PlausibilityProblem(v).value_or(""),
              StartsWith("axles[2].spring.force: does not rise on its last segment"));
  v = testing::Shipped("linear_2axle");
  v.axles[0].tyre.force = Characteristic({0.0, 0.05, 0.1}, {0.0, 2e4, 1e4});
  EXPECT_THAT(PassiveProblem(v).value_or(""), StartsWith("axles[1].tyre.force: decreases"));
}

// The reader applies the rules and the static equilibrium, naming the file and the key.
TEST(VehicleRules, TheReaderNamesTheFileAndTheKey) {
  const std::string text = FormatVehicle(testing::Shipped("linear_2axle"));
  const auto refusal = [&](const std::string& from, const std::string& to) -> std::string {
    std::string edited = text;
    const auto at = edited.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    edited.replace(at, from.size(), to);
    try {
      ParseVehicle(edited, "v.toml");
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "v.toml");
      return e.key() + ": " + e.reason();
    }
    return "accepted";
  };
  EXPECT_THAT(refusal("x = 0.5", "x = 500.0"), StartsWith("driver.x: 500 m"));
  EXPECT_THAT(refusal("mass = 1500.0", "mass = 1.5e6"), StartsWith("body.mass: "));
  EXPECT_THAT(refusal("force = [0.0, 4000.0]", "force = [0.0, 4.0]"),
              StartsWith("axles[1].spring.force: at rest the static suspension compression is"));
  // A UTF-8 byte-order mark is not part of the first key.
  EXPECT_EQ(ParseVehicle("\xEF\xBB\xBF" + text, "v.toml").name, "linear_2axle");
}

}  // namespace
}  // namespace vsopt::model
