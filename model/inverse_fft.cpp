#include "model/inverse_fft.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#include <unsupported/Eigen/FFT>
#pragma GCC diagnostic pop

#include "model/fft_kernel.hpp"

namespace vsopt::model::internal {

using Complex = std::complex<double>;
using KissPlan = Eigen::internal::kiss_cpx_fft<double>;

namespace {

// Eigen's twiddle i for the inverse transform of size n: m_twiddles[i] after make_twiddles(n,
// true), bit for bit (inverse_fft_test).
//
// Eigen 3.4's make_twiddles sets twiddle i (and n - i, conjugated) from the cosine and sine of
// a * phinc, phinc = pi / (4 n), for an integer a in [0, n] that is 8 i in the first eighth of
// the circle, 2n - 8i in the second, 8i - 2n in the third and 4n - 8i in the fourth. When n is a
// multiple of 4, every a is a multiple of 8, so the four eighths share the n/8 + 1 angles 8 j
// phinc: each is computed once here, by the same libm calls on the same double, and read as
// make_twiddles places it. Other n keep make_twiddles' own table.
class KissTwiddles {
 public:
  explicit KissTwiddles(int n) : n_(static_cast<std::size_t>(n)) {
    if (n % 4 != 0) {
      KissPlan plan;
      plan.make_twiddles(n, true);
      table_ = std::move(plan.m_twiddles);
      return;
    }
    const double phinc = 0.25 * static_cast<double>(EIGEN_PI) / n;
    const std::size_t angles = n_ / 8 + 1;
    cosine_.resize(angles);
    sine_.resize(angles);
    for (std::size_t j = 0; j < angles; ++j) {
      const double a = static_cast<double>(8 * j) * phinc;
      cosine_[j] = std::cos(a);
      sine_[j] = std::sin(a);
    }
  }

  // twiddles[t] = twiddle step * t for t < count (step * (count - 1) < n). Run by run through the
  // eighths, rather than an eighth found for each twiddle: the twiddles of the plan's stages are
  // such runs. make_twiddles' (1, 0) at 0 and (-1, 0) at n / 2 are the first and the fourth
  // eighth's cos 0 and sin 0, and its twiddle n - i the conjugate of twiddle i.
  void Fill(std::size_t step, std::size_t count, Complex* twiddles) const {
    if (!table_.empty()) {
      for (std::size_t t = 0; t < count; ++t) twiddles[t] = table_[step * t];
      return;
    }
    const std::size_t n = n_, quarter = n / 4, half = n / 2;
    const auto first = [&](std::size_t a) { return Complex(cosine_[a], sine_[a]); };  // 8 i
    const auto second = [&](std::size_t a) {                                          // 2n - 8i
      return Complex(sine_[quarter - a], cosine_[quarter - a]);
    };
    const auto third = [&](std::size_t a) {  // 8i - 2n
      return Complex(-sine_[a - quarter], cosine_[a - quarter]);
    };
    const auto fourth = [&](std::size_t a) {  // 4n - 8i
      return Complex(-cosine_[half - a], sine_[half - a]);
    };
    std::size_t t = 0;
    // i = step t up to n / 2, each eighth while i is below its end.
    const auto below = [&](std::size_t end, const auto& eighth) {
      for (; t < count && step * t < end; ++t) twiddles[t] = eighth(step * t);
    };
    below((n + 7) / 8, first);      // 8i < n
    below(quarter, second);         // 4i < n
    below((3 * n + 7) / 8, third);  // 8i < 3n
    below(half + 1, fourth);        // 2i <= n
    // Above n / 2: the conjugate of twiddle a = n - i, a falling through the eighths.
    const auto above = [&](std::size_t lowest, const auto& eighth) {
      for (; t < count && n - step * t >= lowest; ++t)
        twiddles[t] = std::conj(eighth(n - step * t));
    };
    above((3 * n + 7) / 8, fourth);
    above(quarter, third);
    above((n + 7) / 8, second);
    above(1, first);
  }

  // Twiddle i: the second of the run 0, i.
  Complex operator()(std::size_t i) const {
    Complex run[2];
    Fill(i, 2, run);
    return run[1];
  }

 private:
  std::size_t n_;
  std::vector<double> cosine_, sine_;
  std::vector<Complex> table_;
};

// Kiss's plan for n as fft_kernel.cpp runs it: the stages kiss_cpx_fft::factorize chooses (4s
// first, then 2, then 3, 5, 7, ...; a factor above the square root of what is left is all of it)
// and each stage's twiddles tw[j k stride]. None if a radix is above 5 (kiss's bfly_generic,
// which the kernel does not have; NextFastSize's sizes have none), or for n = 1.
std::optional<FftPlan> KissPlanFor(int n) {
  FftPlan plan;
  int left = n, p = 4;
  std::size_t stride = 1;
  do {
    while (left % p != 0) {
      p = p == 4 ? 2 : p == 2 ? 3 : p + 2;
      if (p * p > left) p = left;
    }
    if (p < 2 || p > 5) return std::nullopt;  // n = 1 gives p = 1
    left /= p;
    plan.stages.push_back(
        {.radix = p, .remainder = static_cast<std::size_t>(left), .stride = stride});
    stride *= static_cast<std::size_t>(p);
  } while (left > 1);
  const KissTwiddles twiddle(n);
  std::size_t size = 0;
  for (const FftStage& stage : plan.stages) {
    size += static_cast<std::size_t>(stage.radix - 1) * stage.remainder;
  }
  plan.twiddles.resize(size);
  Complex* next = plan.twiddles.data();
  for (FftStage& stage : plan.stages) {
    const std::size_t m = stage.remainder, f = stage.stride;
    stage.twiddles = static_cast<std::size_t>(next - plan.twiddles.data());
    for (std::size_t j = 1; j < static_cast<std::size_t>(stage.radix); ++j, next += m) {
      twiddle.Fill(j * f, m, next);  // (j f) (m - 1) < n
    }
    // f m = n / radix < n, and 2 f m < n from radix 3 on.
    if (stage.radix >= 3) stage.ya = twiddle(f * m);
    if (stage.radix == 5) stage.yb = twiddle(2 * f * m);
  }
  return plan;
}

}  // namespace

std::vector<Complex> InverseTwiddles(int n) {
  std::vector<Complex> twiddles(static_cast<std::size_t>(n));
  KissTwiddles(n).Fill(1, twiddles.size(), twiddles.data());
  return twiddles;
}

// What Eigen::FFT<double>::inv does (kissfft_impl::inv: the plan's work(0, out, in, 1, 1)): on
// vectors where the CPU has them (fft_kernel.cpp), else by Eigen's own code.
void InverseFftOfBand(std::span<const Complex> band, std::size_t first, Complex* out, int n) {
  if (const std::optional<FftPlan> plan = KissPlanFor(n)) {
    if (RunFftPlan(*plan, band, first, out)) return;
  }
  std::vector<Complex> in(static_cast<std::size_t>(n), Complex(0.0, 0.0));
  std::copy(band.begin(), band.end(), in.begin() + static_cast<std::ptrdiff_t>(first));
  KissPlan plan;
  plan.m_inverse = true;
  plan.m_twiddles = InverseTwiddles(n);
  plan.factorize(n);
  plan.work(0, out, in.data(), 1, 1);
}

void InverseFftUnscaled(const Complex* in, Complex* out, int n) {
  InverseFftOfBand({in, static_cast<std::size_t>(n)}, 0, out, n);
}

}  // namespace vsopt::model::internal
