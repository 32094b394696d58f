// The time loops, compiled once per SIMD target by Highway's foreach_target (time_loops.hpp). Built
// with -ffp-contract=off (model/CMakeLists.txt): no multiply-add is fused, so every target and
// the scalar Dynamics round identically.

#include "model/simd_targets.h"  // before foreach_target
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "model/time_loops.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "model/criteria_accumulator-inl.h"
#include "model/time_loops.hpp"

HWY_BEFORE_NAMESPACE();
namespace vsopt::model::HWY_NAMESPACE {

void RunScalarLoop(internal::ScalarLoop& loop) {
  using D1 = hn::CappedTag<double, 1>;
  Dynamics& dynamics = *loop.dynamics;
  const int n = dynamics.axles();
  const int dofs = dynamics.dofs();
  const long steps = loop.length.steps, every = loop.length.every;
  const double dt = loop.dt_s;
  std::optional<CriteriaAccumulator<D1>> accumulator;
  if (loop.plan != nullptr) accumulator.emplace(*loop.plan, loop.static_compression.data());
  LaneSample<D1> sample{};

  DynamicState state;  // static equilibrium: all zero
  std::array<double, kMaxDofs> a{};
  std::array<AxleState, kMaxAxles> axle_states{};
  std::size_t j = 0;  // output samples so far
  auto output = [&](double t, const DynamicState& at) {
    if (loop.record) {
      double* const* body = loop.body.data();
      body[0][j] = t;
      body[1][j] = a[0] + loop.driver_x_m * a[1];
      body[2][j] = at.q[0];
      body[3][j] = at.q[1];
      body[4][j] = a[0];
      body[5][j] = a[1];
      for (int k = 0; k < n; ++k) {
        const AxleState& s = axle_states[static_cast<std::size_t>(k)];
        double* const* out = loop.axle[k].data();
        out[0][j] = s.tyre_force;
        out[1][j] = s.tyre_deflection;
        out[2][j] = s.compression;
        out[3][j] = s.compression_rate;
        out[4][j] = s.suspension_force;
        out[5][j] = s.bump_stop_force;
        out[6][j] = at.q[2 + k];
        out[7][j] = s.road_height;
      }
      loop.written = j + 1;
    }
    if (accumulator) {
      sample.driver[0] = a[0] + loop.driver_x_m * a[1];
      sample.body[0] = a[0];
      sample.pitch[0] = a[1];
      for (int k = 0; k < n; ++k) {
        const AxleState& s = axle_states[static_cast<std::size_t>(k)];
        sample.tyre_force[k][0] = s.tyre_force;
        sample.tyre_deflection[k][0] = s.tyre_deflection;
        sample.compression[k][0] = s.compression;
        sample.bump_stop_force[k][0] = s.bump_stop_force;
      }
      accumulator->Add(j, sample);
    }
    ++j;
  };
  // The last step whose look-ups the road is final for: all of them unless it is still filling.
  long awaited = loop.road != nullptr ? -1 : steps;
  // No allocation and no virtual call in the loop; one call out of it every kAwaitSteps steps
  // while the road fills.
  for (long i = 0;; ++i) {
    if (i > awaited) {
      // Steps up to `awaited` look up the road at times up to (awaited + 1) dt.
      awaited = std::min(steps, i + internal::kAwaitSteps - 1);
      loop.road->AwaitPosition(
          dynamics.FurthestRoadPosition(static_cast<double>(awaited + 1) * dt));
    }
    const double t = static_cast<double>(i) * dt;
    const bool is_output = i % every == 0;
    if (i == steps) {
      if (is_output) {
        dynamics.Accelerations(t, state, a, &axle_states);
        output(t, state);
      }
      break;
    }
    // The first RK4 stage is the state at t: it doubles as the output sample.
    if (is_output) {
      const DynamicState at = state;
      dynamics.Step(t, dt, state, &a, &axle_states);
      output(t, at);
    } else {
      dynamics.Step(t, dt, state, nullptr, nullptr);
    }
    // One test for the usual case (NaN fails every comparison); the detailed one names the
    // failure.
    bool ok = true;
    for (int k = 0; k < dofs; ++k) {
      ok &= std::abs(state.q[k]) <= (k == 1 ? internal::kMaxPitch : internal::kMaxTravel);
      ok &= std::abs(state.v[k]) <= std::numeric_limits<double>::max();
    }
    if (ok) continue;
    if (auto why = internal::Divergence(t + dt, dofs, state)) {
      throw SimulationDiverged(*why, t + dt);
    }
  }
  if (j != loop.length.samples) throw std::logic_error("Simulate: sample count mismatch");
  if (accumulator) loop.measures = accumulator->Measures(0);
}

}  // namespace vsopt::model::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "model/simd_dispatch.hpp"

namespace vsopt::model {

namespace internal {
void RunScalarLoop(ScalarLoop& loop) { VSOPT_SIMD_DISPATCH(RunScalarLoop)(loop); }
}  // namespace internal
}  // namespace vsopt::model
#endif  // HWY_ONCE
