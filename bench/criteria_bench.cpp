// ComputeCriteria over a synthetic 90 s run at 1 kHz (90 001 samples, 3 axles): the criteria
// must cost less than the simulation that produced the run (~5 ms target).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "model/criteria.hpp"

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

}  // namespace
