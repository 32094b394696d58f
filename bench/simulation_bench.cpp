// Vehsim2d kernels: apc6x6 over 1000 m of dirt road (ISO 8608 Gd(n0) = 2048e-6 m^3, w = 2,
// seed 1) at 40 km/h, dt = 1 ms (90 000 RK4 steps). Road generation and the disc envelope are
// benchmarked separately from the time loop. Each benchmark checks its result after the timed
// loop (docs/development.md, practice 9), so a broken kernel cannot look fast.
#include <benchmark/benchmark.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "model/road_generators.hpp"
#include "model/simulation.hpp"
#include "model/vehicle_file.hpp"

namespace {

using namespace vsopt::model;

Vehicle Apc() { return LoadVehicle(std::string(VSOPT_SOURCE_DIR) + "/model/vehicles/apc6x6.toml"); }

Iso8608Spec DirtRoad() {
  Iso8608Spec spec;
  spec.gd_n0_m3 = 2048e-6;
  spec.waviness = 2.0;
  spec.length_m = 1000.0;
  spec.seed = 1;
  return spec;
}

void Check(bool ok, const char* what) {
  if (!ok) throw std::runtime_error(std::string("benchmark result wrong: ") + what);
}

void BM_RoadIso8608(benchmark::State& state) {
  for (auto _ : state) {
    RoadProfile road = MakeIso8608(DirtRoad());
    benchmark::DoNotOptimize(road.heights_m().data());
  }
  const RoadProfile road = MakeIso8608(DirtRoad());
  Check(road.end_m() >= 1000.0 && road.heights_m().size() > 10000, "road length");
}
BENCHMARK(BM_RoadIso8608)->Unit(benchmark::kMillisecond);

void BM_DiscEnvelope(benchmark::State& state) {
  const RoadProfile road = MakeIso8608(DirtRoad());
  for (auto _ : state) {
    RoadProfile e = DiscEnvelope(road, 0.62);
    benchmark::DoNotOptimize(e.heights_m().data());
  }
  // The envelope lies on or above the road everywhere and touches it somewhere.
  const RoadProfile e = DiscEnvelope(road, 0.62);
  double lowest = 1e9;
  for (std::size_t i = 0; i < road.heights_m().size(); ++i) {
    const double x = road.start_m() + static_cast<double>(i) * road.spacing_m();
    const double gap = e.Height(x) - road.heights_m()[i];
    Check(gap >= -1e-12, "envelope below the road");
    lowest = std::min(lowest, gap);
  }
  Check(lowest < 1e-12, "envelope never touches the road");
  state.counters["samples"] = static_cast<double>(road.heights_m().size());
}
BENCHMARK(BM_DiscEnvelope)->Unit(benchmark::kMillisecond);

// The road's envelope and one streamed run, as `vsopt simulate` does them after reading the road:
// the envelope first (Arg 0, --threads 1) or beside the run on a second thread (Arg 1, the
// default on two cores). Real time: the second thread's work is the point.
void BM_EnvelopeThenRunDirtRoad(benchmark::State& state) {
  const Vehicle vehicle = Apc();
  const RoadProfile road = MakeIso8608(DirtRoad());
  const auto when =
      state.range(0) == 0 ? PreparedRoad::Envelopes::kFirst : PreparedRoad::Envelopes::kAlongside;
  const double speed = KmhToMps(40.0);
  const CriteriaPlan plan = PlanCriteria(3, PreparedRoad(road, vehicle), speed, {});
  Criteria criteria;
  for (auto _ : state) {
    const PreparedRoad prepared(road, vehicle, when);
    criteria = SimulateCriteria(vehicle, prepared, speed, {}, plan);
    benchmark::DoNotOptimize(criteria.values.data());
  }
  Check(criteria.Get("wk_rms_driver_acceleration") > 0.1, "criteria");
}
BENCHMARK(BM_EnvelopeThenRunDirtRoad)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// One simulation into a fresh Response (as `vsopt simulate` does); the road and its envelope are
// prepared once, outside. Dominated by the first touch of the 22 MB of output.
void BM_SimulateApc6x6DirtRoad40kmh(benchmark::State& state) {
  const Vehicle vehicle = Apc();
  const PreparedRoad road(MakeIso8608(DirtRoad()), vehicle);
  const double speed = KmhToMps(40.0);
  double rms = 0.0;
  std::size_t samples = 0;
  for (auto _ : state) {
    const Response r = Simulate(vehicle, road, speed);
    samples = r.samples();
    benchmark::DoNotOptimize(r.driver_acceleration.data());
  }
  const Response r = Simulate(vehicle, road, speed);
  for (double a : r.driver_acceleration) rms += a * a;
  rms = std::sqrt(rms / static_cast<double>(r.samples()));
  // 1000 m at 40 km/h is 90 s; the dirt road gives a few m/s^2 at the driver.
  Check(samples == 90001 && r.samples() == samples, "sample count");
  Check(std::isfinite(rms) && rms > 0.3 && rms < 30.0, "driver acceleration RMS");
  state.counters["driver_rms_mps2"] = rms;
  state.counters["x_real_time"] = benchmark::Counter(90.0 * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulateApc6x6DirtRoad40kmh)->Unit(benchmark::kMillisecond);

}  // namespace

namespace {

// The same with one Response reused across runs (SimulateInto): no fresh output pages.
void BM_SimulateIntoApc6x6DirtRoad40kmh(benchmark::State& state) {
  const Vehicle vehicle = Apc();
  const PreparedRoad road(MakeIso8608(DirtRoad()), vehicle);
  const double speed = KmhToMps(40.0);
  Response r;
  for (auto _ : state) {
    SimulateInto(vehicle, road, speed, {}, r);
    benchmark::DoNotOptimize(r.driver_acceleration.data());
  }
  const Response fresh = Simulate(vehicle, road, speed);
  Check(r.samples() == 90001 && r.driver_acceleration == fresh.driver_acceleration,
        "reused response differs from a fresh one");
  state.counters["x_real_time"] = benchmark::Counter(90.0 * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulateIntoApc6x6DirtRoad40kmh)->Unit(benchmark::kMillisecond);

// Integration alone: output every 1000th step (1 Hz), so the loop is 90 000 RK4 steps.
void BM_SimulateApc6x6SparseOutput(benchmark::State& state) {
  const Vehicle vehicle = Apc();
  const PreparedRoad road(MakeIso8608(DirtRoad()), vehicle);
  SimulationOptions options;
  options.output_every = 1000;
  Response r;
  for (auto _ : state) {
    SimulateInto(vehicle, road, KmhToMps(40.0), options, r);
    benchmark::DoNotOptimize(r.driver_acceleration.data());
  }
  const Response full = Simulate(vehicle, road, KmhToMps(40.0));
  Check(r.samples() == 91 && r.body_pitch[50] == full.body_pitch[50000], "sparse output");
  state.counters["x_real_time"] = benchmark::Counter(90.0 * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulateApc6x6SparseOutput)->Unit(benchmark::kMillisecond);

}  // namespace
