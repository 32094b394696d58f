#pragma once
// The equations of motion of Vehsim2d (docs/model.md), one per-run workspace. Simulate() drives it;
// tests use it directly (energy, kinematics).
//
// Coordinates, all from static equilibrium (StaticEquilibrium): q = [z, theta, w_1 .. w_n],
// z the body bounce at the centre of gravity (m, up), theta the pitch (rad, nose up, small: a
// body point at x moves z + x theta), w_k the absolute vertical travel of wheel centre k (m, up).
// A single-axle vehicle is a quarter car: (ours) its pitch is held at zero.
//
// Axle k (x_k its current wheel-centre position, m ahead of the centre of gravity):
//   suspension compression  s_k = s0_k + w_k - z - x_k theta                            (m)
//   suspension force        F_s = spring(s) + damper(s_dot) + bump_stop(s)              (N)
//   tyre deflection         d_k = d0_k + r_k - w_k, r_k the road (disc: envelope) height (m)
//   tyre force              F_t = max(0, tyre(d) + c_t d_dot) if d > 0, else 0 (lift-off) (N)
//   road position           p_k = V t + x_k - x_1,static: the front axle starts at 0       (m)
// Equivalent trailing arm (length l, pivot h above the wheel centre at static, ahead of it):
//   sin(beta) = h/l - (s - s0)/l, x_k = x_k0 - l (cos beta - cos beta0), dx_k/ds = -tan(beta)
// (wheel recession). A disc tyre's contact force is normal to the envelope, so it has the
// horizontal part F_x = -F_t slope(p_k) (point follower: 0). By virtual work with a massless arm
// the suspension transmits F = F_s + F_x tan(beta), to the body at x_k and, reversed, to the
// wheel. The horizontal forces' own pitch moment about the centre of gravity is neglected
// (ours): constant speed, the longitudinal forces are balanced by the drive line.
//   M z''     = sum_k F_k - M g
//   I theta'' = sum_k x_k F_k
//   m_k w_k'' = F_t,k - F_k - m_k g
// Gravity stays explicit; static equilibrium makes every right-hand side zero at rest.
// (ours) x_k and s_k depend on each other through theta; x_k is evaluated at the compression
// with x_k0 in the pitch term (error about tan(beta) (x - x0) theta, 1e-6 m).
#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "model/equilibrium.hpp"
#include "model/road_profile.hpp"
#include "model/vehicle.hpp"

namespace vsopt::model {

class PreparedRoad;

inline constexpr int kMaxDofs = 2 + kMaxAxles;

struct DynamicState {
  std::array<double, kMaxDofs> q{};  // z (m), theta (rad), w_1..w_n (m)
  std::array<double, kMaxDofs> v{};  // their rates
};

// Everything about one axle at one instant (for the outputs).
struct AxleState {
  double compression = 0.0;        // m, s
  double compression_rate = 0.0;   // m/s
  double spring_force = 0.0;       // N
  double damper_force = 0.0;       // N
  double bump_stop_force = 0.0;    // N
  double suspension_force = 0.0;   // N, F_s
  double transmitted_force = 0.0;  // N, F_s + F_x tan(beta), on the body
  double tyre_deflection = 0.0;    // m
  double tyre_force = 0.0;         // N, vertical
  double road_height = 0.0;        // m, what the tyre sees
  double road_position = 0.0;      // m, along the road
  double x = 0.0;                  // m, wheel centre ahead of the centre of gravity
};

// A piecewise-linear look-up that remembers its segment: O(1) when the argument moves little
// between calls, as it does from one integration stage to the next. The first segment's lower
// bound and the last one's upper bound are NaN: every comparison with them is false, so the
// search stops at the ends without index checks, also for an infinite or NaN argument. The
// value is computed as Characteristic::operator() does (y_i + slope_i (v - x_i)), bit for bit.
class SegmentCursor {
 public:
  SegmentCursor() = default;
  explicit SegmentCursor(const Characteristic& c);
  // Copies remember their own segment (the position, not a pointer into the other's table).
  SegmentCursor(const SegmentCursor& other) { *this = other; }
  SegmentCursor& operator=(const SegmentCursor& other) {
    if (this != &other) {
      segments_ = other.segments_;
      current_ = other.current_ == nullptr
                     ? nullptr
                     : segments_.data() + (other.current_ - other.segments_.data());
    }
    return *this;
  }
  double operator()(double v) {
    const Segment* s = current_;
    while (v < s->lo) --s;
    while (v >= s->hi) ++s;
    current_ = s;
    return s->y + s->slope * (v - s->x);
  }

  struct Segment {
    double lo, hi;  // where it serves: [x_i, x_{i+1}); NaN at the two open ends
    double x, y, slope;
  };
  // The segments in order (the lockstep simulator selects them by comparison instead).
  std::span<const Segment> segments() const { return segments_; }

 private:
  std::vector<Segment> segments_;
  const Segment* current_ = nullptr;  // the segment of the last call, in segments_
};

class Dynamics {
 public:
  // Whether construction waits for the road's disc envelopes (PreparedRoad::Envelopes): kWhole
  // until they are complete; kAsComputed not at all, its caller then awaiting each stretch before
  // the steps that reach it (PreparedRoad::AwaitPosition with FurthestRoadPosition; the scalar
  // loop).
  enum class EnvelopeWait { kWhole, kAsComputed };
  // The vehicle and road must outlive this. Throws std::invalid_argument for an invalid vehicle,
  // a non-positive speed or a failed static equilibrium.
  Dynamics(const Vehicle& vehicle, const PreparedRoad& road, double speed_mps,
           EnvelopeWait wait = EnvelopeWait::kWhole);

  // A road position (m) that no wheel centre's road look-up passes up to time t_s: the front
  // axle's, plus the furthest any wheel centre can be ahead of the centre of gravity (with an
  // arm, at most its pivot).
  double FurthestRoadPosition(double t_s) const { return speed_ * t_s - front_x0_ + reach_; }

  int axles() const { return n_; }
  int dofs() const { return 2 + n_; }
  const StaticEquilibrium& equilibrium() const { return equilibrium_; }

  // Accelerations at time t (s) in state `state`; `axle_states` (may be null) gets the details.
  void Accelerations(double t, const DynamicState& state, std::array<double, kMaxDofs>& a,
                     std::array<AxleState, kMaxAxles>* axle_states);
  // One classic RK4 step of dt; `a0`/`axle_states` receive the first stage (the state at t).
  void Step(double t, double dt, DynamicState& state, std::array<double, kMaxDofs>* a0,
            std::array<AxleState, kMaxAxles>* axle_states);

  // The constants the right-hand side uses, as the lockstep simulator copies them into its lanes.
  struct AxleData {
    SegmentCursor spring, damper, bump_stop, tyre;
    bool has_bump_stop = false;
    double bump_stop_start = 0.0;
    const double* road_heights = nullptr;
    std::size_t road_samples = 0;
    double road_last = 0.0, road_start = 0.0, road_inverse_spacing = 0.0;
    bool disc = false;
    double x0 = 0.0, s0 = 0.0, d0 = 0.0, inverse_mass = 0.0, tyre_damping = 0.0;
    bool has_arm = false;
    double arm_length = 0.0, inverse_arm_length = 0.0, sin_beta0 = 0.0, cos_beta0 = 1.0;
    double x_pivot_in_samples = 0.0, arm_length_in_samples = 0.0;  // divided by the road spacing
    double x_pivot = 0.0;  // m, x0 + l cos(beta0): the wheel centre is at x_pivot - l cos(beta)
  };
  const AxleData& axle_data(int k) const { return axle_[static_cast<std::size_t>(k)]; }
  double gravity() const { return g_; }
  double inverse_body_mass() const { return inverse_body_mass_; }
  double inverse_inertia() const { return inverse_inertia_; }
  double front_x0() const { return front_x0_; }

 private:
  // The right-hand side for N axles; kRecord fills `axle_states`.
  template <int N, bool kRecord>
  void Evaluate(double t, const DynamicState& state, std::array<double, kMaxDofs>& a,
                std::array<AxleState, kMaxAxles>* axle_states);
  template <int N>
  void StepN(double t, double dt, DynamicState& state, std::array<double, kMaxDofs>* a0,
             std::array<AxleState, kMaxAxles>* axle_states);

  int n_ = 0;
  double speed_ = 0.0, g_ = 0.0, inverse_body_mass_ = 0.0, inverse_inertia_ = 0.0;
  double front_x0_ = 0.0;
  double reach_ = 0.0;  // m, the furthest any wheel centre is ahead of the centre of gravity
  std::array<AxleData, kMaxAxles> axle_;
  StaticEquilibrium equilibrium_;
};

}  // namespace vsopt::model
