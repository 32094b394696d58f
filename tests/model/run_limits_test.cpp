// What a run may be (model/run_limits.hpp): the plan matches what Simulate does, and each limit
// holds at its documented end.
#include "model/run_limits.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/road_file.hpp"
#include "model_test_util.hpp"

namespace vsopt::model {
namespace {

using ::testing::HasSubstr;

TEST(RunLimits, ThePlanIsTheRunSimulateMakes) {
  const Vehicle car = testing::Shipped("car");
  const RoadProfile ditch =
      LoadRoad(std::string(VSOPT_SOURCE_DIR) + "/model/roads/ditch_bump.toml");
  SimulationOptions options;
  options.output_every = 2;
  const RunPlan plan = PlanRun(ditch, 2, KmhToMps(20.0), options);
  const Response r = Simulate(car, ditch, KmhToMps(20.0), options);
  EXPECT_EQ(plan.samples, static_cast<double>(r.samples()));
  EXPECT_EQ(plan.steps, (plan.samples - 1.0) * 2.0);
  EXPECT_NEAR(plan.duration_s, 51.5 / (20.0 / 3.6), 1e-12);
  // Every channel: 6 of the body and 8 per axle, 8 bytes a sample.
  EXPECT_EQ(plan.bytes, plan.samples * (6 + 8 * 2) * 8.0);
  options.duration_s = 2.0;
  EXPECT_EQ(PlanRun(ditch, 2, KmhToMps(20.0), options).samples, 1001.0);
}

TEST(RunLimits, EachLimitHoldsAtItsEnd) {
  RunPlan plan;
  plan.duration_s = 0.099;
  plan.samples = 100.0;
  plan.bytes = 1e6;
  EXPECT_FALSE(RunProblem(plan, kMaxSpeedKmh));
  EXPECT_THAT(RunProblem(plan, kMaxSpeedKmh * 1.001).value_or(""), HasSubstr("faster than 500"));
  plan.samples = 99.0;
  EXPECT_THAT(RunProblem(plan, 20.0).value_or(""),
              HasSubstr("99 output samples, fewer than the 100"));
  plan.samples = 1e5;
  plan.steps = kMaxRunSteps;
  EXPECT_FALSE(RunProblem(plan, 20.0));
  plan.steps = kMaxRunSteps + 1.0;
  EXPECT_THAT(RunProblem(plan, 20.0).value_or(""), HasSubstr("time steps, more than the 1e+09"));
  // Memory counts only when the histories are kept (the criteria stream otherwise).
  plan.steps = 1e6;
  plan.bytes = 1.76e14;
  EXPECT_FALSE(RunProblem(plan, 20.0));
  EXPECT_THAT(RunProblem(plan, 20.0, true).value_or(""), HasSubstr("about 176 TB of memory"));
  plan.bytes = MaxRunBytes();
  EXPECT_FALSE(RunProblem(plan, 20.0, true));
}

}  // namespace
}  // namespace vsopt::model
