#include "model/road_generators.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "model/inverse_fft.hpp"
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
  // so that the real part of the unscaled inverse transform is the sum of cosines. Only the band
  // k_min..k_max is nonzero (the dirt road's 10..10 000 of 100 000).
  const double dn = 1.0 / period;
  std::vector<std::complex<double>> band(k_max - k_min + 1);
  Random random(spec.seed);
  for (std::size_t k = k_min; k <= k_max; ++k) {
    const double n = static_cast<double>(k) * dn;
    const double gd = spec.gd_n0_m3 * std::pow(n / kIso8608N0, -spec.waviness);
    const double amplitude = std::sqrt(2.0 * gd * dn);
    const double phase = 2.0 * kPi * random.Uniform();
    band[k - k_min] = std::polar(amplitude, phase);
  }
  std::vector<std::complex<double>> samples(n_fft);
  InverseFftOfBand(band, k_min, samples.data(), static_cast<int>(n_fft));

  heights.resize(intervals + 1);
  const double h0 = samples[0].real();
  // j = N, when M = N, is sample 0 again (whole periods).
  for (std::size_t j = 0; j <= intervals; ++j) {
    heights[j] = samples[j < n_fft ? j : j - n_fft].real() - h0;
  }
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
  if (before == 0) {  // no copy of the body (a random road without lead-in: 100 001 heights)
    const double last = body.back();
    body.insert(body.end(), after, last);
    return RoadProfile(start, spacing, std::move(body), std::move(description));
  }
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

Iso8608Spec DirtRoadIso8608Spec(const DirtRoadSpec& spec) {
  Iso8608Spec iso;
  iso.gd_n0_m3 = 2048e-6;
  iso.waviness = 2.0;
  iso.n_min = 0.01;
  iso.n_max = 10.0;
  iso.length_m = spec.length_m;
  iso.seed = spec.seed;
  iso.lead_in_m = spec.lead_in_m;
  iso.spacing_m = spec.spacing_m;
  return iso;
}

RoadProfile MakeDirtRoad(const DirtRoadSpec& spec) {
  const Iso8608Spec iso = DirtRoadIso8608Spec(spec);
  std::vector<double> body;
  const double spacing = internal::SampleIso8608(iso, body);
  return internal::WithLeadIn(
      spec.lead_in_m, spacing, std::move(body), 0.0,
      Format("dirt road: ISO 8608 Gd(n0) = 2.048e-03 m^3, w = 2, n 0.01..10 cycles/m, %g m, seed "
             "%llu",
             spec.length_m, static_cast<unsigned long long>(spec.seed)));
}

namespace {

void RequireObstacleGrid(double lead_in, double run_out, double spacing, double length) {
  Require(std::isfinite(lead_in) && lead_in >= 0.0, "road: lead-in must be finite and >= 0");
  Require(std::isfinite(run_out) && run_out >= 0.0, "road: run-out must be finite and >= 0");
  Require(IsFinitePositive(spacing), "road: spacing must be finite and positive");
  Require((lead_in + length + run_out) / spacing <= kMaxRoadSamples, "road: too many samples");
}

// Samples f(u) at u = j * spacing, j = 0..M with M * spacing >= length.
template <typename Shape>
std::vector<double> SampleShape(double length, double spacing, Shape shape) {
  const std::size_t intervals = IntervalsCovering(length, spacing);
  std::vector<double> body(intervals + 1);
  for (std::size_t j = 0; j <= intervals; ++j) body[j] = shape(static_cast<double>(j) * spacing);
  return body;
}

}  // namespace

RoadProfile MakeBelgianPaving(const BelgianPavingSpec& spec) {
  Require(IsFinitePositive(spec.length_m), "MakeBelgianPaving: length must be finite and > 0");
  RequireObstacleGrid(spec.lead_in_m, 0.0, spec.spacing_m, spec.length_m);
  Require(IsFinitePositive(spec.sett_pitch_m) && IsFinitePositive(spec.joint_width_m),
          "MakeBelgianPaving: pitch and joint width must be finite and > 0");
  Require(std::isfinite(spec.pitch_jitter_m) && spec.pitch_jitter_m >= 0.0 &&
              std::isfinite(spec.sett_height_sigma_m) && spec.sett_height_sigma_m >= 0.0 &&
              std::isfinite(spec.joint_depth_m) && spec.joint_depth_m >= 0.0,
          "MakeBelgianPaving: jitter, height sigma and joint depth must be finite and >= 0");
  Require(spec.sett_pitch_m - spec.pitch_jitter_m > spec.joint_width_m,
          "MakeBelgianPaving: the shortest sett (pitch - jitter) must exceed the joint width");
  Require(std::isfinite(spec.undulation_gd_n0_m3) && spec.undulation_gd_n0_m3 >= 0.0,
          "MakeBelgianPaving: undulation Gd(n0) must be finite and >= 0");

  // Setts: boundary i at b[i] (b[0] = w / 2, so the first joint spans [0, w]); sett i + 1 lies
  // between b[i] and b[i + 1] with height heights[i + 1]; heights[0] = 0 is the lead-in.
  Random random(spec.seed);
  const double w = spec.joint_width_m;
  std::vector<double> boundary{0.5 * w};
  std::vector<double> level{0.0};
  while (boundary.back() - 0.5 * w <= spec.length_m + spec.spacing_m) {
    const double pitch =
        spec.sett_pitch_m + random.Uniform(-spec.pitch_jitter_m, spec.pitch_jitter_m);
    level.push_back(spec.sett_height_sigma_m * random.Normal());
    boundary.push_back(boundary.back() + pitch);
  }
  level.push_back(spec.sett_height_sigma_m * random.Normal());

  std::size_t i = 0;  // the next boundary at or ahead of u - w / 2
  std::vector<double> body = SampleShape(spec.length_m, spec.spacing_m, [&](double u) {
    while (u >= boundary[i] + 0.5 * w) ++i;
    const double v = u - (boundary[i] - 0.5 * w);
    if (v <= 0.0) return level[i];  // on the plateau of sett i
    const double hl = level[i];
    const double hr = level[i + 1];
    return hl + (hr - hl) * 0.5 * (1.0 - std::cos(kPi * v / w)) -
           spec.joint_depth_m * 0.5 * (1.0 - std::cos(2.0 * kPi * v / w));
  });

  if (spec.undulation_gd_n0_m3 > 0.0) {
    Iso8608Spec iso;
    iso.gd_n0_m3 = spec.undulation_gd_n0_m3;
    iso.waviness = 2.0;
    iso.n_min = spec.undulation_n_min;
    iso.n_max = spec.undulation_n_max;
    iso.length_m = spec.length_m;
    iso.seed = MixSeed(spec.seed);
    iso.spacing_m = spec.spacing_m;
    std::vector<double> undulation;
    internal::SampleIso8608(iso, undulation);
    for (std::size_t j = 0; j < body.size(); ++j) body[j] += undulation[j];
  }
  return internal::WithLeadIn(
      spec.lead_in_m, spec.spacing_m, std::move(body), 0.0,
      Format("Belgian paving: setts %g +- %g m, sigma %g m, joints %g m x %g m, undulation "
             "Gd(n0) = %.3e m^3 (n %g..%g), %g m, seed %llu",
             spec.sett_pitch_m, spec.pitch_jitter_m, spec.sett_height_sigma_m, spec.joint_width_m,
             spec.joint_depth_m, spec.undulation_gd_n0_m3, spec.undulation_n_min,
             spec.undulation_n_max, spec.length_m, static_cast<unsigned long long>(spec.seed)));
}

RoadProfile MakeDitch(const DitchSpec& spec) {
  Require(IsFinitePositive(spec.depth_m) && IsFinitePositive(spec.length_m),
          "MakeDitch: depth and length must be finite and > 0");
  RequireObstacleGrid(spec.lead_in_m, spec.run_out_m, spec.spacing_m, spec.length_m);
  const double d = spec.depth_m;
  const double l = spec.length_m;
  std::vector<double> body = SampleShape(l, spec.spacing_m, [&](double u) {
    return u >= l ? 0.0 : -d * 0.5 * (1.0 - std::cos(2.0 * kPi * u / l));
  });
  return internal::WithLeadIn(
      spec.lead_in_m, spec.spacing_m, std::move(body), spec.run_out_m,
      Format("ditch: raised cosine %g m deep, %g m long, after %g m level, %g m run-out", d, l,
             spec.lead_in_m, spec.run_out_m));
}

RoadProfile MakeHalfRound(const HalfRoundSpec& spec) {
  Require(IsFinitePositive(spec.height_m), "MakeHalfRound: height must be finite and > 0");
  const double r = spec.height_m;
  RequireObstacleGrid(spec.lead_in_m, spec.run_out_m, spec.spacing_m, 2.0 * r);
  std::vector<double> body = SampleShape(2.0 * r, spec.spacing_m, [&](double u) {
    const double c = u - r;
    return std::abs(c) >= r ? 0.0 : std::sqrt(r * r - c * c);
  });
  return internal::WithLeadIn(
      spec.lead_in_m, spec.spacing_m, std::move(body), spec.run_out_m,
      Format("half-round bump: radius %g m (%g m long), after %g m level, %g m run-out", r, 2.0 * r,
             spec.lead_in_m, spec.run_out_m));
}

RoadProfile MakeTable(const std::vector<double>& distance_m, const std::vector<double>& height_m,
                      double lead_in_m, double run_out_m, double spacing_m,
                      std::string description) {
  Require(distance_m.size() == height_m.size(), "MakeTable: as many heights as distances");
  Require(distance_m.size() >= 2, "MakeTable: at least two points");
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < distance_m.size(); ++i) {
    Require(std::isfinite(distance_m[i]) && std::isfinite(height_m[i]),
            "MakeTable: distances and heights must be finite");
    if (i > 0) {
      const double step = distance_m[i] - distance_m[i - 1];
      Require(step > 0.0, "MakeTable: distances must be strictly increasing");
      smallest = std::min(smallest, step);
    }
  }
  const double span = distance_m.back() - distance_m.front();
  Require(std::isfinite(spacing_m) && spacing_m >= 0.0, "MakeTable: spacing must be >= 0");
  double spacing = spacing_m > 0.0 ? spacing_m : std::max(smallest, span / kMaxTableSamples);
  RequireObstacleGrid(lead_in_m, run_out_m, spacing, span);

  const double d0 = distance_m.front();
  const double h0 = height_m.front();
  std::size_t i = 0;  // segment [i, i + 1] of the table under u
  std::vector<double> body = SampleShape(span, spacing, [&](double u) {
    const double d = d0 + u;
    if (d >= distance_m.back()) return height_m.back() - h0;
    while (distance_m[i + 1] <= d) ++i;
    const double t = (d - distance_m[i]) / (distance_m[i + 1] - distance_m[i]);
    return height_m[i] + t * (height_m[i + 1] - height_m[i]) - h0;
  });
  return internal::WithLeadIn(lead_in_m, spacing, std::move(body), run_out_m,
                              std::move(description));
}

}  // namespace vsopt::model
