#pragma once
// The Vehsim2d simulation: static equilibrium on level ground, then fixed-step RK4 at constant
// forward speed over a road (docs/model.md). Thread-safe: the vehicle and road are read-only, each
// call owns its workspace, and nothing is allocated inside the time loop.
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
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

namespace internal {
struct PreparedEnvelope;  // one radius's envelope and how far it is computed (prepared_road.cpp)
}

// What a simulation needs of a road, prepared once and reusable for many simulations (studies
// generate roads once per study): the profile and, for each disc-tyre radius, its envelope.
class PreparedRoad {
 public:
  // When the disc envelopes are computed. kFirst: in the constructor. kAlongside: stretch by
  // stretch in road order, the first in the constructor and the rest on a thread of their own
  // that it starts. A scalar run
  // (Simulate, SimulateInto, SimulateCriteria) then starts at once and, before each stretch of
  // its steps, waits until the envelopes are final as far as its wheels can reach; everything
  // else waits for the whole envelope (ForTyre). The same envelopes and runs bit for bit: only
  // the envelope's time (about 2 ms for 1 km of road) leaves the run's wall time when a second
  // core is free (vsopt simulate, bench/README.md).
  enum class Envelopes { kFirst, kAlongside };
  // Precomputes the envelope for every distinct disc-tyre radius of the vehicle.
  PreparedRoad(RoadProfile road, const Vehicle& vehicle, Envelopes when = Envelopes::kFirst);
  // For tests: kAlongside's thread calls after_stretch after each stretch (to slow it down).
  PreparedRoad(RoadProfile road, const Vehicle& vehicle, Envelopes when,
               std::function<void()> after_stretch);
  PreparedRoad(PreparedRoad&&) noexcept;
  PreparedRoad& operator=(PreparedRoad&&) = delete;
  ~PreparedRoad();  // waits for kAlongside's thread

  const RoadProfile& profile() const { return road_; }
  // The road the tyre of the given model and radius sees (the profile itself for kPoint), once
  // complete. Rethrows what stopped kAlongside's thread (std::bad_alloc).
  const RoadProfile& ForTyre(TyreModel model, double radius_m) const;

  // For a run that follows kAlongside's envelopes (model internals): the road the tyre sees, its
  // heights final only as far as AwaitPosition has returned for.
  struct RoadView {
    const double* heights = nullptr;
    std::size_t samples = 0;
    double start_m = 0.0, spacing_m = 0.0;
  };
  RoadView ForTyreAsComputed(TyreModel model, double radius_m) const;
  // Returns once every envelope is final wherever a look-up at a road position up to position_m
  // reads. Rethrows as ForTyre.
  void AwaitPosition(double position_m) const;
  // Whether every envelope is complete (always, with kFirst).
  bool EnvelopesComplete() const;

 private:
  const internal::PreparedEnvelope& EnvelopeFor(double radius_m) const;

  RoadProfile road_;
  std::vector<std::unique_ptr<internal::PreparedEnvelope>> envelopes_;  // by radius
  std::jthread filling_;  // kAlongside; the last member, so joined before the rest is destroyed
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
