// The inverse FFT of the random roads (InverseFftUnscaled, inverse_fft.cpp) on vectors, compiled
// once per SIMD target by Highway's foreach_target with -ffp-contract=off (model/CMakeLists.txt).
//
// It is Eigen's kiss FFT (unsupported/Eigen/src/FFT/ei_kissfft_impl.h, Eigen 3.4): the same
// recursion over the same stages, and in each butterfly the same operations on the same operands
// in the same order, so every point is rounded as Eigen rounds it (inverse_fft_test compares them
// bit for bit on every target). What differs is how they are issued:
// - complexes are interleaved (re, im) in vectors, one (SSE4) to four (AVX-512) butterflies of
//   a stage side by side;
// - the complex products have no NaN check: std::complex<double>'s operator* computes
//   (ar tr - ai ti, ar ti + ai tr) and calls __muldc3 only when both parts are NaN, which finite
//   operands never give (a road's spectrum and the twiddles are finite);
// - each stage reads its twiddle factors from a table of its own (FftPlan::twiddles), in the
//   order of its loads, instead of every stride-th entry of one table of n.
// The sign changes of kiss's butterflies (a product with -1, a - b as a + (-b)) are exact, so a
// lane's negation gives the same bits.
#include "model/simd_targets.h"  // before foreach_target
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "model/fft_kernel.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <complex>
#include <cstddef>
#include <span>

#include "model/fft_kernel.hpp"

HWY_BEFORE_NAMESPACE();
namespace vsopt::model::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET != HWY_SCALAR
namespace {

using Complex = std::complex<double>;
using internal::FftPlan;
using internal::FftStage;

// std::complex<double> is an array of two doubles, real part first ([complex.numbers.general]).
template <class D>
HWY_INLINE hn::Vec<D> Load(D d, const Complex* z) {
  return hn::LoadU(d, reinterpret_cast<const double*>(z));
}
template <class D>
HWY_INLINE void Store(D d, hn::Vec<D> v, Complex* z) {
  hn::StoreU(v, d, reinterpret_cast<double*>(z));
}

// a t: (ar tr - ai ti, ar ti + ai tr), each product rounded, then the sum (x - y is x + (-y)).
template <class D, class V>
HWY_INLINE V Times(D d, V a, V t) {
  const V u = hn::Mul(a, hn::DupEven(t));                  // (ar tr, ai tr)
  const V v = hn::Mul(hn::Reverse2(d, a), hn::DupOdd(t));  // (ai ti, ar ti)
  return hn::Add(u, hn::OddEven(v, hn::Neg(v)));
}
// (-im, re), i z.
template <class D, class V>
HWY_INLINE V TimesI(D d, V z) {
  const V s = hn::Reverse2(d, z);
  return hn::OddEven(s, hn::Neg(s));
}
// (im, -re), -i z.
template <class D, class V>
HWY_INLINE V TimesMinusI(D d, V z) {
  const V s = hn::Reverse2(d, z);
  return hn::OddEven(hn::Neg(s), s);
}

// The butterflies of kiss's bfly2, bfly3, bfly4 (inverse) and bfly5 for the points k of f[0, m),
// f[m, 2m), ... (as many as the vector holds), kiss's scratch names in the comments.
template <class D>
HWY_INLINE void Radix2(D d, Complex* f, const Complex* tw, std::size_t m, std::size_t k) {
  const auto t = Times(d, Load(d, f + m + k), Load(d, tw + k));
  const auto f0 = Load(d, f + k);
  Store(d, hn::Sub(f0, t), f + m + k);
  Store(d, hn::Add(f0, t), f + k);
}

template <class D>
HWY_INLINE void Radix3(D d, Complex* f, const Complex* tw, std::size_t m, std::size_t k,
                       double epi3_im) {
  const auto s1 = Times(d, Load(d, f + m + k), Load(d, tw + k));
  const auto s2 = Times(d, Load(d, f + 2 * m + k), Load(d, tw + m + k));
  const auto s3 = hn::Add(s1, s2);
  const auto s0 = hn::Mul(hn::Sub(s1, s2), hn::Set(d, epi3_im));
  const auto f0 = Load(d, f + k);
  const auto f1 = hn::Sub(f0, hn::Mul(hn::Set(d, 0.5), s3));
  Store(d, hn::Add(f0, s3), f + k);
  Store(d, hn::Add(f1, TimesMinusI(d, s0)), f + 2 * m + k);
  Store(d, hn::Add(f1, TimesI(d, s0)), f + m + k);
}

template <class D>
HWY_INLINE void Radix4(D d, Complex* f, const Complex* tw, std::size_t m, std::size_t k) {
  const auto s0 = Times(d, Load(d, f + m + k), Load(d, tw + k));
  const auto s1 = Times(d, Load(d, f + 2 * m + k), Load(d, tw + m + k));
  const auto s2 = Times(d, Load(d, f + 3 * m + k), Load(d, tw + 2 * m + k));
  const auto f0 = Load(d, f + k);
  const auto s5 = hn::Sub(f0, s1);
  const auto g0 = hn::Add(f0, s1);
  const auto s3 = hn::Add(s0, s2);
  const auto s4 = TimesI(d, hn::Sub(s0, s2));  // the inverse's (s4.im * -1, -s4.re * -1)
  Store(d, hn::Sub(g0, s3), f + 2 * m + k);
  Store(d, hn::Add(g0, s3), f + k);
  Store(d, hn::Add(s5, s4), f + m + k);
  Store(d, hn::Sub(s5, s4), f + 3 * m + k);
}

template <class D>
HWY_INLINE void Radix5(D d, Complex* f, const Complex* tw, std::size_t m, std::size_t k, Complex ya,
                       Complex yb) {
  const auto s0 = Load(d, f + k);
  const auto s1 = Times(d, Load(d, f + m + k), Load(d, tw + k));
  const auto s2 = Times(d, Load(d, f + 2 * m + k), Load(d, tw + m + k));
  const auto s3 = Times(d, Load(d, f + 3 * m + k), Load(d, tw + 2 * m + k));
  const auto s4 = Times(d, Load(d, f + 4 * m + k), Load(d, tw + 3 * m + k));
  const auto s7 = hn::Add(s1, s4), s10 = hn::Sub(s1, s4);
  const auto s8 = hn::Add(s2, s3), s9 = hn::Sub(s2, s3);
  const auto yar = hn::Set(d, ya.real()), yai = hn::Set(d, ya.imag());
  const auto ybr = hn::Set(d, yb.real()), ybi = hn::Set(d, yb.imag());
  Store(d, hn::Add(hn::Add(s0, s7), s8), f + k);
  // s6 = (s10.im ya.im + s9.im yb.im, -(s10.re ya.im) - s9.re yb.im)
  const auto s5 = hn::Add(s0, hn::Add(hn::Mul(s7, yar), hn::Mul(s8, ybr)));
  const auto s6 = hn::Add(TimesMinusI(d, hn::Mul(s10, yai)), TimesMinusI(d, hn::Mul(s9, ybi)));
  Store(d, hn::Sub(s5, s6), f + m + k);
  Store(d, hn::Add(s5, s6), f + 4 * m + k);
  // s12 = (-(s10.im yb.im) + s9.im ya.im, s10.re yb.im - s9.re ya.im)
  const auto s11 = hn::Add(s0, hn::Add(hn::Mul(s7, ybr), hn::Mul(s8, yar)));
  const auto s12 = hn::Add(TimesI(d, hn::Mul(s10, ybi)), TimesMinusI(d, hn::Mul(s9, yai)));
  Store(d, hn::Add(s11, s12), f + 2 * m + k);
  Store(d, hn::Sub(s11, s12), f + 3 * m + k);
}

// butterfly(d, k) for k in [0, m): whole vectors, then one complex (128 bits) at a time.
template <class Butterfly>
HWY_INLINE void ForEachPoint(std::size_t m, const Butterfly& butterfly) {
  const hn::ScalableTag<double> d;
  const hn::CappedTag<double, 2> one;
  const std::size_t per_vector = hn::Lanes(d) / 2;
  std::size_t k = 0;
  for (; k + per_vector <= m; k += per_vector) butterfly(d, k);
  for (; k < m; ++k) butterfly(one, k);
}

void Combine(const FftStage& stage, const Complex* tw, Complex* f) {
  const std::size_t m = stage.remainder;
  switch (stage.radix) {
    case 2:
      ForEachPoint(m, [&](auto d, std::size_t k) { Radix2(d, f, tw, m, k); });
      break;
    case 3:
      ForEachPoint(m, [&](auto d, std::size_t k) { Radix3(d, f, tw, m, k, stage.ya.imag()); });
      break;
    case 4:
      ForEachPoint(m, [&](auto d, std::size_t k) { Radix4(d, f, tw, m, k); });
      break;
    default:  // 5: FftPlan has no other radix
      ForEachPoint(m, [&](auto d, std::size_t k) { Radix5(d, f, tw, m, k, stage.ya, stage.yb); });
      break;
  }
}

// kiss_cpx_fft::work(s, out, in, stride, 1) once the inputs are in place (Permute): the stage's
// radix transforms, each of its own m points of out, then their combination.
void Work(const FftPlan& plan, std::size_t s, Complex* out) {
  const FftStage& stage = plan.stages[s];
  if (stage.remainder > 1) {
    for (int j = 0; j < stage.radix; ++j) Work(plan, s + 1, out + j * stage.remainder);
  }
  Combine(stage, plan.twiddles.data() + stage.twiddles, out);
}

// Where kiss's innermost stage copies each input to: in[sum_s j_s stride_s] to
// out[sum_s j_s m_s] (j_s < radix_s), a digit reversal in the mixed radix of the stages, here for
// the inputs of the band, all others (+0, +0). In input order: kiss's order (every n/5-th input of
// 100 000, one per cache line) waits on a cache miss for nearly every load.
void Permute(const FftPlan& plan, std::span<const Complex> band, std::size_t first, Complex* out) {
  std::fill(out, out + plan.size(), Complex(0.0, 0.0));
  const std::size_t stages = plan.stages.size();
  std::size_t digit[64] = {};  // a stage per prime factor of an int: at most 31
  std::size_t at = 0;
  for (std::size_t s = 0, rest = first; s < stages; ++s) {
    const auto radix = static_cast<std::size_t>(plan.stages[s].radix);
    digit[s] = rest % radix;
    rest /= radix;
    at += digit[s] * plan.stages[s].remainder;
  }
  for (const Complex& z : band) {
    out[at] = z;
    // The next input: its lowest digit up by one, carried as the stages' radices require.
    for (std::size_t s = 0; s < stages; ++s) {
      const FftStage& stage = plan.stages[s];
      at += stage.remainder;
      if (++digit[s] < static_cast<std::size_t>(stage.radix)) break;
      digit[s] = 0;
      at -= static_cast<std::size_t>(stage.radix) * stage.remainder;
    }
  }
}

}  // namespace

bool RunFftPlan(const FftPlan& plan, std::span<const Complex> band, std::size_t first,
                Complex* out) {
  Permute(plan, band, first, out);
  Work(plan, 0, out);
  return true;
}
#else
bool RunFftPlan(const internal::FftPlan&, std::span<const std::complex<double>>, std::size_t,
                std::complex<double>*) {
  return false;
}
#endif  // HWY_TARGET != HWY_SCALAR

}  // namespace vsopt::model::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "model/simd_dispatch.hpp"

namespace vsopt::model::internal {
bool RunFftPlan(const FftPlan& plan, std::span<const std::complex<double>> band, std::size_t first,
                std::complex<double>* out) {
  return VSOPT_SIMD_DISPATCH(RunFftPlan)(plan, band, first, out);
}
}  // namespace vsopt::model::internal
#endif
