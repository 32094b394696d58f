// The named road cases (docs/roads.md): dirt road, Belgian paving, ditch, half-round, tables.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "model/road_generators.hpp"

namespace vsopt::model {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(RoadShapesTest, DirtRoadIsTheIso8608CaseOfRoadsMd) {
  DirtRoadSpec dirt;
  dirt.length_m = 200.0;
  dirt.seed = 4;
  const RoadProfile road = MakeDirtRoad(dirt);
  Iso8608Spec iso;  // docs/roads.md: Gd(n0) = 2048e-6 m^3, w = 2, n 0.01..10 cycles/m
  iso.gd_n0_m3 = 2048e-6;
  iso.waviness = 2.0;
  iso.n_min = 0.01;
  iso.n_max = 10.0;
  iso.length_m = 200.0;
  iso.seed = 4;
  EXPECT_EQ(road.heights_m(), MakeIso8608(iso).heights_m());
  EXPECT_NE(road.description().find("dirt road"), std::string::npos);
  EXPECT_EQ(road.description().find('\n'), std::string::npos);
  EXPECT_NEAR(MakeDirtRoad(DirtRoadSpec{}).end_m(), 1000.0, 1e-9);  // 1000 m by default
}

TEST(RoadShapesTest, DitchDepthLengthAndSmoothness) {
  const DitchSpec spec;  // 0.2 m deep, 1.5 m long, 20 m lead-in, 30 m run-out
  const RoadProfile road = MakeDitch(spec);
  EXPECT_NEAR(road.Height(20.0 + 0.75), -0.2, 1e-12);  // deepest in the middle
  double lowest = 0.0;
  for (double h : road.heights_m()) lowest = std::min(lowest, h);
  EXPECT_NEAR(lowest, -0.2, 1e-12);
  // Raised cosine: half depth at a quarter and three quarters of the length.
  EXPECT_NEAR(road.Height(20.0 + 0.375), -0.1, 1e-6);
  EXPECT_NEAR(road.Height(20.0 + 1.125), -0.1, 1e-6);
  // Level before and after, the profile 1.5 m long.
  for (double x = -1.0; x <= 20.0; x += 0.01) EXPECT_EQ(road.Height(x), 0.0) << x;
  for (double x = 21.5; x <= 55.0; x += 0.01) EXPECT_NEAR(road.Height(x), 0.0, 1e-15) << x;
  EXPECT_LT(road.Height(20.01), 0.0);
  EXPECT_LT(road.Height(21.49), 0.0);
  EXPECT_NEAR(road.end_m(), 51.5, 1e-9);  // 30 m run-out
  // Smooth: no kink anywhere, the largest second difference is the cosine's curvature
  // d (2 pi / L)^2 / 2 = 1.75 1/m (a kink of slope change k would show k / spacing).
  const std::vector<double>& h = road.heights_m();
  const double s = road.spacing_m();
  double curvature = 0.0;
  for (std::size_t i = 1; i + 1 < h.size(); ++i) {
    curvature = std::max(curvature, std::abs(h[i + 1] - 2.0 * h[i] + h[i - 1]) / (s * s));
  }
  const double expected = 0.2 * std::pow(2.0 * kPi / 1.5, 2) / 2.0;
  EXPECT_LT(curvature, expected * 1.01);
  EXPECT_GT(curvature, expected * 0.95);
  EXPECT_LE(s, 0.002);
}

TEST(RoadShapesTest, HalfRoundHeightAndCircularShape) {
  const HalfRoundSpec spec;  // radius 0.2 m, 20 m lead-in, 30 m run-out
  const RoadProfile road = MakeHalfRound(spec);
  EXPECT_NEAR(road.Height(20.2), 0.2, 1e-12);
  double highest = 0.0;
  for (double h : road.heights_m()) highest = std::max(highest, h);
  EXPECT_NEAR(highest, 0.2, 1e-12);
  // On the circle x^2 + h^2 = R^2 about the centre at 20.2 m (exactly at samples, within the
  // chord error of linear interpolation between them).
  for (double c = -0.19; c <= 0.19; c += 0.01) {
    EXPECT_NEAR(road.Height(20.2 + c), std::sqrt(0.04 - c * c), 2e-3) << c;
  }
  EXPECT_NEAR(road.Height(20.2 + 0.1), 0.2 * std::sqrt(3.0) / 2.0, 1e-12);
  // 0.4 m long: zero outside [20, 20.4], positive inside.
  for (double x = 0.0; x <= 20.0; x += 0.01) EXPECT_EQ(road.Height(x), 0.0);
  for (double x = 20.4; x <= 50.0; x += 0.01) EXPECT_NEAR(road.Height(x), 0.0, 1e-12);
  EXPECT_GT(road.Height(20.01), 0.0);
  EXPECT_GT(road.Height(20.39), 0.0);
  EXPECT_NEAR(road.end_m(), 50.4, 1e-9);
  EXPECT_LE(road.spacing_m(), 0.002);
}

// Plateaus of a paving without undulation: runs of at least 3 equal samples.
struct Plateau {
  std::size_t first;
  std::size_t last;
  double height;
};
std::vector<Plateau> Plateaus(const std::vector<double>& h) {
  std::vector<Plateau> runs;
  std::size_t i = 0;
  while (i < h.size()) {
    std::size_t j = i;
    while (j + 1 < h.size() && h[j + 1] == h[i]) ++j;
    if (j >= i + 2) runs.push_back({i, j, h[i]});
    i = j + 1;
  }
  return runs;
}

TEST(RoadShapesTest, BelgianPavingSettPitchHeightsAndJoints) {
  BelgianPavingSpec spec;
  spec.undulation_gd_n0_m3 = 0.0;  // setts alone
  spec.spacing_m = 0.002;
  spec.seed = 5;
  const RoadProfile road = MakeBelgianPaving(spec);
  const std::vector<double>& h = road.heights_m();
  const double s = road.spacing_m();
  std::vector<Plateau> runs = Plateaus(h);
  runs.pop_back();  // the last sett is cut by the end of the road
  ASSERT_GT(runs.size(), 2000u);
  // Joint centres: midway between the end of one plateau and the start of the next (each known
  // to s / 2); pitches are their differences.
  std::vector<double> pitch;
  for (std::size_t k = 0; k + 2 < runs.size(); ++k) {
    const double a = 0.5 * static_cast<double>(runs[k].last + runs[k + 1].first) * s;
    const double b = 0.5 * static_cast<double>(runs[k + 1].last + runs[k + 2].first) * s;
    pitch.push_back(b - a);
  }
  double mean = 0.0;
  for (double p : pitch) mean += p;
  mean /= static_cast<double>(pitch.size());
  double var = 0.0;
  for (double p : pitch) var += (p - mean) * (p - mean);
  var /= static_cast<double>(pitch.size());
  // Uniform 0.20 +- 0.03 m: mean 0.2 (standard error 3.5e-4 m), sd 0.06 / sqrt(12) = 0.01732 m
  // (standard error 0.9 % for n = 2500; the s / 2 location error adds about 0.2 %).
  EXPECT_NEAR(mean, 0.20, 0.002);
  EXPECT_NEAR(std::sqrt(var) / (0.06 / std::sqrt(12.0)), 1.0, 0.05);
  EXPECT_GE(*std::min_element(pitch.begin(), pitch.end()), 0.17 - 2 * s);
  EXPECT_LE(*std::max_element(pitch.begin(), pitch.end()), 0.23 + 2 * s);
  // Plateau length = pitch - joint width: mean 0.18 m.
  double plateau = 0.0;
  for (const Plateau& r : runs) plateau += static_cast<double>(r.last - r.first) * s;
  EXPECT_NEAR(plateau / static_cast<double>(runs.size()), 0.18, 0.005);
  // Sett heights N(0, 8 mm): standard errors 1.6e-4 m (mean) and 1.4 % (sd).
  double hm = 0.0;
  for (const Plateau& r : runs) hm += r.height;
  hm /= static_cast<double>(runs.size());
  double hv = 0.0;
  for (const Plateau& r : runs) hv += (r.height - hm) * (r.height - hm);
  hv /= static_cast<double>(runs.size());
  EXPECT_NEAR(hm, 0.0, 8e-4);
  EXPECT_NEAR(std::sqrt(hv) / 0.008, 1.0, 0.06);
  // Joints: the groove bottom is 10 mm below the mean of the two setts, to within the sampling
  // of a 20 mm raised cosine at 2 mm (<= 2.5 % of the depth).
  for (std::size_t k = 0; k + 1 < runs.size(); ++k) {
    const double bottom = *std::min_element(h.begin() + static_cast<long>(runs[k].last),
                                            h.begin() + static_cast<long>(runs[k + 1].first));
    const double mean_sett = 0.5 * (runs[k].height + runs[k + 1].height);
    EXPECT_LE(bottom, mean_sett - 0.0097);
    EXPECT_GE(bottom, std::min(runs[k].height, runs[k + 1].height) - 0.0101);
    EXPECT_LE(runs[k + 1].first - runs[k].last, static_cast<std::size_t>(0.020 / s + 1.5));
  }
  // Starts level at 0 and joins the first sett through a joint.
  EXPECT_EQ(road.Height(0.0), 0.0);
  EXPECT_LT(road.Height(0.010), std::min(0.0, runs[0].height) + 1e-9);
}

TEST(RoadShapesTest, BelgianPavingUndulationIsClassBLongWave) {
  // The same seed with and without the undulation: the difference is the undulation, ISO 8608
  // class B with w = 2 on n 0.01..1, variance 64e-6 * 0.01 * (1/0.01 - 1/1) = 6.34e-5 m^2. Over
  // 500 m the synthesis starts at the 5th harmonic, so its midpoint sum is about 1 / (2 * 5) =
  // 10 % above the integral; tolerance 15 %.
  BelgianPavingSpec spec;
  spec.seed = 8;
  const RoadProfile with = MakeBelgianPaving(spec);
  spec.undulation_gd_n0_m3 = 0.0;
  const RoadProfile without = MakeBelgianPaving(spec);
  ASSERT_EQ(with.heights_m().size(), without.heights_m().size());
  std::vector<double> d;
  for (std::size_t i = 0; i + 1 < with.heights_m().size(); ++i) {
    d.push_back(with.heights_m()[i] - without.heights_m()[i]);
  }
  double mean = 0.0;
  for (double x : d) mean += x;
  mean /= static_cast<double>(d.size());
  double var = 0.0;
  for (double x : d) var += (x - mean) * (x - mean);
  var /= static_cast<double>(d.size());
  EXPECT_NEAR(var / (64e-6 * 0.01 * 99.0), 1.0, 0.15);
  // Long wave: the undulation's steepest slope is far below a sett step (8 mm over 20 mm).
  double slope = 0.0;
  for (std::size_t i = 1; i < d.size(); ++i) {
    slope = std::max(slope, std::abs(d[i] - d[i - 1]) / with.spacing_m());
  }
  EXPECT_LT(slope, 0.05);
  EXPECT_NEAR(with.end_m(), 500.0, 1e-9);
  EXPECT_NE(with.description(), without.description());
}

TEST(RoadShapesTest, BelgianPavingSameSeedIdentical) {
  BelgianPavingSpec spec;
  spec.length_m = 50.0;
  EXPECT_EQ(MakeBelgianPaving(spec).heights_m(), MakeBelgianPaving(spec).heights_m());
  BelgianPavingSpec other = spec;
  other.seed = 2;
  EXPECT_NE(MakeBelgianPaving(spec).heights_m(), MakeBelgianPaving(other).heights_m());
}

// Linear interpolation in a table, level outside (the reference for the resampled profiles).
double Interpolate(const std::vector<double>& d, const std::vector<double>& h, double x) {
  if (x <= d.front()) return h.front();
  for (std::size_t i = 0; i + 1 < d.size(); ++i) {
    if (x <= d[i + 1]) return h[i] + (x - d[i]) / (d[i + 1] - d[i]) * (h[i + 1] - h[i]);
  }
  return h.back();
}

TEST(RoadShapesTest, TableIsInterpolatedAndResampled) {
  const std::vector<double> d{2.0, 2.5, 3.0, 3.3, 5.0};
  const std::vector<double> h{0.01, 0.11, 0.01, 0.01, -0.04};
  const RoadProfile road = MakeTable(d, h, 10.0, 5.0, 0.0, "test table");
  // The smallest point spacing, 0.3 m, is the default grid spacing; at the grid nodes the profile
  // is the table's linear interpolation, placed after the lead-in and relative to the first
  // point: x = 10 + (d - 2), height h - 0.01.
  EXPECT_NEAR(road.spacing_m(), 0.3, 1e-12);
  for (int j = 0; j <= 10; ++j) {
    const double x = 10.0 + 0.3 * j;
    EXPECT_NEAR(road.Height(x), Interpolate(d, h, 2.0 + 0.3 * j) - 0.01, 1e-12) << x;
  }
  EXPECT_EQ(road.Height(9.0), 0.0);
  EXPECT_NEAR(road.Height(17.0), -0.05, 1e-12);  // run-out, level at the last height
  EXPECT_GE(road.end_m(), 18.0 - 1e-9);
  EXPECT_LT(road.end_m(), 18.0 + 0.6);
  // A grid that holds every point reproduces the table everywhere.
  const RoadProfile fine = MakeTable(d, h, 10.0, 5.0, 0.01, "test table");
  for (double x = 9.5; x <= 16.0; x += 0.0137) {
    EXPECT_NEAR(fine.Height(x), Interpolate(d, h, x - 8.0) - 0.01, 1e-12) << x;
  }
  EXPECT_NEAR(fine.Height(10.5), 0.10, 1e-12);
  EXPECT_EQ(fine.description(), "test table");
  EXPECT_THROW(MakeTable({0.0, 1.0, 1.0}, {0.0, 0.0, 0.0}, 0.0, 0.0, 0.0, "x"),
               std::invalid_argument);
}

}  // namespace
}  // namespace vsopt::model
