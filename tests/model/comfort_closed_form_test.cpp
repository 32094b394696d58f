// Weighted comfort criteria against closed forms (issue 3): the linear 2-axle test vehicle
// (I = m a b: two exact quarter cars) on an ISO 8608 w = 2 road (white road velocity). The
// expected frequency-weighted variance of the body acceleration over an axle is
//   var(a_w) = integral over f of |W(f)|^2 |H_a(f)|^2 S_v(f) df,
// with S_v = 4 pi^2 Gd(n0) n0^2 V the one-sided road-velocity PSD and H_a the quarter car's
// body-acceleration response to road velocity. The quadrature is first checked against the
// unweighted closed form of docs/model.md with W = 1; then ComputeCriteria's Wk- and Wb-weighted
// RMS of the driver acceleration (driver seat over the front axle) and the weighting filters on the
// rear body point are checked against it.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <numbers>
#include <vector>

#include "model/criteria.hpp"
#include "model/road_generators.hpp"
#include "model/simulation.hpp"
#include "model/weighting.hpp"
#include "model_test_util.hpp"

namespace vsopt::model {
namespace {

constexpr double kPi = std::numbers::pi;

// model/vehicles/linear_2axle.toml with the driver seat over the front axle (x = a = 1.2 m), so
// that the driver acceleration z'' + x_d theta'' is the front quarter car's body acceleration.
Vehicle DriverOverFrontAxle() {
  Vehicle v = testing::Shipped("linear_2axle");
  v.driver_x_m = v.axles[0].x_m;
  return v;
}

struct QuarterCar {
  double ms, mu, k, c, kt;
};

// Body acceleration per unit road velocity. With D(s) = (ms s^2 + c s + k)(mu s^2 + c s + k +
// kt) - (c s + k)^2, the body displacement per road displacement is kt (c s + k) / D(s); the
// body acceleration is s^2 times that, the road velocity s times the road displacement, so
// H_a(s) = s kt (c s + k) / D(s).
std::complex<double> BodyAccelerationPerRoadVelocity(const QuarterCar& q, double f_hz) {
  const std::complex<double> s(0.0, 2.0 * kPi * f_hz);
  const auto d = (q.ms * s * s + q.c * s + q.k) * (q.mu * s * s + q.c * s + q.k + q.kt) -
                 (q.c * s + q.k) * (q.c * s + q.k);
  return s * q.kt * (q.c * s + q.k) / d;
}

// One-sided road-velocity PSD of Gd(n) = Gd(n0) (n / n0)^-2 at speed V (m^2/s^2/Hz).
double RoadVelocityPsd(double gd0, double speed) {
  return 4.0 * kPi * kPi * gd0 * kIso8608N0 * kIso8608N0 * speed;
}

// Simpson's rule for integral over [f0, f1] of |W(f)|^2 |H_a(f)|^2 S_v df. 2e5 intervals: with
// resonances of width >= 0.1 Hz and a step below 5e-4 Hz the quadrature error is < 1e-8.
double WeightedVariance(const QuarterCar& q, const std::function<double(double)>& w2, double gd0,
                        double speed, double f0, double f1) {
  const int n = 200000;
  const double h = (f1 - f0) / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double f = f0 + i * h;
    const double weight = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += weight * w2(f) * std::norm(BodyAccelerationPerRoadVelocity(q, f));
  }
  return sum * h / 3.0 * RoadVelocityPsd(gd0, speed);
}

// docs/model.md: q = 2 pi^2 Gd(n0) n0^2 V, var(a) = q (kt c^2 + M k^2) / (2 c ms^2).
double ClosedFormAccelerationVariance(const QuarterCar& q, double gd0, double speed) {
  const double intensity = 2.0 * kPi * kPi * gd0 * kIso8608N0 * kIso8608N0 * speed;
  return intensity * (q.kt * q.c * q.c + (q.ms + q.mu) * q.k * q.k) / (2.0 * q.c * q.ms * q.ms);
}

double One(double) { return 1.0; }

QuarterCar QuarterCarOf(const Vehicle& v, int k) {
  const Axle& a = v.axles[k];
  const double length = v.axles[0].x_m - v.axles[1].x_m;
  // Front carries m b / (a + b), rear m a / (a + b).
  const double share = (k == 0 ? -v.axles[1].x_m : v.axles[0].x_m) / length;
  return {v.body_mass_kg * share, a.unsprung_mass_kg, a.spring.Slope(0.0), a.damper.Slope(0.0),
          a.tyre.force.Slope(0.01)};
}

TEST(ComfortClosedForm, UnweightedQuadratureMatchesTheClosedForm) {
  // Over [0, 2 kHz] (the tail beyond is below 1e-6 of the variance: |H_a|^2 falls as f^-2
  // above wheel hop) the W = 1 integral is docs/model.md's closed form.
  const Vehicle v = DriverOverFrontAxle();
  for (int k = 0; k < 2; ++k) {
    const QuarterCar q = QuarterCarOf(v, k);
    EXPECT_NEAR(WeightedVariance(q, One, 256e-6, 10.0, 0.0, 2000.0) /
                    ClosedFormAccelerationVariance(q, 256e-6, 10.0),
                1.0, 1e-4)
        << "axle " << k + 1;
  }
}

TEST(ComfortClosedForm, WeightedRmsOfTheLinearVehicleMatchesTheWeightedIntegral) {
  const Vehicle v = DriverOverFrontAxle();
  ASSERT_DOUBLE_EQ(v.driver_x_m, v.axles[0].x_m);
  ASSERT_NEAR(v.pitch_inertia_kg_m2, v.body_mass_kg * v.axles[0].x_m * -v.axles[1].x_m, 1e-9);

  // As linear_limit_test: the ISO synthesis has deterministic amplitudes sqrt(2 Gd(n_k) dn) and
  // is periodic over its length, so two periods are driven, the first absorbs the vehicle's start
  // transient and the filters' (the 0.4 Hz high-pass decays as exp(-t / 0.56 s): nothing left
  // after 50 s), and the mean square over exactly one period of the second is the discrete
  // spectrum's variance with no statistical error of a finite record.
  const double gd0 = 256e-6, speed = 10.0;
  Iso8608Spec spec;
  spec.gd_n0_m3 = gd0;
  spec.waviness = 2.0;
  spec.length_m = 500.0;
  spec.seed = 7;
  const testing::TwoPeriodRoad two = testing::MakeTwoPeriodIso8608(spec);
  const RoadProfile& road = two.road;
  const double period_s = two.period_m / speed;  // 50 s
  SimulationOptions options;
  options.duration_s = 2.0 * period_s;
  const Response r = Simulate(v, road, speed, options);
  ASSERT_EQ(r.samples(), 100001u);
  for (const AxleResponse& a : r.axles) {
    for (double f : a.tyre_force) ASSERT_GT(f, 0.0) << "lift-off: not linear";
  }
  const Criteria c = ComputeCriteria(r, {period_s, 2.0 * period_s});
  const double rate = 1.0 / r.output_dt_s;
  const WeightingFilter wk = WeightingFilter::Wk(rate), wb = WeightingFilter::Wb(rate);
  auto analog2 = [](const WeightingFilter& w) {
    return [&w](double f) { return std::norm(w.AnalogResponse(f)); };
  };
  auto digital2 = [](const WeightingFilter& w) {
    return [&w](double f) { return std::norm(w.DigitalResponse(f)); };
  };

  // The road holds only n in [0.01, 10] cycles/m, i.e. f in [0.1, 100] Hz at 10 m/s.
  const double f0 = spec.n_min * speed, f1 = spec.n_max * speed;
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(k == 0 ? "front (driver, ComputeCriteria)" : "rear (body point, filters)");
    const QuarterCar q = QuarterCarOf(v, k);
    const double expected_plain = WeightedVariance(q, One, gd0, speed, f0, f1);
    const double expected_wk = WeightedVariance(q, analog2(wk), gd0, speed, f0, f1);
    const double expected_wb = WeightedVariance(q, analog2(wb), gd0, speed, f0, f1);
    const double digital_wk = WeightedVariance(q, digital2(wk), gd0, speed, f0, f1);
    const double digital_wb = WeightedVariance(q, digital2(wb), gd0, speed, f0, f1);
    // The weighting matters here (body bounce near 1 Hz where |Wk| ~ 0.5): a test with W = 1
    // would not pass in its place.
    ASSERT_LT(expected_wk, 0.8 * expected_plain);

    double plain = 0.0, a_wk = 0.0, a_wb = 0.0;
    if (k == 0) {
      plain = c.Get("rms_driver_acceleration");
      a_wk = c.Get("wk_rms_driver_acceleration");
      a_wb = c.Get("wb_rms_driver_acceleration");
    } else {
      // The rear body point z'' + x_k theta'', weighted by the same filters over the whole run.
      std::vector<double> point(r.samples());
      for (std::size_t i = 0; i < r.samples(); ++i) {
        point[i] = r.body_acceleration[i] + v.axles[k].x_m * r.pitch_acceleration[i];
      }
      const std::vector<double> w_k = wk.Filter(point), w_b = wb.Filter(point);
      const std::size_t start = r.samples() / 2;
      plain = testing::Rms(point, start);
      a_wk = testing::Rms(w_k, start);
      a_wb = testing::Rms(w_b, start);
    }
    std::printf(
        "axle %d: rms %.5f vs %.5f; Wk %.5f vs %.5f (digital %.5f); Wb %.5f vs %.5f "
        "(digital %.5f)\n",
        k + 1, plain, std::sqrt(expected_plain), a_wk, std::sqrt(expected_wk),
        std::sqrt(digital_wk), a_wb, std::sqrt(expected_wb), std::sqrt(digital_wb));
    // Tolerance 0.2 % on the RMS. There is no statistical error (see above); what remains is
    // the discrete spectrum (0.02 Hz lines) vs the integral, RK4 at 1 ms and the road's linear
    // interpolation between 1 cm samples (about 0.03 % together here), and for the analog
    // weighting also the digital filter's deviation from it (below 0.01 % on this spectrum: the
    // filters are designed for the 0.5-80 Hz band, and the energy lies in 1-15 Hz). 0.2 % still
    // tells Wk from Wb (3 % apart here) and catches a gain or stage error of either.
    EXPECT_NEAR(plain / std::sqrt(expected_plain), 1.0, 2e-3);
    EXPECT_NEAR(a_wk / std::sqrt(digital_wk), 1.0, 2e-3);
    EXPECT_NEAR(a_wb / std::sqrt(digital_wb), 1.0, 2e-3);
    EXPECT_NEAR(a_wk / std::sqrt(expected_wk), 1.0, 2e-3);
    EXPECT_NEAR(a_wb / std::sqrt(expected_wb), 1.0, 2e-3);
  }
}

}  // namespace
}  // namespace vsopt::model
