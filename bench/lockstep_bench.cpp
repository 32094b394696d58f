// The lockstep simulator against the scalar loop: apc6x6 over 1000 m of dirt road (ISO 8608
// Gd(n0) = 2048e-6 m^3, w = 2, seed 1) at 40 km/h, dt = 1 ms, every criterion streamed, designs
// whose dampers differ (so that no two lanes compute the same). Throughput per core is simulated
// seconds per CPU second ("x_real_time"); BM_LockstepOverScalar measures both in one iteration
// (thread CPU time) for the ratio the issue asks for. Each benchmark checks its results against
// the scalar run's after the timed loop (docs/development.md, practice 9).
#include <benchmark/benchmark.h>
#include <time.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/lockstep.hpp"
#include "model/road_generators.hpp"
#include "model/simulation.hpp"
#include "model/vehicle_file.hpp"

namespace {

using namespace vsopt::model;

struct DirtCase {
  Vehicle base;
  PreparedRoad road;
  double speed_mps;
  CriteriaPlan plan;
};

const DirtCase& Dirt() {
  static const DirtCase c = [] {
    Vehicle v = LoadVehicle(std::string(VSOPT_SOURCE_DIR) + "/model/vehicles/apc6x6.toml");
    PreparedRoad road(MakeDirtRoad({}), v);
    const double speed = KmhToMps(40.0);
    CriteriaPlan plan = PlanCriteria(3, road, speed, {});
    return DirtCase{std::move(v), std::move(road), speed, std::move(plan)};
  }();
  return c;
}

// Designs with damper scales 0.7, 0.72, ... (all valid, none diverges).
std::vector<Vehicle> Designs(int n) {
  std::vector<Vehicle> out;
  for (int i = 0; i < n; ++i) {
    Vehicle v = Dirt().base;
    for (Axle& a : v.axles) {
      std::vector<double> y = a.damper.y();
      for (double& f : y) f *= 0.7 + 0.02 * i;
      a.damper = Characteristic(a.damper.x(), y);
    }
    out.push_back(std::move(v));
  }
  return out;
}

std::vector<const Vehicle*> Pointers(const std::vector<Vehicle>& v) {
  std::vector<const Vehicle*> p;
  for (const Vehicle& x : v) p.push_back(&x);
  return p;
}

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void CheckAgainstScalar(const std::vector<Vehicle>& designs,
                        const std::vector<LockstepResult>& results) {
  const DirtCase& c = Dirt();
  for (std::size_t i : {std::size_t{0}, designs.size() - 1}) {
    const Criteria scalar = SimulateCriteria(designs[i], c.road, c.speed_mps, {}, c.plan);
    if (results[i].status != LockstepResult::Status::kOk ||
        results[i].criteria.values != scalar.values) {
      throw std::runtime_error("lockstep criteria differ from the scalar run's");
    }
  }
}

// The scalar loop with every criterion streamed: the yardstick.
void BM_ScalarStreamingDirtRoad(benchmark::State& state) {
  const DirtCase& c = Dirt();
  const std::vector<Vehicle> designs = Designs(1);
  Criteria criteria;
  for (auto _ : state) {
    criteria = SimulateCriteria(designs[0], c.road, c.speed_mps, {}, c.plan);
    benchmark::DoNotOptimize(criteria.values.data());
  }
  if (!(criteria.Get("wk_rms_driver_acceleration") > 0.1)) throw std::runtime_error("criteria");
  state.counters["x_real_time"] = benchmark::Counter(90.0 * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ScalarStreamingDirtRoad)->Unit(benchmark::kMillisecond);

// W designs in one lockstep loop.
void BM_LockstepDirtRoad(benchmark::State& state) {
  const DirtCase& c = Dirt();
  const std::vector<Vehicle> designs = Designs(static_cast<int>(state.range(0)));
  std::vector<LockstepResult> results;
  for (auto _ : state) {
    results = SimulateLockstep(Pointers(designs), c.road, c.speed_mps, {}, c.plan);
    benchmark::DoNotOptimize(results.data());
  }
  CheckAgainstScalar(designs, results);
  state.counters["x_real_time"] = benchmark::Counter(
      90.0 * static_cast<double>(designs.size() * state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(LockstepTarget() + ", " + std::to_string(LockstepLanes()) + " lanes");
}
BENCHMARK(BM_LockstepDirtRoad)
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Arg(8)
    ->Arg(16)
    ->Arg(32)
    ->Unit(benchmark::kMillisecond);

// A batch of W against W scalar runs, interleaved in each iteration (thread CPU time): counter
// "throughput_ratio" = W t_scalar / t_batch.
void BM_LockstepOverScalar(benchmark::State& state) {
  const DirtCase& c = Dirt();
  const std::vector<Vehicle> designs = Designs(static_cast<int>(state.range(0)));
  std::vector<LockstepResult> results;
  Criteria scalar;
  double scalar_s = 0.0, batch_s = 0.0;
  for (auto _ : state) {
    const double t0 = ThreadCpuSeconds();
    scalar = SimulateCriteria(designs[0], c.road, c.speed_mps, {}, c.plan);
    const double t1 = ThreadCpuSeconds();
    results = SimulateLockstep(Pointers(designs), c.road, c.speed_mps, {}, c.plan);
    const double t2 = ThreadCpuSeconds();
    scalar_s += t1 - t0;
    batch_s += t2 - t1;
    benchmark::DoNotOptimize(results.data());
  }
  CheckAgainstScalar(designs, results);
  const auto n = static_cast<double>(state.iterations());
  state.counters["scalar_ms"] = 1e3 * scalar_s / n;
  state.counters["batch_ms"] = 1e3 * batch_s / n;
  state.counters["throughput_ratio"] = static_cast<double>(designs.size()) * scalar_s / batch_s;
  state.counters["batch_x_real_time"] = 90.0 * static_cast<double>(designs.size()) * n / batch_s;
}
BENCHMARK(BM_LockstepOverScalar)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond);

}  // namespace
