// Frequency weightings against the tables of the standards, and the digital filters against
// their analog form and against sinusoids of known amplitude.
#include "model/weighting.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "model/comfort_measures.hpp"

namespace vsopt::model {
namespace {

// One-third-octave centre frequencies 0.5-80 Hz (ISO 2631-1:1997 Tables 3 and 4).
const std::vector<double> kBandHz = {0.5,  0.63, 0.8,  1.0,  1.25, 1.6,  2.0,  2.5,
                                     3.15, 4.0,  5.0,  6.3,  8.0,  10.0, 12.5, 16.0,
                                     20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0};
// ISO 2631-1:1997 Table 3 (Wk, Wd) and Table 4 (We), factors x 1000, as transcribed in a public
// whole-body-vibration analysis tool ("ISO2631Analyzer", Python; Wk identical in a second public
// transcription, wbv_shock_logger.py). The check values of docs/criteria.md, |Wk| at 1, 4, 8, 16 Hz
// (0.482, 0.967, 1.036, 0.768) are entries of this table.
const std::vector<double> kWkTable = {418,  459, 477, 482, 484, 494, 531, 631, 804, 967, 1039, 1054,
                                      1036, 988, 902, 768, 636, 513, 405, 314, 246, 186, 132};
const std::vector<double> kWdTable = {853, 944,  992,  1011, 1008, 968,  890, 776,
                                      642, 512,  409,  323,  253,  212,  161, 125,
                                      100, 80.0, 63.2, 49.4, 38.8, 29.5, 21.1};
const std::vector<double> kWeTable = {862,  939,  941,  880,  772,  632,  512,  409,
                                      323,  253,  202,  160,  125,  100,  80.1, 62.5,
                                      50.0, 39.9, 31.6, 24.7, 19.4, 14.8, 10.5};

// Tolerance: ISO 8041 gives the instrument tolerance on a frequency weighting as +-1 dB over the
// nominal band (taken here as the standards' tolerance, factor 10^(1/20)). The realisation of
// the exact analog form is expected to be much closer: the table is rounded to three figures, so
// each entry is also checked to 1 % (kRoundingTolerance), except where noted.
const double kOneDb = std::pow(10.0, 1.0 / 20.0);
constexpr double kRoundingTolerance = 0.01;

struct Deviation {
  double largest = 0.0;
  double at_hz = 0.0;
};

Deviation CheckAgainstTable(const WeightingFilter& w, const std::vector<double>& table,
                            bool digital, double skip_tight_at_hz = -1.0) {
  Deviation d;
  for (std::size_t i = 0; i < kBandHz.size(); ++i) {
    const double f = kBandHz[i];
    const double expected = table[i] / 1000.0;
    const double got = std::abs(digital ? w.DigitalResponse(f) : w.AnalogResponse(f));
    const double ratio = got / expected;
    EXPECT_LT(ratio, kOneDb) << w.name() << " at " << f << " Hz";
    EXPECT_GT(ratio, 1.0 / kOneDb) << w.name() << " at " << f << " Hz";
    if (f != skip_tight_at_hz) {
      EXPECT_NEAR(ratio, 1.0, kRoundingTolerance) << w.name() << " at " << f << " Hz";
    }
    if (std::abs(ratio - 1.0) > d.largest) d = {std::abs(ratio - 1.0), f};
  }
  return d;
}

void Report(const std::string& what, const Deviation& d) {
  std::cout << "[ deviation ] " << what << ": largest " << 100.0 * d.largest << " % at " << d.at_hz
            << " Hz\n";
}

TEST(WeightingTest, WkMatchesIso2631Table3AnalogAndDigital) {
  const WeightingFilter wk = WeightingFilter::Wk(1000.0);
  Report("Wk analog vs ISO 2631-1 Table 3", CheckAgainstTable(wk, kWkTable, false));
  Report("Wk digital 1 kHz vs ISO 2631-1 Table 3", CheckAgainstTable(wk, kWkTable, true));
  // docs/criteria.md check values.
  EXPECT_NEAR(std::abs(wk.AnalogResponse(1.0)), 0.482, 0.0015);
  EXPECT_NEAR(std::abs(wk.AnalogResponse(4.0)), 0.967, 0.0015);
  EXPECT_NEAR(std::abs(wk.AnalogResponse(8.0)), 1.036, 0.0015);
  EXPECT_NEAR(std::abs(wk.AnalogResponse(16.0)), 0.768, 0.0015);
}

TEST(WeightingTest, WdMatchesIso2631Table3AnalogAndDigital) {
  const WeightingFilter wd = WeightingFilter::Wd(1000.0);
  // The 10 Hz entry of the transcription (212) is 5 % above the exact form (0.2017) while its
  // neighbours agree to 0.3 %: a transcription or print error; it is held to +-1 dB only.
  Report("Wd analog vs ISO 2631-1 Table 3", CheckAgainstTable(wd, kWdTable, false, 10.0));
  Report("Wd digital 1 kHz vs ISO 2631-1 Table 3", CheckAgainstTable(wd, kWdTable, true, 10.0));
}

TEST(WeightingTest, WeMatchesIso2631Table4AnalogAndDigital) {
  const WeightingFilter we = WeightingFilter::We(1000.0);
  Report("We analog vs ISO 2631-1 Table 4", CheckAgainstTable(we, kWeTable, false));
  Report("We digital 1 kHz vs ISO 2631-1 Table 4", CheckAgainstTable(we, kWeTable, true));
}

TEST(WeightingTest, ReferenceValuesAt100RadPerSecond) {
  // ISO 8041 reference values of each weighting at 100 rad/s (15.915 Hz), as listed by ZETLAB
  // (zetlab.com/en/shop/virtual-devices/frequency-weighting-functions): Wb 0.8126, Wd 0.1261,
  // We 0.06287. This is the one tabulated Wb value found; it checks the 1.024 normalisation
  // (mixing BS 6841's 0.4 with the normalised step would be 2.56x off).
  const double f = 100.0 / (2.0 * std::numbers::pi);
  for (bool digital : {false, true}) {
    auto mag = [&](const WeightingFilter& w) {
      return std::abs(digital ? w.DigitalResponse(f) : w.AnalogResponse(f));
    };
    EXPECT_NEAR(mag(WeightingFilter::Wb()) / 0.8126, 1.0, 2e-4);
    EXPECT_NEAR(mag(WeightingFilter::Wd()) / 0.1261, 1.0, 5e-4);
    EXPECT_NEAR(mag(WeightingFilter::We()) / 0.06287, 1.0, 2e-4);
  }
}

TEST(WeightingTest, WbFollowsBs6841Asymptotes) {
  // BS 6841:1987 defines Wb by straight-line asymptotes: 0.4 (0.5-2 Hz), f/5 (2-5 Hz), 1 (5-16 Hz),
  // 16/f (16-80 Hz). The realisable filter rounds the corners; away from the corners (including the
  // 0.4 and 100 Hz band limits; more than a third octave) it stays within +-1 dB of the asymptotes,
  // and everywhere within +-2 dB.
  const WeightingFilter wb = WeightingFilter::Wb(1000.0);
  double largest_db = 0.0, at = 0.0;
  for (double f : kBandHz) {
    const double asymptote = f <= 2.0 ? 0.4 : f <= 5.0 ? f / 5.0 : f <= 16.0 ? 1.0 : 16.0 / f;
    for (bool digital : {false, true}) {
      const double got = std::abs(digital ? wb.DigitalResponse(f) : wb.AnalogResponse(f));
      const double db = 20.0 * std::log10(got / asymptote);
      const bool corner = std::abs(std::log2(f / 2.0)) < 0.4 ||
                          std::abs(std::log2(f / 5.0)) < 0.4 ||
                          std::abs(std::log2(f / 16.0)) < 0.4 || f < 0.7 || f > 60.0;
      EXPECT_LT(std::abs(db), corner ? 2.0 : 1.0) << "Wb at " << f << " Hz";
      if (std::abs(db) > largest_db) largest_db = std::abs(db), at = f;
    }
  }
  std::cout << "[ deviation ] Wb vs BS 6841 asymptotes: largest " << largest_db << " dB at " << at
            << " Hz\n";
}

TEST(WeightingTest, DigitalFollowsAnalogAcrossTheBand) {
  for (double rate : {1000.0, 2000.0}) {
    for (Weighting kind : {Weighting::kWk, Weighting::kWd, Weighting::kWe, Weighting::kWb}) {
      const WeightingFilter w = WeightingFilter::Make(kind, rate);
      double largest = 0.0;
      for (double f = 0.5; f <= 80.0; f *= 1.05) {
        largest = std::max(
            largest,
            std::abs(std::abs(w.DigitalResponse(f)) / std::abs(w.AnalogResponse(f)) - 1.0));
      }
      EXPECT_LT(largest, 2e-4) << w.name() << " at " << rate << " Hz";
      std::cout << "[ deviation ] " << w.name() << " digital at " << rate
                << " Hz vs analog, 0.5-80 Hz: " << largest << "\n";
    }
  }
}

TEST(WeightingTest, SinusoidWeightedRmsIsAmplitudeTimesGainOverRoot2) {
  constexpr double kRate = 1000.0, kDt = 1.0 / kRate, kAmplitude = 1.3;
  for (Weighting kind : {Weighting::kWk, Weighting::kWd, Weighting::kWe, Weighting::kWb}) {
    const WeightingFilter w = WeightingFilter::Make(kind, kRate);
    for (double f : {0.8, 2.0, 4.0, 8.0, 16.0, 40.0}) {
      // 20 s from rest; the first 10 s hold the start-up transient of the 0.4 Hz high-pass
      // (time constant 0.56 s). Measured over the last 10 s (whole cycles).
      const int n = 20001;
      std::vector<double> x(n);
      for (int i = 0; i < n; ++i)
        x[i] = kAmplitude * std::sin(2.0 * std::numbers::pi * f * i * kDt);
      const std::vector<double> y = w.Filter(x);
      const std::span<const double> tail(y.data() + 10000, 10001);
      const double expected = kAmplitude * std::abs(w.AnalogResponse(f)) / std::sqrt(2.0);
      EXPECT_NEAR(Rms(tail, kDt) / expected, 1.0, 5e-4) << w.name() << " at " << f << " Hz";
    }
  }
}

TEST(WeightingTest, ZeroStateAndInPlaceFiltering) {
  const WeightingFilter wk = WeightingFilter::Wk();
  std::vector<double> x(3000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::sin(0.05 * static_cast<double>(i));
  const std::vector<double> y = wk.Filter(x);
  // First output sample of a zero-state filter is the direct-feedthrough term only: |y0| << |x1|.
  EXPECT_EQ(y[0], 0.0);  // x[0] = 0
  std::vector<double> z = x;
  wk.Filter(z, z);  // output may alias input
  for (std::size_t i = 0; i < x.size(); ++i) ASSERT_DOUBLE_EQ(z[i], y[i]);
}

// The designs tabulated for 1 and 2 kHz (so that building a filter costs no search) are the
// search's own: every entry, every standard stage at both rates.
TEST(WeightingTest, TabulatedDesignsAreTheSearchsResults) {
  std::size_t checked = 0;
  for (const WeightingFilter::TabulatedChoice& t : WeightingFilter::TabulatedChoices()) {
    const std::vector<AnalogStage> stages = WeightingFilter::StandardStages(t.cascade);
    const WeightingFilter::DesignChoice searched = WeightingFilter::SearchDesign(
        stages.at(static_cast<std::size_t>(t.stage)), t.sample_rate_hz);
    EXPECT_EQ(searched.method, t.choice.method) << static_cast<int>(t.cascade) << " " << t.stage;
    EXPECT_EQ(searched.candidate, t.choice.candidate)
        << static_cast<int>(t.cascade) << " " << t.stage;
    ++checked;
  }
  // Wk 4, Wd 3, We 3, Wb 4, absorbed power 2 stages, at two rates.
  EXPECT_EQ(checked, 2u * (4 + 3 + 3 + 4 + 2));
  // Off the table the constructor searches: the same filter design at a rate near 1 kHz.
  const WeightingFilter off = WeightingFilter::Wk(1000.5);
  const WeightingFilter on = WeightingFilter::Wk(1000.0);
  ASSERT_EQ(off.stage_designs().size(), on.stage_designs().size());
  double largest = 0.0;
  for (std::size_t i = 0; i < on.stage_designs().size(); ++i) {
    EXPECT_EQ(on.stage_designs()[i].method, off.stage_designs()[i].method);
    EXPECT_NEAR(on.StageBandError(i), off.StageBandError(i), 1e-4);
    // Each stage within 0.1 % of its analog magnitude over the band (Wk at 1 kHz: 1e-11 to 2e-5).
    EXPECT_LT(on.StageBandError(i), 1e-3) << "stage " << i;
    largest = std::max(largest, on.StageBandError(i));
  }
  EXPECT_GT(largest, 1e-7);  // a real discretisation error, not a zero
}

TEST(WeightingTest, RejectsSampleRatesBelow1kHz) {
  EXPECT_THROW(WeightingFilter::Wk(500.0), std::invalid_argument);
  EXPECT_THROW(WeightingFilter::Wb(0.0), std::invalid_argument);
  EXPECT_NO_THROW(WeightingFilter::We(1000.0));
  const WeightingFilter wk = WeightingFilter::Wk();
  std::vector<double> in(10), out(9);
  EXPECT_THROW(wk.Filter(in, out), std::invalid_argument);
}

}  // namespace
}  // namespace vsopt::model
