// The row maxima of the disc envelope (DiscEnvelope, simulation.cpp), compiled once per SIMD
// target (Highway). Maxima are exact, so every target gives the same envelope bit for bit.
#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS (HWY_SSSE3 | HWY_AVX3_DL)
#endif
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "model/envelope_kernel.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <limits>

#include "model/envelope_kernel.hpp"

HWY_BEFORE_NAMESPACE();
namespace vsopt::model::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void EnvelopeMaxima(const internal::EnvelopeRows& rows) {
  const hn::ScalableTag<double> d;
  const long n = static_cast<long>(hn::Lanes(d));
  const long w = rows.half_width, m = rows.points, block = rows.block;
  const double* padded = rows.padded;
  double* e = rows.envelope;
  for (long b0 = 0; b0 < m; b0 += block) {
    const long b1 = std::min(m, b0 + block);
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

}  // namespace vsopt::model::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "model/simd_dispatch.hpp"

namespace vsopt::model {
namespace internal {
void EnvelopeMaxima(const EnvelopeRows& rows) { VSOPT_SIMD_DISPATCH(EnvelopeMaxima)(rows); }
}  // namespace internal
}  // namespace vsopt::model
#endif
