// The lockstep time loop (lockstep.hpp), compiled once per SIMD target by Highway's foreach_target
// with -ffp-contract=off (model/CMakeLists.txt). The right-hand side is Dynamics::Evaluate's, term
// by term in its order, on vectors of designs; the piecewise-linear look-ups keep each lane's last
// segment, as SegmentCursor does, and select a new one by comparisons when a lane leaves it.
#include "model/simd_targets.h"  // before foreach_target
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "model/lockstep.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/criteria_accumulator-inl.h"
#include "model/dynamics.hpp"
#include "model/lockstep.hpp"
#include "model/lockstep_lanes.hpp"
#include "model/time_loops.hpp"

// The step's loops over the axles and the state (at most 2 + 4 terms) are unrolled, so that each
// stage's vectors stay in registers rather than in arrays on the stack: about 5 % off a step. The
// sanitized builds (the sanitized tests, the fuzzers) keep them rolled: unrolled, clang's
// instrumented compile of this file for the fuzzers takes 5 min and 3 GB instead of 1.5 min and
// 1.1 GB, and those builds check the same arithmetic.
#ifndef VSOPT_UNROLLED
#if defined(__SANITIZE_ADDRESS__) || defined(VSOPT_SANITIZED)
#define VSOPT_UNROLLED
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VSOPT_UNROLLED
#endif
#endif
#ifndef VSOPT_UNROLLED
#define VSOPT_UNROLLED _Pragma("GCC unroll 6")
#endif
#endif

HWY_BEFORE_NAMESPACE();
namespace vsopt::model::HWY_NAMESPACE {
namespace {

using internal::LaneSet;

// Constant loads of lane-group values: c + offset is the group's first lane.
template <class D>
HWY_INLINE hn::Vec<D> At(D d, const std::vector<double>& c, std::size_t offset) {
  return hn::LoadU(d, c.data() + offset);
}

// A characteristic's value: the last segment whose lower bound v reaches (segment 0 below all),
// y + slope (v - x), as SegmentCursor computes it.
//
// Each look-up keeps the segment every lane used last (`cached`: rows lo, hi, x, y, slope of
// kCachedRows, n lanes each), as SegmentCursor keeps its own: a lane's argument stays inside one
// segment for many calls, so the search over every segment, which a vector cannot skip the way
// the scalar cursor does, runs only when some lane has left its cached segment. A hit selects the
// segment the search would: the cached segment serves [lo, hi), where lo is its lower bound
// (-inf for segment 0, which extends below) and hi the next one's (+inf past the last; padded
// rows are +inf), and the lower bounds rise with the segment. A NaN argument always misses.
constexpr std::size_t kCachedRows = 5;
enum CachedRow : std::size_t { kLo, kHi, kX, kY, kSlope };

// The search when some lane has left its cached segment: every segment compared, which selects
// the segment SegmentCursor's search finds, and the cache refilled. Out of line: it runs for a
// few per cent of the calls, and inlined at every look-up it would multiply the step's code.
template <class D>
HWY_NOINLINE void FindSegments(D d, const internal::LaneTable& t, std::size_t offset, hn::Vec<D> v,
                               double* HWY_RESTRICT cached) {
  const std::size_t n = hn::Lanes(d), lanes = t.lanes;
  auto x = hn::LoadU(d, t.x.data() + offset);
  auto y = hn::LoadU(d, t.y.data() + offset);
  auto k = hn::LoadU(d, t.slope.data() + offset);
  const auto infinity = hn::Set(d, std::numeric_limits<double>::infinity());
  auto lo = hn::Neg(infinity);
  auto hi = t.segments > 1 ? hn::LoadU(d, t.x.data() + lanes + offset) : infinity;
  for (int j = 1; j < t.segments; ++j) {
    const std::size_t at = static_cast<std::size_t>(j) * lanes + offset;
    const auto lower = hn::LoadU(d, t.x.data() + at);
    const auto m = hn::Ge(v, lower);
    x = hn::IfThenElse(m, lower, x);
    y = hn::IfThenElse(m, hn::LoadU(d, t.y.data() + at), y);
    k = hn::IfThenElse(m, hn::LoadU(d, t.slope.data() + at), k);
    lo = hn::IfThenElse(m, lower, lo);
    hi = hn::IfThenElse(m, j + 1 < t.segments ? hn::LoadU(d, t.x.data() + at + lanes) : infinity,
                        hi);
  }
  hn::Store(lo, d, cached + kLo * n);
  hn::Store(hi, d, cached + kHi * n);
  hn::Store(x, d, cached + kX * n);
  hn::Store(y, d, cached + kY * n);
  hn::Store(k, d, cached + kSlope * n);
}

template <class D>
HWY_INLINE hn::Vec<D> Lookup(D d, const internal::LaneTable& t, std::size_t offset, hn::Vec<D> v,
                             double* HWY_RESTRICT cached) {
  const std::size_t n = hn::Lanes(d);
  const auto inside =
      hn::And(hn::Ge(v, hn::Load(d, cached + kLo * n)), hn::Lt(v, hn::Load(d, cached + kHi * n)));
  if (HWY_UNLIKELY(!hn::AllTrue(d, inside))) FindSegments(d, t, offset, v, cached);
  const auto x = hn::Load(d, cached + kX * n);
  const auto y = hn::Load(d, cached + kY * n);
  const auto k = hn::Load(d, cached + kSlope * n);
  return hn::Add(y, hn::Mul(k, hn::Sub(v, x)));
}

// An axle's look-ups, in the order of their cached segments.
enum LookupSite : std::size_t {
  kTyreLookup,
  kSpringLookup,
  kBumpStopLookup,
  kDamperLookup,
  kSitesPerAxle
};

// The right-hand side for NA axles: Dynamics::Evaluate, vectorised across the group's designs.
template <int NA, class D>
HWY_INLINE void Evaluate(D d, const LaneSet& c, std::size_t offset, double t, const hn::Vec<D>* q,
                         const hn::Vec<D>* v, hn::Vec<D>* a, LaneSample<D>* record,
                         double* HWY_RESTRICT cached) {
  using V = hn::Vec<D>;
  const V zero = hn::Zero(d);
  const V z = q[0], theta = q[1];
  const V z_dot = v[0], theta_dot = v[1];
  const V travelled = hn::Sub(hn::Set(d, c.speed * t), At(d, c.front_x0, offset));
  V body_force = zero, body_moment = zero;
  V wheel_acceleration[NA];
  VSOPT_UNROLLED
  for (int k = 0; k < NA; ++k) {
    const internal::AxleLanes& e = c.axles[static_cast<std::size_t>(k)];
    const V w = q[2 + k], w_dot = v[2 + k];
    auto cache_of = [&](LookupSite site) {
      return cached +
             ((static_cast<std::size_t>(k) * kSitesPerAxle + site) * kCachedRows) * hn::Lanes(d);
    };
    const V relative = hn::Sub(w, z), relative_rate = hn::Sub(w_dot, z_dot);
    V x, s, s_dot, tan_beta = zero, x_in_samples;
    if (e.has_arm) {
      const V sin_raw = hn::Sub(At(d, e.sin_beta0, offset),
                                hn::Mul(hn::Sub(relative, hn::Mul(At(d, e.x0, offset), theta)),
                                        At(d, e.inverse_arm_length, offset)));
      // std::clamp(v, -0.999, 0.999): v < lo ? lo : (hi < v ? hi : v).
      const V lo = hn::Set(d, -0.999), hi = hn::Set(d, 0.999);
      const V sin_beta =
          hn::IfThenElse(hn::Lt(sin_raw, lo), lo, hn::IfThenElse(hn::Lt(hi, sin_raw), hi, sin_raw));
      const V cos_beta = hn::Sqrt(hn::Sub(hn::Set(d, 1.0), hn::Mul(sin_beta, sin_beta)));
      const V x_pivot = At(d, e.x_pivot, offset), arm = At(d, e.arm_length, offset);
      x = hn::Sub(x_pivot, hn::Mul(arm, cos_beta));
      x_in_samples = hn::Sub(At(d, e.x_pivot_in_samples, offset),
                             hn::Mul(At(d, e.arm_length_in_samples, offset), cos_beta));
      s = hn::Add(hn::Sub(hn::Add(At(d, e.s0, offset), relative), hn::Mul(x_pivot, theta)),
                  hn::Mul(hn::Mul(arm, theta), cos_beta));
      const V rate = hn::Add(hn::Sub(relative_rate, hn::Mul(x_pivot, theta_dot)),
                             hn::Mul(hn::Mul(arm, theta_dot), cos_beta));
      s_dot = hn::Div(hn::Mul(rate, cos_beta), hn::Sub(cos_beta, hn::Mul(sin_beta, theta)));
      tan_beta = hn::Div(sin_beta, cos_beta);
    } else {
      x = At(d, e.x0, offset);
      x_in_samples = hn::Mul(x, hn::Set(d, e.road_inverse_spacing));
      s = hn::Sub(hn::Add(At(d, e.s0, offset), relative), hn::Mul(x, theta));
      s_dot = hn::Sub(relative_rate, hn::Mul(x, theta_dot));
    }
    const V x_dot = hn::Mul(hn::Neg(tan_beta), s_dot);
    // The road height and slope as Dynamics reads them; the index clamped into the road so that
    // the gathers stay inside it for every lane (the ends are selected after).
    V road, slope;
    {
      const V u = hn::Add(
          hn::Mul(hn::Sub(travelled, hn::Set(d, e.road_start)), hn::Set(d, e.road_inverse_spacing)),
          x_in_samples);
      const V last = hn::Set(d, e.road_last);
      const V inner_max = hn::Set(d, e.road_last - 1.0);
      V inner = hn::IfThenElse(hn::Lt(zero, u), u, zero);
      inner = hn::IfThenElse(hn::Lt(inner, inner_max), inner, inner_max);
      const hn::RebindToSigned<D> di;
      const auto i = hn::ConvertTo(di, inner);
      // The lanes' wheels are usually over one road interval (their designs differ little in
      // where the arm puts the wheel): then two loads serve them all instead of two gathers.
      V h0, h1;
      const auto i0 = hn::GetLane(i);
      if (HWY_LIKELY(hn::AllTrue(di, hn::Eq(i, hn::Set(di, i0))))) {
        h0 = hn::Set(d, e.road_heights[i0]);
        h1 = hn::Set(d, e.road_heights[i0 + 1]);
      } else {
        h0 = hn::GatherIndex(d, e.road_heights, i);
        h1 = hn::GatherIndex(d, e.road_heights + 1, i);
      }
      const V dh = hn::Sub(h1, h0);
      const V slope_in = hn::Mul(dh, hn::Set(d, e.road_inverse_spacing));
      const V road_in = hn::Add(h0, hn::Mul(hn::Sub(u, hn::ConvertTo(d, i)), dh));
      const auto before = hn::Le(u, zero), after = hn::Ge(u, last);
      road = hn::IfThenElse(
          before, hn::Set(d, e.road_heights[0]),
          hn::IfThenElse(after, hn::Set(d, e.road_heights[e.road_samples - 1]), road_in));
      slope = hn::IfThenElseZero(hn::Not(hn::Or(before, after)), slope_in);
    }
    const V deflection = hn::Add(hn::Sub(At(d, e.d0, offset), w), road);
    V force = Lookup(d, e.tyre, offset, deflection, cache_of(kTyreLookup));
    if (e.any_tyre_damping) {
      const V damping = At(d, e.tyre_damping, offset);
      const V deflection_dot = hn::Sub(hn::Mul(slope, hn::Add(hn::Set(d, c.speed), x_dot)), w_dot);
      force = hn::IfThenElse(hn::Ne(damping, zero),
                             hn::Add(force, hn::Mul(damping, deflection_dot)), force);
    }
    // deflection > 0 ? std::max(0.0, force) : 0.0.
    const V tyre_force = hn::IfThenElseZero(hn::Lt(zero, deflection),
                                            hn::IfThenElseZero(hn::Lt(zero, force), force));
    const V spring = Lookup(d, e.spring, offset, s, cache_of(kSpringLookup));
    V bump = zero;
    if (e.has_bump_stop) {
      const auto engaged = hn::Lt(At(d, e.bump_stop_start, offset), s);
      if (!hn::AllFalse(d, engaged)) {
        bump = hn::IfThenElseZero(engaged,
                                  Lookup(d, e.bump_stop, offset, s, cache_of(kBumpStopLookup)));
      }
    }
    const V damper = Lookup(d, e.damper, offset, s_dot, cache_of(kDamperLookup));
    const V suspension = hn::Add(hn::Add(spring, bump), damper);
    const V horizontal_gain = e.disc ? hn::Mul(slope, tan_beta) : zero;
    const V transmitted = hn::Sub(suspension, hn::Mul(tyre_force, horizontal_gain));
    body_force = hn::Add(body_force, transmitted);
    body_moment = hn::Add(body_moment, hn::Mul(x, transmitted));
    wheel_acceleration[k] = hn::Sub(
        hn::Mul(hn::Sub(hn::Mul(tyre_force, hn::Add(hn::Set(d, 1.0), horizontal_gain)), suspension),
                At(d, e.inverse_mass, offset)),
        At(d, c.g, offset));
    if (record != nullptr) {
      hn::Store(tyre_force, d, record->tyre_force[k]);
      hn::Store(deflection, d, record->tyre_deflection[k]);
      hn::Store(s, d, record->compression[k]);
      hn::Store(bump, d, record->bump_stop_force[k]);
    }
  }
  a[0] = hn::Sub(hn::Mul(body_force, At(d, c.inverse_body_mass, offset)), At(d, c.g, offset));
  a[1] = hn::Mul(body_moment, At(d, c.inverse_inertia, offset));
  for (int k = 0; k < NA; ++k) a[2 + k] = wheel_acceleration[k];
  if (record != nullptr) {
    hn::Store(hn::Add(a[0], hn::Mul(At(d, c.driver_x, offset), a[1])), d, record->driver);
    hn::Store(a[0], d, record->body);
    hn::Store(a[1], d, record->pitch);
  }
}

// One classic RK4 step of the group at `offset`, as Dynamics::StepN.
template <int NA, class D>
HWY_INLINE void Step(D d, const LaneSet& c, std::size_t offset, double t, double dt, hn::Vec<D>* q,
                     hn::Vec<D>* v, LaneSample<D>* record, double* HWY_RESTRICT cached) {
  using V = hn::Vec<D>;
  constexpr int m = 2 + NA;
  V k1[m], k2[m], k3[m], k4[m];
  V yq[m], yv[m], y2q[m], y2v[m], y3q[m], y3v[m];
  Evaluate<NA>(d, c, offset, t, q, v, k1, record, cached);
  const double h = 0.5 * dt;
  const V hv = hn::Set(d, h), dtv = hn::Set(d, dt);
  VSOPT_UNROLLED
  for (int i = 0; i < m; ++i) {
    yq[i] = hn::Add(q[i], hn::Mul(hv, v[i]));
    yv[i] = hn::Add(v[i], hn::Mul(hv, k1[i]));
  }
  LaneSample<D>* const none = nullptr;
  Evaluate<NA>(d, c, offset, t + h, yq, yv, k2, none, cached);
  VSOPT_UNROLLED
  for (int i = 0; i < m; ++i) {
    y2q[i] = hn::Add(q[i], hn::Mul(hv, yv[i]));
    y2v[i] = hn::Add(v[i], hn::Mul(hv, k2[i]));
  }
  Evaluate<NA>(d, c, offset, t + h, y2q, y2v, k3, none, cached);
  VSOPT_UNROLLED
  for (int i = 0; i < m; ++i) {
    y3q[i] = hn::Add(q[i], hn::Mul(dtv, y2v[i]));
    y3v[i] = hn::Add(v[i], hn::Mul(dtv, k3[i]));
  }
  Evaluate<NA>(d, c, offset, t + dt, y3q, y3v, k4, none, cached);
  const V sixth = hn::Set(d, dt / 6.0), two = hn::Set(d, 2.0);
  VSOPT_UNROLLED
  for (int i = 0; i < m; ++i) {
    const V dq = hn::Add(hn::Add(hn::Add(v[i], hn::Mul(two, yv[i])), hn::Mul(two, y2v[i])), y3v[i]);
    const V dv = hn::Add(hn::Add(hn::Add(k1[i], hn::Mul(two, k2[i])), hn::Mul(two, k3[i])), k4[i]);
    q[i] = hn::Add(q[i], hn::Mul(sixth, dq));
    v[i] = hn::Add(v[i], hn::Mul(sixth, dv));
  }
}

template <int NA>
void RunGroups(LaneSet& c) {
  using D = hn::ScalableTag<double>;
  using V = hn::Vec<D>;
  const D d;
  constexpr int m = 2 + NA;
  const std::size_t n = hn::Lanes(d);
  const std::size_t groups = c.lanes / n;
  const double dt = c.dt_s;
  const long steps = c.length.steps, every = c.length.every;
  // Per group: its state (in memory between steps), criteria and sample buffer.
  std::vector<double> q_state(groups * m * n, 0.0), v_state(groups * m * n, 0.0);
  std::vector<CriteriaAccumulator<D>> accumulators;
  accumulators.reserve(groups);
  std::vector<double> static_compression(kMaxAxles * n, 0.0);
  for (std::size_t g = 0; g < groups; ++g) {
    for (int k = 0; k < NA; ++k) {
      for (std::size_t l = 0; l < n; ++l) {
        static_compression[static_cast<std::size_t>(k) * n + l] =
            c.axles[static_cast<std::size_t>(k)].s0[g * n + l];
      }
    }
    accumulators.emplace_back(*c.plan, static_compression.data());
  }
  // Per group: each look-up's cached segments, empty at first ([+inf, -inf): every lane misses).
  const std::size_t cache_per_group = NA * kSitesPerAxle * kCachedRows * n;
  std::vector<double> cache_storage(groups * cache_per_group + n);
  void* cache_start = cache_storage.data();
  std::size_t cache_space = cache_storage.size() * sizeof(double);
  auto* const segment_cache = static_cast<double*>(
      std::align(n * sizeof(double), groups * cache_per_group * sizeof(double), cache_start,
                 cache_space));  // vector-aligned: n doubles of slack
  // (Plain doubles: a std::vector of Highway vectors is not aligned to them here, which the
  // aligned loads and stores would fault on.)
  for (std::size_t i = 0; i < groups * cache_per_group; i += kCachedRows * n) {
    std::fill_n(segment_cache + i + kLo * n, n, std::numeric_limits<double>::infinity());
    std::fill_n(segment_cache + i + kHi * n, n, -std::numeric_limits<double>::infinity());
  }
  auto group_cache = [&](std::size_t g) { return segment_cache + g * cache_per_group; };
  LaneSample<D> sample{};
  std::vector<unsigned char> live(groups, 1);  // a group with an active lane
  std::size_t j = 0;                           // output samples so far
  for (long i = 0;; ++i) {
    const double t = static_cast<double>(i) * dt;
    const bool is_output = i % every == 0;
    const bool final_step = i == steps;
    for (std::size_t g = 0; g < groups; ++g) {
      if (!live[g]) continue;
      const std::size_t offset = g * n;
      V q[m], v[m];
      VSOPT_UNROLLED
      for (int k = 0; k < m; ++k) {
        q[k] = hn::LoadU(d, q_state.data() + (g * m + k) * n);
        v[k] = hn::LoadU(d, v_state.data() + (g * m + k) * n);
      }
      if (final_step) {
        if (is_output) {
          V a[m];
          Evaluate<NA>(d, c, offset, t, q, v, a, &sample, group_cache(g));
          accumulators[g].Add(j, sample);
        }
        continue;
      }
      Step<NA>(d, c, offset, t, dt, q, v, is_output ? &sample : nullptr, group_cache(g));
      if (is_output) accumulators[g].Add(j, sample);
      // Divergence, as the scalar loop tests it; a failing lane is reported and restarted at
      // rest (its later values are never used), so it cannot disturb the others.
      auto ok = hn::Le(hn::Abs(q[0]), hn::Set(d, internal::kMaxTravel));
      ok = hn::And(ok, hn::Le(hn::Abs(q[1]), hn::Set(d, internal::kMaxPitch)));
      VSOPT_UNROLLED
      for (int k = 2; k < m; ++k) {
        ok = hn::And(ok, hn::Le(hn::Abs(q[k]), hn::Set(d, internal::kMaxTravel)));
      }
      VSOPT_UNROLLED
      for (int k = 0; k < m; ++k) {
        ok = hn::And(ok, hn::Le(hn::Abs(v[k]), hn::Set(d, std::numeric_limits<double>::max())));
      }
      if (!hn::AllTrue(d, ok)) {
        HWY_ALIGN double qs[m][hn::MaxLanes(D())], vs[m][hn::MaxLanes(D())];
        for (int k = 0; k < m; ++k) {
          hn::Store(q[k], d, qs[k]);
          hn::Store(v[k], d, vs[k]);
        }
        bool any_active = false;
        for (std::size_t l = 0; l < n; ++l) {
          DynamicState lane;
          for (int k = 0; k < m; ++k) {
            lane.q[k] = qs[k][l];
            lane.v[k] = vs[k][l];
          }
          if (auto why = internal::Divergence(t + dt, m, lane)) {
            if (c.active[offset + l]) {
              c.failure[offset + l] = *why;
              c.failure_time_s[offset + l] = t + dt;
            }
            c.active[offset + l] = 0;
            for (int k = 0; k < m; ++k) qs[k][l] = vs[k][l] = 0.0;
          }
          any_active = any_active || c.active[offset + l];
        }
        for (int k = 0; k < m; ++k) {
          q[k] = hn::Load(d, qs[k]);
          v[k] = hn::Load(d, vs[k]);
        }
        live[g] = any_active;
      }
      VSOPT_UNROLLED
      for (int k = 0; k < m; ++k) {
        hn::StoreU(q[k], d, q_state.data() + (g * m + k) * n);
        hn::StoreU(v[k], d, v_state.data() + (g * m + k) * n);
      }
    }
    if (is_output) ++j;
    if (final_step) break;
  }
  for (std::size_t g = 0; g < groups; ++g) {
    for (std::size_t l = 0; l < n; ++l) {
      if (c.active[g * n + l]) c.measures[g * n + l] = accumulators[g].Measures(l);
    }
  }
}

}  // namespace

void RunLockstep(internal::LaneSet& c) {
  switch (c.axles.size()) {
    case 1:
      return RunGroups<1>(c);
    case 2:
      return RunGroups<2>(c);
    case 3:
      return RunGroups<3>(c);
    default:
      return RunGroups<4>(c);
  }
}

std::size_t VectorLanes() { return hn::Lanes(hn::ScalableTag<double>()); }
const char* LockstepTargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace vsopt::model::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "model/simd_dispatch.hpp"

namespace vsopt::model {

std::size_t LockstepLanes() { return VSOPT_SIMD_DISPATCH(VectorLanes)(); }
std::string LockstepTarget() { return VSOPT_SIMD_DISPATCH(LockstepTargetName)(); }

namespace internal {
void RunLaneSet(LaneSet& lanes) { VSOPT_SIMD_DISPATCH(RunLockstep)(lanes); }
}  // namespace internal
}  // namespace vsopt::model
#endif  // HWY_ONCE

#if HWY_ONCE
namespace vsopt::model {
namespace {

// The structure lanes share: axle count, tyre model and radius, arms, bump stops.
bool SameStructure(const Vehicle& a, const Vehicle& b) {
  if (a.axles.size() != b.axles.size()) return false;
  for (std::size_t k = 0; k < a.axles.size(); ++k) {
    const Axle &x = a.axles[k], &y = b.axles[k];
    if (x.tyre.model != y.tyre.model || x.arm.has_value() != y.arm.has_value() ||
        x.bump_stop.has_value() != y.bump_stop.has_value()) {
      return false;
    }
    if (x.tyre.model == TyreModel::kDisc && x.tyre.radius_m != y.tyre.radius_m) return false;
  }
  return true;
}

void FillTable(internal::LaneTable& t, std::size_t lanes,
               const std::vector<std::span<const SegmentCursor::Segment>>& per_lane) {
  t.lanes = lanes;
  t.segments = 0;
  for (const auto& s : per_lane) t.segments = std::max(t.segments, static_cast<int>(s.size()));
  const std::size_t size = static_cast<std::size_t>(t.segments) * lanes;
  t.x.assign(size, std::numeric_limits<double>::infinity());
  t.y.assign(size, 0.0);
  t.slope.assign(size, 0.0);
  for (std::size_t l = 0; l < lanes; ++l) {
    const auto& segments = per_lane[l];
    for (std::size_t j = 0; j < segments.size(); ++j) {
      t.x[j * lanes + l] = segments[j].x;
      t.y[j * lanes + l] = segments[j].y;
      t.slope[j * lanes + l] = segments[j].slope;
    }
  }
}

// One structure's designs (all with a Dynamics), in one time loop per chunk of lanes.
void RunStructure(const std::vector<std::size_t>& designs, const std::vector<const Vehicle*>& v,
                  const std::vector<std::unique_ptr<Dynamics>>& dynamics, double speed_mps,
                  const SimulationOptions& options, const internal::RunLength& length,
                  const CriteriaPlan& plan, std::vector<LockstepResult>& results) {
  const std::size_t n = LockstepLanes();
  // One vector per loop: the step is bound by issue, not by its chain, so more vectors per loop
  // only grow the working set (bench/README.md: 8 designs 12 950x real time per design, 16 in
  // one loop 12 500x, 32 12 190x).
  const std::size_t chunk = n;
  for (std::size_t begin = 0; begin < designs.size(); begin += chunk) {
    const std::size_t count = std::min(chunk, designs.size() - begin);
    const std::size_t lanes = (count + n - 1) / n * n;
    auto design_of = [&](std::size_t l) { return designs[begin + (l < count ? l : 0)]; };
    internal::LaneSet c;
    c.lanes = lanes;
    c.dt_s = options.dt_s;
    c.speed = speed_mps;
    c.length = length;
    c.plan = &plan;
    c.active.assign(lanes, 0);
    c.failure.assign(lanes, std::string());
    c.failure_time_s.assign(lanes, 0.0);
    c.measures.assign(lanes, StreamedMeasures());
    const int n_axles = dynamics[design_of(0)]->axles();
    c.axles.resize(static_cast<std::size_t>(n_axles));
    for (std::size_t l = 0; l < lanes; ++l) {
      const Dynamics& d = *dynamics[design_of(l)];
      c.active[l] = l < count;
      c.inverse_body_mass.push_back(d.inverse_body_mass());
      c.inverse_inertia.push_back(d.inverse_inertia());
      c.g.push_back(d.gravity());
      c.driver_x.push_back(v[design_of(l)]->driver_x_m);
      c.front_x0.push_back(d.front_x0());
      for (int k = 0; k < n_axles; ++k) {
        const Dynamics::AxleData& a = d.axle_data(k);
        internal::AxleLanes& e = c.axles[static_cast<std::size_t>(k)];
        e.has_arm = a.has_arm;
        e.has_bump_stop = a.has_bump_stop;
        e.disc = a.disc;
        e.any_tyre_damping = e.any_tyre_damping || a.tyre_damping != 0.0;
        e.road_heights = a.road_heights;
        e.road_samples = a.road_samples;
        e.road_last = a.road_last;
        e.road_start = a.road_start;
        e.road_inverse_spacing = a.road_inverse_spacing;
        e.x0.push_back(a.x0);
        e.s0.push_back(a.s0);
        e.d0.push_back(a.d0);
        e.inverse_mass.push_back(a.inverse_mass);
        e.tyre_damping.push_back(a.tyre_damping);
        e.bump_stop_start.push_back(a.bump_stop_start);
        e.sin_beta0.push_back(a.sin_beta0);
        e.arm_length.push_back(a.arm_length);
        e.inverse_arm_length.push_back(a.inverse_arm_length);
        e.x_pivot.push_back(a.x_pivot);
        e.x_pivot_in_samples.push_back(a.x_pivot_in_samples);
        e.arm_length_in_samples.push_back(a.arm_length_in_samples);
      }
    }
    for (int k = 0; k < n_axles; ++k) {
      std::vector<std::span<const SegmentCursor::Segment>> spring, damper, tyre, bump_stop;
      for (std::size_t l = 0; l < lanes; ++l) {
        const Dynamics::AxleData& a = dynamics[design_of(l)]->axle_data(k);
        spring.push_back(a.spring.segments());
        damper.push_back(a.damper.segments());
        tyre.push_back(a.tyre.segments());
        bump_stop.push_back(a.bump_stop.segments());
      }
      internal::AxleLanes& e = c.axles[static_cast<std::size_t>(k)];
      FillTable(e.spring, lanes, spring);
      FillTable(e.damper, lanes, damper);
      FillTable(e.tyre, lanes, tyre);
      FillTable(e.bump_stop, lanes, bump_stop);
    }
    internal::RunLaneSet(c);
    for (std::size_t l = 0; l < count; ++l) {
      LockstepResult& r = results[designs[begin + l]];
      if (c.failure[l].empty()) {
        r.status = LockstepResult::Status::kOk;
        r.criteria = FinishCriteria(plan, c.measures[l]);
      } else {
        r.status = LockstepResult::Status::kDiverged;
        r.message = c.failure[l];
        r.diverged_at_s = c.failure_time_s[l];
      }
    }
  }
}

}  // namespace

std::vector<LockstepResult> SimulateLockstep(std::span<const Vehicle* const> vehicles,
                                             const PreparedRoad& road, double speed_mps,
                                             const SimulationOptions& options,
                                             const CriteriaPlan& plan) {
  internal::CheckOptions(options);
  if (!(speed_mps > 0.0) || !std::isfinite(speed_mps)) {
    throw std::invalid_argument("Simulate: speed must be positive and finite");
  }
  const internal::RunLength length = internal::RunLengthOf(road, speed_mps, options);
  if (plan.samples() != length.samples ||
      plan.output_dt_s() != options.dt_s * static_cast<double>(options.output_every)) {
    throw std::logic_error("SimulateLockstep: the criteria plan is for another run");
  }
  std::vector<LockstepResult> results(vehicles.size());
  // Each design's equilibrium and constants, exactly as its scalar run has them.
  std::vector<std::unique_ptr<Dynamics>> dynamics(vehicles.size());
  const std::vector<const Vehicle*> v(vehicles.begin(), vehicles.end());
  std::vector<std::vector<std::size_t>> structures;  // designs by structure, in order
  for (std::size_t i = 0; i < v.size(); ++i) {
    try {
      dynamics[i] = std::make_unique<Dynamics>(*v[i], road, speed_mps);
    } catch (const std::invalid_argument& e) {
      results[i].status = LockstepResult::Status::kInvalid;
      results[i].message = e.what();
      continue;
    }
    if (dynamics[i]->axles() != plan.n_axles()) {
      throw std::logic_error("SimulateLockstep: the criteria plan is for another vehicle");
    }
    auto same = std::find_if(structures.begin(), structures.end(),
                             [&](const auto& s) { return SameStructure(*v[s.front()], *v[i]); });
    if (same == structures.end()) {
      structures.push_back({i});
    } else {
      same->push_back(i);
    }
  }
  for (const auto& designs : structures) {
    RunStructure(designs, v, dynamics, speed_mps, options, length, plan, results);
  }
  return results;
}

}  // namespace vsopt::model
#endif  // HWY_ONCE
