#pragma once
// Frequency weightings of ISO 2631-1:1997 (Wk, Wd, We) and BS 6841:1987 (Wb) as cascades of
// analog second-order stages (docs/criteria.md, ISO 2631-1 Annex A, ISO 8041 Table 3) and their
// digital realisation at a given sample rate.
//
// Digital form: each stage becomes one biquad, by whichever of two designs has the smaller
// largest magnitude error against the analog stage over the 0.5-80 Hz band of the standards
// (chosen at construction over a grid of design frequencies):
//  - "bilinear": the bilinear transform pre-warped at the design frequency;
//  - "matched": poles mapped exactly (z = exp(sT)), numerator set so that |H| matches the
//    analog stage at 0 Hz, at the design frequency and at an upper frequency (80 Hz, 120 Hz or
//    Nyquist) (after M. Vicanek, "Matched second order digital filters", 2016, who matches at
//    0 Hz, the pole frequency and Nyquist).
// Filtering is a cascade of biquads (transposed direct form II).
//
// Start-up: the filter starts from a zero state, i.e. it assumes the input was zero before the
// first sample. Every simulation starts at static equilibrium with zero acceleration, so this is
// exact there. A signal that does not start at zero sees a step at t = 0; the transient of the
// 0.4 Hz band-limiting high-pass decays as exp(-t / 0.56 s) (below 1e-4 after about 5 s), and a
// criteria window can exclude such a lead-in (ComputeCriteria filters the whole history and only
// measures the window's samples).
#include <complex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vsopt::model {

// H(s) = (b[0] s^2 + b[1] s + b[2]) / (a[0] s^2 + a[1] s + a[2]), s in rad/s. First-order stages
// have b[0] = a[0] = 0.
struct AnalogStage {
  double b[3];
  double a[3];
  std::complex<double> Response(double f_hz) const;
};

enum class Weighting { kWk, kWd, kWe, kWb };
std::string_view WeightingName(Weighting weighting);  // "Wk", "Wd", "We", "Wb"

class WeightingFilter {
 public:
  static constexpr double kDefaultSampleRateHz = 1000.0;
  // Lowest sample rate accepted: docs/criteria.md requires >= 1 kHz for the 100 Hz band limit.
  static constexpr double kMinSampleRateHz = 1000.0;
  // Band over which the pre-warping is optimised and the standards tabulate (Hz).
  static constexpr double kBandLowHz = 0.5;
  static constexpr double kBandHighHz = 80.0;

  // The standard weightings; throws std::invalid_argument for sample_rate_hz < 1 kHz.
  static WeightingFilter Make(Weighting weighting, double sample_rate_hz = kDefaultSampleRateHz);
  static WeightingFilter Wk(double sample_rate_hz = kDefaultSampleRateHz) {
    return Make(Weighting::kWk, sample_rate_hz);
  }
  static WeightingFilter Wd(double sample_rate_hz = kDefaultSampleRateHz) {
    return Make(Weighting::kWd, sample_rate_hz);
  }
  static WeightingFilter We(double sample_rate_hz = kDefaultSampleRateHz) {
    return Make(Weighting::kWe, sample_rate_hz);
  }
  static WeightingFilter Wb(double sample_rate_hz = kDefaultSampleRateHz) {
    return Make(Weighting::kWb, sample_rate_hz);
  }

  // Any cascade of analog stages times gain (used for absorbed power).
  WeightingFilter(std::string name, std::vector<AnalogStage> stages, double gain,
                  double sample_rate_hz = kDefaultSampleRateHz);

  // The analog (continuous) weighting at f_hz: gain * product of the stages. This is the
  // transfer function for closed-form variance integrals (integral of |W|^2 S(f) df).
  std::complex<double> AnalogResponse(double f_hz) const;
  // The frequency response of the digital filter actually applied, at f_hz < sample_rate / 2.
  std::complex<double> DigitalResponse(double f_hz) const;

  // Filters input into output (same length; output may alias input), from a zero state.
  // No allocation.
  void Filter(std::span<const double> input, std::span<double> output) const;
  std::vector<double> Filter(std::span<const double> input) const;

  const std::string& name() const { return name_; }
  const std::vector<AnalogStage>& analog_stages() const { return stages_; }
  double gain() const { return gain_; }
  double sample_rate_hz() const { return sample_rate_hz_; }
  // How each stage was discretised.
  struct StageDesign {
    std::string method;   // "bilinear" or "matched"
    double frequency_hz;  // pre-warp or matching frequency
  };
  const std::vector<StageDesign>& stage_designs() const { return designs_; }
  // Stage `stage`'s largest relative magnitude error over the band, max over 0.5-80 Hz of
  // | |Hd|/|Ha| - 1 |: computed when asked (89 frequencies; a run never needs it).
  double StageBandError(std::size_t stage) const;

  // The digital cascade Filter applies: per stage, in transposed direct form II from a zero
  // state, out = b0 v + s1, s1 = b1 v - a1 out + s2, s2 = b2 v - a2 out; the output is gain times
  // the last stage's (streaming criteria run the same recurrence sample by sample).
  struct Biquad {  // y = b0 x + b1 x1 + b2 x2 - a1 y1 - a2 y2
    double b0, b1, b2, a1, a2;
  };
  const std::vector<Biquad>& biquads() const { return biquads_; }

  // Which design a stage gets: method 0 bilinear, 1..3 matched with the upper matching frequency
  // at 80 Hz, 120 Hz or Nyquist; candidate c of the 96 log-spaced design frequencies from 0.1 Hz
  // to 0.4 fs. method < 0: none has a digital form.
  struct DesignChoice {
    int method;
    int candidate;
  };
  // The search over every candidate (what the constructor does for a stage it has no table entry
  // for): the smallest largest band error.
  static DesignChoice SearchDesign(const AnalogStage& stage, double sample_rate_hz);
  // The search's result for the stages of the standard weightings and absorbed power at 1 and
  // 2 kHz, tabulated so that building them costs no search (tests check it against the search).
  enum class StandardCascade { kWk, kWd, kWe, kWb, kAbsorbedPower };
  struct TabulatedChoice {
    StandardCascade cascade;
    int stage;
    double sample_rate_hz;
    DesignChoice choice;
  };
  static std::span<const TabulatedChoice> TabulatedChoices();
  static std::vector<AnalogStage> StandardStages(StandardCascade cascade);

 private:
  static Biquad Bilinear(const AnalogStage& stage, double prewarp_hz, double sample_rate_hz);
  // false when the magnitude match has no real solution at this frequency.
  static bool Matched(const AnalogStage& stage, double match_hz, double high_hz,
                      double sample_rate_hz, Biquad* out);
  static std::complex<double> BiquadResponse(const Biquad& q, double f_hz, double sample_rate_hz);
  static std::optional<DesignChoice> TabulatedDesign(const AnalogStage& stage,
                                                     double sample_rate_hz);
  // The candidate's biquad (false when the matched form has no real solution there).
  static bool DesignCandidate(const AnalogStage& stage, double sample_rate_hz, DesignChoice choice,
                              Biquad* q, double* design_hz);
  static double BandError(const AnalogStage& stage, const Biquad& q, double sample_rate_hz);
  static void FilterCascade(const Biquad* biquads, std::size_t n_stages, double gain,
                            const double* x, double* y, std::size_t n);

  std::string name_;
  std::vector<AnalogStage> stages_;
  double gain_;
  double sample_rate_hz_;
  std::vector<StageDesign> designs_;
  std::vector<Biquad> biquads_;
};

}  // namespace vsopt::model
