#include "model/weighting.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "model/absorbed_power.hpp"
#include "model/format.hpp"

namespace vsopt::model {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Stage parameters (docs/criteria.md; ISO 2631-1:1997 Annex A; ISO 8041 Table 3 for Wb).
struct WeightingParameters {
  double f1, f2, f3, f4, q4;
  double f5, q5, f6, q6;  // f5 <= 0: no upward step
  double gain;
};

WeightingParameters ParametersOf(Weighting weighting) {
  switch (weighting) {
    case Weighting::kWk:
      return {0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0};
    case Weighting::kWd:
      return {0.4, 100.0, 2.0, 2.0, 0.63, 0.0, 0.0, 0.0, 0.0, 1.0};
    case Weighting::kWe:
      return {0.4, 100.0, 1.0, 1.0, 0.63, 0.0, 0.0, 0.0, 0.0, 1.0};
    case Weighting::kWb:
      // BS 6841 writes the step without (w5/w6)^2 and a gain of 0.4; in this normalised form
      // the gain is 0.4 / (2.5/4)^2 = 1.024 (ISO 8041 Table 3).
      return {0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.90, 4.0, 0.95, 1.024};
  }
  throw std::invalid_argument("WeightingFilter: unknown weighting");
}

std::vector<AnalogStage> StagesOf(const WeightingParameters& p) {
  const double w1 = kTwoPi * p.f1, w2 = kTwoPi * p.f2, w3 = kTwoPi * p.f3, w4 = kTwoPi * p.f4;
  std::vector<AnalogStage> stages;
  // Band limiting: 2nd-order Butterworth high-pass and low-pass (Q = 1/sqrt 2).
  stages.push_back({{1.0, 0.0, 0.0}, {1.0, std::numbers::sqrt2 * w1, w1 * w1}});
  stages.push_back({{0.0, 0.0, w2 * w2}, {1.0, std::numbers::sqrt2 * w2, w2 * w2}});
  // Acceleration-velocity transition (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2).
  stages.push_back({{0.0, 1.0 / w3, 1.0}, {1.0 / (w4 * w4), 1.0 / (p.q4 * w4), 1.0}});
  if (p.f5 > 0.0) {
    // Upward step (w5/w6)^2 (1 + s/(Q5 w5) + s^2/w5^2) / (1 + s/(Q6 w6) + s^2/w6^2).
    const double w5 = kTwoPi * p.f5, w6 = kTwoPi * p.f6;
    const double k = (w5 / w6) * (w5 / w6);
    stages.push_back(
        {{k / (w5 * w5), k / (p.q5 * w5), k}, {1.0 / (w6 * w6), 1.0 / (p.q6 * w6), 1.0}});
  }
  return stages;
}

// Sample by sample through the whole cascade: the stages' recurrences are independent chains,
// so they overlap in the pipeline (stage by stage, each pass would be bound by one chain's
// latency). The stage count is a template parameter so the inner loop unrolls and the states
// stay in registers (transposed direct form II, zero at the start); no allocation.
template <std::size_t kStages, typename Biquad>
void FilterFixed(const Biquad* biquads, double gain, const double* x, double* y, std::size_t n) {
  Biquad q[kStages];
  double s1[kStages] = {}, s2[kStages] = {};
  for (std::size_t k = 0; k < kStages; ++k) q[k] = biquads[k];
  for (std::size_t i = 0; i < n; ++i) {
    double v = x[i];
    for (std::size_t k = 0; k < kStages; ++k) {
      const double out = q[k].b0 * v + s1[k];
      s1[k] = q[k].b1 * v - q[k].a1 * out + s2[k];
      s2[k] = q[k].b2 * v - q[k].a2 * out;
      v = out;
    }
    y[i] = gain * v;
  }
}

}  // namespace

std::complex<double> AnalogStage::Response(double f_hz) const {
  const std::complex<double> s(0.0, kTwoPi * f_hz);
  return (b[0] * s * s + b[1] * s + b[2]) / (a[0] * s * s + a[1] * s + a[2]);
}

std::string_view WeightingName(Weighting weighting) {
  switch (weighting) {
    case Weighting::kWk:
      return "Wk";
    case Weighting::kWd:
      return "Wd";
    case Weighting::kWe:
      return "We";
    case Weighting::kWb:
      return "Wb";
  }
  return "?";
}

WeightingFilter WeightingFilter::Make(Weighting weighting, double sample_rate_hz) {
  const WeightingParameters p = ParametersOf(weighting);
  return WeightingFilter(std::string(WeightingName(weighting)), StagesOf(p), p.gain,
                         sample_rate_hz);
}

WeightingFilter::WeightingFilter(std::string name, std::vector<AnalogStage> stages, double gain,
                                 double sample_rate_hz)
    : name_(std::move(name)),
      stages_(std::move(stages)),
      gain_(gain),
      sample_rate_hz_(sample_rate_hz) {
  if (!std::isfinite(sample_rate_hz) || sample_rate_hz < kMinSampleRateHz * (1.0 - 1e-9)) {
    throw std::invalid_argument("WeightingFilter " + name_ + ": sample rate " +
                                FormatShortest(sample_rate_hz) +
                                " Hz is below the 1 kHz the 100 Hz band limit needs");
  }
  if (!std::isfinite(gain)) throw std::invalid_argument("WeightingFilter: gain is not finite");
  for (const AnalogStage& stage : stages_) {
    const std::optional<DesignChoice> known = TabulatedDesign(stage, sample_rate_hz);
    const DesignChoice choice = known ? *known : SearchDesign(stage, sample_rate_hz);
    if (choice.method < 0) {
      throw std::invalid_argument("WeightingFilter " + name_ + ": a stage has no digital form");
    }
    Biquad q{};
    double fd = 0.0;
    DesignCandidate(stage, sample_rate_hz, choice, &q, &fd);
    designs_.push_back({choice.method == 0 ? "bilinear" : "matched", fd});
    biquads_.push_back(q);
  }
}

// The design search: log-spaced design frequencies from 0.1 Hz to 0.4 fs for both methods; the
// error is measured on 1/12-octave points of the 0.5-80 Hz band.
namespace {
constexpr int kCandidates = 96;
constexpr int kPoints = 89;  // 0.5 .. 80 Hz, 12 per octave (7.3 octaves)

double BandPoint(int i) {
  return WeightingFilter::kBandLowHz *
         std::pow(WeightingFilter::kBandHighHz / WeightingFilter::kBandLowHz, i / (kPoints - 1.0));
}
}  // namespace

bool WeightingFilter::DesignCandidate(const AnalogStage& stage, double sample_rate_hz,
                                      DesignChoice choice, Biquad* q, double* design_hz) {
  const double f_lo = 0.1, f_hi = 0.4 * sample_rate_hz;
  // method 0: bilinear; methods 1..: matched, with the upper matching frequency at the band
  // edge, 1.5 times it, or Nyquist.
  const double high_hz[] = {kBandHighHz, 1.5 * kBandHighHz, 0.5 * sample_rate_hz};
  const double fd = f_lo * std::pow(f_hi / f_lo, choice.candidate / (kCandidates - 1.0));
  *design_hz = fd;
  if (choice.method == 0) {
    *q = Bilinear(stage, fd, sample_rate_hz);
    return true;
  }
  return Matched(stage, fd, high_hz[choice.method - 1], sample_rate_hz, q);
}

double WeightingFilter::StageBandError(std::size_t stage) const {
  return BandError(stages_.at(stage), biquads_.at(stage), sample_rate_hz_);
}

double WeightingFilter::BandError(const AnalogStage& stage, const Biquad& q,
                                  double sample_rate_hz) {
  double error = 0.0;
  for (int i = 0; i < kPoints && std::isfinite(error); ++i) {
    const double ha = std::abs(stage.Response(BandPoint(i)));
    const double hd = std::abs(BiquadResponse(q, BandPoint(i), sample_rate_hz));
    error = ha > 0.0 ? std::max(error, std::abs(hd / ha - 1.0))
                     : std::numeric_limits<double>::infinity();
  }
  return error;
}

WeightingFilter::DesignChoice WeightingFilter::SearchDesign(const AnalogStage& stage,
                                                            double sample_rate_hz) {
  double band_hz[kPoints], analog[kPoints];
  for (int i = 0; i < kPoints; ++i) {
    band_hz[i] = BandPoint(i);
    analog[i] = std::abs(stage.Response(band_hz[i]));
  }
  DesignChoice best{-1, -1};
  double best_error = std::numeric_limits<double>::infinity();
  for (int method = 0; method < 4; ++method) {
    for (int c = 0; c < kCandidates; ++c) {
      Biquad q{};
      double fd = 0.0;
      if (!DesignCandidate(stage, sample_rate_hz, {method, c}, &q, &fd)) continue;
      double error = 0.0;
      for (int i = 0; i < kPoints && std::isfinite(error); ++i) {
        const double ha = analog[i];
        const double hd = std::abs(BiquadResponse(q, band_hz[i], sample_rate_hz));
        error = ha > 0.0 ? std::max(error, std::abs(hd / ha - 1.0))
                         : std::numeric_limits<double>::infinity();
      }
      if (error < best_error) {
        best_error = error;
        best = {method, c};
      }
    }
  }
  return best;
}

std::optional<WeightingFilter::DesignChoice> WeightingFilter::TabulatedDesign(
    const AnalogStage& stage, double sample_rate_hz) {
  for (const TabulatedChoice& t : TabulatedChoices()) {
    if (t.sample_rate_hz != sample_rate_hz) continue;
    const std::vector<AnalogStage> stages = StandardStages(t.cascade);
    const AnalogStage& s = stages.at(static_cast<std::size_t>(t.stage));
    if (std::equal(s.b, s.b + 3, stage.b) && std::equal(s.a, s.a + 3, stage.a)) return t.choice;
  }
  return std::nullopt;
}

std::span<const WeightingFilter::TabulatedChoice> WeightingFilter::TabulatedChoices() {
  // SearchDesign's results (weighting_test.cpp checks every entry against it); a stage is looked
  // up by its exact analog coefficients, so another cascade never picks these up.
  static const TabulatedChoice kTable[] = {{StandardCascade::kWk, 0, 1000.0, {1, 11}},
                                           {StandardCascade::kWk, 1, 1000.0, {1, 73}},
                                           {StandardCascade::kWk, 2, 1000.0, {1, 69}},
                                           {StandardCascade::kWk, 3, 1000.0, {1, 40}},
                                           {StandardCascade::kWd, 0, 1000.0, {1, 11}},
                                           {StandardCascade::kWd, 1, 1000.0, {1, 73}},
                                           {StandardCascade::kWd, 2, 1000.0, {1, 67}},
                                           {StandardCascade::kWe, 0, 1000.0, {1, 11}},
                                           {StandardCascade::kWe, 1, 1000.0, {1, 73}},
                                           {StandardCascade::kWe, 2, 1000.0, {1, 67}},
                                           {StandardCascade::kWb, 0, 1000.0, {1, 11}},
                                           {StandardCascade::kWb, 1, 1000.0, {1, 73}},
                                           {StandardCascade::kWb, 2, 1000.0, {1, 69}},
                                           {StandardCascade::kWb, 3, 1000.0, {1, 40}},
                                           {StandardCascade::kAbsorbedPower, 0, 1000.0, {1, 66}},
                                           {StandardCascade::kAbsorbedPower, 1, 1000.0, {1, 0}},
                                           {StandardCascade::kWk, 0, 2000.0, {1, 0}},
                                           {StandardCascade::kWk, 1, 2000.0, {1, 67}},
                                           {StandardCascade::kWk, 2, 2000.0, {1, 63}},
                                           {StandardCascade::kWk, 3, 2000.0, {1, 37}},
                                           {StandardCascade::kWd, 0, 2000.0, {1, 0}},
                                           {StandardCascade::kWd, 1, 2000.0, {1, 67}},
                                           {StandardCascade::kWd, 2, 2000.0, {1, 62}},
                                           {StandardCascade::kWe, 0, 2000.0, {1, 0}},
                                           {StandardCascade::kWe, 1, 2000.0, {1, 67}},
                                           {StandardCascade::kWe, 2, 2000.0, {1, 61}},
                                           {StandardCascade::kWb, 0, 2000.0, {1, 0}},
                                           {StandardCascade::kWb, 1, 2000.0, {1, 67}},
                                           {StandardCascade::kWb, 2, 2000.0, {1, 64}},
                                           {StandardCascade::kWb, 3, 2000.0, {1, 37}},
                                           {StandardCascade::kAbsorbedPower, 0, 2000.0, {1, 61}},
                                           {StandardCascade::kAbsorbedPower, 1, 2000.0, {1, 0}}};
  return kTable;
}

std::vector<AnalogStage> WeightingFilter::StandardStages(StandardCascade cascade) {
  switch (cascade) {
    case StandardCascade::kWk:
      return StagesOf(ParametersOf(Weighting::kWk));
    case StandardCascade::kWd:
      return StagesOf(ParametersOf(Weighting::kWd));
    case StandardCascade::kWe:
      return StagesOf(ParametersOf(Weighting::kWe));
    case StandardCascade::kWb:
      return StagesOf(ParametersOf(Weighting::kWb));
    case StandardCascade::kAbsorbedPower:
      return AbsorbedPowerStages();
  }
  throw std::invalid_argument("WeightingFilter: unknown cascade");
}

WeightingFilter::Biquad WeightingFilter::Bilinear(const AnalogStage& st, double prewarp_hz,
                                                  double sample_rate_hz) {
  // s = K (1 - z^-1) / (1 + z^-1) with K = wp / tan(wp T / 2): exact at the pre-warp frequency.
  const double wp = kTwoPi * prewarp_hz;
  const double k = wp / std::tan(wp / (2.0 * sample_rate_hz));
  const double k2 = k * k;
  if (st.a[0] == 0.0 && st.b[0] == 0.0) {
    // First order: (b1 s + b2) / (a1 s + a2); kept first order (no pole at z = -1).
    const double d0 = st.a[1] * k + st.a[2];
    return {(st.b[1] * k + st.b[2]) / d0, (st.b[2] - st.b[1] * k) / d0, 0.0,
            (st.a[2] - st.a[1] * k) / d0, 0.0};
  }
  const double d0 = st.a[0] * k2 + st.a[1] * k + st.a[2];
  return {(st.b[0] * k2 + st.b[1] * k + st.b[2]) / d0, 2.0 * (st.b[2] - st.b[0] * k2) / d0,
          (st.b[0] * k2 - st.b[1] * k + st.b[2]) / d0, 2.0 * (st.a[2] - st.a[0] * k2) / d0,
          (st.a[0] * k2 - st.a[1] * k + st.a[2]) / d0};
}

bool WeightingFilter::Matched(const AnalogStage& st, double match_hz, double high_hz,
                              double sample_rate_hz, Biquad* out) {
  const double t = 1.0 / sample_rate_hz;
  const bool first_order = st.a[0] == 0.0 && st.b[0] == 0.0;
  // Poles by z = exp(s T).
  double a1 = 0.0, a2 = 0.0;
  if (st.a[0] == 0.0) {
    if (st.a[1] == 0.0) return false;
    a1 = -std::exp(-st.a[2] / st.a[1] * t);
  } else {
    const double p = st.a[1] / st.a[0], q = st.a[2] / st.a[0];  // s^2 + p s + q
    const double disc = p * p - 4.0 * q;
    if (disc < 0.0) {
      a1 = -2.0 * std::exp(-0.5 * p * t) * std::cos(0.5 * std::sqrt(-disc) * t);
    } else {
      const double r1 = 0.5 * (-p + std::sqrt(disc)), r2 = 0.5 * (-p - std::sqrt(disc));
      a1 = -(std::exp(r1 * t) + std::exp(r2 * t));
    }
    a2 = std::exp(-p * t);
  }
  // Target |B|^2 = |Ha|^2 |A|^2 at 0 Hz and two frequencies f_m < f_h, where
  // |B|^2 = B0 phi0 + B1 phi1 + B2 phi2, phi1 = sin^2(w/2), phi0 = 1 - phi1, phi2 = 4 phi0 phi1.
  const Biquad den{1.0, a1, a2, 0.0, 0.0};
  auto target = [&](double f_hz) {
    const double ha = std::abs(st.Response(f_hz));
    const double ad = std::abs(BiquadResponse(den, f_hz, sample_rate_hz));  // A(z) as "b"
    return ha * ha * ad * ad;
  };
  auto phi = [&](double f_hz, double* p0, double* p1, double* p2) {
    *p1 = std::pow(std::sin(std::numbers::pi * f_hz * t), 2);
    *p0 = 1.0 - *p1;
    *p2 = 4.0 * *p0 * *p1;
  };
  const double big_b0 = target(0.0);
  double big_b1 = 0.0, big_b2 = 0.0;
  if (first_order) {
    // |B|^2 = B0 phi0 + B1 phi1: matched at 0 Hz and f_h only.
    double p0, p1, p2;
    phi(high_hz, &p0, &p1, &p2);
    big_b1 = (target(high_hz) - big_b0 * p0) / p1;
  } else {
    if (!(match_hz < high_hz)) return false;
    double m0, m1, m2, h0, h1, h2;
    phi(match_hz, &m0, &m1, &m2);
    phi(high_hz, &h0, &h1, &h2);
    const double rm = target(match_hz) - big_b0 * m0, rh = target(high_hz) - big_b0 * h0;
    const double det = m1 * h2 - m2 * h1;
    if (!(std::abs(det) > 1e-300)) return false;
    big_b1 = (rm * h2 - m2 * rh) / det;
    big_b2 = (m1 * rh - rm * h1) / det;
  }
  if (!(big_b0 >= 0.0) || !(big_b1 >= 0.0)) return false;
  const double w = std::sqrt(big_b0), v = std::sqrt(big_b1);
  if (first_order) {
    *out = {0.5 * (w + v), 0.5 * (w - v), 0.0, a1, 0.0};
    return std::isfinite(out->b0) && std::isfinite(out->b1);
  }
  const double sum02 = 0.5 * (w + v), product02 = -0.25 * big_b2;  // b0 + b2, b0 b2
  const double disc = sum02 * sum02 - 4.0 * product02;
  if (!(disc >= 0.0)) return false;
  const double b0 = 0.5 * (sum02 + std::sqrt(disc));
  *out = {b0, 0.5 * (w - v), sum02 - b0, a1, a2};
  return std::isfinite(out->b0) && std::isfinite(out->b2);
}

std::complex<double> WeightingFilter::BiquadResponse(const Biquad& q, double f_hz,
                                                     double sample_rate_hz) {
  const std::complex<double> z1 = std::polar(1.0, -kTwoPi * f_hz / sample_rate_hz);  // z^-1
  const std::complex<double> z2 = z1 * z1;
  return (q.b0 + q.b1 * z1 + q.b2 * z2) / (1.0 + q.a1 * z1 + q.a2 * z2);
}

std::complex<double> WeightingFilter::AnalogResponse(double f_hz) const {
  std::complex<double> h = gain_;
  for (const AnalogStage& stage : stages_) h *= stage.Response(f_hz);
  return h;
}

std::complex<double> WeightingFilter::DigitalResponse(double f_hz) const {
  std::complex<double> h = gain_;
  for (const Biquad& q : biquads_) h *= BiquadResponse(q, f_hz, sample_rate_hz_);
  return h;
}

void WeightingFilter::Filter(std::span<const double> input, std::span<double> output) const {
  if (input.size() != output.size()) {
    throw std::invalid_argument("WeightingFilter::Filter: input and output differ in length");
  }
  FilterCascade(biquads_.data(), biquads_.size(), gain_, input.data(), output.data(), input.size());
}

void WeightingFilter::FilterCascade(const Biquad* biquads, std::size_t n_stages, double gain,
                                    const double* x, double* y, std::size_t n) {
  switch (n_stages) {
    case 0:
      for (std::size_t i = 0; i < n; ++i) y[i] = gain * x[i];
      return;
    case 1:
      return FilterFixed<1>(biquads, gain, x, y, n);
    case 2:
      return FilterFixed<2>(biquads, gain, x, y, n);
    case 3:
      return FilterFixed<3>(biquads, gain, x, y, n);
    case 4:
      return FilterFixed<4>(biquads, gain, x, y, n);
    case 5:
      return FilterFixed<5>(biquads, gain, x, y, n);
    case 6:
      return FilterFixed<6>(biquads, gain, x, y, n);
    default:
      break;
  }
  // Longer cascades: in chunks of up to 6 stages, in place after the first.
  FilterFixed<6>(biquads, 1.0, x, y, n);
  FilterCascade(biquads + 6, n_stages - 6, gain, y, y, n);
}

std::vector<double> WeightingFilter::Filter(std::span<const double> input) const {
  std::vector<double> output(input.size());
  Filter(input, output);
  return output;
}

}  // namespace vsopt::model
