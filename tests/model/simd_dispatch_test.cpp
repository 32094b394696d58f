// The SIMD kernels compiled per target (model/simd_dispatch.hpp): every target this CPU runs
// gives the same results bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "model/road_file.hpp"
#include "model/simd_dispatch.hpp"
#include "model/simulation.hpp"
#include "model_test_util.hpp"

namespace vsopt::model {
namespace {

using testing::ShippedRoad;

TEST(SimdTargets, TheDiscEnvelopeIsTheSameOnEveryTarget) {
  const RoadProfile road = ShippedRoad("belgian_paving");
  internal::ForceSimdTarget(internal::SimdTarget::kScalar);
  const RoadProfile reference = DiscEnvelope(road, 0.62);
  for (internal::SimdTarget target : internal::SupportedSimdTargets()) {
    internal::ForceSimdTarget(target);
    EXPECT_EQ(DiscEnvelope(road, 0.62).heights_m(), reference.heights_m())
        << internal::SimdTargetName(target);
  }
  internal::ForceSimdTarget(std::nullopt);
}

// The bit patterns (so that -0.0 and +0.0 differ).
std::vector<std::uint64_t> Bits(const std::vector<double>& v) {
  std::vector<std::uint64_t> bits;
  for (double x : v) bits.push_back(std::bit_cast<std::uint64_t>(x));
  return bits;
}

// DiscEnvelope's definition evaluated directly (no blocks skipped, no vectors): the highest of
// road sample plus the disc's lift over every offset within R, then every interval's touch point,
// each candidate computed as DiscEnvelope computes it (prepared_road.cpp).
std::vector<double> DirectEnvelope(const RoadProfile& road, double radius) {
  const std::vector<double>& h = road.heights_m();
  const double dx = road.spacing_m();
  const long n = static_cast<long>(h.size());
  const long w = static_cast<long>(std::floor(radius / dx));
  const long extra = w + 1, m = n + 2 * extra;
  auto at = [&](long p) { return h[static_cast<std::size_t>(std::clamp(p, 0L, n - 1))]; };
  std::vector<double> e(static_cast<std::size_t>(m), -std::numeric_limits<double>::infinity());
  for (long i = 0; i < m; ++i) {
    for (long j = -w; j <= w; ++j) {
      const double u = static_cast<double>(j) * dx;
      const double lift = std::sqrt(std::max(0.0, radius * radius - u * u)) - radius;
      e[static_cast<std::size_t>(i)] =
          std::max(e[static_cast<std::size_t>(i)], at(i - extra + j) + lift);
    }
  }
  for (long j = 0; j + 1 < n; ++j) {
    const double slope = (h[j + 1] - h[j]) / dx;
    if (slope == 0.0) continue;
    const double root = std::sqrt(1.0 + slope * slope);
    const double q = radius * slope / root;
    const long k = static_cast<long>(std::ceil(-q / dx));
    const long i = j + k + extra;
    if (i < 0 || i >= m) continue;
    const double candidate = h[j] + slope * static_cast<double>(k) * dx + radius * (root - 1.0);
    e[static_cast<std::size_t>(i)] = std::max(e[static_cast<std::size_t>(i)], candidate);
  }
  return e;
}

// The blocks skipped and the vectors of every target change nothing: on each shipped road the
// envelope is its definition's, bit for bit (the dirt road's 100 001 samples included).
TEST(SimdTargets, TheDiscEnvelopeIsItsDefinitionEvaluatedDirectly) {
  for (const std::string name : {"dirt_road", "belgian_paving", "ditch_bump"}) {
    const RoadProfile road = ShippedRoad(name);
    for (double radius : {0.62, 0.35}) {
      const std::vector<std::uint64_t> expected = Bits(DirectEnvelope(road, radius));
      for (internal::SimdTarget target : internal::SupportedSimdTargets()) {
        internal::ForceSimdTarget(target);
        EXPECT_EQ(Bits(DiscEnvelope(road, radius).heights_m()), expected)
            << name << ", R = " << radius << ", " << internal::SimdTargetName(target);
      }
      internal::ForceSimdTarget(std::nullopt);
    }
  }
}

}  // namespace
}  // namespace vsopt::model
