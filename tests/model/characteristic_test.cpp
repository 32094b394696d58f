#include "model/characteristic.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "model/dynamics.hpp"

namespace vsopt::model {
namespace {

const Characteristic kSpring({0.0, 0.1, 0.3}, {0.0, 10.0, 50.0});  // slopes 100 then 200

TEST(Characteristic, InterpolatesBetweenBreakpoints) {
  EXPECT_DOUBLE_EQ(kSpring(0.0), 0.0);
  EXPECT_DOUBLE_EQ(kSpring(0.05), 5.0);
  EXPECT_DOUBLE_EQ(kSpring(0.1), 10.0);
  EXPECT_DOUBLE_EQ(kSpring(0.2), 30.0);
  EXPECT_DOUBLE_EQ(kSpring(0.3), 50.0);
}

TEST(Characteristic, ExtrapolatesLinearlyPastTheEnds) {
  EXPECT_DOUBLE_EQ(kSpring(-0.1), -10.0);  // first segment's slope
  EXPECT_DOUBLE_EQ(kSpring(0.5), 90.0);    // last segment's slope
}

TEST(Characteristic, SlopeOfTheSegment) {
  EXPECT_DOUBLE_EQ(kSpring.Slope(-1.0), 100.0);
  EXPECT_DOUBLE_EQ(kSpring.Slope(0.05), 100.0);
  EXPECT_DOUBLE_EQ(kSpring.Slope(0.2), 200.0);
  EXPECT_DOUBLE_EQ(kSpring.Slope(7.0), 200.0);
}

TEST(Characteristic, RefusesInvalidInput) {
  EXPECT_THAT(*Characteristic::Problem({0.0}, {0.0}), ::testing::HasSubstr("fewer than two"));
  EXPECT_THAT(*Characteristic::Problem({0.0, 1.0}, {0.0}), ::testing::HasSubstr("points"));
  EXPECT_THAT(*Characteristic::Problem({0.0, 1.0, 1.0}, {0.0, 1.0, 2.0}),
              ::testing::HasSubstr("not strictly increasing at point 3"));
  EXPECT_THAT(*Characteristic::Problem({0.0, 1.0}, {0.0, std::nan("")}),
              ::testing::HasSubstr("force not finite at point 2"));
  EXPECT_THAT(*Characteristic::Problem({0.0, std::numeric_limits<double>::infinity()}, {0.0, 1.0}),
              ::testing::HasSubstr("coordinate not finite at point 2"));
  EXPECT_FALSE(Characteristic::Problem({0.0, 1.0}, {5.0, 1.0}).has_value());  // falling is allowed
  EXPECT_THROW(Characteristic({1.0, 0.0}, {0.0, 1.0}), std::invalid_argument);
}

TEST(Characteristic, CursorAgreesWithTheDirectLookUpInAnyOrder) {
  // The simulation's O(1) cursor must give the same value whatever the previous argument was.
  SegmentCursor cursor(kSpring);
  for (double x : {0.05, 0.25, -0.3, 0.7, 0.1, 0.0999, 0.3, 0.2999, -5.0, 5.0, 0.15}) {
    EXPECT_DOUBLE_EQ(cursor(x), kSpring(x)) << x;
  }
}

}  // namespace
}  // namespace vsopt::model
