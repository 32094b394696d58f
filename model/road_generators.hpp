#pragma once
// Road profiles from their definitions (ROADS.md, INTERFACE §3). Every profile starts at distance
// 0 (where the front axle starts) with `lead_in_m` of level road at height 0.
#include <cstdint>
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
// gives the same profile on every machine and compiler.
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

}  // namespace vsopt::model
