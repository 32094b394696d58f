// Convergence of the criteria (docs/model.md, "Checks it passes": halving dt changes every
// criterion by less than 0.5 %): every value of ComputeCriteria, not just the output signals
// (simulation_test), for apc6x6 on a shortened dirt road at 40 km/h and over the ditch bump at
// 20 km/h. The fine run (dt = 0.5 ms) records every second step, so both runs give the same 1 kHz
// output times and the criteria use the same digital filters: only the integration differs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "model/criteria.hpp"
#include "model/road_generators.hpp"
#include "model/simulation.hpp"
#include "model_test_util.hpp"

namespace vsopt::model {
namespace {

// Returns the coarse run's criteria (empty if the runs could not be compared).
Criteria ExpectCriteriaConverge(const Vehicle& v, const PreparedRoad& road, double speed) {
  SimulationOptions coarse, fine;
  fine.dt_s = 0.5 * coarse.dt_s;
  fine.output_every = 2;
  const Response a = Simulate(v, road, speed, coarse);
  const Response b = Simulate(v, road, speed, fine);
  EXPECT_EQ(a.samples(), b.samples());
  EXPECT_DOUBLE_EQ(a.output_dt_s, b.output_dt_s);
  if (a.samples() != b.samples()) return {};
  const Criteria ca = ComputeCriteria(a), cb = ComputeCriteria(b);
  EXPECT_EQ(ca.names, cb.names);
  if (ca.names != cb.names) return {};
  for (std::size_t i = 0; i < ca.names.size(); ++i) {
    const std::string& name = ca.names[i];
    const double x = ca.values[i], y = cb.values[i];
    std::printf("  %-34s %14.7g %14.7g  %+.3e\n", name.c_str(), x, y,
                x == y ? 0.0 : (x - y) / std::max(std::abs(x), std::abs(y)));
    EXPECT_TRUE(std::isfinite(x) && std::isfinite(y)) << name;
    // Relative 0.5 % for every criterion, the shares of samples (lift-off, bump-stop contact)
    // included: they are counts of 1 kHz samples and could move by one sample per event edge
    // when an edge shifts by a fraction of a step, but on both cases here they agree exactly
    // (a wheel leaves the ground in the same output sample at either step). A criterion that is
    // 0 in both runs (no bump-stop contact on the dirt road) passes with zero tolerance.
    const double tolerance = 5e-3 * std::max(std::abs(x), std::abs(y));
    EXPECT_LE(std::abs(x - y), tolerance) << name << ": " << x << " (1 ms) vs " << y << " (0.5 ms)";
  }
  return ca;
}

TEST(CriteriaConvergence, DirtRoadAt40Kmh) {
  const Vehicle v = testing::Shipped("apc6x6");
  DirtRoadSpec spec;
  spec.length_m = 250.0;  // 22.5 s at 40 km/h: the full 1000 m would cost 4x more
  spec.seed = 1;
  const PreparedRoad road(MakeDirtRoad(spec), v);
  const Criteria c = ExpectCriteriaConverge(v, road, KmhToMps(40.0));
  // Rough enough to matter: wheels leave the ground (so the share is tested), a_w > 1 m/s^2.
  EXPECT_GT(c.Find("tyre_lift_off_fraction").value_or(0.0), 0.0);
  EXPECT_GT(c.Find("wk_rms_driver_acceleration").value_or(0.0), 1.0);
}

TEST(CriteriaConvergence, DitchBumpAt20Kmh) {
  const Vehicle v = testing::Shipped("apc6x6");
  const PreparedRoad road(MakeDitch(DitchSpec{}), v);
  const Criteria c = ExpectCriteriaConverge(v, road, KmhToMps(20.0));
  // The ditch exercises the event criteria: lift-off and bump-stop contact.
  EXPECT_GT(c.Find("tyre_lift_off_fraction").value_or(0.0), 0.0);
  EXPECT_GT(c.Find("bump_stop_contact_fraction").value_or(0.0), 0.0);
}

}  // namespace
}  // namespace vsopt::model
