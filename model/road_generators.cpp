#include "model/road_generators.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#include <unsupported/Eigen/FFT>
#pragma GCC diagnostic pop

#include "model/random.hpp"

namespace vsopt::model {
namespace {

constexpr double kPi = std::numbers::pi;

void Require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

bool IsFinitePositive(double x) { return std::isfinite(x) && x > 0.0; }

// The smallest n' >= n whose only prime factors are 2, 3 and 5 (fast sizes for the FFT).
std::size_t NextFastSize(std::size_t n) {
  for (std::size_t m = n < 1 ? 1 : n;; ++m) {
    std::size_t r = m;
    for (std::size_t p : {2u, 3u, 5u}) {
      while (r % p == 0) r /= p;
    }
    if (r == 1) return m;
  }
}

// Number of whole intervals of `spacing` covering `length` (tolerant of the rounding of
// length / spacing, so 1000 / 0.01 gives 100000, not 100001).
std::size_t IntervalsCovering(double length, double spacing) {
  return static_cast<std::size_t>(std::ceil(length / spacing * (1.0 - 1e-12)));
}

std::string Format(const char* format, auto... args) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, format, args...);
  return buffer;
}

}  // namespace

double Iso8608ClassGdN0(char road_class) {
  // ISO 8608 class geometric means: A = 16e-6 m^3, each class 4 times the one before.
  if (road_class < 'A' || road_class > 'H') {
    throw std::invalid_argument(std::string("ISO 8608 class must be A..H, not '") + road_class +
                                "'");
  }
  return 16e-6 * std::pow(4.0, road_class - 'A');
}

namespace internal {

// The ISO 8608 synthesis without lead-in: heights at u = j * spacing, j = 0..M (M * spacing >=
// length), starting at 0. Returns the spacing used.
double SampleIso8608(const Iso8608Spec& spec, std::vector<double>& heights) {
  Require(IsFinitePositive(spec.gd_n0_m3), "MakeIso8608: gd_n0 must be finite and positive");
  Require(std::isfinite(spec.waviness), "MakeIso8608: waviness must be finite");
  Require(IsFinitePositive(spec.length_m), "MakeIso8608: length must be finite and positive");
  Require(IsFinitePositive(spec.n_min) && IsFinitePositive(spec.n_max),
          "MakeIso8608: n_min and n_max must be finite and positive");
  Require(spec.n_min < spec.n_max, "MakeIso8608: n_min must be below n_max");
  Require(std::isfinite(spec.lead_in_m) && spec.lead_in_m >= 0.0,
          "MakeIso8608: lead-in must be finite and non-negative");
  Require(std::isfinite(spec.spacing_m) && spec.spacing_m >= 0.0,
          "MakeIso8608: spacing must be finite and non-negative (0: automatic)");

  double spacing = 0.0;
  std::size_t intervals = 0;  // M: samples 0..M cover the length
  std::size_t n_fft = 0;      // N: samples per period P = N * spacing
  if (spec.spacing_m == 0.0) {
    // Default: at least 10 samples per shortest wavelength and no coarser than 1 cm, then
    // shrunk so that the length is a fast FFT size of samples (P = length: whole periods).
    const double target = std::min(0.01, 1.0 / (10.0 * spec.n_max));
    Require(spec.length_m / target <= kMaxRoadSamples, "MakeIso8608: too many samples");
    intervals = NextFastSize(IntervalsCovering(spec.length_m, target));
    spacing = spec.length_m / static_cast<double>(intervals);
    n_fft = intervals;
  } else {
    spacing = spec.spacing_m;
    Require(spec.length_m / spacing <= kMaxRoadSamples, "MakeIso8608: too many samples");
    intervals = IntervalsCovering(spec.length_m, spacing);
    n_fft = NextFastSize(intervals);
  }
  const double period = spacing * static_cast<double>(n_fft);
  const auto k_min =
      static_cast<std::size_t>(std::max(1.0, std::ceil(spec.n_min * period * (1.0 - 1e-12))));
  const auto k_max = static_cast<std::size_t>(std::floor(spec.n_max * period * (1.0 + 1e-12)));
  Require(2 * k_max < n_fft, "MakeIso8608: spacing must be below 1 / (2 n_max)");
  Require(k_min <= k_max, "MakeIso8608: no component in [n_min, n_max]: the road is too short");

  // Spectrum of h_j = sum_k A_k cos(2 pi k j / N + phi_k): X_k = A_k exp(i phi_k) for k > 0 only,
  // so that the real part of the unscaled inverse transform is the sum of cosines.
  const double dn = 1.0 / period;
  std::vector<std::complex<double>> spectrum(n_fft, {0.0, 0.0});
  Random random(spec.seed);
  for (std::size_t k = k_min; k <= k_max; ++k) {
    const double n = static_cast<double>(k) * dn;
    const double gd = spec.gd_n0_m3 * std::pow(n / kIso8608N0, -spec.waviness);
    const double amplitude = std::sqrt(2.0 * gd * dn);
    const double phase = 2.0 * kPi * random.Uniform();
    spectrum[k] = std::polar(amplitude, phase);
  }
  std::vector<std::complex<double>> samples(n_fft);
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::Unscaled);
  fft.inv(samples.data(), spectrum.data(), static_cast<Eigen::Index>(n_fft));

  heights.resize(intervals + 1);
  const double h0 = samples[0].real();
  for (std::size_t j = 0; j <= intervals; ++j) heights[j] = samples[j % n_fft].real() - h0;
  return spacing;
}

// A profile from `body` (heights at lead_in + j * spacing, body[0] = 0) with a level lead-in at
// 0 before it and `run_out` m of level road at the last height after it. The grid is shifted so
// that one sample falls on the lead-in's end; its first sample lies in [0, spacing).
RoadProfile WithLeadIn(double lead_in, double spacing, std::vector<double> body, double run_out,
                       std::string description) {
  const auto before = static_cast<std::size_t>(std::floor(lead_in / spacing * (1.0 + 1e-12)));
  double start = lead_in - static_cast<double>(before) * spacing;
  if (start < 1e-9 * spacing) start = 0.0;
  const std::size_t after = run_out > 0.0 ? IntervalsCovering(run_out, spacing) : 0;
  std::vector<double> heights;
  heights.reserve(before + body.size() + after);
  heights.assign(before, 0.0);
  heights.insert(heights.end(), body.begin(), body.end());
  heights.insert(heights.end(), after, body.back());
  return RoadProfile(start, spacing, std::move(heights), std::move(description));
}

}  // namespace internal

RoadProfile MakeIso8608(const Iso8608Spec& spec) {
  std::vector<double> body;
  const double spacing = internal::SampleIso8608(spec, body);
  return internal::WithLeadIn(
      spec.lead_in_m, spacing, std::move(body), 0.0,
      Format("ISO 8608 Gd(n0) = %.3e m^3, w = %g, n %g..%g cycles/m, %g m, seed %llu",
             spec.gd_n0_m3, spec.waviness, spec.n_min, spec.n_max, spec.length_m,
             static_cast<unsigned long long>(spec.seed)));
}

}  // namespace vsopt::model
