// The SIMD kernels compiled per target (model/simd_dispatch.hpp): every target this CPU runs
// gives the same results bit for bit.
#include <gtest/gtest.h>

#include <string>

#include "model/road_file.hpp"
#include "model/simd_dispatch.hpp"
#include "model/simulation.hpp"

namespace vsopt::model {
namespace {

RoadProfile ShippedRoad(const std::string& name) {
  return LoadRoad(std::string(VSOPT_SOURCE_DIR) + "/model/roads/" + name + ".toml");
}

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

}  // namespace
}  // namespace vsopt::model
