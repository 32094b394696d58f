// The roads' inverse FFT (model/inverse_fft.hpp): Eigen's kiss FFT bit for bit on every SIMD target
// (model/fft_kernel.cpp), with the twiddles computed once per angle.
#include "model/inverse_fft.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <complex>
#include <cstdint>
#include <numbers>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#include <unsupported/Eigen/FFT>
#pragma GCC diagnostic pop

#include "model/random.hpp"
#include "model/simd_dispatch.hpp"

namespace vsopt::model::internal {
namespace {

using Complex = std::complex<double>;

// Bit patterns, so that -0.0 and +0.0 differ.
std::vector<std::uint64_t> Bits(const std::vector<Complex>& v) {
  std::vector<std::uint64_t> bits;
  for (const Complex& z : v) {
    bits.push_back(std::bit_cast<std::uint64_t>(z.real()));
    bits.push_back(std::bit_cast<std::uint64_t>(z.imag()));
  }
  return bits;
}

// Sizes: multiples of 4 (the shared angles), of 2 only, odd, tiny, the 2^a 3^b 5^c sizes of the
// shipped random roads (1 km dirt road at 1 cm: 100 000), and two with a factor 7 (kiss's
// generic butterfly, which the vectors leave to Eigen's own code).
const std::vector<int> kSizes = {2,    3,     4,     5,     6,     8,      12,     20,   30,
                                 60,   64,    100,   250,   1000,  1024,   1536,   6000, 6750,
                                 8192, 30000, 31250, 50000, 81000, 100000, 196608, 28,   7000};

TEST(InverseFft, TwiddlesAreEigensBitForBit) {
  for (int n : kSizes) {
    Eigen::internal::kiss_cpx_fft<double> eigen;
    eigen.make_twiddles(n, true);
    EXPECT_EQ(Bits(InverseTwiddles(n)), Bits(eigen.m_twiddles)) << "n = " << n;
  }
}

std::vector<Complex> RandomSpectrum(int n, std::uint64_t seed) {
  Random random(seed);
  std::vector<Complex> x(static_cast<std::size_t>(n));
  for (Complex& z : x) z = Complex(random.Uniform() - 0.5, random.Uniform() - 0.5);
  return x;
}

std::vector<Complex> EigensInverse(const std::vector<Complex>& in) {
  std::vector<Complex> out(in.size());
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::Unscaled);
  fft.inv(out.data(), in.data(), static_cast<Eigen::Index>(in.size()));
  return out;
}

std::vector<Complex> OursOn(SimdTarget target, const std::vector<Complex>& in) {
  ForceSimdTarget(target);
  std::vector<Complex> out(in.size());
  InverseFftUnscaled(in.data(), out.data(), static_cast<int>(in.size()));
  ForceSimdTarget(std::nullopt);
  return out;
}

// Every target this CPU runs, SCALAR (Eigen's own code) included.
TEST(InverseFft, IsEigensUnscaledInverseBitForBitOnEveryTarget) {
  for (SimdTarget target : SupportedSimdTargets()) {
    for (int n : kSizes) {
      const std::vector<Complex> in = RandomSpectrum(n, 7);
      EXPECT_EQ(Bits(OursOn(target, in)), Bits(EigensInverse(in)))
          << SimdTargetName(target) << ", n = " << n;
    }
  }
}

// A road's spectrum: nonzero only in a band (k_min..k_max), zero elsewhere, here with zeros of
// both signs, so that a butterfly that skipped a product with a zero, or added in another order,
// would show in the signs of the zeros it leaves.
TEST(InverseFft, IsEigensOnASpectrumThatIsMostlyZeros) {
  for (SimdTarget target : SupportedSimdTargets()) {
    for (int n : {60, 1000, 6750, 100000}) {
      std::vector<Complex> in = RandomSpectrum(n, 13);
      for (int k = 0; k < n; ++k) {
        if (k < n / 100 + 1 || k > n / 10)
          in[static_cast<std::size_t>(k)] = Complex(k % 3 ? 0.0 : -0.0, k % 2 ? -0.0 : 0.0);
      }
      EXPECT_EQ(Bits(OursOn(target, in)), Bits(EigensInverse(in)))
          << SimdTargetName(target) << ", n = " << n;
    }
  }
}

// The band's transform is that of the whole spectrum, zero outside the band, on every target.
TEST(InverseFft, OfABandIsEigensOfTheWholeSpectrum) {
  struct Case {
    int n;
    std::size_t first, size;
  };
  // The dirt road's band (10..10 000 of 100 000), bands at either end, one point, all points.
  for (const Case c : {Case{100000, 10, 9991}, Case{6750, 0, 40}, Case{6000, 5990, 10},
                       Case{1000, 333, 1}, Case{60, 0, 60}, Case{31250, 7, 3000}}) {
    const std::vector<Complex> values = RandomSpectrum(static_cast<int>(c.size), 17);
    std::vector<Complex> whole(static_cast<std::size_t>(c.n), Complex(0.0, 0.0));
    std::copy(values.begin(), values.end(), whole.begin() + static_cast<std::ptrdiff_t>(c.first));
    for (SimdTarget target : SupportedSimdTargets()) {
      ForceSimdTarget(target);
      std::vector<Complex> ours(whole.size());
      InverseFftOfBand(values, c.first, ours.data(), c.n);
      ForceSimdTarget(std::nullopt);
      EXPECT_EQ(Bits(ours), Bits(EigensInverse(whole)))
          << SimdTargetName(target) << ", n = " << c.n << ", band from " << c.first;
    }
  }
}

// The transform itself, against the sum that defines it (an independent reference).
TEST(InverseFft, IsTheUnscaledInverseDft) {
  for (int n : {4, 12, 60, 100}) {
    const std::vector<Complex> in = RandomSpectrum(n, 11);
    std::vector<Complex> out(in.size());
    InverseFftUnscaled(in.data(), out.data(), n);
    for (int j = 0; j < n; ++j) {
      Complex sum = 0.0;
      for (int k = 0; k < n; ++k) {
        sum +=
            in[static_cast<std::size_t>(k)] * std::polar(1.0, 2.0 * std::numbers::pi * j * k / n);
      }
      EXPECT_NEAR(std::abs(out[static_cast<std::size_t>(j)] - sum), 0.0, 1e-12 * n)
          << "n = " << n << ", j = " << j;
    }
  }
}

}  // namespace
}  // namespace vsopt::model::internal
