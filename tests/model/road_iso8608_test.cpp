// The ISO 8608 generator (model/road_generators.hpp): spectrum, variance, determinism, lead-in.
#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#include <unsupported/Eigen/FFT>
#pragma GCC diagnostic pop

#include "model/road_generators.hpp"

namespace vsopt::model {
namespace {

// Integral of Gd(n) = gd_n0 (n / 0.1)^-w over [a, b] (closed form).
double BandIntegral(double gd_n0, double w, double a, double b) {
  const double n0 = 0.1;
  if (w == 1.0) return gd_n0 * n0 * std::log(b / a);
  return gd_n0 * std::pow(n0, w) * (std::pow(a, 1.0 - w) - std::pow(b, 1.0 - w)) / (w - 1.0);
}

// The record [lead_in, lead_in + length) of a profile, sampled on its own grid.
std::vector<double> Record(const RoadProfile& road, double lead_in, double length) {
  std::vector<double> x;
  const double s = road.spacing_m();
  const auto first = static_cast<std::size_t>(std::llround((lead_in - road.start_m()) / s));
  const auto count = static_cast<std::size_t>(std::llround(length / s));
  for (std::size_t j = 0; j < count; ++j) x.push_back(road.heights_m().at(first + j));
  return x;
}

// Checks the octave-band powers of a generated profile against the integral of the target PSD.
// The estimate is the one-sided periodogram of the whole record (rectangular window, forward
// FFT): power 2 |X_k|^2 / M^2 at n = k / L. With the default spacing the record holds whole
// periods of the synthesis, so the periodogram resolves each component in its own bin and the
// band power is the sum of A_k^2 / 2 over the B components of the band; that sum of
// Gd(n_k) dn differs from the integral of Gd by the half-spacing offset of a midpoint rule,
// (1/2)(1 - 2^-w)(w - 1) / (1 - 2^(1-w)) / B: 0.75 / B for w = 2, 1.17 / B for w = 3. The
// tolerance is 1.5 / B + 0.5 %. A wrong amplitude (a factor 2 in power), a wrong slope (an octave
// changes the power by 2^(w-1)) or a wrong frequency scale all fail it.
void ExpectOctaveBandsMatch(const Iso8608Spec& spec) {
  const RoadProfile road = MakeIso8608(spec);
  std::vector<double> x = Record(road, spec.lead_in_m, spec.length_m);
  const std::size_t m = x.size();
  const double length = static_cast<double>(m) * road.spacing_m();
  std::vector<std::complex<double>> spectrum;
  Eigen::FFT<double> fft;
  fft.fwd(spectrum, x);
  ASSERT_EQ(spectrum.size(), m);
  int bands = 0;
  for (double a = spec.n_min; a < spec.n_max * (1 - 1e-9); a *= 2.0) {
    const double b = std::min(2.0 * a, spec.n_max);
    const auto k_lo = static_cast<std::size_t>(std::ceil(a * length - 1e-6));
    const auto k_hi = b == spec.n_max ? static_cast<std::size_t>(std::floor(b * length + 1e-6))
                                      : static_cast<std::size_t>(std::ceil(b * length - 1e-6)) - 1;
    double power = 0.0;
    for (std::size_t k = k_lo; k <= k_hi; ++k) {
      power += 2.0 * std::norm(spectrum[k]) / (static_cast<double>(m) * static_cast<double>(m));
    }
    const double expected = BandIntegral(spec.gd_n0_m3, spec.waviness, a, b);
    const double components = (b - a) * length;
    EXPECT_NEAR(power / expected, 1.0, 1.5 / components + 0.005)
        << "band " << a << ".." << b << " cycles/m";
    ++bands;
  }
  EXPECT_GE(bands, 5);
  // No power outside the band (below n_min, above n_max up to Nyquist).
  double outside = 0.0;
  for (std::size_t k = 1; k < m / 2; ++k) {
    const double n = static_cast<double>(k) / length;
    if (n < spec.n_min * (1 - 1e-9) || n > spec.n_max * (1 + 1e-9))
      outside += std::norm(spectrum[k]);
  }
  EXPECT_LT(2.0 * outside / (static_cast<double>(m) * static_cast<double>(m)),
            1e-9 * BandIntegral(spec.gd_n0_m3, spec.waviness, spec.n_min, spec.n_max));
}

TEST(RoadIso8608Test, ClassGeometricMeans) {
  // docs/roads.md: A 16, B 64, C 256, D 1024, E 4096, F 16384, G 65536, H 262144 (1e-6 m^3).
  const double means[] = {16, 64, 256, 1024, 4096, 16384, 65536, 262144};
  for (int i = 0; i < 8; ++i) {
    EXPECT_DOUBLE_EQ(Iso8608ClassGdN0(static_cast<char>('A' + i)), means[i] * 1e-6);
  }
  EXPECT_THROW(Iso8608ClassGdN0('I'), std::invalid_argument);
  EXPECT_THROW(Iso8608ClassGdN0('c'), std::invalid_argument);
  EXPECT_THROW(Iso8608ClassGdN0('@'), std::invalid_argument);
}

TEST(RoadIso8608Test, OctaveBandPowersMatchTheTargetForWavinessTwo) {
  Iso8608Spec spec;
  spec.gd_n0_m3 = Iso8608ClassGdN0('C');
  spec.length_m = 2000.0;
  spec.seed = 3;
  ExpectOctaveBandsMatch(spec);
}

TEST(RoadIso8608Test, OctaveBandPowersMatchTheTargetForWavinessThree) {
  Iso8608Spec spec;
  spec.gd_n0_m3 = Iso8608ClassGdN0('D');
  spec.waviness = 3.0;
  spec.length_m = 1000.0;
  spec.n_min = 0.05;
  spec.n_max = 5.0;
  spec.seed = 9;
  spec.lead_in_m = 7.5;
  ExpectOctaveBandsMatch(spec);
}

TEST(RoadIso8608Test, VarianceMatchesTheClosedFormForWavinessTwo) {
  // For w = 2: sigma^2 = integral of Gd over [n_min, n_max] = Gd(n0) n0^2 (1/n_min - 1/n_max).
  // The synthesis sums Gd(n_k) dn from k = n_min L: a midpoint sum offset by dn / 2, which makes
  // it larger by about 1 / (2 n_min L) (2.5 % here); tolerance 1 / (2 n_min L) + 1 %.
  Iso8608Spec spec;
  spec.gd_n0_m3 = 2048e-6;
  spec.length_m = 2000.0;
  spec.seed = 21;
  const RoadProfile road = MakeIso8608(spec);
  const std::vector<double> x = Record(road, 0.0, spec.length_m);
  double mean = 0.0;
  for (double h : x) mean += h;
  mean /= static_cast<double>(x.size());
  double variance = 0.0;
  for (double h : x) variance += (h - mean) * (h - mean);
  variance /= static_cast<double>(x.size());
  const double expected = 2048e-6 * 0.01 * (1.0 / 0.01 - 1.0 / 10.0);
  EXPECT_NEAR(variance / expected, 1.0, 0.5 / (0.01 * 2000.0) + 0.01);
}

TEST(RoadIso8608Test, SameSeedIdenticalOtherSeedDifferent) {
  Iso8608Spec spec;
  spec.length_m = 300.0;
  spec.seed = 17;
  const RoadProfile a = MakeIso8608(spec);
  const RoadProfile b = MakeIso8608(spec);
  EXPECT_EQ(a.heights_m(), b.heights_m());  // bitwise
  spec.seed = 18;
  const RoadProfile c = MakeIso8608(spec);
  ASSERT_EQ(a.heights_m().size(), c.heights_m().size());
  double difference = 0.0;
  for (std::size_t i = 0; i < a.heights_m().size(); ++i) {
    difference = std::max(difference, std::abs(a.heights_m()[i] - c.heights_m()[i]));
  }
  EXPECT_GT(difference, 1e-3);
}

TEST(RoadIso8608Test, RegressionBaselineSeedOneDirtRoadHeights) {
  // REGRESSION BASELINE, not a reference: heights of the seed-1 dirt road (Gd(n0) = 2048e-6 m^3,
  // w = 2, n 0.01..10, 1000 m) as this generator produced them when it was written. They catch an
  // unintended change of the synthesis (phase order, RNG, grid) or a machine whose arithmetic
  // differs; the tolerance allows for rounding differences of libm and the FFT only.
  Iso8608Spec spec;
  spec.gd_n0_m3 = 2048e-6;
  spec.seed = 1;
  const RoadProfile road = MakeIso8608(spec);
  EXPECT_NEAR(road.Height(100.0), 0.0022860291641369074, 1e-9);
  EXPECT_NEAR(road.Height(250.0), 0.0098725713675361509, 1e-9);
  EXPECT_NEAR(road.Height(500.0), -0.02316564093053982, 1e-9);
  EXPECT_NEAR(road.Height(999.5), 0.028139640964391092, 1e-9);
}

TEST(RoadIso8608Test, StartsAtZeroAfterALevelLeadIn) {
  Iso8608Spec spec;
  spec.gd_n0_m3 = Iso8608ClassGdN0('E');
  spec.length_m = 200.0;
  spec.lead_in_m = 20.0;
  const RoadProfile road = MakeIso8608(spec);
  EXPECT_GE(road.start_m(), 0.0);
  EXPECT_LT(road.start_m(), road.spacing_m());
  for (double x = -5.0; x <= 20.0; x += 0.013) EXPECT_EQ(road.Height(x), 0.0) << x;
  double peak = 0.0;
  for (double x = 20.0; x <= 220.0; x += 0.05) peak = std::max(peak, std::abs(road.Height(x)));
  EXPECT_GT(peak, 1e-3);
  EXPECT_NEAR(road.end_m(), 220.0, 1e-9);
  // Continuous where the profile starts: the first step is one sample's worth of slope, well
  // within 5 slope standard deviations, sigma^2 = 4 pi^2 Gd(n0) n0^2 (n_max - n_min) for w = 2.
  const double slope_sigma = 2.0 * M_PI * std::sqrt(spec.gd_n0_m3 * 0.01 * (10.0 - 0.01));
  EXPECT_LT(std::abs(road.Height(20.0 + road.spacing_m())), 5.0 * slope_sigma * road.spacing_m());
}

TEST(RoadIso8608Test, DefaultAndExplicitSpacing) {
  Iso8608Spec spec;
  spec.length_m = 100.0;
  spec.n_max = 20.0;
  const RoadProfile automatic = MakeIso8608(spec);
  EXPECT_LE(automatic.spacing_m(), 1.0 / (10.0 * 20.0));
  EXPECT_NEAR(automatic.end_m(), 100.0, 1e-9);
  spec.n_max = 10.0;
  spec.spacing_m = 0.0075;
  const RoadProfile explicit_spacing = MakeIso8608(spec);
  EXPECT_DOUBLE_EQ(explicit_spacing.spacing_m(), 0.0075);
  EXPECT_GE(explicit_spacing.end_m(), 100.0 - 1e-9);
  EXPECT_LT(explicit_spacing.end_m(), 100.0 + 0.0075);
  spec.spacing_m = 0.05;  // Nyquist of n_max = 10 is 0.05 m: refused
  EXPECT_THROW(MakeIso8608(spec), std::invalid_argument);
}

TEST(RoadIso8608Test, RefusesBadSpecs) {
  Iso8608Spec spec;
  spec.length_m = 50.0;
  auto refuses = [](Iso8608Spec s) { EXPECT_THROW(MakeIso8608(s), std::invalid_argument); };
  Iso8608Spec s = spec;
  s.n_min = 10.0;
  refuses(s);
  s = spec;
  s.gd_n0_m3 = std::nan("");
  refuses(s);
  s = spec;
  s.length_m = -1.0;
  refuses(s);
  s = spec;
  s.lead_in_m = -1.0;
  refuses(s);
  s = spec;
  s.length_m = 1e9;
  refuses(s);
}

}  // namespace
}  // namespace vsopt::model
