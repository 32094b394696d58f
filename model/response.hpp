#pragma once
// The time histories of one simulation, one sample per output step (docs/interface.md §4).
// Signs: z up, pitch nose-up positive, suspension compression (bump) positive.
#include <string>
#include <vector>

namespace vsopt::model {

struct AxleResponse {
  std::vector<double> tyre_force;       // N, vertical, >= 0 (0 while the wheel is off the ground)
  std::vector<double> tyre_deflection;  // m, from the unloaded radius (negative: lifted off)
  std::vector<double> suspension_deflection;  // m, compression from the spring's zero-force length
  std::vector<double> suspension_velocity;    // m/s, compression rate (bump +)
  std::vector<double> suspension_force;       // N, spring + damper + bump stop, on the body
  std::vector<double> bump_stop_force;        // N, >= 0
  std::vector<double> wheel_travel;           // m, wheel-centre height from its static position
  std::vector<double> road_height;            // m, the road the tyre sees (the envelope for "disc")
};

struct Response {
  double dt_s = 0.0;         // integration step
  double output_dt_s = 0.0;  // spacing of the samples below
  double speed_mps = 0.0;
  std::string tyre_models;                  // e.g. "disc,disc,disc", recorded with every result
  std::vector<double> time;                 // s
  std::vector<double> driver_acceleration;  // m/s^2, vertical at the driver seat, gravity excluded
  std::vector<double> body_displacement;    // m, centre of gravity, from static equilibrium
  std::vector<double> body_pitch;           // rad, nose up, from static equilibrium
  std::vector<double> body_acceleration;    // m/s^2, centre of gravity
  std::vector<double> pitch_acceleration;   // rad/s^2
  std::vector<AxleResponse> axles;          // front first

  // Static equilibrium the run started from, per axle.
  std::vector<double> static_tyre_force;             // N
  std::vector<double> static_suspension_deflection;  // m
  std::vector<double> static_suspension_force;       // N

  std::size_t samples() const { return time.size(); }
};

}  // namespace vsopt::model
