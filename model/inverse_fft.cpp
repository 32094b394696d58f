#include "model/inverse_fft.hpp"

#include <cmath>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#include <unsupported/Eigen/FFT>
#pragma GCC diagnostic pop

namespace vsopt::model::internal {

using Complex = std::complex<double>;
using KissPlan = Eigen::internal::kiss_cpx_fft<double>;

// Eigen 3.4's make_twiddles sets twiddle i (and n - i, conjugated) from the cosine and sine of
// a * phinc, phinc = pi / (4 n), for an integer a in [0, n] that is 8 i in the first eighth of
// the circle, 2n - 8i in the second, 8i - 2n in the third and 4n - 8i in the fourth. When n is a
// multiple of 4, every a is a multiple of 8, so the four eighths share the n/8 + 1 angles 8 j
// phinc: each is computed once here, by the same libm calls on the same double, and placed as
// make_twiddles places it. Other n take make_twiddles itself.
std::vector<Complex> InverseTwiddles(int n) {
  if (n % 4 != 0) {
    KissPlan plan;
    plan.make_twiddles(n, true);
    return plan.m_twiddles;
  }
  const double phinc = 0.25 * static_cast<double>(EIGEN_PI) / n;
  const int angles = n / 8 + 1;
  std::vector<double> cosine(static_cast<std::size_t>(angles)), sine(cosine.size());
  for (int j = 0; j < angles; ++j) {
    const double a = static_cast<double>(8 * j) * phinc;
    cosine[static_cast<std::size_t>(j)] = std::cos(a);
    sine[static_cast<std::size_t>(j)] = std::sin(a);
  }
  auto c = [&](int j) { return cosine[static_cast<std::size_t>(j)]; };
  auto s = [&](int j) { return sine[static_cast<std::size_t>(j)]; };
  std::vector<Complex> twiddles(static_cast<std::size_t>(n));
  auto set = [&](int i, double re, double im) {
    twiddles[static_cast<std::size_t>(i)] = Complex(re, im);
    twiddles[static_cast<std::size_t>(n - i)] = Complex(re, -im);
  };
  twiddles[0] = Complex(1.0, 0.0);
  twiddles[static_cast<std::size_t>(n / 2)] = Complex(-1.0, 0.0);  // n is even
  int i = 1;
  for (; i * 8 < n; ++i) set(i, c(i), s(i));                       // a = 8 i
  for (; i * 4 < n; ++i) set(i, s(n / 4 - i), c(n / 4 - i));       // a = 2n - 8i
  for (; i * 8 < 3 * n; ++i) set(i, -s(i - n / 4), c(i - n / 4));  // a = 8i - 2n
  for (; i * 2 < n; ++i) set(i, -c(n / 2 - i), s(n / 2 - i));      // a = 4n - 8i
  return twiddles;
}

// What Eigen::FFT<double>::inv does (kissfft_impl::inv: the plan's work(0, out, in, 1, 1)), with
// the plan built from InverseTwiddles.
void InverseFftUnscaled(const Complex* in, Complex* out, int n) {
  KissPlan plan;
  plan.m_inverse = true;
  plan.m_twiddles = InverseTwiddles(n);
  plan.factorize(n);
  plan.work(0, out, in, 1, 1);
}

}  // namespace vsopt::model::internal
