// vsopt._core: the compiled part of the Python package vsopt (docs/interface.md §13). Problems
// (studies and the built-in analytic problems), evaluations, simulations, counted runs through
// the Harness and the built-in optimisers. The pure-Python package (python/vsopt/) imports it
// lazily and wraps it; the heavy work runs here with the GIL released.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Python.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "model/input_error.hpp"
#include "model/road_file.hpp"
#include "model/simulation.hpp"
#include "model/vehicle_file.hpp"
#include "optimisers/harness.hpp"
#include "optimisers/library_versions.hpp"
#include "optimisers/optimiser.hpp"
#include "optimisers/parallel_for.hpp"
#include "optimisers/problems/problems.hpp"
#include "optimisers/registry.hpp"
#include "results/run_file.hpp"
#include "studies/cli/checks.hpp"
#include "studies/cli/design.hpp"
#include "studies/cli/optimise.hpp"
#include "studies/cli/run_metadata.hpp"
#include "studies/cli/settings.hpp"
#include "studies/study.hpp"
#include "studies/study_objective.hpp"

namespace vsopt::python {
namespace {

namespace py = pybind11;
using optimisers::Evaluation;
using optimisers::Objective;
using Vector = py::array_t<double, py::array::c_style | py::array::forcecast>;

// ---------------------------------------------------------------------------------------------
// Problems

class Problem {
 public:
  // `instance` (>= 1) re-seeds every random road of the study (docs/interface.md §10).
  static std::shared_ptr<Problem> FromStudy(const std::string& file, int instance) {
    if (instance < 1) {
      throw std::invalid_argument(file + ": instance " + std::to_string(instance) + " < 1");
    }
    auto p = std::shared_ptr<Problem>(new Problem);
    studies::Study study = studies::LoadStudy(file, instance);
    p->instance_ = instance;
    p->harness_options_ = studies::HarnessOptionsFor(study);
    p->record_name_ = study.name;
    p->file_ = file;
    p->inputs_ = cli::StudyInputs(study);
    auto objective = std::make_unique<studies::StudyObjective>(std::move(study));
    p->study_ = objective.get();
    p->objective_ = std::move(objective);
    return p;
  }
  static std::shared_ptr<Problem> FromName(const std::string& name) {
    auto p = std::shared_ptr<Problem>(new Problem);
    p->objective_ = optimisers::problems::MakeProblem(name);
    p->record_name_ = "problem:" + name;
    return p;
  }

  const Objective& objective() const { return *objective_; }
  bool is_study() const { return study_ != nullptr; }
  // The `study` of a result file (docs/interface.md §6): the study's name or "problem:<name>".
  const std::string& record_name() const { return record_name_; }
  const std::string& file() const { return file_; }
  int instance() const { return instance_; }
  // The files the study read (none for a built-in problem), recorded at load (provenance).
  const std::vector<results::InputFile>& inputs() const { return inputs_; }
  const optimisers::HarnessOptions& harness_options() const { return harness_options_; }
  long default_budget() const {
    return is_study() ? cli::kDefaultStudyBudget : cli::kDefaultProblemBudget;
  }

  // x as a vector of the problem's dimension; std::invalid_argument (ValueError) otherwise.
  std::vector<double> Design(const Vector& x, const std::string& what) const {
    const std::size_t n = objective_->dimension();
    if (x.ndim() != 1 || static_cast<std::size_t>(x.shape(0)) != n) {
      throw std::invalid_argument(
          what + ": x has " +
          (x.ndim() == 1 ? std::to_string(x.shape(0)) + " values" : "shape " + Shape(x)) + "; " +
          objective_->name() + " has " + std::to_string(n) + " variables (" +
          cli::VariableList(objective_->variables()) + ")");
    }
    return std::vector<double>(x.data(), x.data() + n);
  }

  std::vector<std::string> constraint_names() const {
    std::vector<std::string> names;
    for (const auto& c : objective_->constraints()) names.push_back(c.name);
    return names;
  }

 private:
  Problem() = default;
  static std::string Shape(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
    return s + ")";
  }
  std::unique_ptr<Objective> objective_;
  const studies::StudyObjective* study_ = nullptr;
  optimisers::HarnessOptions harness_options_;
  std::string record_name_, file_;
  int instance_ = 1;
  std::vector<results::InputFile> inputs_;
};

// A numpy array that owns the vector's storage (no copy).
py::array_t<double> Take(std::vector<double>&& values) {
  auto* owner = new std::vector<double>(std::move(values));
  py::capsule free(owner, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>(static_cast<py::ssize_t>(owner->size()), owner->data(), free);
}
py::array_t<double> Copy(const std::vector<double>& values) {
  return py::array_t<double>(static_cast<py::ssize_t>(values.size()), values.data());
}

// Criteria named "<case>/<criterion>" (studies) as {case: {criterion: value}}; a name without a
// case goes under "".
py::dict CriteriaByCase(const std::vector<std::string>& names, const std::vector<double>& values) {
  py::dict cases;
  for (std::size_t k = 0; k < names.size() && k < values.size(); ++k) {
    const auto slash = names[k].rfind('/');
    const std::string case_name = slash == std::string::npos ? "" : names[k].substr(0, slash);
    const std::string criterion =
        slash == std::string::npos ? names[k] : names[k].substr(slash + 1);
    py::str key(case_name);
    if (!cases.contains(key)) cases[key] = py::dict();
    cases[key].cast<py::dict>()[py::str(criterion)] = values[k];
  }
  return cases;
}

// One evaluation as Python sees it (docs/interface.md §13): ok, reason, f, constraints, criteria.
struct EvaluationResult {
  std::shared_ptr<const Problem> problem;
  std::vector<double> x;
  Evaluation e;
};

std::vector<EvaluationResult> EvaluateAll(const std::shared_ptr<const Problem>& p,
                                          std::vector<std::vector<double>> designs, int threads) {
  const Objective& objective = p->objective();
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (objective.thread_safety() != optimisers::ThreadSafety::kConcurrent) threads = 1;
  std::vector<EvaluationResult> results(designs.size());
  {
    py::gil_scoped_release release;
    // As the harness calls it: contiguous parts, one Objective::EvaluateBatch each (a study runs
    // a part's designs in lockstep), so a design's values do not depend on `threads`.
    const std::span<const std::vector<double>> all(designs);
    optimisers::ParallelParts(designs.size(), threads, [&](std::size_t begin, std::size_t end) {
      std::vector<Evaluation> part = objective.EvaluateBatch(all.subspan(begin, end - begin));
      for (std::size_t k = begin; k < end; ++k) results[k].e = std::move(part[k - begin]);
    });
  }
  for (std::size_t k = 0; k < designs.size(); ++k) {
    results[k].problem = p;
    results[k].x = std::move(designs[k]);
  }
  return results;
}

// ---------------------------------------------------------------------------------------------
// Simulations

py::dict Simulate(const std::string& vehicle_file, const std::string& road_file, double speed_kmh,
                  double dt_s, std::optional<double> duration_s) {
  if (!(speed_kmh > 0.0)) throw std::invalid_argument("simulate: speed_kmh must be > 0");
  if (!(dt_s > 0.0) || dt_s > 0.01)
    throw std::invalid_argument("simulate: dt must be in (0, 0.01] s");
  if (duration_s && !(*duration_s > 0.0)) {
    throw std::invalid_argument("simulate: duration must be > 0 s");
  }
  const model::Vehicle vehicle = model::LoadVehicle(vehicle_file);
  model::RoadProfile road = model::LoadRoad(road_file);
  const std::string road_description = road.description();
  model::SimulationOptions options;
  options.dt_s = dt_s;
  options.duration_s = duration_s;
  model::Response r;
  model::Criteria criteria;
  {
    py::gil_scoped_release release;
    const model::PreparedRoad prepared(std::move(road), vehicle);
    const double speed = model::KmhToMps(speed_kmh);
    const model::CriteriaPlan plan =
        model::PlanCriteria(static_cast<int>(vehicle.axles.size()), prepared, speed, options);
    criteria = model::SimulateCriteria(vehicle, prepared, speed, options, plan, &r);
  }
  py::dict out;
  out["vehicle"] = vehicle.name;
  out["road"] = road_description;
  out["speed_kmh"] = speed_kmh;
  out["dt"] = r.dt_s;
  out["output_dt"] = r.output_dt_s;
  out["tyre_models"] = r.tyre_models;
  out["time"] = Take(std::move(r.time));
  out["driver_acceleration"] = Take(std::move(r.driver_acceleration));
  out["body_displacement"] = Take(std::move(r.body_displacement));
  out["body_pitch"] = Take(std::move(r.body_pitch));
  out["body_acceleration"] = Take(std::move(r.body_acceleration));
  out["pitch_acceleration"] = Take(std::move(r.pitch_acceleration));
  py::list axles;
  for (model::AxleResponse& a : r.axles) {
    py::dict axle;
    axle["tyre_force"] = Take(std::move(a.tyre_force));
    axle["tyre_deflection"] = Take(std::move(a.tyre_deflection));
    axle["suspension_deflection"] = Take(std::move(a.suspension_deflection));
    axle["suspension_velocity"] = Take(std::move(a.suspension_velocity));
    axle["suspension_force"] = Take(std::move(a.suspension_force));
    axle["bump_stop_force"] = Take(std::move(a.bump_stop_force));
    axle["wheel_travel"] = Take(std::move(a.wheel_travel));
    axle["road_height"] = Take(std::move(a.road_height));
    axles.append(std::move(axle));
  }
  out["axles"] = std::move(axles);
  out["static_tyre_force"] = Copy(r.static_tyre_force);
  out["static_suspension_deflection"] = Copy(r.static_suspension_deflection);
  out["static_suspension_force"] = Copy(r.static_suspension_force);
  py::dict by_name;
  for (std::size_t k = 0; k < criteria.names.size(); ++k)
    by_name[py::str(criteria.names[k])] = criteria.values[k];
  out["criteria"] = std::move(by_name);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Runs

// An optimiser the harness does not run itself (a Python function, or code driving a vsopt.Run):
// its name, capabilities and options, so that refusals read as the built-in optimisers' do and
// the options are recorded with the run.
class ExternalOptimiser final : public optimisers::Optimiser {
 public:
  ExternalOptimiser(std::string name, optimisers::Capabilities capabilities)
      : name_(std::move(name)), capabilities_(capabilities) {}
  std::string name() const override { return name_; }
  std::string description() const override { return "an optimiser written in Python"; }
  optimisers::Capabilities capabilities() const override { return capabilities_; }
  void SetOption(std::string_view key, std::string_view value) override {
    for (auto& [k, v] : options_) {
      if (k == key) {
        v = value;
        return;
      }
    }
    options_.emplace_back(std::string(key), std::string(value));
  }
  std::vector<optimisers::OptionInfo> Options() const override {
    std::vector<optimisers::OptionInfo> out;
    for (const auto& [k, v] : options_) out.push_back({k, v, ""});
    return out;
  }

 protected:
  Outcome DoMinimise(optimisers::Harness&, std::uint64_t) override {
    throw std::logic_error(name_ + ": runs from Python (vsopt.Run), not through Minimise");
  }

 private:
  std::string name_;
  optimisers::Capabilities capabilities_;
  std::vector<std::pair<std::string, std::string>> options_;
};

// The capabilities by the names Python uses for them (vsopt.Run's `capabilities`).
constexpr std::pair<const char*, bool optimisers::Capabilities::*> kCapabilityKeys[] = {
    {"needs_gradient", &optimisers::Capabilities::needs_gradient},
    {"inequality_constraints", &optimisers::Capabilities::inequality_constraints},
    {"equality_constraints", &optimisers::Capabilities::equality_constraints},
    {"respects_bounds", &optimisers::Capabilities::respects_bounds},
    {"needs_finite_bounds", &optimisers::Capabilities::needs_finite_bounds},
    {"stochastic", &optimisers::Capabilities::stochastic},
};

// An optimiser that says nothing is taken to respect the bounds and take no constraints (the
// defaults of optimisers::Capabilities).
optimisers::Capabilities CapabilitiesFrom(const py::dict& d) {
  optimisers::Capabilities c;
  for (const auto& [key, value] : d) {
    const std::string k = py::str(key);
    const auto* found = std::find_if(std::begin(kCapabilityKeys), std::end(kCapabilityKeys),
                                     [&](const auto& entry) { return k == entry.first; });
    if (found == std::end(kCapabilityKeys)) {
      throw std::invalid_argument("capabilities: unknown key '" + k + "'");
    }
    c.*(found->second) = value.cast<bool>();
  }
  return c;
}

py::dict CapabilitiesDict(const optimisers::Capabilities& c) {
  py::dict d;
  for (const auto& [key, member] : kCapabilityKeys) d[key] = c.*member;
  return d;
}

results::FileMetadata MetadataWith(const std::vector<std::pair<std::string, std::string>>& more) {
  results::FileMetadata metadata = cli::RunMetadata();
  metadata.libraries = optimisers::LibraryVersions();
  metadata.libraries.emplace_back("python", PY_VERSION);
  metadata.libraries.emplace_back("pybind11", std::to_string(PYBIND11_VERSION_MAJOR) + "." +
                                                  std::to_string(PYBIND11_VERSION_MINOR) + "." +
                                                  std::to_string(PYBIND11_VERSION_PATCH));
  for (const auto& library : more) metadata.libraries.push_back(library);
  return metadata;
}

// The suite a run is a task of (`vsopt optimise --suite-file` for a python: optimiser), read and
// checked before the run's first evaluation (cli::SuiteOfTask): its provenance and the suite file.
struct SuiteTask {
  results::SuiteProvenance provenance;
  std::vector<results::InputFile> inputs;
};

void WriteRun(const std::string& out, const Problem& problem, const std::string& optimiser,
              std::uint64_t seed, const optimisers::Summary& summary,
              const std::vector<std::pair<std::string, std::string>>& libraries,
              const SuiteTask* suite = nullptr) {
  results::RunRecord record;
  record.study = problem.record_name();
  record.optimiser = optimiser;
  record.seed = seed;
  record.instance = problem.instance();
  record.run_id =
      results::MakeRunId(record.study, "", record.optimiser, record.seed, record.instance);
  record.summary = summary;
  record.command_line = results::CommandLine();
  record.inputs = problem.inputs();
  record.known_optimum = problem.objective().known_optimum();
  if (suite != nullptr) {
    record.suite = suite->provenance;
    record.inputs.insert(record.inputs.end(), suite->inputs.begin(), suite->inputs.end());
  }
  results::WriteRuns(out, MetadataWith(libraries), std::span(&record, 1));
}

// The settings of `optimise --set`: harness.KEY=VALUE, stop.KEY=VALUE and the optimiser's own.
optimisers::HarnessOptions HarnessOptionsWith(const Problem& problem, long budget,
                                              const std::string& optimiser_name,
                                              optimisers::Optimiser& optimiser,
                                              const std::vector<std::string>& settings) {
  optimisers::HarnessOptions options =
      optimisers::ScalarisedFor(optimiser.capabilities(), problem.harness_options());
  options.stopping.max_evaluations = budget;
  for (const std::string& s : settings) {
    cli::ApplySetting(s, cli::Family(optimiser_name), optimiser, options);
  }
  return options;
}

// vsopt.Run (docs/interface.md §13): a harness over the problem that Python code drives. Like
// Optimiser::Minimise it evaluates the initial design first (unless the optimiser refuses the
// problem), so that f_initial is known and runs compare on equal terms with the built-in ones.
class RunCore {
 public:
  RunCore(std::shared_ptr<Problem> problem, std::string optimiser, long budget, std::uint64_t seed,
          std::vector<std::string> settings, const py::dict& capabilities,
          std::vector<std::pair<std::string, std::string>> libraries,
          std::shared_ptr<const SuiteTask> suite)
      : problem_(std::move(problem)),
        optimiser_(optimiser, CapabilitiesFrom(capabilities)),
        name_(std::move(optimiser)),
        seed_(seed),
        budget_(budget > 0 ? budget : problem_->default_budget()),
        libraries_(std::move(libraries)),
        suite_(std::move(suite)),
        start_(std::chrono::steady_clock::now()) {
    if (name_.empty()) throw std::invalid_argument("Run: optimiser must not be empty");
    harness_ = std::make_unique<optimisers::Harness>(
        problem_->objective(), HarnessOptionsWith(*problem_, budget_, name_, optimiser_, settings));
    summary_ = optimisers::NewSummary(*harness_, name_, seed_);
    refusal_ = optimiser_.Refusal(*harness_);
    if (!refusal_) Guarded([&] { harness_->Evaluate(harness_->initial()); });
  }

  const std::shared_ptr<Problem>& problem() const { return problem_; }
  const std::string& optimiser() const { return name_; }
  std::uint64_t seed() const { return seed_; }
  long budget() const { return budget_; }
  const std::optional<std::string>& refusal() const { return refusal_; }
  const optimisers::Harness& harness() const { return *harness_; }
  bool closed() const { return closed_; }

  // One counted evaluation: f, the constraints in the problem's order, ok and the violation.
  optimisers::PointValues Values(const Vector& x, optimisers::EvaluationKind kind) {
    const Eigen::VectorXd point = Point(x, "Run.f");
    optimisers::PointValues v;
    Guarded([&] { v = harness_->Evaluate(point, kind); });
    return v;
  }
  std::pair<optimisers::PointValues, optimisers::PointGradients> WithGradient(const Vector& x) {
    const Eigen::VectorXd point = Point(x, "Run.gradient");
    std::pair<optimisers::PointValues, optimisers::PointGradients> out;
    Guarded([&] { out.first = harness_->EvaluateWithGradient(point, &out.second); });
    return out;
  }
  // g and h back in the problem's constraint order.
  std::vector<double> Constraints(const optimisers::PointValues& v) const {
    std::vector<double> c;
    int gi = 0, hi = 0;
    for (const auto& info : problem_->objective().constraints()) {
      c.push_back(info.kind == optimisers::ConstraintKind::kInequality ? v.g(gi++) : v.h(hi++));
    }
    return c;
  }
  py::array_t<double> Jacobian(const optimisers::PointGradients& d) const {
    const auto& infos = problem_->objective().constraints();
    const py::ssize_t n = harness_->dimension();
    py::array_t<double> j({static_cast<py::ssize_t>(infos.size()), n});
    auto m = j.mutable_unchecked<2>();
    int gi = 0, hi = 0;
    for (std::size_t k = 0; k < infos.size(); ++k) {
      const bool ineq = infos[k].kind == optimisers::ConstraintKind::kInequality;
      const int row = ineq ? gi++ : hi++;
      for (py::ssize_t i = 0; i < n; ++i) m(k, i) = ineq ? d.dg(row, i) : d.dh(row, i);
    }
    return j;
  }

  void EndIteration(double f, double step_norm, const std::string& note) {
    CheckOpen();
    optimisers::IterationRecord record;
    record.f = f;
    record.step_norm = step_norm;
    record.note = note;
    harness_->EndIteration(std::move(record));
  }

  // Ends the run: the summary with `status` (a Termination name; empty: refused when refused,
  // max_evaluations or max_time when the harness stopped the run or the budget is used up, else
  // max_iterations, the method having ended by its own count) and writes the result file when
  // `out` is given.
  const optimisers::Summary& Close(const std::string& status, const std::string& message,
                                   const std::string& out, const py::dict& options) {
    if (closed_) throw std::logic_error("Run: the run is closed");
    optimisers::Termination t = optimisers::Termination::kMaxIterations;
    std::string why = message;
    if (!status.empty()) {
      const auto parsed = optimisers::ParseTermination(status);
      if (!parsed || *parsed == optimisers::Termination::kNotRun) {
        throw std::invalid_argument("Run.close: unknown status '" + status + "'");
      }
      t = *parsed;
    } else if (refusal_) {
      t = optimisers::Termination::kRefused;
      if (why.empty()) why = *refusal_;
    } else if (stopped_) {
      t = *stopped_;
      if (why.empty()) why = stop_message_;
    } else if (harness_->evaluations_left() == 0) {
      t = optimisers::Termination::kMaxEvaluations;
      if (why.empty()) why = "the budget of " + std::to_string(budget_) + " evaluations is used up";
    }
    for (const auto& [key, value] : options) {
      optimiser_.SetOption(std::string(py::str(key)), std::string(py::str(value)));
    }
    for (optimisers::OptionInfo& o : optimiser_.Options()) {
      summary_.options.emplace_back(std::move(o.key), std::move(o.value));
    }
    summary_.status = t;
    summary_.message = why;
    optimisers::FinishSummary(*harness_, &summary_);
    summary_.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    closed_ = true;
    if (!out.empty()) WriteRun(out, *problem_, name_, seed_, summary_, libraries_, suite_.get());
    return summary_;
  }
  const optimisers::Summary& summary() const {
    if (!closed_) throw std::logic_error("Run.summary: the run is still open (close it first)");
    return summary_;
  }

 private:
  void CheckOpen() const {
    if (closed_) throw std::logic_error("Run: the run is closed");
    if (refusal_)
      throw std::logic_error(name_ + " refuses " + problem_->objective().name() + ": " + *refusal_);
  }
  Eigen::VectorXd Point(const Vector& x, const std::string& what) {
    CheckOpen();
    const std::vector<double> v = problem_->Design(x, what);
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  }
  // Runs the harness without the GIL and remembers why it stopped the run, if it did.
  template <class Body>
  void Guarded(Body&& body) {
    try {
      py::gil_scoped_release release;
      body();
    } catch (const optimisers::TimeLimitReached& e) {
      stopped_ = optimisers::Termination::kMaxTime;
      stop_message_ = e.what();
      throw;
    } catch (const optimisers::BudgetExhausted& e) {
      stopped_ = optimisers::Termination::kMaxEvaluations;
      stop_message_ = e.what();
      throw;
    } catch (const optimisers::EvaluationAborted& e) {
      stopped_ = optimisers::Termination::kEvaluationFailed;
      stop_message_ = std::string("evaluation failed: ") + e.what();
      throw;
    }
  }

  std::shared_ptr<Problem> problem_;
  ExternalOptimiser optimiser_;
  std::string name_;
  std::uint64_t seed_;
  long budget_;
  std::vector<std::pair<std::string, std::string>> libraries_;
  std::shared_ptr<const SuiteTask> suite_;  // null: no suite's task
  std::chrono::steady_clock::time_point start_;
  std::unique_ptr<optimisers::Harness> harness_;
  optimisers::Summary summary_;
  std::optional<std::string> refusal_;
  std::optional<optimisers::Termination> stopped_;
  std::string stop_message_;
  bool closed_ = false;
};

// vsopt.optimise for a built-in optimiser: as `vsopt optimise` runs it.
optimisers::Summary Optimise(const std::shared_ptr<Problem>& problem, const std::string& name,
                             long budget, std::uint64_t seed,
                             const std::vector<std::string>& settings, const std::string& out) {
  auto optimiser = optimisers::MakeOptimiser(name);
  // Before the first evaluation: a run is never lost to an output it cannot write.
  if (!out.empty()) cli::RequireOutputFile("out", out, cli::InputPaths(problem->inputs()));
  if (budget <= 0) budget = problem->default_budget();
  const optimisers::HarnessOptions options =
      HarnessOptionsWith(*problem, budget, name, *optimiser, settings);
  optimisers::Summary summary;
  {
    py::gil_scoped_release release;
    optimisers::Harness harness(problem->objective(), options);
    summary = optimiser->Minimise(harness, seed);
  }
  if (!out.empty()) WriteRun(out, *problem, name, seed, summary, {});
  return summary;
}

py::dict HistoryDict(const optimisers::History& h, std::size_t n) {
  const auto rows = static_cast<py::ssize_t>(h.rows.size());
  py::array_t<double> f(rows), violation(rows), time(rows);
  py::array_t<double> x({rows, static_cast<py::ssize_t>(n)});
  py::array_t<long> iteration(rows);
  py::array_t<bool> ok(rows);
  py::list kind, reason;
  auto fm = f.mutable_unchecked<1>();
  auto vm = violation.mutable_unchecked<1>();
  auto tm = time.mutable_unchecked<1>();
  auto xm = x.mutable_unchecked<2>();
  auto im = iteration.mutable_unchecked<1>();
  auto om = ok.mutable_unchecked<1>();
  for (py::ssize_t r = 0; r < rows; ++r) {
    const optimisers::HistoryRow& row = h.rows[static_cast<std::size_t>(r)];
    fm(r) = row.f;
    vm(r) = row.constraint_violation;
    tm(r) = row.time_s;
    for (std::size_t i = 0; i < n && i < row.x.size(); ++i)
      xm(r, static_cast<py::ssize_t>(i)) = row.x[i];
    im(r) = row.iteration;
    om(r) = row.ok;
    kind.append(std::string(optimisers::ToString(row.kind)));
    reason.append(row.failure_reason);
  }
  py::dict d;
  d["f"] = f;
  d["x"] = x;
  d["constraint_violation"] = violation;
  d["kind"] = kind;
  d["iteration"] = iteration;
  d["ok"] = ok;
  d["failure_reason"] = reason;
  d["time_s"] = time;
  return d;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "The compiled part of vsopt (docs/interface.md §13); use it through `import vsopt`.";

  // C++ errors arrive as Python exceptions with the C++ message. pybind11 tries the translators
  // registered last first, so a derived class is registered after its base.
  auto& budget_exhausted =
      py::register_exception<optimisers::BudgetExhausted>(m, "BudgetExhausted", PyExc_RuntimeError);
  py::register_exception<optimisers::TimeLimitReached>(m, "TimeLimitReached",
                                                       budget_exhausted.ptr());
  py::register_exception<optimisers::EvaluationAborted>(m, "EvaluationAborted", PyExc_RuntimeError);
  py::register_exception<vsopt::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<optimisers::OptionError>(m, "OptionError", PyExc_ValueError);

  py::class_<Problem, std::shared_ptr<Problem>>(m, "Problem")
      .def_property_readonly("name", [](const Problem& p) { return p.objective().name(); })
      .def_property_readonly("study", &Problem::record_name,
                             "the name result files give it: the study's, or problem:<name>")
      .def_property_readonly("file", &Problem::file)
      .def_property_readonly("is_study", &Problem::is_study)
      .def_property_readonly("dimension",
                             [](const Problem& p) { return p.objective().dimension(); })
      .def_property_readonly("variable_names",
                             [](const Problem& p) {
                               std::vector<std::string> names;
                               for (const auto& v : p.objective().variables())
                                 names.push_back(v.name);
                               return names;
                             })
      .def_property_readonly("lower",
                             [](const Problem& p) {
                               std::vector<double> v;
                               for (const auto& var : p.objective().variables())
                                 v.push_back(var.lower);
                               return Take(std::move(v));
                             })
      .def_property_readonly("upper",
                             [](const Problem& p) {
                               std::vector<double> v;
                               for (const auto& var : p.objective().variables())
                                 v.push_back(var.upper);
                               return Take(std::move(v));
                             })
      .def_property_readonly("x0",
                             [](const Problem& p) {
                               std::vector<double> v;
                               for (const auto& var : p.objective().variables())
                                 v.push_back(var.initial);
                               return Take(std::move(v));
                             })
      .def_property_readonly("constraint_names", &Problem::constraint_names)
      .def_property_readonly("constraint_kinds",
                             [](const Problem& p) {
                               std::vector<std::string> kinds;
                               for (const auto& c : p.objective().constraints()) {
                                 kinds.push_back(c.kind == optimisers::ConstraintKind::kInequality
                                                     ? "inequality"
                                                     : "equality");
                               }
                               return kinds;
                             })
      .def_property_readonly("criterion_names",
                             [](const Problem& p) { return p.objective().criterion_names(); })
      .def_property_readonly("n_objectives", [](const Problem&) { return 1; })
      .def_property_readonly("has_gradient",
                             [](const Problem& p) { return p.objective().has_gradient(); })
      .def_property_readonly("thread_safe",
                             [](const Problem& p) {
                               return p.objective().thread_safety() ==
                                      optimisers::ThreadSafety::kConcurrent;
                             })
      .def_property_readonly("default_budget", &Problem::default_budget)
      .def_property_readonly("known_optimum",
                             [](const Problem& p) -> py::object {
                               const auto k = p.objective().known_optimum();
                               if (!k) return py::none();
                               py::dict d;
                               d["f"] = k->f;
                               d["x"] = k->x;
                               d["source"] = k->source;
                               return d;
                             })
      .def(
          "evaluate",
          [](const std::shared_ptr<Problem>& p, const Vector& x) {
            std::vector<std::vector<double>> one{p->Design(x, "evaluate")};
            return std::move(EvaluateAll(p, std::move(one), 1).front());
          },
          py::arg("x"), "One evaluation (not counted: only a Run counts).")
      .def(
          "evaluate_batch",
          [](const std::shared_ptr<Problem>& p,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& X, int threads) {
            const std::size_t n = p->objective().dimension();
            if (X.ndim() != 2 || static_cast<std::size_t>(X.shape(1)) != n) {
              throw std::invalid_argument("evaluate_batch: X must be designs x variables (n x " +
                                          std::to_string(n) + " for " + p->objective().name() +
                                          ")");
            }
            std::vector<std::vector<double>> designs(static_cast<std::size_t>(X.shape(0)));
            for (std::size_t k = 0; k < designs.size(); ++k) {
              designs[k].assign(X.data(static_cast<py::ssize_t>(k), 0),
                                X.data(static_cast<py::ssize_t>(k), 0) + n);
            }
            return EvaluateAll(p, std::move(designs), threads);
          },
          py::arg("X"), py::arg("threads") = 0,
          "Evaluations of the rows of X, in order, on `threads` threads (0: every core).")
      .def("__repr__", [](const Problem& p) {
        return "<vsopt.Problem " + p.record_name() + ": " +
               std::to_string(p.objective().dimension()) + " variables, " +
               std::to_string(p.objective().constraints().size()) + " constraints>";
      });

  py::class_<EvaluationResult>(m, "Evaluation")
      .def_property_readonly("ok", [](const EvaluationResult& r) { return r.e.ok; })
      .def_property_readonly("reason", [](const EvaluationResult& r) { return r.e.failure_reason; })
      .def_property_readonly("f", [](const EvaluationResult& r) { return r.e.value; })
      .def_property_readonly("x", [](const EvaluationResult& r) { return Copy(r.x); })
      .def_property_readonly("constraints",
                             [](const EvaluationResult& r) { return r.e.constraints; })
      .def_property_readonly("criteria",
                             [](const EvaluationResult& r) {
                               return CriteriaByCase(r.problem->objective().criterion_names(),
                                                     r.e.criteria);
                             })
      .def("__repr__", [](const EvaluationResult& r) {
        return r.e.ok
                   ? "<vsopt.Evaluation f=" + py::repr(py::float_(r.e.value)).cast<std::string>() +
                         ">"
                   : "<vsopt.Evaluation failed: " + r.e.failure_reason + ">";
      });

  py::class_<optimisers::Summary>(m, "Summary")
      .def_readonly("optimiser", &optimisers::Summary::optimiser)
      .def_readonly("problem", &optimisers::Summary::problem)
      .def_readonly("seed", &optimisers::Summary::seed)
      .def_property_readonly(
          "status",
          [](const optimisers::Summary& s) { return std::string(optimisers::ToString(s.status)); })
      .def_readonly("message", &optimisers::Summary::message)
      .def_property_readonly("succeeded", &optimisers::Summary::succeeded)
      .def_readonly("variable_names", &optimisers::Summary::variable_names)
      .def_property_readonly("x_best", [](const optimisers::Summary& s) { return Copy(s.x_best); })
      .def_property_readonly("x_initial",
                             [](const optimisers::Summary& s) { return Copy(s.x_initial); })
      .def_readonly("f_best", &optimisers::Summary::f_best)
      .def_readonly("f_initial", &optimisers::Summary::f_initial)
      .def_readonly("max_constraint_violation", &optimisers::Summary::max_constraint_violation)
      .def_property_readonly("criteria_best",
                             [](const optimisers::Summary& s) {
                               return CriteriaByCase(s.criterion_names, s.criteria_best);
                             })
      .def_readonly("n_evaluations", &optimisers::Summary::n_evaluations)
      .def_readonly("n_gradient_evaluations", &optimisers::Summary::n_gradient_evaluations)
      .def_readonly("n_iterations", &optimisers::Summary::n_iterations)
      .def_readonly("n_failed_evaluations", &optimisers::Summary::n_failed_evaluations)
      .def_readonly("n_cache_hits", &optimisers::Summary::n_cache_hits)
      .def_readonly("budget_overshoot", &optimisers::Summary::budget_overshoot)
      .def_readonly("wall_time_s", &optimisers::Summary::wall_time_s)
      .def_readonly("evaluation_time_s", &optimisers::Summary::evaluation_time_s)
      .def_property_readonly("options",
                             [](const optimisers::Summary& s) {
                               py::dict d;
                               for (const auto& [k, v] : s.options) d[py::str(k)] = v;
                               return d;
                             })
      .def_property_readonly("history",
                             [](const optimisers::Summary& s) {
                               return HistoryDict(s.history, s.variable_names.size());
                             })
      .def("brief_report", &optimisers::Summary::BriefReport)
      .def("full_report", &optimisers::Summary::FullReport)
      .def("__repr__",
           [](const optimisers::Summary& s) { return "<vsopt.Summary " + s.BriefReport() + ">"; });

  py::class_<RunCore>(m, "RunCore")
      .def(py::init<std::shared_ptr<Problem>, std::string, long, std::uint64_t,
                    std::vector<std::string>, const py::dict&,
                    std::vector<std::pair<std::string, std::string>>,
                    std::shared_ptr<const SuiteTask>>(),
           py::arg("problem"), py::arg("optimiser"), py::arg("budget"), py::arg("seed"),
           py::arg("settings"), py::arg("capabilities"), py::arg("libraries"),
           py::arg("suite") = nullptr)
      .def_property_readonly("problem", &RunCore::problem)
      .def_property_readonly("optimiser", &RunCore::optimiser)
      .def_property_readonly("seed", &RunCore::seed)
      .def_property_readonly("budget", &RunCore::budget)
      .def_property_readonly("refusal", &RunCore::refusal)
      .def_property_readonly("closed", &RunCore::closed)
      .def_property_readonly("n_evaluations",
                             [](const RunCore& r) { return r.harness().n_evaluations(); })
      .def_property_readonly("n_gradient_evaluations",
                             [](const RunCore& r) { return r.harness().n_gradient_evaluations(); })
      .def_property_readonly("evaluations_left",
                             [](const RunCore& r) { return r.harness().evaluations_left(); })
      .def_property_readonly("iteration", [](const RunCore& r) { return r.harness().iteration(); })
      .def_property_readonly("x_best",
                             [](const RunCore& r) -> py::object {
                               if (!r.harness().has_best()) return py::none();
                               return Copy(r.harness().best().x);
                             })
      .def_property_readonly("f_best",
                             [](const RunCore& r) -> py::object {
                               if (!r.harness().has_best()) return py::none();
                               return py::float_(r.harness().best().f);
                             })
      .def_property_readonly("history",
                             [](const RunCore& r) {
                               return HistoryDict(
                                   r.harness().history(),
                                   static_cast<std::size_t>(r.harness().dimension()));
                             })
      .def("f", [](RunCore& r,
                   const Vector& x) { return r.Values(x, optimisers::EvaluationKind::kValue).f; })
      .def("constraints",
           [](RunCore& r, const Vector& x) {
             return r.Constraints(r.Values(x, optimisers::EvaluationKind::kValue));
           })
      .def(
          "evaluate",
          [](RunCore& r, const Vector& x, const std::string& kind) {
            const auto parsed = optimisers::ParseEvaluationKind(kind);
            if (!parsed) throw std::invalid_argument("Run.evaluate: unknown kind '" + kind + "'");
            const optimisers::PointValues v = r.Values(x, *parsed);
            return py::make_tuple(v.f, r.Constraints(v), v.ok, v.violation_without_bounds);
          },
          py::arg("x"), py::arg("kind") = "value")
      .def("gradient",
           [](RunCore& r, const Vector& x) {
             auto [v, d] = r.WithGradient(x);
             std::vector<double> df(d.df.data(), d.df.data() + d.df.size());
             return py::make_tuple(v.f, Take(std::move(df)), r.Constraints(v), r.Jacobian(d));
           })
      .def("end_iteration", &RunCore::EndIteration, py::arg("f"), py::arg("step_norm"),
           py::arg("note"))
      .def("close", &RunCore::Close, py::arg("status"), py::arg("message"), py::arg("out"),
           py::arg("options"), py::return_value_policy::copy)
      .def_property_readonly("summary", &RunCore::summary, py::return_value_policy::copy);

  m.def("load_study", &Problem::FromStudy, py::arg("file"), py::arg("instance") = 1);
  // InputError (ValueError) when `out` cannot be written as the run's result file: checked before
  // the first evaluation (docs/command_line.md, "What is checked before any work").
  m.def(
      "require_output_file",
      [](const std::string& option, const std::string& out, const Problem& problem) {
        cli::RequireOutputFile(option, out, cli::InputPaths(problem.inputs()));
      },
      py::arg("option"), py::arg("out"), py::arg("problem"));
  m.def("problem", &Problem::FromName, py::arg("name"));
  // The suite of a python: optimiser's suite task (vsopt.optimise_command's --suite-file and
  // --suite-sha256), checked as `vsopt optimise` checks a built-in optimiser's: ValueError for a
  // suite file that cannot be read or was edited since the suite was planned.
  py::class_<SuiteTask, std::shared_ptr<SuiteTask>>(m, "SuiteTask")
      .def_property_readonly("name", [](const SuiteTask& t) { return t.provenance.name; });
  m.def(
      "suite_task",
      [](const std::string& file, const std::string& sha256, const Problem& problem,
         const std::string& optimiser, std::uint64_t seed,
         const std::vector<std::string>& settings) {
        auto task = std::make_shared<SuiteTask>();
        task->provenance = cli::SuiteOfTask({file, sha256}, problem.record_name(), optimiser, seed,
                                            problem.instance(), settings, task->inputs);
        return task;
      },
      py::arg("file"), py::arg("sha256"), py::arg("problem"), py::arg("optimiser"), py::arg("seed"),
      py::arg("settings"));
  m.def("problem_names", [] {
    std::vector<std::string> names;
    for (const auto& p : optimisers::problems::ListProblems()) names.push_back(p.name);
    return names;
  });
  m.def("optimiser_names", &optimisers::OptimiserNames);
  m.def("optimiser_capabilities", [](const std::string& name) {
    return CapabilitiesDict(optimisers::MakeOptimiser(name)->capabilities());
  });
  m.def("refusal", [](const std::string& name, const py::dict& capabilities,
                      const std::shared_ptr<Problem>& p) {
    ExternalOptimiser o(name, CapabilitiesFrom(capabilities));
    optimisers::Harness h(p->objective(), p->harness_options());
    return o.Refusal(h);
  });
  m.def("simulate", &Simulate, py::arg("vehicle"), py::arg("road"), py::arg("speed_kmh"),
        py::arg("dt") = 1e-3, py::arg("duration") = py::none());
  m.def("optimise", &Optimise, py::arg("problem"), py::arg("optimiser"), py::arg("budget"),
        py::arg("seed"), py::arg("settings"), py::arg("out"));
  m.def("optimise_json", [](const optimisers::Summary& s, const std::shared_ptr<Problem>& p,
                            long budget) {
    return cli::OptimiseJson(s, p->objective(), p->is_study() ? "study" : "problem",
                             p->is_study() ? p->record_name() : p->objective().name(), budget);
  });
  m.attr("version") = std::string(results::VsoptVersion());
}

}  // namespace vsopt::python
