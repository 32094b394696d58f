// Cost of a study evaluation against the simulations it is made of, and of a finite-difference
// gradient through the harness (threads 1 and 2) against one simulation. Each benchmark checks
// its result after the timed loop (docs/development.md, practice 9). DoNotOptimize gets const
// references: with GCC 12 the non-const overload of Google Benchmark 1.7.1 ("+m,r") was seen to
// clobber a double.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <utility>
#include <vector>

#include "model/criteria.hpp"
#include "model/simulation.hpp"
#include "optimisers/harness.hpp"
#include "optimisers/parallel_for.hpp"
#include "studies/study.hpp"
#include "studies/study_objective.hpp"

namespace vsopt::studies {
namespace {

const std::filesystem::path kThesis = std::filesystem::path(VSOPT_SOURCE_DIR) / "studies/thesis";
const std::vector<double> kDesign = {1.2, 0.8};  // damper_bump, damper_rebound

const StudyObjective& AllRoads() {
  static const StudyObjective objective(LoadStudy(kThesis / "damper_all_roads.toml"));
  return objective;
}
const StudyObjective& Ditch() {
  static const StudyObjective objective(LoadStudy(kThesis / "damper_ditch_bump.toml"));
  return objective;
}

void Check(bool ok, const char* what) {
  if (!ok) throw std::runtime_error(what);
}

// Study evaluation of damper_all_roads at one design: targets, three simulations, criteria,
// objective bookkeeping.
void BM_AllRoadsStudyEvaluation(benchmark::State& state) {
  const StudyObjective& objective = AllRoads();
  optimisers::Evaluation e;
  for (auto _ : state) {
    e = objective.Evaluate(kDesign);
    benchmark::DoNotOptimize(std::as_const(e.value));
  }
  if (!e.ok) throw std::runtime_error("all-roads evaluation failed: " + e.failure_reason);
  Check(std::isfinite(e.value) && e.value > 0.0,
        ("all-roads objective not positive: " + std::to_string(e.value) + " after " +
         std::to_string(state.iterations()) + " iterations")
            .c_str());
}
BENCHMARK(BM_AllRoadsStudyEvaluation)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same three simulations and criteria called directly on the modified vehicle (made once),
// into one reused response as the study does.
void BM_AllRoadsThreeSimulations(benchmark::State& state) {
  const StudyObjective& objective = AllRoads();
  const model::Vehicle vehicle = objective.VehicleAt(kDesign);
  model::Response response;
  double wk_sum = 0.0;
  for (auto _ : state) {
    wk_sum = 0.0;
    for (std::size_t i = 0; i < objective.cases().size(); ++i) {
      const StudyCase& c = objective.cases()[i];
      model::SimulationOptions options;
      options.dt_s = objective.study().dt_s;
      options.output_every = objective.study().output_every;
      options.duration_s = c.duration_s;
      model::SimulateInto(vehicle, objective.prepared_road(i), model::KmhToMps(c.speed_kmh),
                          options, response);
      const model::Criteria criteria = model::ComputeCriteria(response, c.window);
      wk_sum += criteria.Get("wk_rms_driver_acceleration") / objective.normaliser(i, 0);
    }
    benchmark::DoNotOptimize(std::as_const(wk_sum));
  }
  const optimisers::Evaluation e = objective.Evaluate(kDesign);
  Check(e.ok && std::abs(e.value - wk_sum) <= 1e-12 * e.value, "direct sum differs from study");
}
BENCHMARK(BM_AllRoadsThreeSimulations)->Unit(benchmark::kMillisecond)->UseRealTime();

// One simulation of the 2-variable ditch-bump study (its only case), into a reused response as
// the study's evaluations do.
void BM_DitchOneSimulation(benchmark::State& state) {
  const StudyObjective& objective = Ditch();
  const model::Vehicle vehicle = objective.VehicleAt(kDesign);
  const StudyCase& c = objective.cases()[0];
  model::SimulationOptions options;
  options.dt_s = objective.study().dt_s;
  model::Response r;
  std::size_t samples = 0;
  for (auto _ : state) {
    model::SimulateInto(vehicle, objective.prepared_road(0), model::KmhToMps(c.speed_kmh), options,
                        r);
    samples = r.samples();
    benchmark::DoNotOptimize(std::as_const(samples));
  }
  Check(samples > 0, "no samples");
}
BENCHMARK(BM_DitchOneSimulation)->Unit(benchmark::kMillisecond)->UseRealTime();

// A forward-difference gradient of the ditch-bump study through the harness: the base point and
// one probe per variable (3 evaluations), probes in parallel with threads = 2. The cache is off,
// so every iteration simulates.
void BM_DitchForwardGradientThroughHarness(benchmark::State& state) {
  const StudyObjective& objective = Ditch();
  optimisers::HarnessOptions options = HarnessOptionsFor(objective.study());
  options.fd_scheme = optimisers::FiniteDifferenceScheme::kForward;
  options.threads = static_cast<int>(state.range(0));
  options.cache = false;
  Eigen::VectorXd x(2);
  x << kDesign[0], kDesign[1];
  optimisers::PointGradients g;
  long evaluations = 0;
  for (auto _ : state) {
    optimisers::Harness harness(objective, options);
    const optimisers::PointValues p = harness.EvaluateWithGradient(x, &g);
    benchmark::DoNotOptimize(std::as_const(p.f));
    evaluations = harness.n_evaluations();
  }
  Check(evaluations == 3 && g.df.size() == 2 && std::isfinite(g.df[0]) && std::isfinite(g.df[1]),
        "gradient");
  state.counters["evaluations"] = static_cast<double>(evaluations);
}
BENCHMARK(BM_DitchForwardGradientThroughHarness)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Designs per second of damper_all_roads (three roads): 16 designs evaluated one by one with the
// scalar loop (EvaluateStudy, designs shared over the threads) against the same designs in
// lockstep batches (EvaluateStudies, split over the threads); args: lockstep (0/1), threads.
// Wall time; the two paths give the same values bit for bit (checked after the loop).
std::vector<std::vector<double>> SixteenDesigns() {
  std::vector<std::vector<double>> xs;
  for (int i = 0; i < 16; ++i) xs.push_back({0.6 + 0.1 * i, 1.5 - 0.05 * i});
  return xs;
}

void BM_AllRoadsDesignsPerSecond(benchmark::State& state) {
  const StudyObjective& objective = AllRoads();
  const bool lockstep = state.range(0) != 0;
  const int threads = static_cast<int>(state.range(1));
  const std::vector<std::vector<double>> xs = SixteenDesigns();
  std::vector<StudyEvaluation> out(xs.size());
  for (auto _ : state) {
    if (lockstep) {
      out = objective.EvaluateStudies(xs, threads);
    } else {
      optimisers::ParallelFor(xs.size(), threads,
                              [&](std::size_t k) { out[k] = objective.EvaluateStudy(xs[k]); });
    }
    benchmark::DoNotOptimize(std::as_const(out.back().objective));
  }
  for (std::size_t k : {std::size_t{0}, xs.size() - 1}) {
    const StudyEvaluation alone = objective.EvaluateStudy(xs[k]);
    Check(out[k].ok && alone.ok && out[k].objective == alone.objective, "designs differ");
  }
  state.counters["designs_per_s"] = benchmark::Counter(
      static_cast<double>(xs.size() * state.iterations()), benchmark::Counter::kIsRate);
  state.counters["x_real_time"] = benchmark::Counter(
      out[0].simulated_time_s * static_cast<double>(xs.size() * state.iterations()),
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_AllRoadsDesignsPerSecond)
    ->ArgNames({"lockstep", "threads"})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Args({0, 2})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace vsopt::studies
