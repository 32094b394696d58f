// The deterministic random numbers behind every generated road (model/random.hpp).
#include <cmath>
#include <cstdint>
#include <random>

#include <gtest/gtest.h>

#include "model/random.hpp"

namespace vsopt::model {
namespace {

TEST(RoadRandomTest, RawOutputIsTheStandardMt19937_64Sequence) {
  // [rand.predef]: the 10000th consecutive invocation of a default-constructed mt19937_64
  // (seed 5489) produces 9981545732273789042.
  Random random(std::mt19937_64::default_seed);
  std::uint64_t value = 0;
  for (int i = 0; i < 10000; ++i) value = random.Raw();
  EXPECT_EQ(value, 9981545732273789042ULL);
}

TEST(RoadRandomTest, UniformIsTheTop53BitsScaled) {
  Random random(42);
  std::mt19937_64 engine(42);
  for (int i = 0; i < 100; ++i) {
    const double expected = std::ldexp(static_cast<double>(engine() >> 11), -53);
    EXPECT_EQ(random.Uniform(), expected);
  }
}

TEST(RoadRandomTest, UniformRangeMeanAndVariance) {
  Random random(7);
  constexpr int kCount = 200000;
  double sum = 0.0;
  double sum_sq = 0.0;
  double low = 1.0;
  double high = 0.0;
  for (int i = 0; i < kCount; ++i) {
    const double u = random.Uniform();
    sum += u;
    sum_sq += u * u;
    low = std::min(low, u);
    high = std::max(high, u);
  }
  EXPECT_GE(low, 0.0);
  EXPECT_LT(high, 1.0);
  const double mean = sum / kCount;
  const double variance = sum_sq / kCount - mean * mean;
  // Standard errors: sqrt(1/12 / n) = 6.5e-4 for the mean, about 1.9e-4 for the variance; the
  // bounds are 5 standard errors.
  EXPECT_NEAR(mean, 0.5, 3.3e-3);
  EXPECT_NEAR(variance, 1.0 / 12.0, 1.0e-3);
}

TEST(RoadRandomTest, UniformOnAnInterval) {
  Random random(3);
  for (int i = 0; i < 1000; ++i) {
    const double u = random.Uniform(-0.03, 0.03);
    EXPECT_GE(u, -0.03);
    EXPECT_LT(u, 0.03);
  }
}

TEST(RoadRandomTest, NormalMomentsAndOneSigmaMass) {
  Random random(11);
  constexpr int kCount = 200000;
  double sum = 0.0;
  double sum_sq = 0.0;
  double sum_4 = 0.0;
  int within_one = 0;
  for (int i = 0; i < kCount; ++i) {
    const double z = random.Normal();
    sum += z;
    sum_sq += z * z;
    sum_4 += z * z * z * z;
    if (std::abs(z) < 1.0) ++within_one;
  }
  const double mean = sum / kCount;
  // Standard errors for n = 2e5: mean 2.2e-3, E[z^2] 3.2e-3, E[z^4] (variance 96) 2.2e-2,
  // P(|z| < 1) = 0.6827 with 1.0e-3. Bounds are about 5 standard errors.
  EXPECT_NEAR(mean, 0.0, 0.011);
  EXPECT_NEAR(sum_sq / kCount, 1.0, 0.016);
  EXPECT_NEAR(sum_4 / kCount, 3.0, 0.11);
  EXPECT_NEAR(static_cast<double>(within_one) / kCount, std::erf(1.0 / std::sqrt(2.0)), 0.005);
}

TEST(RoadRandomTest, SameSeedSameStreamOtherSeedOtherStream) {
  Random a(5);
  Random b(5);
  Random c(6);
  int differ = 0;
  for (int i = 0; i < 100; ++i) {
    const double x = a.Normal();
    EXPECT_EQ(x, b.Normal());
    if (x != c.Normal()) ++differ;
  }
  EXPECT_EQ(differ, 100);
}

TEST(RoadRandomTest, MixSeedSeparatesNeighbouringSeeds) {
  EXPECT_NE(MixSeed(1), MixSeed(2));
  EXPECT_NE(MixSeed(1), 1u);
  EXPECT_EQ(MixSeed(1), MixSeed(1));
}

}  // namespace
}  // namespace vsopt::model
