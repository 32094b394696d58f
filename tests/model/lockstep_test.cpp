// The lockstep simulator against the scalar one: every design's criteria bit for bit, whatever
// the batch, its order, its size, the SIMD target; diverging and invalid designs drop out alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "model/lockstep.hpp"
#include "model/road_file.hpp"
#include "model/simd_dispatch.hpp"
#include "model/simulation.hpp"
#include "model_test_util.hpp"

namespace vsopt::model {
namespace {

using testing::ShippedRoad;

::testing::AssertionResult SameCriteria(const Criteria& a, const Criteria& b) {
  if (a.names != b.names) return ::testing::AssertionFailure() << "different names";
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a.values[i]) != std::bit_cast<std::uint64_t>(b.values[i])) {
      return ::testing::AssertionFailure()
             << a.names[i] << ": lockstep " << a.values[i] << ", scalar " << b.values[i];
    }
  }
  return ::testing::AssertionSuccess();
}

// Designs that differ where studies vary them: damper and spring scales, tyre damping, masses.
std::vector<Vehicle> Designs(const Vehicle& base, int n) {
  std::vector<Vehicle> out;
  for (int i = 0; i < n; ++i) {
    Vehicle v = base;
    const double f = 0.6 + 0.1 * i;
    for (Axle& a : v.axles) {
      std::vector<double> y = a.damper.y();
      for (double& yi : y) yi *= f;
      a.damper = Characteristic(a.damper.x(), y);
      std::vector<double> ys = a.spring.y();
      for (double& yi : ys) yi *= 1.0 + 0.03 * i;
      a.spring = Characteristic(a.spring.x(), ys);
      if (i % 3 == 1) a.tyre.damping_n_s_per_m = 500.0 * i;
    }
    v.body_mass_kg *= 1.0 + 0.01 * i;
    out.push_back(std::move(v));
  }
  return out;
}

std::vector<const Vehicle*> Pointers(const std::vector<Vehicle>& v) {
  std::vector<const Vehicle*> p;
  for (const Vehicle& x : v) p.push_back(&x);
  return p;
}

struct Case {
  std::string vehicle, road;
  double speed_kmh;
  int designs;
};
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.vehicle << " on " << c.road << " at " << c.speed_kmh << " km/h, " << c.designs
      << " designs";
}

class LockstepEqualsScalar : public ::testing::TestWithParam<Case> {};

TEST_P(LockstepEqualsScalar, EveryDesignBitForBit) {
  const Case& c = GetParam();
  const Vehicle base = testing::Shipped(c.vehicle);
  const PreparedRoad road(ShippedRoad(c.road), base);
  const double speed = KmhToMps(c.speed_kmh);
  const CriteriaPlan plan =
      PlanCriteria(static_cast<int>(base.axles.size()), road, speed, {}, {{2.0, 1e9}, {}});
  const std::vector<Vehicle> designs = Designs(base, c.designs);
  const std::vector<LockstepResult> batch =
      SimulateLockstep(Pointers(designs), road, speed, {}, plan);
  ASSERT_EQ(batch.size(), designs.size());
  for (std::size_t i = 0; i < designs.size(); ++i) {
    ASSERT_EQ(batch[i].status, LockstepResult::Status::kOk) << i << ": " << batch[i].message;
    EXPECT_TRUE(
        SameCriteria(batch[i].criteria, SimulateCriteria(designs[i], road, speed, {}, plan)))
        << "design " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Roads, LockstepEqualsScalar,
                         ::testing::Values(Case{"apc6x6", "dirt_road", 40.0, 4},
                                           Case{"apc6x6", "ditch_bump", 20.0, 11},
                                           Case{"apc6x6", "belgian_paving", 30.0, 3},
                                           Case{"apc6x6", "half_round_bump", 25.0, 9},
                                           Case{"car", "ditch_bump", 40.0, 5},
                                           Case{"truck8x8", "half_round_bump", 15.0, 4},
                                           Case{"utility4x4", "example_table", 30.0, 8},
                                           Case{"linear_2axle", "ditch_bump", 20.0, 2}),
                         [](const auto& p) { return p.param.vehicle + "_" + p.param.road; });

TEST(Lockstep, ResultsDoNotDependOnTheBatchTheOrderOrTheTarget) {
  const Vehicle base = testing::Shipped("apc6x6");
  const PreparedRoad road(ShippedRoad("half_round_bump"), base);
  const double speed = KmhToMps(30.0);
  const CriteriaPlan plan = PlanCriteria(3, road, speed, {});
  const std::vector<Vehicle> designs = Designs(base, 13);
  const auto all = SimulateLockstep(Pointers(designs), road, speed, {}, plan);
  // One at a time, reversed, and every SIMD target this CPU has (each compiled separately).
  std::vector<const Vehicle*> reversed = Pointers(designs);
  std::reverse(reversed.begin(), reversed.end());
  const auto backwards = SimulateLockstep(reversed, road, speed, {}, plan);
  for (std::size_t i = 0; i < designs.size(); ++i) {
    const auto alone =
        SimulateLockstep(std::vector<const Vehicle*>{&designs[i]}, road, speed, {}, plan);
    EXPECT_TRUE(SameCriteria(alone[0].criteria, all[i].criteria)) << i;
    EXPECT_TRUE(SameCriteria(backwards[designs.size() - 1 - i].criteria, all[i].criteria)) << i;
  }
  std::vector<std::string> targets;
  for (internal::SimdTarget target : internal::SupportedSimdTargets()) {
    internal::ForceSimdTarget(target);
    targets.push_back(LockstepTarget());
    const auto there = SimulateLockstep(Pointers(designs), road, speed, {}, plan);
    for (std::size_t i = 0; i < designs.size(); ++i) {
      EXPECT_TRUE(SameCriteria(there[i].criteria, all[i].criteria))
          << targets.back() << ", design " << i;
    }
  }
  internal::ForceSimdTarget(std::nullopt);
  EXPECT_GE(targets.size(), 2u) << "only one SIMD target on this CPU";
  // The scalar loop too (its criteria run on the SIMD targets' accumulator).
  for (internal::SimdTarget target : internal::SupportedSimdTargets()) {
    internal::ForceSimdTarget(target);
    EXPECT_TRUE(SameCriteria(SimulateCriteria(designs[3], road, speed, {}, plan), all[3].criteria))
        << internal::SimdTargetName(target);
  }
  internal::ForceSimdTarget(std::nullopt);
}

TEST(Lockstep, DivergingAndInvalidDesignsDropOutAlone) {
  const Vehicle base = testing::Shipped("apc6x6");
  const PreparedRoad road(ShippedRoad("ditch_bump"), base);
  const double speed = KmhToMps(40.0);
  const CriteriaPlan plan = PlanCriteria(3, road, speed, {});
  std::vector<Vehicle> designs = Designs(base, 6);
  // A negative damper pumps energy in until the run diverges; a tyre that carries nothing gives
  // no static equilibrium.
  Vehicle runaway = base;
  for (Axle& a : runaway.axles) {
    std::vector<double> y = a.damper.y();
    for (double& yi : y) yi *= -40.0;
    a.damper = Characteristic(a.damper.x(), y);
  }
  Vehicle sinking = base;
  for (Axle& a : sinking.axles) {
    a.tyre.force = Characteristic({0.0, 0.1}, {0.0, 0.0});
  }
  designs.insert(designs.begin() + 2, runaway);
  designs.insert(designs.begin() + 5, sinking);
  const auto batch = SimulateLockstep(Pointers(designs), road, speed, {}, plan);
  for (std::size_t i = 0; i < designs.size(); ++i) {
    if (i == 2) {
      ASSERT_EQ(batch[i].status, LockstepResult::Status::kDiverged);
      try {
        SimulateCriteria(designs[i], road, speed, {}, plan);
        ADD_FAILURE() << "the scalar run did not diverge";
      } catch (const SimulationDiverged& e) {
        EXPECT_EQ(batch[i].message, e.what());
      }
    } else if (i == 5) {
      ASSERT_EQ(batch[i].status, LockstepResult::Status::kInvalid);
      EXPECT_THROW(SimulateCriteria(designs[i], road, speed, {}, plan), std::invalid_argument);
    } else {
      ASSERT_EQ(batch[i].status, LockstepResult::Status::kOk) << batch[i].message;
      EXPECT_TRUE(
          SameCriteria(batch[i].criteria, SimulateCriteria(designs[i], road, speed, {}, plan)))
          << i;
    }
  }
}

TEST(Lockstep, DesignsOfSeveralStructuresRunInTheirOwnGroups) {
  // Point tyres on one design, no bump stops on another: three structures in one call.
  const Vehicle base = testing::Shipped("apc6x6");
  Vehicle point = base, no_stops = base;
  for (Axle& a : point.axles) a.tyre.model = TyreModel::kPoint;
  for (Axle& a : no_stops.axles) a.bump_stop.reset();
  const PreparedRoad road(ShippedRoad("ditch_bump"), base);
  const double speed = KmhToMps(20.0);
  const CriteriaPlan plan = PlanCriteria(3, road, speed, {});
  const std::vector<Vehicle> designs = {base, point, no_stops, Designs(base, 2)[1]};
  const auto batch = SimulateLockstep(Pointers(designs), road, speed, {}, plan);
  for (std::size_t i = 0; i < designs.size(); ++i) {
    ASSERT_EQ(batch[i].status, LockstepResult::Status::kOk) << batch[i].message;
    EXPECT_TRUE(
        SameCriteria(batch[i].criteria, SimulateCriteria(designs[i], road, speed, {}, plan)))
        << i;
  }
}

}  // namespace
}  // namespace vsopt::model
