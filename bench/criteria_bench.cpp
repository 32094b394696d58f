// ComputeCriteria over a synthetic 90 s run at 1 kHz (90 001 samples, 3 axles), and against the
// simulation that produced a real run: "computing all criteria must cost less than the
// simulation itself" (issue 3). The real case is apc6x6 over 1000 m of dirt road (ISO 8608
// Gd(n0) = 2048e-6 m^3, w = 2, seed 1) at 40 km/h, dt = 1 ms, output every step.
#include <benchmark/benchmark.h>
#include <time.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "model/criteria.hpp"
#include "model/road_generators.hpp"
#include "model/simulation.hpp"
#include "model/vehicle_file.hpp"

namespace {

using vsopt::model::AxleResponse;
using vsopt::model::Response;

Response SyntheticRun() {
  constexpr int kSamples = 90001;
  constexpr double kDt = 1e-3;
  Response r;
  r.dt_s = r.output_dt_s = kDt;
  r.speed_mps = 10.0;
  r.time.resize(kSamples);
  auto wave = [](double t, double a, double f1, double f2) {
    return a * (std::sin(2.0 * std::numbers::pi * f1 * t) +
                0.5 * std::sin(2.0 * std::numbers::pi * f2 * t + 0.3));
  };
  for (int i = 0; i < kSamples; ++i) r.time[i] = i * kDt;
  for (double t : r.time) {
    r.driver_acceleration.push_back(wave(t, 1.0, 1.7, 9.3));
    r.body_displacement.push_back(wave(t, 0.02, 1.1, 2.3));
    r.body_pitch.push_back(wave(t, 0.01, 0.9, 2.9));
    r.body_acceleration.push_back(wave(t, 0.8, 1.3, 7.1));
    r.pitch_acceleration.push_back(wave(t, 0.3, 1.2, 4.4));
  }
  for (int k = 0; k < 3; ++k) {
    AxleResponse a;
    for (double t : r.time) {
      a.tyre_force.push_back(std::max(0.0, 40000.0 + wave(t, 30000.0, 1.5 + k, 11.0)));
      a.tyre_deflection.push_back(0.05);
      a.suspension_deflection.push_back(0.1 + wave(t, 0.04, 1.4, 3.0 + k));
      a.suspension_velocity.push_back(0.0);
      a.suspension_force.push_back(38000.0);
      a.bump_stop_force.push_back(std::max(0.0, wave(t, 1000.0, 1.4, 3.0 + k) - 1200.0));
      a.wheel_travel.push_back(0.0);
      a.road_height.push_back(0.0);
    }
    r.axles.push_back(std::move(a));
    r.static_tyre_force.push_back(40000.0);
    r.static_suspension_deflection.push_back(0.1);
    r.static_suspension_force.push_back(38000.0);
  }
  return r;
}

void BM_ComputeCriteria90sRun(benchmark::State& state) {
  const Response run = SyntheticRun();
  vsopt::model::Criteria c = vsopt::model::ComputeCriteria(run);  // warm the filter cache
  for (auto _ : state) {
    c = vsopt::model::ComputeCriteria(run);
    benchmark::DoNotOptimize(c.values.data());
  }
  // Correctness after the timed loop: unweighted RMS of the two-tone signal, sqrt(1.25/2).
  const double rms = c.Get("rms_driver_acceleration");
  if (std::abs(rms - std::sqrt(1.25 / 2.0)) > 1e-3) {
    state.SkipWithError("rms_driver_acceleration is wrong");
  }
  state.counters["samples"] = static_cast<double>(run.samples());
}
BENCHMARK(BM_ComputeCriteria90sRun)->Unit(benchmark::kMillisecond);

// The real run: apc6x6, 1000 m of dirt road at 40 km/h (90 s, 90 001 samples).
struct DirtRun {
  vsopt::model::Vehicle vehicle;
  vsopt::model::PreparedRoad road;
  double speed_mps;
};

DirtRun MakeDirtRun() {
  using namespace vsopt::model;
  Vehicle vehicle = LoadVehicle(std::string(VSOPT_SOURCE_DIR) + "/model/vehicles/apc6x6.toml");
  DirtRoadSpec spec;
  spec.length_m = 1000.0;
  spec.seed = 1;
  PreparedRoad road(MakeDirtRoad(spec), vehicle);
  return {std::move(vehicle), std::move(road), KmhToMps(40.0)};
}

void CheckDirtRun(benchmark::State& state, const Response& r, const vsopt::model::Criteria& c) {
  // 90 s at 1 kHz; the dirt road gives the driver a few m/s^2 (a_w below the unweighted RMS).
  const double wk = c.Get("wk_rms_driver_acceleration");
  if (r.samples() != 90001 || !(wk > 0.1 && wk < c.Get("rms_driver_acceleration"))) {
    state.SkipWithError("dirt-road run or its criteria are wrong");
  }
}

// The simulation, reusing one Response (SimulateInto, the studies' path and the cheaper of the
// two, so the ratio below is the strict one).
void BM_CriteriaCaseSimulate(benchmark::State& state) {
  const DirtRun run = MakeDirtRun();
  Response r;
  for (auto _ : state) {
    vsopt::model::SimulateInto(run.vehicle, run.road, run.speed_mps, {}, r);
    benchmark::DoNotOptimize(r.driver_acceleration.data());
  }
  CheckDirtRun(state, r, vsopt::model::ComputeCriteria(r));
}
BENCHMARK(BM_CriteriaCaseSimulate)->Unit(benchmark::kMillisecond);

// Every criterion of that run.
void BM_CriteriaCaseComputeCriteria(benchmark::State& state) {
  const DirtRun run = MakeDirtRun();
  const Response r = vsopt::model::Simulate(run.vehicle, run.road, run.speed_mps);
  vsopt::model::Criteria c = vsopt::model::ComputeCriteria(r);  // warm the filter cache
  for (auto _ : state) {
    c = vsopt::model::ComputeCriteria(r);
    benchmark::DoNotOptimize(c.values.data());
  }
  CheckDirtRun(state, r, c);
}
BENCHMARK(BM_CriteriaCaseComputeCriteria)->Unit(benchmark::kMillisecond);

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Both, interleaved in each iteration, so that the ratio criteria / simulation (counter
// "criteria_over_simulation", thread CPU time) is measured under the same machine load.
void BM_CriteriaCaseRatio(benchmark::State& state) {
  const DirtRun run = MakeDirtRun();
  Response r;
  vsopt::model::Criteria c;
  double simulate_s = 0.0, criteria_s = 0.0;
  for (auto _ : state) {
    const double t0 = ThreadCpuSeconds();
    vsopt::model::SimulateInto(run.vehicle, run.road, run.speed_mps, {}, r);
    const double t1 = ThreadCpuSeconds();
    c = vsopt::model::ComputeCriteria(r);
    const double t2 = ThreadCpuSeconds();
    simulate_s += t1 - t0;
    criteria_s += t2 - t1;
    benchmark::DoNotOptimize(c.values.data());
  }
  CheckDirtRun(state, r, c);
  const auto n = static_cast<double>(state.iterations());
  state.counters["simulate_ms"] = 1e3 * simulate_s / n;
  state.counters["criteria_ms"] = 1e3 * criteria_s / n;
  state.counters["criteria_over_simulation"] = criteria_s / simulate_s;
}
BENCHMARK(BM_CriteriaCaseRatio)->Unit(benchmark::kMillisecond);

}  // namespace

namespace {

// Streaming (SimulateCriteria, the studies' path since the criteria update per sample): no time
// history, every criterion. After the loop its values equal the recorded path's.
void BM_CriteriaCaseStreaming(benchmark::State& state) {
  const DirtRun run = MakeDirtRun();
  const vsopt::model::CriteriaPlan plan =
      vsopt::model::PlanCriteria(3, run.road, run.speed_mps, {});
  vsopt::model::Criteria c;
  for (auto _ : state) {
    c = vsopt::model::SimulateCriteria(run.vehicle, run.road, run.speed_mps, {}, plan);
    benchmark::DoNotOptimize(c.values.data());
  }
  const Response r = vsopt::model::Simulate(run.vehicle, run.road, run.speed_mps);
  CheckDirtRun(state, r, c);
  if (c.values != vsopt::model::ComputeCriteria(r).values) {
    state.SkipWithError("streamed criteria differ from the recorded run's");
  }
  state.counters["x_real_time"] = benchmark::Counter(90.0 * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CriteriaCaseStreaming)->Unit(benchmark::kMillisecond);

// The streamed run against the recorded run plus ComputeCriteria (thread CPU time, interleaved in
// each iteration): counter "streaming_over_recorded".
void BM_CriteriaCaseStreamingRatio(benchmark::State& state) {
  const DirtRun run = MakeDirtRun();
  const vsopt::model::CriteriaPlan plan =
      vsopt::model::PlanCriteria(3, run.road, run.speed_mps, {});
  Response r;
  vsopt::model::Criteria streamed, recorded;
  double streaming_s = 0.0, recorded_s = 0.0;
  for (auto _ : state) {
    const double t0 = ThreadCpuSeconds();
    streamed = vsopt::model::SimulateCriteria(run.vehicle, run.road, run.speed_mps, {}, plan);
    const double t1 = ThreadCpuSeconds();
    vsopt::model::SimulateInto(run.vehicle, run.road, run.speed_mps, {}, r);
    recorded = vsopt::model::ComputeCriteria(r);
    const double t2 = ThreadCpuSeconds();
    streaming_s += t1 - t0;
    recorded_s += t2 - t1;
    benchmark::DoNotOptimize(streamed.values.data());
  }
  CheckDirtRun(state, r, streamed);
  if (streamed.values != recorded.values) state.SkipWithError("streamed and recorded differ");
  const auto n = static_cast<double>(state.iterations());
  state.counters["streaming_ms"] = 1e3 * streaming_s / n;
  state.counters["recorded_ms"] = 1e3 * recorded_s / n;
  state.counters["streaming_over_recorded"] = streaming_s / recorded_s;
}
BENCHMARK(BM_CriteriaCaseStreamingRatio)->Unit(benchmark::kMillisecond);

}  // namespace
