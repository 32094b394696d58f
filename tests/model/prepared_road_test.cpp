// PreparedRoad's envelopes computed stretch by stretch, before the runs or beside them
// (model/simulation.hpp, model/envelope_fill.hpp): the same envelopes and the same runs bit for
// bit.
#include <sched.h>

#include <bit>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "model/characteristic.hpp"
#include "model/envelope_fill.hpp"
#include "model/lockstep.hpp"
#include "model/road_file.hpp"
#include "model/road_generators.hpp"
#include "model/simulation.hpp"
#include "model_test_util.hpp"

namespace vsopt::model {
namespace {

std::vector<std::uint64_t> Bits(const double* v, std::size_t n) {
  std::vector<std::uint64_t> bits(n);
  for (std::size_t i = 0; i < n; ++i) bits[i] = std::bit_cast<std::uint64_t>(v[i]);
  return bits;
}
std::vector<std::uint64_t> Bits(const std::vector<double>& v) { return Bits(v.data(), v.size()); }

using testing::ShippedRoad;

// What a stretch declares final is final: no later stretch changes it. The radii span a disc
// much narrower than a stretch to one wider than it (90 m: 9 000 samples each side, so the first
// stretches declare nothing), on a rough road whose touch points win on many intervals.
TEST(DiscEnvelopeFill, WhatAStretchDeclaresFinalStaysFinal) {
  const RoadProfile road = ShippedRoad("dirt_road");
  for (double radius : {0.3, 0.62, 5.0, 90.0}) {
    internal::DiscEnvelopeFill fill(road.heights_m(), road.spacing_m(), radius);
    std::vector<double> e(static_cast<std::size_t>(fill.points()));
    std::vector<std::vector<std::uint64_t>> declared;
    long final = 0;
    while (final < fill.points()) {
      const long next = fill.FillNext(e.data());
      ASSERT_GE(next, final) << "R = " << radius;
      final = next;
      declared.push_back(Bits(e.data(), static_cast<std::size_t>(final)));
    }
    ASSERT_GT(declared.size(), 2u) << "R = " << radius;
    const std::vector<std::uint64_t> whole = Bits(e);
    EXPECT_EQ(whole, Bits(DiscEnvelope(road, radius).heights_m())) << "R = " << radius;
    for (const auto& prefix : declared) {
      EXPECT_TRUE(std::equal(prefix.begin(), prefix.end(), whole.begin()))
          << "R = " << radius << ": a point declared final after " << prefix.size()
          << " points changed later";
    }
  }
}

// A slow envelope: a stretch (82 m of road) every 20 ms, 4 m per millisecond, where the run covers
// about 40 m per millisecond (several times less under the sanitizers, still more), so the run
// overtakes it and waits at almost every stretch.
std::function<void()> Slowly() {
  return [] { std::this_thread::sleep_for(std::chrono::milliseconds(20)); };
}

DirtRoadSpec Dirt300m() {
  DirtRoadSpec spec;
  spec.length_m = 300.0;
  spec.seed = 5;
  return spec;
}

void ExpectSameResponse(const Response& a, const Response& b) {
  ASSERT_EQ(a.samples(), b.samples());
  EXPECT_EQ(Bits(a.driver_acceleration), Bits(b.driver_acceleration));
  EXPECT_EQ(Bits(a.body_pitch), Bits(b.body_pitch));
  ASSERT_EQ(a.axles.size(), b.axles.size());
  for (std::size_t k = 0; k < a.axles.size(); ++k) {
    EXPECT_EQ(Bits(a.axles[k].road_height), Bits(b.axles[k].road_height)) << "axle " << k;
    EXPECT_EQ(Bits(a.axles[k].tyre_force), Bits(b.axles[k].tyre_force)) << "axle " << k;
    EXPECT_EQ(Bits(a.axles[k].suspension_force), Bits(b.axles[k].suspension_force)) << "axle " << k;
  }
}

// The apc6x6 with a smaller rear tyre: two envelopes, filled side by side.
Vehicle TwoRadii() {
  Vehicle v = testing::Shipped("apc6x6");
  v.axles.back().tyre.radius_m = 0.5;
  return v;
}

// The runs over a road whose envelopes are computed beside them equal those after it: every
// criterion and every channel, for the shipped disc-tyre vehicles and one with two radii, with
// the envelope slowed so that each run waits for it stretch after stretch.
TEST(PreparedRoad, RunsBesideTheEnvelopeEqualRunsAfterIt) {
  const SimulationOptions options;
  for (const std::string name : {"apc6x6", "car", "truck8x8", "utility4x4", "two radii"}) {
    const Vehicle v = name == "two radii" ? TwoRadii() : testing::Shipped(name);
    const double speed = KmhToMps(40.0);
    const PreparedRoad first(MakeDirtRoad(Dirt300m()), v);
    const Criteria expected = SimulateCriteria(v, first, speed, options);
    const Response expected_history = Simulate(v, first, speed, options);
    {
      const PreparedRoad alongside(MakeDirtRoad(Dirt300m()), v, PreparedRoad::Envelopes::kAlongside,
                                   Slowly());
      const Criteria got = SimulateCriteria(v, alongside, speed, options);
      EXPECT_EQ(Bits(got.values), Bits(expected.values)) << name;
    }
    {
      const PreparedRoad alongside(MakeDirtRoad(Dirt300m()), v, PreparedRoad::Envelopes::kAlongside,
                                   Slowly());
      ExpectSameResponse(Simulate(v, alongside, speed, options), expected_history);
    }
  }
}

// Everything other than the scalar run waits for the whole envelope: ForTyre and the lockstep
// batches.
TEST(PreparedRoad, LockstepAndForTyreWaitForTheWholeEnvelope) {
  const Vehicle v = testing::Shipped("apc6x6");
  const double speed = KmhToMps(40.0);
  const SimulationOptions options;
  const PreparedRoad first(MakeDirtRoad(Dirt300m()), v);
  const CriteriaPlan plan = PlanCriteria(3, first, speed, options);
  Vehicle softer = v;
  for (Axle& a : softer.axles) {
    std::vector<double> y = a.damper.y();
    for (double& f : y) f *= 0.8;
    a.damper = Characteristic(a.damper.x(), y);
  }
  const std::vector<const Vehicle*> designs = {&v, &softer};
  const auto expected = SimulateLockstep(designs, first, speed, options, plan);

  const PreparedRoad alongside(MakeDirtRoad(Dirt300m()), v, PreparedRoad::Envelopes::kAlongside,
                               Slowly());
  const auto got = SimulateLockstep(designs, alongside, speed, options, plan);
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(Bits(got[i].criteria.values), Bits(expected[i].criteria.values)) << "design " << i;
  }
  const PreparedRoad again(MakeDirtRoad(Dirt300m()), v, PreparedRoad::Envelopes::kAlongside,
                           Slowly());
  const double r = v.axles[0].tyre.radius_m;
  EXPECT_EQ(Bits(again.ForTyre(TyreModel::kDisc, r).heights_m()),
            Bits(first.ForTyre(TyreModel::kDisc, r).heights_m()));
}

// A PreparedRoad moved while its envelope is being computed still serves it (its thread holds
// only the heap objects, which a move leaves in place).
TEST(PreparedRoad, MovedWhileItsEnvelopeIsComputedStaysValid) {
  const Vehicle v = testing::Shipped("apc6x6");
  const double speed = KmhToMps(40.0);
  const PreparedRoad first(MakeDirtRoad(Dirt300m()), v);
  PreparedRoad moving(MakeDirtRoad(Dirt300m()), v, PreparedRoad::Envelopes::kAlongside, Slowly());
  const PreparedRoad moved(std::move(moving));
  EXPECT_EQ(Bits(SimulateCriteria(v, moved, speed).values),
            Bits(SimulateCriteria(v, first, speed).values));
}

// The thread that computes the envelope starts off its creator's CPU (a start-up placement, not a
// pin): from its first stretch on it may run on every CPU its creator may, whatever CPUs this
// machine gives the test.
TEST(PreparedRoad, TheEnvelopesThreadMayRunWhereverItsCreatorMay) {
  cpu_set_t creator;
  CPU_ZERO(&creator);
  ASSERT_EQ(sched_getaffinity(0, sizeof creator, &creator), 0);
  std::vector<cpu_set_t> seen;  // the thread's affinity after each stretch (only it writes)
  {
    const PreparedRoad road(MakeDirtRoad(Dirt300m()), testing::Shipped("apc6x6"),
                            PreparedRoad::Envelopes::kAlongside, [&seen] {
                              cpu_set_t mine;
                              CPU_ZERO(&mine);
                              if (sched_getaffinity(0, sizeof mine, &mine) == 0)
                                seen.push_back(mine);
                            });
  }  // joined here
  ASSERT_FALSE(seen.empty());
  for (const cpu_set_t& mine : seen) EXPECT_TRUE(CPU_EQUAL(&mine, &creator));
}

}  // namespace
}  // namespace vsopt::model
