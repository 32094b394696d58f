// Target paths: parsing, applicability, and that every kind changes exactly what it names.
#include "studies/targets.hpp"

#include "studies/design_rules.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <vector>

#include "model/vehicle_file.hpp"

namespace vsopt::studies {
namespace {

using model::Characteristic;
using model::Vehicle;
using ::testing::HasSubstr;

// The apc6x6 of docs/vehicles.md, built by hand (independent of the vehicle-file reader).
Vehicle Apc() {
  Vehicle v;
  v.name = "apc6x6";
  v.body_mass_kg = 13600.0;
  v.pitch_inertia_kg_m2 = 49000.0;
  v.driver_x_m = 2.8;
  for (double x : {2.2, -0.6, -2.0}) {
    model::Axle a;
    a.x_m = x;
    a.unsprung_mass_kg = 900.0;
    a.spring = Characteristic({0, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30},
                              {0, 15e3, 30e3, 45e3, 62e3, 82e3, 105e3});
    a.bump_stop = Characteristic({0.30, 0.32, 0.34, 0.36, 0.38, 0.40, 0.42},
                                 {0, 20e3, 60e3, 130e3, 230e3, 360e3, 520e3});
    a.damper = Characteristic({-2.0, -0.5, -0.2, 0, 0.2, 0.5, 2.0},
                              {-28.0e3, -14.4e3, -7.2e3, 0, 2.4e3, 5.4e3, 11.4e3});
    a.tyre.force = Characteristic({0, 0.01, 0.02, 0.04, 0.06, 0.08, 0.10},
                                  {0, 11e3, 25e3, 53e3, 82e3, 115e3, 170e3});
    a.tyre.model = model::TyreModel::kDisc;
    a.tyre.radius_m = 0.62;
    a.arm = model::TrailingArm{0.55, 0.10};
    v.axles.push_back(a);
  }
  return v;
}

bool Same(const Characteristic& a, const Characteristic& b) {
  return a.x() == b.x() && a.y() == b.y();
}

// Every field of two vehicles, compared exactly; the message names the first difference.
::testing::AssertionResult SameVehicle(const Vehicle& a, const Vehicle& b) {
  auto fail = [](const std::string& what) { return ::testing::AssertionFailure() << what; };
  if (a.name != b.name) return fail("name");
  if (a.body_mass_kg != b.body_mass_kg) return fail("body.mass");
  if (a.pitch_inertia_kg_m2 != b.pitch_inertia_kg_m2) return fail("body.pitch_inertia");
  if (a.driver_x_m != b.driver_x_m) return fail("driver.x");
  if (a.gravity_m_per_s2 != b.gravity_m_per_s2) return fail("gravity");
  if (a.axles.size() != b.axles.size()) return fail("number of axles");
  for (std::size_t k = 0; k < a.axles.size(); ++k) {
    const auto& p = a.axles[k];
    const auto& q = b.axles[k];
    const std::string ax = "axles[" + std::to_string(k + 1) + "].";
    if (p.x_m != q.x_m) return fail(ax + "x");
    if (p.unsprung_mass_kg != q.unsprung_mass_kg) return fail(ax + "unsprung_mass");
    if (!Same(p.spring, q.spring)) return fail(ax + "spring");
    if (!Same(p.damper, q.damper)) return fail(ax + "damper");
    if (p.bump_stop.has_value() != q.bump_stop.has_value() ||
        (p.bump_stop && !Same(*p.bump_stop, *q.bump_stop))) {
      return fail(ax + "bump_stop");
    }
    if (!Same(p.tyre.force, q.tyre.force)) return fail(ax + "tyre.force");
    if (p.tyre.model != q.tyre.model || p.tyre.radius_m != q.tyre.radius_m)
      return fail(ax + "tyre");
    if (p.tyre.damping_n_s_per_m != q.tyre.damping_n_s_per_m) return fail(ax + "tyre.damping");
    if (p.arm.has_value() != q.arm.has_value() ||
        (p.arm &&
         (p.arm->length_m != q.arm->length_m || p.arm->pivot_height_m != q.arm->pivot_height_m))) {
      return fail(ax + "arm");
    }
  }
  return ::testing::AssertionSuccess();
}

Vehicle Applied(const Vehicle& base, const std::vector<std::string>& paths,
                const std::vector<double>& values) {
  std::vector<Target> targets;
  for (const auto& p : paths) {
    targets.push_back(ParseTarget(p));
    EXPECT_FALSE(TargetProblem(targets.back(), base).has_value()) << p;
  }
  return ApplyTargets(base, targets, values);
}

std::vector<double> Times(std::vector<double> y, double s) {
  for (double& v : y) v *= s;
  return y;
}

TEST(TargetParse, AcceptsEveryCataloguePatternWithStarAndIndex) {
  for (const auto& info : TargetCatalogue()) {
    std::string path = info.pattern;
    if (const auto i = path.find("[i]"); i != std::string::npos) path.replace(i, 3, "[2]");
    EXPECT_NO_THROW(ParseTarget(path)) << path;
    if (path.starts_with("axles[*]")) {
      path.replace(6, 1, "3");
      const Target t = ParseTarget(path);
      EXPECT_EQ(t.axle, 3) << path;
    }
  }
  const Target t = ParseTarget("axles[2].damper.force[5]");
  EXPECT_EQ(t.pattern(), "axles[*].damper.force[i]");
  EXPECT_EQ(t.axle, 2);
  EXPECT_EQ(t.index, 5);
  EXPECT_FALSE(t.is_scale());
  EXPECT_TRUE(ParseTarget("axles[1].damper.rebound_scale").is_scale());
  EXPECT_EQ(ParseTarget("body.mass").pattern(), "body.mass");
  EXPECT_EQ(ParseTarget("axles[*].spring.scale").axle, 0);
}

TEST(TargetParse, CatalogueHasTheInterfaceTargets) {
  std::vector<std::string> patterns;
  for (const auto& info : TargetCatalogue()) {
    patterns.push_back(info.pattern);
    EXPECT_FALSE(info.unit.empty()) << info.pattern;
    EXPECT_FALSE(info.description.empty()) << info.pattern;
  }
  for (const char* p :
       {"axles[*].damper.scale", "axles[*].damper.bump_scale", "axles[*].damper.rebound_scale",
        "axles[*].spring.scale", "axles[*].bump_stop.gap", "axles[*].tyre.scale"}) {
    EXPECT_THAT(patterns, ::testing::Contains(std::string(p)));
  }
}

TEST(TargetParse, RefusesBadPathsWithAReason) {
  struct Case {
    const char* path;
    const char* reason;
  };
  for (const Case& c : std::vector<Case>{
           {"body.colour", "unknown target"},
           {"axles[0].spring.scale", "1-based"},
           {"axles[x].spring.scale", "1-based"},
           {"axles[-1].spring.scale", "1-based"},
           {"axles[2.spring.scale", "missing ']'"},
           {"axles[2]spring.scale", "expected '.'"},
           {"axles[*].spring.stiffness", "no axle parameter"},
           {"axles[*].damper.force[0]", "1-based"},
           {"axles[*].damper.force[a]", "1-based"},
           {"axles[*].damper.scale[2]", "no axle parameter"},
           {"", "unknown target"},
       }) {
    try {
      ParseTarget(c.path);
      ADD_FAILURE() << "accepted " << c.path;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr(c.reason)) << c.path;
    }
  }
}

// Two targets overlap when they set one parameter (same kind, same index) of an axle they share.
TEST(TargetParse, OverlapIsOneParameterOfOneAxle) {
  const auto overlap = [](const char* a, const char* b) {
    return ParseTarget(a).Overlaps(ParseTarget(b));
  };
  EXPECT_TRUE(overlap("axles[*].damper.scale", "axles[2].damper.scale"));
  EXPECT_TRUE(overlap("axles[2].damper.force[3]", "axles[2].damper.force[3]"));
  EXPECT_TRUE(overlap("body.mass", "body.mass"));
  EXPECT_FALSE(overlap("axles[1].damper.scale", "axles[2].damper.scale"));
  EXPECT_FALSE(overlap("axles[2].damper.force[3]", "axles[2].damper.force[4]"));
  EXPECT_FALSE(overlap("axles[*].damper.scale", "axles[*].damper.bump_scale"));
  EXPECT_FALSE(overlap("body.mass", "body.pitch_inertia"));
  // A breakpoint force and a segment slope of one curve fight (the order would decide); slopes of
  // different segments, branches or curves do not.
  EXPECT_TRUE(overlap("axles[*].spring.slope[2]", "axles[1].spring.force[5]"));
  EXPECT_TRUE(overlap("axles[2].damper.force[1]", "axles[2].damper.rebound_slope[3]"));
  EXPECT_FALSE(overlap("axles[1].damper.force[1]", "axles[2].damper.rebound_slope[3]"));
  EXPECT_FALSE(overlap("axles[*].spring.slope[2]", "axles[*].spring.slope[3]"));
  EXPECT_FALSE(overlap("axles[*].damper.bump_slope[1]", "axles[*].damper.rebound_slope[1]"));
  EXPECT_FALSE(overlap("axles[*].spring.slope[1]", "axles[*].tyre.force[1]"));
  EXPECT_FALSE(overlap("axles[*].bump_stop.slope[1]", "axles[*].bump_stop.gap"));
  EXPECT_TRUE(overlap("axles[*].tyre.slope[4]", "axles[3].tyre.slope[4]"));
}

TEST(TargetProblemTest, NamesWhatTheVehicleLacks) {
  Vehicle v = Apc();
  EXPECT_THAT(TargetProblem(ParseTarget("axles[4].spring.scale"), v).value_or(""),
              HasSubstr("has 3 axles"));
  EXPECT_THAT(TargetProblem(ParseTarget("axles[*].spring.force[8]"), v).value_or(""),
              HasSubstr("has 7 points"));
  EXPECT_FALSE(TargetProblem(ParseTarget("axles[3].spring.force[7]"), v).has_value());
  v.axles[1].bump_stop.reset();
  EXPECT_THAT(TargetProblem(ParseTarget("axles[*].bump_stop.gap"), v).value_or(""),
              HasSubstr("axle 2 has no bump stop"));
  EXPECT_FALSE(TargetProblem(ParseTarget("axles[1].bump_stop.gap"), v).has_value());
  // Slopes count segments: 6 of 7 points; the damper's 3 on each side of v = 0.
  EXPECT_FALSE(TargetProblem(ParseTarget("axles[*].spring.slope[6]"), v).has_value());
  EXPECT_THAT(TargetProblem(ParseTarget("axles[*].spring.slope[7]"), v).value_or(""),
              HasSubstr("has 6 segments"));
  EXPECT_FALSE(TargetProblem(ParseTarget("axles[*].damper.rebound_slope[3]"), v).has_value());
  EXPECT_THAT(TargetProblem(ParseTarget("axles[*].damper.bump_slope[4]"), v).value_or(""),
              HasSubstr("has 3 bump segments"));
  EXPECT_THAT(TargetProblem(ParseTarget("axles[2].bump_stop.slope[1]"), v).value_or(""),
              HasSubstr("axle 2 has no bump stop"));
}

// One test per kind: the expected vehicle is the base with the named field edited by hand.
TEST(TargetApply, Scalars) {
  const Vehicle base = Apc();
  Vehicle expected = base;
  expected.body_mass_kg = 12000.0;
  EXPECT_TRUE(SameVehicle(Applied(base, {"body.mass"}, {12000.0}), expected));
  expected = base;
  expected.pitch_inertia_kg_m2 = 40000.0;
  EXPECT_TRUE(SameVehicle(Applied(base, {"body.pitch_inertia"}, {40000.0}), expected));
  expected = base;
  expected.driver_x_m = 1.5;
  EXPECT_TRUE(SameVehicle(Applied(base, {"driver.x"}, {1.5}), expected));
  expected = base;
  expected.axles[1].unsprung_mass_kg = 700.0;
  EXPECT_TRUE(SameVehicle(Applied(base, {"axles[2].unsprung_mass"}, {700.0}), expected));
  expected = base;
  for (auto& a : expected.axles) a.tyre.damping_n_s_per_m = 2500.0;
  EXPECT_TRUE(SameVehicle(Applied(base, {"axles[*].tyre.damping"}, {2500.0}), expected));
}

TEST(TargetApply, WholeCharacteristicScales) {
  const Vehicle base = Apc();
  Vehicle expected = base;
  for (auto& a : expected.axles) a.spring = Characteristic(a.spring.x(), Times(a.spring.y(), 1.2));
  EXPECT_TRUE(SameVehicle(Applied(base, {"axles[*].spring.scale"}, {1.2}), expected));

  expected = base;
  expected.axles[2].damper =
      Characteristic(base.axles[2].damper.x(), Times(base.axles[2].damper.y(), 0.5));
  EXPECT_TRUE(SameVehicle(Applied(base, {"axles[3].damper.scale"}, {0.5}), expected));

  expected = base;
  expected.axles[0].tyre.force =
      Characteristic(base.axles[0].tyre.force.x(), Times(base.axles[0].tyre.force.y(), 1.1));
  EXPECT_TRUE(SameVehicle(Applied(base, {"axles[1].tyre.scale"}, {1.1}), expected));

  expected = base;
  for (auto& a : expected.axles) {
    a.bump_stop = Characteristic(a.bump_stop->x(), Times(a.bump_stop->y(), 2.0));
  }
  EXPECT_TRUE(SameVehicle(Applied(base, {"axles[*].bump_stop.scale"}, {2.0}), expected));
}

TEST(TargetApply, BumpAndReboundScalesTouchOnlyTheirBranch) {
  const Vehicle base = Apc();
  const Vehicle bump = Applied(base, {"axles[*].damper.bump_scale"}, {1.5});
  const Vehicle rebound = Applied(base, {"axles[*].damper.rebound_scale"}, {0.4});
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& f = base.axles[k].damper;
    for (double v : {-3.0, -2.0, -0.7, -0.2, -0.05}) {
      EXPECT_EQ(bump.axles[k].damper(v), f(v)) << v;
      EXPECT_NEAR(rebound.axles[k].damper(v), 0.4 * f(v), 1e-9) << v;
    }
    for (double v : {0.05, 0.2, 0.35, 2.0, 3.0}) {
      EXPECT_NEAR(bump.axles[k].damper(v), 1.5 * f(v), 1e-9) << v;
      EXPECT_EQ(rebound.axles[k].damper(v), f(v)) << v;
    }
    EXPECT_EQ(bump.axles[k].damper(0.0), 0.0);
  }
  // Nothing but the dampers moved.
  Vehicle expected = base;
  for (std::size_t k = 0; k < 3; ++k) expected.axles[k].damper = bump.axles[k].damper;
  EXPECT_TRUE(SameVehicle(bump, expected));
}

TEST(TargetApply, BumpScaleInsertsAZeroVelocityPointWhenAbsent) {
  Vehicle base = Apc();
  base.axles.resize(1);
  base.axles[0].damper = Characteristic({-1.0, 1.0}, {-4000.0, 2000.0});  // F(0) = -1000 N
  const Vehicle v = Applied(base, {"axles[1].damper.bump_scale"}, {2.0});
  EXPECT_EQ(v.axles[0].damper.x(), (std::vector<double>{-1.0, 0.0, 1.0}));
  EXPECT_EQ(v.axles[0].damper.y(), (std::vector<double>{-4000.0, -1000.0, 4000.0}));
  EXPECT_EQ(v.axles[0].damper(-0.5), base.axles[0].damper(-0.5));  // rebound unchanged
}

TEST(TargetApply, BumpStopGapMovesTheCurve) {
  const Vehicle base = Apc();
  const Vehicle v = Applied(base, {"axles[2].bump_stop.gap"}, {0.25});
  std::vector<double> x = base.axles[1].bump_stop->x();
  for (double& xi : x) xi -= 0.05;  // first point 0.30 -> 0.25, same shape
  Vehicle expected = base;
  expected.axles[1].bump_stop = Characteristic(x, base.axles[1].bump_stop->y());
  ASSERT_TRUE(v.axles[1].bump_stop.has_value());
  EXPECT_DOUBLE_EQ(v.axles[1].bump_stop->x().front(), 0.25);
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_NEAR(v.axles[1].bump_stop->x()[i], x[i], 1e-15);
  }
  expected.axles[1].bump_stop = v.axles[1].bump_stop;  // x checked to round-off above
  EXPECT_TRUE(SameVehicle(v, expected));
  EXPECT_EQ(v.axles[1].bump_stop->y(), base.axles[1].bump_stop->y());
}

TEST(TargetApply, BreakpointForcesAreAbsoluteAndOneBased) {
  const Vehicle base = Apc();
  struct Case {
    const char* path;
    double value;
    int axle;           // 0-based
    std::size_t point;  // 0-based
    int which;          // 0 spring, 1 damper, 2 bump stop, 3 tyre
  };
  for (const Case& c : std::vector<Case>{{"axles[1].spring.force[3]", 31e3, 0, 2, 0},
                                         {"axles[2].damper.force[5]", 3000.0, 1, 4, 1},
                                         {"axles[3].bump_stop.force[7]", 600e3, 2, 6, 2},
                                         {"axles[1].tyre.force[1]", 100.0, 0, 0, 3}}) {
    Vehicle expected = base;
    model::Axle& a = expected.axles[static_cast<std::size_t>(c.axle)];
    Characteristic* ch = c.which == 0   ? &a.spring
                         : c.which == 1 ? &a.damper
                         : c.which == 2 ? &*a.bump_stop
                                        : &a.tyre.force;
    std::vector<double> y = ch->y();
    y[c.point] = c.value;
    *ch = Characteristic(ch->x(), y);
    EXPECT_TRUE(SameVehicle(Applied(base, {c.path}, {c.value}), expected)) << c.path;
  }
  // [*] sets the breakpoint on every axle.
  const Vehicle all = Applied(base, {"axles[*].damper.force[5]"}, {3000.0});
  for (const auto& a : all.axles) EXPECT_EQ(a.damper.y()[4], 3000.0);
}

TEST(TargetApply, AbsoluteValuesFirstThenScalesWhateverTheOrder) {
  const Vehicle base = Apc();
  const Vehicle a =
      Applied(base, {"axles[1].damper.scale", "axles[1].damper.force[5]"}, {2.0, 3000.0});
  const Vehicle b =
      Applied(base, {"axles[1].damper.force[5]", "axles[1].damper.scale"}, {3000.0, 2.0});
  EXPECT_EQ(a.axles[0].damper.y()[4], 6000.0);
  EXPECT_TRUE(SameVehicle(a, b));
  // Scales compose: scale 2 and bump_scale 1.5 give 3 on the bump branch.
  const Vehicle c =
      Applied(base, {"axles[1].damper.scale", "axles[1].damper.bump_scale"}, {2.0, 1.5});
  EXPECT_NEAR(c.axles[0].damper(0.5), 3.0 * base.axles[0].damper(0.5), 1e-9);
  EXPECT_NEAR(c.axles[0].damper(-0.5), 2.0 * base.axles[0].damper(-0.5), 1e-9);
}

// Slope targets, against curves worked out by hand from docs/vehicles.md's apc6x6: the segment's
// far side (outward from the anchor) moves by the change of force across it, nothing else does.
TEST(TargetApply, SlopeMovesThePointsBeyondTheSegmentOutwardFromTheAnchor) {
  const Vehicle base = Apc();
  struct Case {
    const char* path;
    double value;
    std::vector<double> y;  // the expected forces of axle 1's curve, N
    int which;              // 0 spring, 1 damper, 2 bump stop, 3 tyre
  };
  for (const Case& c : std::vector<Case>{
           // spring segment 2 (0.05-0.10 m) from 300 to 500 kN/m: +10 kN from point 3 on
           {"axles[1].spring.slope[2]", 500e3, {0, 15e3, 40e3, 55e3, 72e3, 92e3, 115e3}, 0},
           // bump segment 1 (0-0.2 m/s) from 12 to 20 kN s/m: +1.6 kN from 0.2 m/s on
           {"axles[1].damper.bump_slope[1]",
            20e3,
            {-28.0e3, -14.4e3, -7.2e3, 0, 4.0e3, 7.0e3, 13.0e3},
            1},
           // rebound segment 2 (-0.5 to -0.2 m/s) from 24 to 30 kN s/m: -1.8 kN from -0.5 m/s out
           {"axles[1].damper.rebound_slope[2]",
            30e3,
            {-29.8e3, -16.2e3, -7.2e3, 0, 2.4e3, 5.4e3, 11.4e3},
            1},
           // bump-stop segment 1 (0.30-0.32 m) from 1 to 2 MN/m: +20 kN from point 2 on
           {"axles[1].bump_stop.slope[1]", 2e6, {0, 40e3, 80e3, 150e3, 250e3, 380e3, 540e3}, 2},
           // tyre segment 3 (0.02-0.04 m) from 1.4 to 1.5 MN/m: +2 kN from point 4 on
           {"axles[1].tyre.slope[3]", 1.5e6, {0, 11e3, 25e3, 55e3, 84e3, 117e3, 172e3}, 3},
       }) {
    const Vehicle applied = Applied(base, {c.path}, {c.value});
    const model::Axle& a = applied.axles[0];
    const Characteristic& got = c.which == 0   ? a.spring
                                : c.which == 1 ? a.damper
                                : c.which == 2 ? *a.bump_stop
                                               : a.tyre.force;
    const model::Axle& b = base.axles[0];
    const Characteristic& before = c.which == 0   ? b.spring
                                   : c.which == 1 ? b.damper
                                   : c.which == 2 ? *b.bump_stop
                                                  : b.tyre.force;
    EXPECT_EQ(got.x(), before.x()) << c.path;
    ASSERT_EQ(got.y().size(), c.y.size()) << c.path;
    for (std::size_t i = 0; i < c.y.size(); ++i) EXPECT_NEAR(got.y()[i], c.y[i], 1e-6) << c.path;
  }
  const Vehicle one = Applied(base, {"axles[1].spring.slope[2]"}, {500e3});
  Vehicle expected = base;
  expected.axles[0].spring = one.axles[0].spring;
  EXPECT_TRUE(SameVehicle(one, expected));
}

// A curve rebuilt from its own slopes is the curve (to round-off), for every characteristic and
// every way of counting: in point order, and outward from v = 0 on the damper's two branches.
TEST(TargetApply, ACurveRebuiltFromItsOwnSlopesIsTheCurve) {
  const Vehicle base = Apc();
  const model::Axle& a = base.axles[1];
  const auto slopes = [](const Characteristic& c) {
    std::vector<double> s;
    for (std::size_t i = 0; i + 1 < c.size(); ++i) {
      s.push_back((c.y()[i + 1] - c.y()[i]) / (c.x()[i + 1] - c.x()[i]));
    }
    return s;
  };
  std::vector<std::string> paths;
  std::vector<double> values;
  const auto add = [&](const std::string& curve, const std::vector<double>& s) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      paths.push_back("axles[2]." + curve + "[" + std::to_string(i + 1) + "]");
      values.push_back(s[i]);
    }
  };
  add("spring.slope", slopes(a.spring));
  add("bump_stop.slope", slopes(*a.bump_stop));
  add("tyre.slope", slopes(a.tyre.force));
  const std::vector<double> damper = slopes(a.damper);  // points 1..7, v = 0 is point 4
  add("damper.bump_slope", {damper[3], damper[4], damper[5]});
  add("damper.rebound_slope", {damper[2], damper[1], damper[0]});
  const Vehicle v = Applied(base, paths, values);
  const auto near = [](const Characteristic& p, const Characteristic& q) {
    if (p.x() != q.x()) return false;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (std::abs(p.y()[i] - q.y()[i]) > 1e-9 * (1.0 + std::abs(q.y()[i]))) return false;
    }
    return true;
  };
  EXPECT_TRUE(near(v.axles[1].spring, a.spring));
  EXPECT_TRUE(near(v.axles[1].damper, a.damper));
  EXPECT_TRUE(near(*v.axles[1].bump_stop, *a.bump_stop));
  EXPECT_TRUE(near(v.axles[1].tyre.force, a.tyre.force));
}

// A curve that crosses 0 between points is split there first (unchanged as a curve), and the
// force at 0 is what every slope target keeps.
TEST(TargetApply, SlopesSplitACurveAtZeroAndKeepItsForceThere) {
  Vehicle base = Apc();
  base.axles.resize(1);
  base.axles[0].x_m = 0.0;
  base.axles[0].damper = Characteristic({-1.0, 1.0}, {-4000.0, 2000.0});  // F(0) = -1000 N
  base.axles[0].spring = Characteristic({-0.1, 0.1, 0.3}, {-2000.0, 2000.0, 10000.0});
  EXPECT_FALSE(TargetProblem(ParseTarget("axles[1].damper.rebound_slope[1]"), base).has_value());
  EXPECT_TRUE(TargetProblem(ParseTarget("axles[1].damper.rebound_slope[2]"), base).has_value());
  EXPECT_FALSE(TargetProblem(ParseTarget("axles[1].spring.slope[3]"), base).has_value());
  const Vehicle v = Applied(base, {"axles[1].damper.bump_slope[1]", "axles[1].spring.slope[1]"},
                            {1000.0, 5000.0});
  EXPECT_EQ(v.axles[0].damper.x(), (std::vector<double>{-1.0, 0.0, 1.0}));
  EXPECT_EQ(v.axles[0].damper.y(), (std::vector<double>{-4000.0, -1000.0, 0.0}));
  // Spring split at 0 (force 0 there): segment 1 is -0.1..0, its far side (outward) moves.
  EXPECT_EQ(v.axles[0].spring.x(), (std::vector<double>{-0.1, 0.0, 0.1, 0.3}));
  EXPECT_EQ(v.axles[0].spring.y(), (std::vector<double>{-500.0, 0.0, 2000.0, 10000.0}));
}

// Every shipped vehicle, every segment of every characteristic given a random slope >= 0: always a
// valid design (monotone, dissipative, a bump stop that only pushes), so a box of slopes >= 0
// holds no invalid design.
TEST(TargetApply, AnySlopesOfZeroOrMoreGiveAValidDesign) {
  const std::filesystem::path vehicles =
      std::filesystem::path(VSOPT_SOURCE_DIR) / "model" / "vehicles";
  std::mt19937_64 random(13);
  int designs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(vehicles)) {
    if (entry.path().extension() != ".toml") continue;
    const Vehicle base = model::LoadVehicle(entry.path());
    ASSERT_FALSE(DesignProblem(base).has_value()) << entry.path();
    std::vector<Target> targets;
    for (const char* pattern : {"spring.slope", "damper.bump_slope", "damper.rebound_slope",
                                "bump_stop.slope", "tyre.slope"}) {
      for (std::size_t k = 1; k <= base.axles.size(); ++k) {
        for (int i = 1;; ++i) {
          Target t = ParseTarget("axles[" + std::to_string(k) + "]." + pattern + "[" +
                                 std::to_string(i) + "]");
          if (TargetProblem(t, base)) break;
          targets.push_back(std::move(t));
        }
      }
    }
    ASSERT_GE(targets.size(), 4 * base.axles.size()) << entry.path();  // one per curve at least
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<double> x;
      for (std::size_t k = 0; k < targets.size(); ++k) {
        // Zero, huge and everything between, on a log scale.
        const double u = std::uniform_real_distribution<double>(-1.0, 8.0)(random);
        x.push_back(trial == 0 ? 0.0 : std::pow(10.0, u) - 0.1);
        if (x.back() < 0.0) x.back() = 0.0;
      }
      const Vehicle v = ApplyTargets(base, targets, x);
      EXPECT_FALSE(DesignProblem(v).has_value()) << entry.path() << ": " << *DesignProblem(v);
      ++designs;
    }
  }
  EXPECT_GE(designs, 1000);
}

TEST(DesignProblemTest, BaseIsValidAndBrokenDesignsAreNamed) {
  const Vehicle base = Apc();
  EXPECT_FALSE(DesignProblem(base).has_value()) << DesignProblem(base).value_or("");
  struct Case {
    std::vector<std::string> paths;
    std::vector<double> values;
    const char* reason;
  };
  for (const Case& c : std::vector<Case>{
           {{"axles[*].spring.scale"}, {-1.0}, "axles[1].spring.force: decreases"},
           {{"axles[2].spring.force[4]"}, {20e3}, "axles[2].spring.force: decreases from point 3"},
           {{"axles[3].tyre.force[7]"}, {100e3}, "axles[3].tyre.force: decreases"},
           {{"axles[1].damper.force[5]"}, {-100.0}, "axles[1].damper.force"},
           {{"axles[1].damper.force[5]"}, {6000.0}, "axles[1].damper.force: decreases"},
           {{"axles[2].damper.force[3]"}, {100.0}, "axles[2].damper.force"},
           {{"axles[*].bump_stop.scale"}, {-1.0}, "axles[1].bump_stop.force"},
           {{"axles[*].tyre.damping"}, {-5.0}, "axles[1].tyre.damping"},
       }) {
    const Vehicle v = Applied(base, c.paths, c.values);
    EXPECT_THAT(DesignProblem(v).value_or("valid"), HasSubstr(c.reason)) << c.paths[0];
  }
  // model::Problem comes first: a negative mass is reported by the model's own check.
  EXPECT_TRUE(DesignProblem(Applied(base, {"body.mass"}, {-1.0})).has_value());
}

TEST(TargetApply, NonFiniteValuesAreInvalidDesignsNotCrashes) {
  const Vehicle base = Apc();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Applied(base, {"axles[*].damper.force[2]"}, {nan}), InvalidDesign);
  EXPECT_THROW(Applied(base, {"axles[*].bump_stop.gap"}, {nan}), InvalidDesign);
  EXPECT_THROW(Applied(base, {"axles[*].spring.scale"}, {nan}), InvalidDesign);
  EXPECT_THROW(Applied(base, {"axles[*].spring.slope[2]"}, {nan}), InvalidDesign);
  EXPECT_THROW(Applied(base, {"axles[*].damper.rebound_slope[1]"}, {nan}), InvalidDesign);
}

}  // namespace
}  // namespace vsopt::studies
