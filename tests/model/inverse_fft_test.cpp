// The roads' inverse FFT (model/inverse_fft.hpp): Eigen's kiss FFT bit for bit, with the twiddles
// computed once per angle.
#include "model/inverse_fft.hpp"

#include <bit>
#include <cmath>
#include <complex>
#include <cstdint>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#include <unsupported/Eigen/FFT>
#pragma GCC diagnostic pop

#include "model/random.hpp"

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

// Sizes: multiples of 4 (the shared angles), of 2 only, odd, tiny, and the 2^a 3^b 5^c sizes of
// the shipped random roads (1 km dirt road at 1 cm: 100 000).
const std::vector<int> kSizes = {2,    3,     4,     5,     6,     8,      12,    20,   30,
                                 60,   64,    100,   250,   1000,  1024,   1536,  6000, 6750,
                                 8192, 30000, 31250, 50000, 81000, 100000, 196608};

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

TEST(InverseFft, IsEigensUnscaledInverseBitForBit) {
  for (int n : kSizes) {
    const std::vector<Complex> in = RandomSpectrum(n, 7);
    std::vector<Complex> ours(in.size()), eigen(in.size());
    InverseFftUnscaled(in.data(), ours.data(), n);
    Eigen::FFT<double> fft;
    fft.SetFlag(Eigen::FFT<double>::Unscaled);
    fft.inv(eigen.data(), in.data(), static_cast<Eigen::Index>(n));
    EXPECT_EQ(Bits(ours), Bits(eigen)) << "n = " << n;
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
