// Comfort measures against closed forms, absorbed power against its analog form, and
// ComputeCriteria on hand-made Responses.
#include "model/criteria.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "model/absorbed_power.hpp"
#include "model/comfort_measures.hpp"
#include "model/weighting.hpp"

namespace vsopt::model {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRate = 1000.0, kDt = 1.0 / kRate;

std::vector<double> Sine(double amplitude, double f_hz, int n, double dt = kDt) {
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = amplitude * std::sin(2.0 * kPi * f_hz * i * dt);
  return x;
}

TEST(ComfortMeasuresTest, RmsAndVdvOfSinusoidMatchClosedForms) {
  // T = 4 s of 5 Hz (20 whole cycles), n = T/dt + 1 samples spanning [0, T].
  const double a = 2.5, t = 4.0;
  const std::vector<double> x = Sine(a, 5.0, 4001);
  EXPECT_NEAR(Rms(x, kDt), a / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(Vdv(x, kDt), a * std::pow(3.0 * t / 8.0, 0.25), 1e-12);
  EXPECT_NEAR(CrestFactor(x, kDt), std::sqrt(2.0), 1e-9);  // a sample sits on each crest
  EXPECT_DOUBLE_EQ(MaxAbs(x), a);
  EXPECT_THROW(Rms(std::vector<double>{}, kDt), std::invalid_argument);
  EXPECT_THROW(Vdv(x, 0.0), std::invalid_argument);
}

TEST(ComfortMeasuresTest, MtvvOfBurstMatchesClosedForm) {
  // Zero except a burst of amplitude a lasting d (whole cycles of 10 Hz).
  const double a = 3.0;
  for (double d : {0.5, 2.0}) {
    std::vector<double> x(5000, 0.0);
    const int start = 1200, len = static_cast<int>(std::lround(d * kRate));
    for (int i = 0; i < len; ++i) x[start + i] = a * std::sin(2.0 * kPi * 10.0 * i * kDt);
    // A 1 s window holding min(d, 1 s) of the burst: a/sqrt2 * sqrt(min(d, 1)/1 s).
    const double expected = a / std::sqrt(2.0) * std::sqrt(std::min(d, 1.0));
    EXPECT_NEAR(Mtvv(x, kDt, 1.0), expected, 1e-9) << "burst of " << d << " s";
  }
  // Shorter than the window: the RMS of the whole signal.
  const std::vector<double> short_signal = Sine(1.0, 10.0, 301);
  EXPECT_DOUBLE_EQ(Mtvv(short_signal, kDt, 1.0), Rms(short_signal, kDt));
}

TEST(AbsorbedPowerTest, SinusoidAt4p5HzMatchesAnalogForm) {
  // Project Chrono's H(s) = 14.5 s (s + 44) / ((s + 63)(s^2 + 24 s + 750)), input ft/s^2,
  // evaluated here independently of the filter.
  const double f = 4.5;
  const std::complex<double> s(0.0, 2.0 * kPi * f);
  const double h = std::abs(14.5 * s * (s + 44.0) / ((s + 63.0) * (s * s + 24.0 * s + 750.0)));
  const double rms_mps2 = 1.7, amplitude_mps2 = rms_mps2 * std::sqrt(2.0);
  const double amplitude_ft = amplitude_mps2 / 0.3048;
  const double expected_w = h * h * amplitude_ft * amplitude_ft / 2.0;
  // docs/criteria.md: about 6 W at 1.7 m/s^2 RMS near 4-5 Hz.
  EXPECT_GT(expected_w, 5.5);
  EXPECT_LT(expected_w, 7.0);

  const WeightingFilter ap = AbsorbedPowerFilter(kRate);
  EXPECT_NEAR(std::abs(ap.AnalogResponse(f)), h / 0.3048, 1e-12 * h);
  // 12 s from rest; measured over the last 6 s (27 whole cycles) after the transient.
  const std::vector<double> x = Sine(amplitude_mps2, f, 12001);
  const std::vector<double> y = ap.Filter(x);
  const std::span<const double> tail(y.data() + 6000, 6001);
  EXPECT_NEAR(MeanSquare(tail, kDt) / expected_w, 1.0, 1e-3);
}

// A 3-axle Response at 1 kHz over [0, 10] s with known signals.
Response MakeResponse() {
  const int n = 10001;
  Response r;
  r.dt_s = r.output_dt_s = kDt;
  r.speed_mps = 10.0;
  r.tyre_models = "point,point,point";
  r.time.resize(n);
  for (int i = 0; i < n; ++i) r.time[i] = i * kDt;
  r.driver_acceleration = Sine(1.2, 4.0, n);
  r.body_displacement.assign(n, 0.0);
  r.body_pitch.assign(n, 0.0);
  r.body_acceleration = Sine(0.8, 2.0, n);
  r.pitch_acceleration = Sine(0.3, 1.0, n);
  r.static_tyre_force = {40000.0, 35000.0, 30000.0};
  r.static_suspension_deflection = {0.10, 0.09, 0.08};
  r.static_suspension_force = {38000.0, 33000.0, 28000.0};
  for (int k = 0; k < 3; ++k) {
    AxleResponse a;
    a.tyre_force.assign(n, r.static_tyre_force[k]);
    a.tyre_deflection.assign(n, 0.05);
    a.suspension_deflection.assign(n, r.static_suspension_deflection[k]);
    a.suspension_velocity.assign(n, 0.0);
    a.suspension_force.assign(n, r.static_suspension_force[k]);
    a.bump_stop_force.assign(n, 0.0);
    a.wheel_travel.assign(n, 0.0);
    a.road_height.assign(n, 0.0);
    r.axles.push_back(a);
  }
  // Axle 2 (middle) off the ground over [2, 3) s, axle 3 over [2.5, 3.5) s: any wheel
  // off over [2, 3.5) s = 1500 samples. Peak tyre forces: axle 1 90 kN at 6 s, axle 3 120 kN.
  for (int i = 2000; i < 3000; ++i) r.axles[1].tyre_force[i] = 0.0;
  for (int i = 2500; i < 3500; ++i) r.axles[2].tyre_force[i] = 0.0;
  r.axles[0].tyre_force[6000] = 90000.0;
  r.axles[2].tyre_force[7000] = 120000.0;
  // Bump stops: axle 1 over [5, 5.2) s (compression 0.16 m at its peak), axle 2 over
  // [5.1, 5.4) s: any stop over [5, 5.4) s = 400 samples. Axle 3 extends to 0.02 m at 8 s.
  for (int i = 5000; i < 5200; ++i) r.axles[0].bump_stop_force[i] = 5000.0;
  for (int i = 5100; i < 5400; ++i) r.axles[1].bump_stop_force[i] = 3000.0;
  r.axles[0].suspension_deflection[5100] = 0.16;
  r.axles[2].suspension_deflection[8000] = 0.02;
  // Tyres: 0.05 m static; axle 2 bottoms to 0.09 m at 7.5 s.
  r.axles[1].tyre_deflection[7500] = 0.09;
  return r;
}

TEST(CriteriaTest, CatalogueOrderNamesAndPerAxleEntries) {
  const std::vector<CriterionInfo> c3 = CriteriaCatalogue(3);
  const std::vector<CriterionInfo> c2 = CriteriaCatalogue(2);
  EXPECT_EQ(c3.size(), c2.size() + 2);  // max_tyre_force_axle_k, max_suspension_compression_axle_k
  for (const char* required :
       {"rms_driver_acceleration", "wk_rms_driver_acceleration", "wb_rms_driver_acceleration",
        "vdv_driver", "absorbed_power_driver", "max_abs_driver_acceleration",
        "rms_pitch_acceleration", "max_tyre_force", "tyre_lift_off_fraction",
        "max_suspension_compression", "bump_stop_contact_fraction", "max_tyre_force_axle_3"}) {
    int found = 0;
    for (const CriterionInfo& info : c3) {
      found += info.name == required;
      EXPECT_FALSE(info.unit.empty());
      EXPECT_FALSE(info.description.empty());
    }
    EXPECT_EQ(found, 1) << required;
  }
  EXPECT_THROW(CriteriaCatalogue(0), std::invalid_argument);

  const Criteria c = ComputeCriteria(MakeResponse());
  ASSERT_EQ(c.names.size(), c3.size());
  ASSERT_EQ(c.values.size(), c3.size());
  for (std::size_t i = 0; i < c3.size(); ++i) EXPECT_EQ(c.names[i], c3[i].name);
  EXPECT_FALSE(c.Find("no_such_criterion").has_value());
  EXPECT_THROW(c.Get("no_such_criterion"), std::out_of_range);
}

TEST(CriteriaTest, VehicleResponseCriteriaOnHandMadeResponse) {
  const Criteria c = ComputeCriteria(MakeResponse());
  EXPECT_DOUBLE_EQ(c.Get("max_tyre_force_axle_1"), 90000.0);
  EXPECT_DOUBLE_EQ(c.Get("max_tyre_force_axle_2"), 35000.0);
  EXPECT_DOUBLE_EQ(c.Get("max_tyre_force_axle_3"), 120000.0);
  EXPECT_DOUBLE_EQ(c.Get("max_tyre_force"), 120000.0);
  EXPECT_DOUBLE_EQ(c.Get("max_tyre_deflection"), 0.09);
  EXPECT_NEAR(c.Get("tyre_lift_off_fraction"), 1500.0 / 10001.0, 1e-15);
  EXPECT_NEAR(c.Get("bump_stop_contact_fraction"), 400.0 / 10001.0, 1e-15);
  EXPECT_DOUBLE_EQ(c.Get("max_suspension_compression"), 0.16);
  EXPECT_DOUBLE_EQ(c.Get("max_suspension_compression_axle_1"), 0.16);
  EXPECT_DOUBLE_EQ(c.Get("max_suspension_compression_axle_3"), 0.08);
  EXPECT_NEAR(c.Get("max_suspension_travel"), 0.06, 1e-15);  // both 0.16-0.10 and 0.08-0.02
  // 40 whole cycles of 4 Hz over [0, 10] s.
  EXPECT_NEAR(c.Get("rms_driver_acceleration"), 1.2 / std::sqrt(2.0), 1e-12);
  // The crests of 4 Hz fall half a sample from the nearest sample.
  EXPECT_NEAR(c.Get("max_abs_driver_acceleration"), 1.2 * std::cos(2.0 * kPi * 4.0 * 0.5 * kDt),
              1e-12);
  EXPECT_NEAR(c.Get("rms_body_acceleration"), 0.8 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(c.Get("rms_pitch_acceleration"), 0.3 / std::sqrt(2.0), 1e-12);
}

TEST(CriteriaTest, WeightedCriteriaAfterLeadInMatchAnalogGains) {
  // The window [4, 10] s excludes the start-up transient; 24 whole cycles of 4 Hz.
  const Criteria c = ComputeCriteria(MakeResponse(), {4.0, 10.0});
  const double wk = std::abs(WeightingFilter::Wk().AnalogResponse(4.0));
  const double wb = std::abs(WeightingFilter::Wb().AnalogResponse(4.0));
  const double we = std::abs(WeightingFilter::We().AnalogResponse(1.0));
  const double ap = std::abs(AbsorbedPowerFilter().AnalogResponse(4.0));
  const double aw = 1.2 * wk / std::sqrt(2.0);
  EXPECT_NEAR(c.Get("wk_rms_driver_acceleration") / aw, 1.0, 1e-3);
  EXPECT_NEAR(c.Get("wb_rms_driver_acceleration") / (1.2 * wb / std::sqrt(2.0)), 1.0, 1e-3);
  EXPECT_NEAR(c.Get("we_rms_pitch_acceleration") / (0.3 * we / std::sqrt(2.0)), 1.0, 2e-3);
  EXPECT_NEAR(c.Get("vdv_driver") / (1.2 * wk * std::pow(3.0 * 6.0 / 8.0, 0.25)), 1.0, 1e-3);
  EXPECT_NEAR(c.Get("mtvv_driver") / aw, 1.0, 1e-3);
  EXPECT_NEAR(c.Get("crest_factor_driver"), std::sqrt(2.0), 2e-3);
  EXPECT_NEAR(c.Get("absorbed_power_driver") / (ap * ap * 1.2 * 1.2 / 2.0), 1.0, 2e-3);
}

TEST(CriteriaTest, WindowSelectsAndClipsSamples) {
  const Response r = MakeResponse();
  // [2, 3] s holds samples 2000..3000: the wheel of axle 2 is off on all but sample 3000,
  // where axle 3 is off: all 1001 samples.
  EXPECT_DOUBLE_EQ(ComputeCriteria(r, {2.0, 3.0}).Get("tyre_lift_off_fraction"), 1.0);
  // [3, 4] s: samples 3000..4000, axle 3 off over 3000..3499 = 500 of 1001.
  EXPECT_NEAR(ComputeCriteria(r, {3.0, 4.0}).Get("tyre_lift_off_fraction"), 500.0 / 1001.0, 1e-15);
  // The peak of axle 1 at 6 s and axle 2's tyre bottoming at 7.5 s are outside [0, 5.5] s.
  EXPECT_DOUBLE_EQ(ComputeCriteria(r, {0.0, 5.5}).Get("max_tyre_force_axle_1"), 40000.0);
  EXPECT_DOUBLE_EQ(ComputeCriteria(r, {0.0, 5.5}).Get("max_tyre_deflection"), 0.05);
  // Clipped to the run: [-5, 50] s equals the whole run.
  const Criteria whole = ComputeCriteria(r);
  const Criteria clipped = ComputeCriteria(r, {-5.0, 50.0});
  for (std::size_t i = 0; i < whole.values.size(); ++i) {
    EXPECT_DOUBLE_EQ(clipped.values[i], whole.values[i]) << whole.names[i];
  }
  // The filters run over the whole history, from rest at t = 0; only the window is measured.
  const std::vector<double> wk = WeightingFilter::Wk().Filter(r.driver_acceleration);
  EXPECT_DOUBLE_EQ(ComputeCriteria(r, {4.0, 10.0}).Get("wk_rms_driver_acceleration"),
                   Rms(std::span<const double>(wk.data() + 4000, 6001), kDt));
  EXPECT_THROW(ComputeCriteria(r, {6.0, 5.0}), std::invalid_argument);
  EXPECT_THROW(ComputeCriteria(r, {20.0, 30.0}), std::invalid_argument);
  Response bad = r;
  bad.axles[1].tyre_force.pop_back();
  EXPECT_THROW(ComputeCriteria(bad), std::invalid_argument);
  Response slow = r;
  slow.output_dt_s = 0.002;  // 500 Hz: below the 1 kHz the weightings need
  EXPECT_THROW(ComputeCriteria(slow), std::invalid_argument);
}

}  // namespace
}  // namespace vsopt::model
