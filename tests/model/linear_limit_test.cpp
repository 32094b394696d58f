// Linear limit (docs/model.md, "Checks it passes"): a 2-axle linear vehicle with I = m a b
// decouples into two quarter cars; on an ISO 8608 w = 2 road (white road velocity) their variances
// must match the closed forms, which this test first verifies independently by integrating |H(f)|^2
// times the road-velocity PSD.
#include <gtest/gtest.h>

#include <complex>
#include <numbers>

#include "model/road_generators.hpp"
#include "model/simulation.hpp"
#include "model_test_util.hpp"

namespace vsopt::model {
namespace {

constexpr double kPi = std::numbers::pi;

struct QuarterCar {
  double ms, mu, k, c, kt;
};

// Transfer functions from road velocity: body acceleration and suspension travel (w - z).
std::complex<double> Acceleration(const QuarterCar& q, double f, bool travel) {
  const std::complex<double> s(0.0, 2.0 * kPi * f);
  const auto d = (q.ms * s * s + q.c * s + q.k) * (q.mu * s * s + q.c * s + q.k + q.kt) -
                 (q.c * s + q.k) * (q.c * s + q.k);
  const auto hz = q.kt * (q.c * s + q.k) / d;
  const auto hw = q.kt * (q.ms * s * s + q.c * s + q.k) / d;
  return travel ? (hw - hz) / s : s * hz;
}

// One-sided road-velocity PSD of Gd(n) = Gd0 (n / n0)^-2 at speed V: 4 pi^2 Gd0 n0^2 V
// (m^2/s^2/Hz).
double VelocityPsd(double gd0, double v) { return 4.0 * kPi * kPi * gd0 * 0.01 * v; }

// Simpson integration of |H|^2 G_v over [f0, f1].
double Variance(const QuarterCar& q, double gd0, double v, double f0, double f1, bool travel) {
  const int n = 200000;
  const double h = (f1 - f0) / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * std::norm(Acceleration(q, f0 + i * h, travel));
  }
  return sum * h / 3.0 * VelocityPsd(gd0, v);
}

// docs/model.md: q = 2 pi^2 Gd(n0) n0^2 V; var(a) = q (kt c^2 + M k^2) / (2 c ms^2);
// var(s) = q M / (2 c).
double ClosedFormAcceleration(const QuarterCar& q, double gd0, double v) {
  const double intensity = 2.0 * kPi * kPi * gd0 * 0.01 * v, m = q.ms + q.mu;
  return intensity * (q.kt * q.c * q.c + m * q.k * q.k) / (2.0 * q.c * q.ms * q.ms);
}
double ClosedFormTravel(const QuarterCar& q, double gd0, double v) {
  return 2.0 * kPi * kPi * gd0 * 0.01 * v * (q.ms + q.mu) / (2.0 * q.c);
}

TEST(LinearLimit, ClosedFormsAgreeWithTheIntegral) {
  const QuarterCar q{681.8, 80.0, 40e3, 3e3, 400e3};
  // Up to 2 kHz the neglected tail is below 1e-6 of the variance.
  EXPECT_NEAR(
      Variance(q, 256e-6, 10.0, 0.0, 2000.0, false) / ClosedFormAcceleration(q, 256e-6, 10.0), 1.0,
      1e-4);
  EXPECT_NEAR(Variance(q, 256e-6, 10.0, 1e-6, 2000.0, true) / ClosedFormTravel(q, 256e-6, 10.0),
              1.0, 1e-4);
}

TEST(LinearLimit, TwoAxleVehicleReproducesTheQuarterCarVariances) {
  const Vehicle v = testing::Shipped("linear_2axle");
  const double length = v.axles[0].x_m - v.axles[1].x_m;
  ASSERT_NEAR(v.pitch_inertia_kg_m2, v.body_mass_kg * v.axles[0].x_m * -v.axles[1].x_m, 1e-9);
  const double gd0 = 256e-6, speed = 10.0;
  Iso8608Spec spec;
  spec.gd_n0_m3 = gd0;
  spec.waviness = 2.0;
  spec.length_m = 500.0;
  spec.seed = 7;
  // Two periods of the periodic synthesis (frequency step V / 500 m = 0.02 Hz, far finer than
  // any resonance): the second gives the discrete-spectrum variance.
  const testing::TwoPeriodRoad two = testing::MakeTwoPeriodIso8608(spec);
  const RoadProfile& road = two.road;
  SimulationOptions options;
  options.duration_s = 2.0 * two.period_m / speed;
  const Response r = Simulate(v, road, speed, options);
  const std::size_t start = r.samples() / 2;

  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(k == 0 ? "front" : "rear");
    const Axle& a = v.axles[k];
    const double share = -v.axles[1 - k].x_m * (k == 0 ? 1.0 : -1.0) / length;
    const QuarterCar q{v.body_mass_kg * std::abs(share), a.unsprung_mass_kg, a.spring.Slope(0.0),
                       a.damper.Slope(0.0), a.tyre.force.Slope(0.01)};
    // Band of the synthesis, n in [0.01, 10] cycles/m: drops under 0.02 % of either variance.
    const double f0 = spec.n_min * speed, f1 = spec.n_max * speed;
    const double expected_acceleration = Variance(q, gd0, speed, f0, f1, false);
    const double expected_travel = Variance(q, gd0, speed, f0, f1, true);
    EXPECT_NEAR(expected_acceleration / ClosedFormAcceleration(q, gd0, speed), 1.0, 2e-3);
    EXPECT_NEAR(expected_travel / ClosedFormTravel(q, gd0, speed), 1.0, 2e-3);

    std::vector<double> body_point, travel;
    const double static_s = r.static_suspension_deflection[k];
    for (std::size_t i = start; i < r.samples(); ++i) {
      body_point.push_back(r.body_acceleration[i] + a.x_m * r.pitch_acceleration[i]);
      travel.push_back(r.axles[k].suspension_deflection[i] - static_s);
      ASSERT_GT(r.axles[k].tyre_force[i], 0.0) << "lift-off: not linear";
    }
    // Tolerance 1 %: the remaining differences are the discrete spectrum vs the integral, RK4
    // at 1 ms and the road's linear interpolation between 1 cm samples (each well below 1 %).
    const double var_a = std::pow(testing::Rms(body_point), 2);
    const double var_s = std::pow(testing::Rms(travel), 2);
    EXPECT_NEAR(var_a / expected_acceleration, 1.0, 0.01);
    EXPECT_NEAR(var_s / expected_travel, 1.0, 0.01);
    std::printf("axle %d: var(a) %.5f vs %.5f, var(s) %.4e vs %.4e\n", k + 1, var_a,
                expected_acceleration, var_s, expected_travel);
  }
}

}  // namespace
}  // namespace vsopt::model
