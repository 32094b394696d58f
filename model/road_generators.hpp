#pragma once
// Road profiles from their definitions (docs/roads.md, docs/interface.md §3). Every profile
// starts at distance 0 (where the front axle starts) with `lead_in_m` of level road at height 0.
// The grid is shifted so that a sample falls on the end of the lead-in: its first sample lies in
// [0, spacing) (at 0 when the lead-in is a multiple of the spacing), and the road is level at 0
// before it.
#include <cstdint>
#include <string>
#include <vector>

#include "model/road_profile.hpp"

namespace vsopt::model {

// ISO 8608 reference spatial frequency n0 in cycles/m.
inline constexpr double kIso8608N0 = 0.1;

// ISO 8608 class geometric mean Gd(n0) in m^3 (n0 = 0.1 cycles/m): 'A' 16e-6 ... 'H' 262144e-6.
// These are the geometric means of the classes (each class spans a factor of 4), not the class
// limits that some public generators use. Throws std::invalid_argument for another letter.
double Iso8608ClassGdN0(char road_class);

// A random profile with displacement PSD Gd(n) = gd_n0 (n / n0)^-waviness, n0 = 0.1 cycles/m, as a
// sum of sinusoids with amplitudes sqrt(2 Gd(n_k) dn) and uniformly random phases. The same seed
// gives the same profile on every machine and compiler: the phases are bitwise portable
// (model/random.hpp), the heights equal to the rounding of libm's pow/sin/cos and the FFT
// (bitwise identical for one build).
//
// Components: n_k = k dn for every integer k with n_min <= k dn <= n_max, dn = 1 / P, where P is
// the period of the synthesis (P = length with the default spacing, see below); phases
// phi_k = 2 pi U_k drawn in increasing k from Random(seed). Evaluated by one inverse FFT of size
// N = P / spacing (N a 2^a 3^b 5^c size), so O(N log N).
// Spacing: 0 chooses target = min(0.01 m, 1 / (10 n_max)) and then the largest spacing <= target
// with length / spacing a 2^a 3^b 5^c integer, so P = length and the profile holds whole periods
// of every component. An explicit spacing is kept exactly; P is then the smallest 2^a 3^b 5^c
// multiple of it >= length. It must be < 1 / (2 n_max) (no aliasing).
// The profile is shifted so that it starts at height 0 at x = lead_in (joining the level lead-in).
// Throws std::invalid_argument for a non-finite or non-positive gd_n0/length/band, n_min >= n_max,
// a negative lead-in, a spacing too coarse for n_max, or more than kMaxRoadSamples samples.
struct Iso8608Spec {
  double gd_n0_m3 = 256e-6;
  double waviness = 2.0;
  double length_m = 1000.0;
  std::uint64_t seed = 1;
  double n_min = 0.01;  // cycles/m
  double n_max = 10.0;  // cycles/m
  double lead_in_m = 0.0;
  double spacing_m = 0.0;  // sample spacing; 0: chosen from n_max
};
RoadProfile MakeIso8608(const Iso8608Spec& spec);

// The largest number of samples a generated road may have (about 160 MB of FFT work space).
inline constexpr double kMaxRoadSamples = 1.0e7;

// The thesis dirt road (docs/roads.md): ISO 8608 with Gd(n0) = 2048e-6 m^3 (between classes D
// and E), w = 2, n from 0.01 to 10 cycles/m, by default 1000 m, seed 1.
struct DirtRoadSpec {
  double length_m = 1000.0;
  std::uint64_t seed = 1;
  double lead_in_m = 0.0;
  double spacing_m = 0.0;  // 0: as MakeIso8608 (about 1 cm)
};
Iso8608Spec DirtRoadIso8608Spec(const DirtRoadSpec& spec);
RoadProfile MakeDirtRoad(const DirtRoadSpec& spec);

// New Belgian paving (docs/roads.md): setts of pitch sett_pitch + U(-pitch_jitter, +pitch_jitter),
// each a flat plateau of height N(0, sett_height_sigma), separated by joints, the whole laid on a
// long-wave ISO 8608 undulation.
// Joint (our choice): joint_width wide, centred on the boundary between two setts of heights hl
// and hr, h(v) = hl + (hr - hl)(1 - cos(pi v / w)) / 2 - D (1 - cos(2 pi v / w)) / 2 for v in
// [0, w]: a half-cosine blend between the plateaus plus a raised-cosine groove D = joint_depth
// deep below their mean, continuous in height and slope. The first joint spans u = [0, w] and
// blends from the level lead-in (0) onto the first sett.
// Undulation (our choice): ISO 8608 class B (64e-6 m^3), w = 2, n from 0.01 to 1 cycles/m
// (wavelengths 1 to 100 m, below the sett rate of 5 cycles/m), sampled on the paving grid;
// undulation_gd_n0 = 0 leaves it out. Setts draw from Random(seed), the undulation from
// MixSeed(seed), so each is reproducible on its own.
struct BelgianPavingSpec {
  double length_m = 500.0;
  std::uint64_t seed = 1;
  double lead_in_m = 0.0;
  double spacing_m = 0.005;  // 4 intervals per joint
  double sett_pitch_m = 0.20;
  double pitch_jitter_m = 0.03;
  double sett_height_sigma_m = 0.008;
  double joint_width_m = 0.020;
  double joint_depth_m = 0.010;
  double undulation_gd_n0_m3 = 64e-6;
  double undulation_n_min = 0.01;
  double undulation_n_max = 1.0;
};
RoadProfile MakeBelgianPaving(const BelgianPavingSpec& spec);

// The ditch bump (docs/roads.md), our shape: a raised cosine
// h(u) = -depth (1 - cos(2 pi u / L)) / 2 for u in [0, L] after the lead-in, level at 0 before
// and after (continuous slope, so smooth forces; width at half depth L / 2). Then run_out m of
// level road so the whole vehicle passes and settles.
struct DitchSpec {
  double depth_m = 0.2;
  double length_m = 1.5;
  double lead_in_m = 20.0;
  double run_out_m = 30.0;
  double spacing_m = 0.002;
};
RoadProfile MakeDitch(const DitchSpec& spec);

// The half-round bump (docs/roads.md): a circular arc h(u) = sqrt(R^2 - (u - R)^2) for u in
// [0, 2R], R = height_m (0.4 m long for 0.2 m), after the lead-in, then run_out m of level road.
struct HalfRoundSpec {
  double height_m = 0.2;
  double lead_in_m = 20.0;
  double run_out_m = 30.0;
  double spacing_m = 0.002;
};
RoadProfile MakeHalfRound(const HalfRoundSpec& spec);

// A profile from a table of points (distance strictly increasing, at least two points), linear
// between them, resampled onto a uniform grid. The table is placed after the lead-in with both
// its distance and height taken relative to its first point (so it joins the level lead-in at
// 0). spacing_m = 0 takes the smallest point spacing, coarsened if needed so that the grid has at
// most kMaxTableSamples samples; a feature narrower than the grid spacing is smoothed out.
inline constexpr double kMaxTableSamples = 4.0e6;
RoadProfile MakeTable(const std::vector<double>& distance_m, const std::vector<double>& height_m,
                      double lead_in_m, double run_out_m, double spacing_m,
                      std::string description);

}  // namespace vsopt::model
