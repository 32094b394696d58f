#pragma once
// Road profiles from their definitions (ROADS.md, INTERFACE §3). Every profile starts at distance
// 0 (where the front axle starts) with `lead_in_m` of level road at height 0.
#include <cstdint>
#include <vector>

#include "model/road_profile.hpp"

namespace vsopt::model {

// ISO 8608 class geometric mean Gd(n0) in m^3 (n0 = 0.1 cycles/m): 'A' 16e-6 ... 'H' 262144e-6.
// Throws std::invalid_argument for another letter.
double Iso8608ClassGdN0(char road_class);

// A random profile with displacement PSD Gd(n) = gd_n0 (n / n0)^-waviness, n0 = 0.1 cycles/m, as a
// sum of sinusoids with amplitudes sqrt(2 Gd(n_k) dn) and uniformly random phases. The same seed
// gives the same profile on every machine and compiler.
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

}  // namespace vsopt::model
