#pragma once
// The Vehsim2d simulation: static equilibrium on level ground, then fixed-step RK4 at constant
// forward speed over a road (docs/model.md). Thread-safe: the vehicle and road are read-only, each
// call owns its workspace, and nothing is allocated inside the time loop.
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "model/criteria.hpp"
#include "model/response.hpp"
#include "model/road_profile.hpp"
#include "model/streaming_criteria.hpp"
#include "model/vehicle.hpp"

namespace vsopt::model {

struct SimulationOptions {
  double dt_s = 1e-3;    // RK4 step
  int output_every = 1;  // one output sample every this many steps
  // Simulated time; default: until the front axle reaches the end of the road profile.
  std::optional<double> duration_s;
};

// What a simulation needs of a road, prepared once and reusable for many simulations (studies
// generate roads once per study): the profile and, for each disc-tyre radius, its envelope.
class PreparedRoad {
 public:
  // Precomputes the envelope for every distinct disc-tyre radius of the vehicle.
  PreparedRoad(RoadProfile road, const Vehicle& vehicle);
  const RoadProfile& profile() const { return road_; }
  // The road the tyre of the given model and radius sees (the profile itself for kPoint).
  const RoadProfile& ForTyre(TyreModel model, double radius_m) const;

 private:
  RoadProfile road_;
  std::vector<std::pair<double, RoadProfile>> envelopes_;  // by radius
};

// The enveloped road of a rigid disc of radius_m: the height of the disc's lowest point when it
// rests on the road, h_e(x) = max over |s - x| <= R of [h(s) + sqrt(R^2 - (s - x)^2)] - R, on the
// road's own grid.
RoadProfile DiscEnvelope(const RoadProfile& road, double radius_m);

// Throws std::invalid_argument for an invalid vehicle (model::Problem), a non-positive speed or
// step, or a failed static equilibrium; a run that diverges (NaN, runaway states) throws
// SimulationDiverged, which studies turn into a failed evaluation.
Response Simulate(const Vehicle& vehicle, const PreparedRoad& road, double speed_mps,
                  const SimulationOptions& options = {});
Response Simulate(const Vehicle& vehicle, const RoadProfile& road, double speed_mps,
                  const SimulationOptions& options = {});
// The same into `out`, reusing its buffers: once they have grown, a run allocates nothing and
// touches no fresh memory (at 1 ms output, writing ~0.25 MB per simulated second into new pages
// costs about as much as the integration). For callers that run many simulations.
void SimulateInto(const Vehicle& vehicle, const PreparedRoad& road, double speed_mps,
                  const SimulationOptions& options, Response& out);

// The criteria of one run, computed as it goes (streaming_criteria.hpp): no time history is
// kept unless `history` is given (it is then filled as SimulateInto fills it), so memory does not
// grow with the road's length. Equal bit for bit to ComputeCriteria(Simulate(...),
// request.window) for the criteria asked for (the others are NaN). Throws as SimulateInto, and
// std::invalid_argument for a window or sample rate the criteria cannot take, before any step.
Criteria SimulateCriteria(const Vehicle& vehicle, const PreparedRoad& road, double speed_mps,
                          const SimulationOptions& options = {},
                          const CriteriaRequest& request = {}, Response* history = nullptr);

// The criteria plan of a run over `road` at `speed_mps` with `options` for a vehicle of n_axles
// axles: built once and reused by every run of that case (studies). Throws as SimulateCriteria
// for the options, the speed and the request.
CriteriaPlan PlanCriteria(int n_axles, const PreparedRoad& road, double speed_mps,
                          const SimulationOptions& options, const CriteriaRequest& request = {});
// SimulateCriteria with a plan from PlanCriteria for the same road, speed and options
// (std::logic_error when its run length differs).
Criteria SimulateCriteria(const Vehicle& vehicle, const PreparedRoad& road, double speed_mps,
                          const SimulationOptions& options, const CriteriaPlan& plan,
                          Response* history = nullptr);

class SimulationDiverged : public std::runtime_error {
 public:
  // `time_s`: the end of the step after which the state had run away.
  SimulationDiverged(const std::string& what, double time_s)
      : std::runtime_error(what), time_s_(time_s) {}
  double time_s() const { return time_s_; }

 private:
  double time_s_;
};

// The simulated time of a run over `road` at speed_mps with `options` (its steps times dt), s.
double SimulatedDuration(const PreparedRoad& road, double speed_mps,
                         const SimulationOptions& options);

inline double KmhToMps(double speed_kmh) { return speed_kmh / 3.6; }

}  // namespace vsopt::model
