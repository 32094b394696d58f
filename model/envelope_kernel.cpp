// The row maxima and touch points of the disc envelope (DiscEnvelopeFill, prepared_road.cpp),
// compiled once per SIMD target (Highway). Maxima are exact, so every target gives the same
// envelope bit for bit.
#include "model/simd_targets.h"  // before foreach_target
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "model/envelope_kernel.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/envelope_kernel.hpp"

HWY_BEFORE_NAMESPACE();
namespace vsopt::model::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void EnvelopeMaxima(const internal::EnvelopeRows& rows) {
  const hn::ScalableTag<double> d;
  const long n = static_cast<long>(hn::Lanes(d));
  const long w = rows.half_width, block = rows.block;
  const double* padded = rows.padded;
  double* e = rows.envelope;
  for (long b0 = rows.begin; b0 < rows.end; b0 += block) {
    const long b1 = std::min(rows.end, b0 + block);
    double lowest = std::numeric_limits<double>::infinity();
    for (long i = b0; i < b1; ++i) lowest = std::min(lowest, padded[i + w]);
    for (long j = -w; j <= w; ++j) {
      const double l = rows.lift[j + w];
      // The row covers padded[b0 + w + j .. b1 - 1 + w + j], fewer than `block` samples.
      const long first = (b0 + w + j) / block, last = (b1 - 1 + w + j) / block;
      const double highest = std::max(rows.block_max[first], rows.block_max[last]);
      if (j != 0 && highest + l < lowest) continue;
      const double* row = padded + (w + j);
      const auto lift = hn::Set(d, l);
      long i = b0;
      for (; i + n <= b1; i += n) {
        const auto candidate = hn::Add(hn::LoadU(d, row + i), lift);
        const auto current = hn::LoadU(d, e + i);
        hn::StoreU(hn::IfThenElse(hn::Gt(candidate, current), candidate, current), d, e + i);
      }
      for (; i < b1; ++i) {
        const double candidate = row[i] + l;
        e[i] = candidate > e[i] ? candidate : e[i];
      }
    }
  }
}

// One interval's candidate, as DiscEnvelope has always computed it (the tail past the vectors).
HWY_INLINE void TouchOne(const internal::EnvelopeTouches& t, long j) {
  const double* h = t.heights;
  const double dx = t.spacing, radius = t.radius;
  const double slope = (h[j + 1] - h[j]) / dx;
  if (slope == 0.0) return;
  const double root = std::sqrt(1.0 + slope * slope);
  const double q = radius * slope / root;  // touch point ahead of x
  const long k = static_cast<long>(std::ceil(-q / dx));
  const long i = j + k + t.extra;
  if (i < 0 || i >= t.points) return;
  const double candidate = h[j] + slope * static_cast<double>(k) * dx + radius * (root - 1.0);
  if (candidate > t.envelope[i]) t.envelope[i] = candidate;
}

void EnvelopeTouchMaxima(const internal::EnvelopeTouches& t) {
  const hn::ScalableTag<double> d;
  const long n = static_cast<long>(hn::Lanes(d));
  const double* h = t.heights;
  const auto dx = hn::Set(d, t.spacing), radius = hn::Set(d, t.radius), one = hn::Set(d, 1.0);
  HWY_ALIGN double slopes[hn::MaxLanes(d)], steps[hn::MaxLanes(d)], candidates[hn::MaxLanes(d)];
  long j = t.begin;
  // The same operations in the same order as TouchOne, lane by lane (no contraction: the model
  // is compiled with -ffp-contract=off); |k| <= R / dx + 1, so k as a double is exact.
  for (; j + n <= t.end; j += n) {
    const auto h0 = hn::LoadU(d, h + j);
    const auto slope = hn::Div(hn::Sub(hn::LoadU(d, h + j + 1), h0), dx);
    const auto root = hn::Sqrt(hn::Add(one, hn::Mul(slope, slope)));
    const auto q = hn::Div(hn::Mul(radius, slope), root);
    // Through an integer, as the scalar k (a long): a ceiling of -0.0 becomes +0.0 there too.
    const hn::RebindToSigned<decltype(d)> di;
    const auto k = hn::ConvertTo(d, hn::ConvertTo(di, hn::Ceil(hn::Div(hn::Neg(q), dx))));
    const auto candidate =
        hn::Add(hn::Add(h0, hn::Mul(hn::Mul(slope, k), dx)), hn::Mul(radius, hn::Sub(root, one)));
    hn::Store(slope, d, slopes);
    hn::Store(k, d, steps);
    hn::Store(candidate, d, candidates);
    for (long l = 0; l < n; ++l) {
      if (slopes[l] == 0.0) continue;
      const long i = j + l + static_cast<long>(steps[l]) + t.extra;
      if (i < 0 || i >= t.points) continue;
      if (candidates[l] > t.envelope[i]) t.envelope[i] = candidates[l];
    }
  }
  for (; j < t.end; ++j) TouchOne(t, j);
}

}  // namespace vsopt::model::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "model/simd_dispatch.hpp"

namespace vsopt::model {
namespace internal {
void EnvelopeMaxima(const EnvelopeRows& rows) { VSOPT_SIMD_DISPATCH(EnvelopeMaxima)(rows); }
void EnvelopeTouchMaxima(const EnvelopeTouches& touches) {
  VSOPT_SIMD_DISPATCH(EnvelopeTouchMaxima)(touches);
}
}  // namespace internal
}  // namespace vsopt::model
#endif
