// Streaming criteria (SimulateCriteria) against ComputeCriteria over the recorded run: every
// criterion, every shipped road, bit for bit (the same operations in the same order).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "model/criteria.hpp"
#include "model/road_file.hpp"
#include "model/simulation.hpp"
#include "model_test_util.hpp"

namespace vsopt::model {
namespace {

using testing::ShippedRoad;

// Equal bit patterns (NaN equal to NaN), with both values in the message.
::testing::AssertionResult SameBits(const std::string& name, double a, double b) {
  if (std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b)) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << name << ": streamed " << a << ", recorded " << b << " (relative difference "
         << std::abs(a - b) / std::abs(b) << ")";
}

void ExpectSameCriteria(const Criteria& streamed, const Criteria& recorded) {
  ASSERT_EQ(streamed.names, recorded.names);
  ASSERT_EQ(streamed.values.size(), recorded.values.size());
  for (std::size_t i = 0; i < streamed.values.size(); ++i) {
    EXPECT_TRUE(SameBits(streamed.names[i], streamed.values[i], recorded.values[i]));
  }
}

struct Case {
  std::string vehicle, road;
  double speed_kmh;
};

class EveryShippedRoad : public ::testing::TestWithParam<Case> {};

TEST_P(EveryShippedRoad, StreamedCriteriaEqualTheRecordedOnesBitForBit) {
  const Case& c = GetParam();
  const Vehicle vehicle = testing::Shipped(c.vehicle);
  const PreparedRoad road(ShippedRoad(c.road), vehicle);
  const double speed = KmhToMps(c.speed_kmh);
  const Response recorded = Simulate(vehicle, road, speed);
  ExpectSameCriteria(SimulateCriteria(vehicle, road, speed), ComputeCriteria(recorded));
  // The same run recorded as it streams: the history equals SimulateInto's.
  Response history;
  const Criteria both = SimulateCriteria(vehicle, road, speed, {}, {}, &history);
  ExpectSameCriteria(both, ComputeCriteria(recorded));
  EXPECT_EQ(history.driver_acceleration, recorded.driver_acceleration);
  EXPECT_EQ(history.axles.back().road_height, recorded.axles.back().road_height);
  // A window that excludes a lead-in, as studies use it.
  const CriteriaWindow window{2.0, 0.8 * recorded.time.back()};
  ExpectSameCriteria(SimulateCriteria(vehicle, road, speed, {}, {window, {}}),
                     ComputeCriteria(recorded, window));
}

INSTANTIATE_TEST_SUITE_P(
    Roads, EveryShippedRoad,
    ::testing::Values(Case{"apc6x6", "dirt_road", 40.0}, Case{"apc6x6", "belgian_paving", 30.0},
                      Case{"apc6x6", "ditch_bump", 20.0}, Case{"apc6x6", "half_round_bump", 20.0},
                      Case{"apc6x6", "example_table", 30.0}, Case{"car", "ditch_bump", 30.0},
                      Case{"truck8x8", "half_round_bump", 15.0},
                      Case{"utility4x4", "belgian_paving", 40.0},
                      Case{"linear_2axle", "ditch_bump", 20.0}),
    [](const auto& p) { return p.param.vehicle + "_" + p.param.road; });

TEST(StreamingCriteria, OnlyTheCriteriaAskedForAreComputedTheOthersAreNaN) {
  const Vehicle vehicle = testing::Shipped("apc6x6");
  const PreparedRoad road(ShippedRoad("ditch_bump"), vehicle);
  const Criteria all = ComputeCriteria(Simulate(vehicle, road, KmhToMps(20.0)));
  for (const std::vector<std::string>& asked :
       {std::vector<std::string>{"wk_rms_driver_acceleration"},
        {"vdv_wb_driver", "max_tyre_force_axle_2"},
        {"mtvv_driver", "bump_stop_contact_fraction", "max_suspension_travel"},
        {"crest_factor_driver", "tyre_lift_off_fraction", "we_rms_pitch_acceleration"}}) {
    const Criteria some = SimulateCriteria(vehicle, road, KmhToMps(20.0), {}, {{}, asked});
    ASSERT_EQ(some.names, all.names);
    for (std::size_t i = 0; i < all.names.size(); ++i) {
      const bool wanted = std::find(asked.begin(), asked.end(), all.names[i]) != asked.end();
      if (wanted) {
        EXPECT_TRUE(SameBits(all.names[i], some.values[i], all.values[i]));
      } else {
        EXPECT_TRUE(std::isnan(some.values[i])) << all.names[i];
      }
    }
  }
}

TEST(StreamingCriteria, CoarserOutputAndShortWindows) {
  // Output every 2nd step of 0.5 ms (1 kHz for the filters), and windows shorter than the MTVV's
  // 1 s and of one and two samples: the short-signal rules of the measures.
  const Vehicle vehicle = testing::Shipped("utility4x4");
  const PreparedRoad road(ShippedRoad("half_round_bump"), vehicle);
  SimulationOptions options;
  options.dt_s = 0.5e-3;
  options.output_every = 2;
  const Response recorded = Simulate(vehicle, road, KmhToMps(25.0), options);
  for (const CriteriaWindow& window :
       {CriteriaWindow{}, CriteriaWindow{3.0, 3.6}, CriteriaWindow{3.0, 3.0},
        CriteriaWindow{3.0, 3.001}, CriteriaWindow{3.0, 3.0025}}) {
    ExpectSameCriteria(SimulateCriteria(vehicle, road, KmhToMps(25.0), options, {window, {}}),
                       ComputeCriteria(recorded, window));
  }
}

TEST(StreamingCriteria, RefusesWhatComputeCriteriaRefusesBeforeAnyStep) {
  const Vehicle vehicle = testing::Shipped("apc6x6");
  const PreparedRoad road(ShippedRoad("ditch_bump"), vehicle);
  const double speed = KmhToMps(20.0);
  EXPECT_THROW(SimulateCriteria(vehicle, road, speed, {}, {{1e6, 2e6}, {}}), std::invalid_argument);
  EXPECT_THROW(SimulateCriteria(vehicle, road, speed, {}, {{5.0, 1.0}, {}}), std::invalid_argument);
  EXPECT_THROW(SimulateCriteria(vehicle, road, speed, {}, {{}, {"no_such_criterion"}}),
               std::invalid_argument);
  SimulationOptions coarse;
  coarse.output_every = 2;  // 500 Hz: below what the weighting filters take
  EXPECT_THROW(SimulateCriteria(vehicle, road, speed, coarse), std::invalid_argument);
  // Unweighted criteria need no filter, so 500 Hz is fine for them.
  const Criteria peak = SimulateCriteria(vehicle, road, speed, coarse, {{}, {"max_tyre_force"}});
  const Response recorded = Simulate(vehicle, road, speed, coarse);
  double largest = 0.0;
  for (const AxleResponse& a : recorded.axles) {
    largest = std::max(largest, *std::max_element(a.tyre_force.begin(), a.tyre_force.end()));
  }
  EXPECT_TRUE(SameBits("max_tyre_force", peak.Get("max_tyre_force"), largest));
}

}  // namespace
}  // namespace vsopt::model
