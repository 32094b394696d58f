#pragma once
// The lanes of a lockstep run (model internals, lockstep.cpp): every per-design constant of
// Dynamics as a structure of arrays, value[lane], for groups of SIMD-vector-many lanes. Lanes past
// the designs repeat the first design and are never reported.
#include <cstddef>
#include <string>
#include <vector>

#include "model/streaming_criteria.hpp"
#include "model/time_loops.hpp"

namespace vsopt::model::internal {

// A piecewise-linear characteristic per lane: segment j of lane l at [j * lanes + l], with x its
// lower bound; lanes with fewer segments are padded with segments that start at +inf.
struct LaneTable {
  int segments = 0;
  std::size_t lanes = 0;
  std::vector<double> x, y, slope;
};

struct AxleLanes {
  // Shared by every lane (one structure, one road).
  bool has_arm = false, has_bump_stop = false, disc = false, any_tyre_damping = false;
  const double* road_heights = nullptr;
  std::size_t road_samples = 0;
  double road_last = 0.0, road_start = 0.0, road_inverse_spacing = 0.0;
  // Per lane.
  std::vector<double> x0, s0, d0, inverse_mass, tyre_damping, bump_stop_start;
  std::vector<double> sin_beta0, arm_length, inverse_arm_length, x_pivot, x_pivot_in_samples,
      arm_length_in_samples;
  LaneTable spring, damper, tyre, bump_stop;
};

struct LaneSet {
  std::size_t lanes = 0;  // a multiple of the vector lanes
  double dt_s = 0.0, speed = 0.0;
  RunLength length;
  const CriteriaPlan* plan = nullptr;
  std::vector<double> inverse_body_mass, inverse_inertia, g, driver_x, front_x0;
  std::vector<AxleLanes> axles;
  // Per lane: still running (0 once it diverged, and for lanes without a design), why it failed,
  // and what the criteria measured.
  std::vector<unsigned char> active;
  std::vector<std::string> failure;
  std::vector<double> failure_time_s;
  std::vector<StreamedMeasures> measures;
};

void RunLaneSet(LaneSet& lanes);

}  // namespace vsopt::model::internal
