#include "model/equilibrium.hpp"

#include <gtest/gtest.h>

#include <numeric>

#include "model/dynamics.hpp"
#include "model/modes.hpp"
#include "model/simulation.hpp"
#include "model_test_util.hpp"

namespace vsopt::model {
namespace {

using testing::LinearVehicle;
using testing::Shipped;

// Balances checked directly from the characteristics (not through the solver's own residuals).
void ExpectBalanced(const Vehicle& v) {
  const StaticEquilibrium eq = SolveStaticEquilibrium(v);
  const double g = v.gravity_m_per_s2;
  double sprung = 0.0, moment = 0.0, ground = 0.0, unsprung = 0.0;
  for (std::size_t k = 0; k < v.axles.size(); ++k) {
    const Axle& a = v.axles[k];
    const double fs = a.spring(eq.suspension_compression[k]);  // no bump stop at static here
    const double ft = a.tyre.force(eq.tyre_deflection[k]);
    EXPECT_NEAR(fs, eq.suspension_force[k], 1e-6);
    EXPECT_NEAR(ft - fs, a.unsprung_mass_kg * g, 1e-6) << "wheel balance, axle " << k + 1;
    // Level-body geometry: s_k + d_k = -(z0 + x_k theta0).
    EXPECT_NEAR(eq.suspension_compression[k] + eq.tyre_deflection[k],
                -(eq.body_bounce_m + a.x_m * eq.body_pitch_rad), 1e-12);
    sprung += fs;
    moment += a.x_m * fs;
    ground += ft;
    unsprung += a.unsprung_mass_kg;
  }
  EXPECT_NEAR(sprung, v.body_mass_kg * g, 1e-6);
  EXPECT_NEAR(ground, (v.body_mass_kg + unsprung) * g, 1e-6) << "loads sum to the weight";
  if (v.axles.size() > 1) {
    EXPECT_NEAR(moment, 0.0, 1e-6);
  }

  // At rest on level ground every acceleration is zero.
  const RoadProfile level(0.0, 0.1, std::vector<double>(50, 0.0), "level");
  const PreparedRoad road(level, v);
  Dynamics dynamics(v, road, 10.0);
  std::array<double, kMaxDofs> a{};
  dynamics.Accelerations(0.3, DynamicState{}, a, nullptr);
  for (int i = 0; i < dynamics.dofs(); ++i) EXPECT_NEAR(a[i], 0.0, 1e-9) << "dof " << i;
}

TEST(StaticEquilibrium, TwoAxles) { ExpectBalanced(LinearVehicle(1500, 2000, {1.2, -1.5})); }
TEST(StaticEquilibrium, ThreeAxles) {
  ExpectBalanced(LinearVehicle(12000, 40000, {2.0, -0.5, -2.1}));
}
TEST(StaticEquilibrium, FourAxlesUnequalSprings) {
  Vehicle v = LinearVehicle(20000, 90000, {2.6, 1.1, -1.4, -2.8});
  v.axles[1].spring = testing::Linear(300e3);
  v.axles[3].tyre.force = testing::Linear(900e3);
  ExpectBalanced(v);
}
TEST(StaticEquilibrium, OneAxleQuarterCar) { ExpectBalanced(LinearVehicle(400, 1, {0.0})); }

TEST(StaticEquilibrium, TwoAxleLeverRule) {
  // Statically determinate: the sprung loads follow from the lever rule alone.
  const Vehicle v = LinearVehicle(1500, 2000, {1.2, -1.5});
  const StaticEquilibrium eq = SolveStaticEquilibrium(v);
  const double w = 1500 * kStandardGravity;
  EXPECT_NEAR(eq.suspension_force[0], w * 1.5 / 2.7, 1e-6);
  EXPECT_NEAR(eq.suspension_force[1], w * 1.2 / 2.7, 1e-6);
}

TEST(StaticEquilibrium, ShippedVehicles) {
  for (const char* name : {"apc6x6", "utility4x4", "truck8x8", "car", "linear_2axle"}) {
    SCOPED_TRACE(name);
    ExpectBalanced(Shipped(name));
  }
}

TEST(StaticEquilibrium, Apc6x6AxleLoads) {
  // docs/vehicles.md: sprung axle loads about 49, 44 and 41 kN front to rear.
  const StaticEquilibrium eq = SolveStaticEquilibrium(Shipped("apc6x6"));
  EXPECT_NEAR(eq.suspension_force[0], 49.0e3, 0.5e3);
  EXPECT_NEAR(eq.suspension_force[1], 43.6e3, 0.5e3);
  EXPECT_NEAR(eq.suspension_force[2], 40.8e3, 0.5e3);
}

TEST(LinearModes, QuarterCarClosedForm) {
  // Two masses: frequencies from the 2x2 eigenproblem in closed form.
  const double ms = 400, mu = 50, k = 20e3, kt = 200e3;
  Vehicle v = LinearVehicle(ms, 1.0, {0.0}, k, 1e3, kt, mu);
  const auto modes = LinearModes(v);
  ASSERT_EQ(modes.size(), 2u);
  // det(K - w^2 M) = 0: ms mu w^4 - (k mu + (k + kt) ms) w^2 + k kt = 0.
  const double b = k * mu + (k + kt) * ms, disc = std::sqrt(b * b - 4 * ms * mu * k * kt);
  const double w1 = std::sqrt((b - disc) / (2 * ms * mu)),
               w2 = std::sqrt((b + disc) / (2 * ms * mu));
  EXPECT_EQ(modes[0].name, "body bounce");
  EXPECT_NEAR(modes[0].frequency_hz, w1 / (2 * std::numbers::pi), 1e-9);
  EXPECT_EQ(modes[1].name, "wheel hop axle 1");
  EXPECT_NEAR(modes[1].frequency_hz, w2 / (2 * std::numbers::pi), 1e-9);
}

TEST(LinearModes, Apc6x6Character) {
  // docs/vehicles.md: body bounce and pitch near 1.1 to 1.2 Hz, wheel hop near 7 Hz, damping about
  // a third of critical.
  const auto modes = LinearModes(Shipped("apc6x6"));
  ASSERT_EQ(modes.size(), 5u);
  int body = 0, hop = 0;
  for (const Mode& m : modes) {
    std::printf("%-18s %6.3f Hz  zeta %.3f\n", m.name.c_str(), m.frequency_hz, m.damping_ratio);
    if (m.name.rfind("body", 0) == 0) {
      ++body;
      EXPECT_GT(m.frequency_hz, 1.0);
      EXPECT_LT(m.frequency_hz, 1.35);
      EXPECT_GT(m.damping_ratio, 0.18);
      EXPECT_LT(m.damping_ratio, 0.40);
    } else {
      ++hop;
      EXPECT_GT(m.frequency_hz, 6.0);
      EXPECT_LT(m.frequency_hz, 8.5);
    }
  }
  EXPECT_EQ(body, 2);
  EXPECT_EQ(hop, 3);
}

}  // namespace
}  // namespace vsopt::model
