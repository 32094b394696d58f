// vsopt optimise: one optimisation run of a study or a built-in analytic problem
// (docs/interface.md §1).
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "model/format.hpp"
#include "model/input_file.hpp"
#include "optimisers/harness.hpp"
#include "optimisers/library_versions.hpp"
#include "optimisers/options.hpp"
#include "optimisers/problems/problems.hpp"
#include "optimisers/registry.hpp"
#include "optimisers/summary_fields.hpp"
#include "results/provenance.hpp"
#include "results/run_file.hpp"
#include "studies/cli/checks.hpp"
#include "studies/cli/cli.hpp"
#include "studies/cli/commands.hpp"
#include "studies/cli/design.hpp"
#include "studies/cli/format.hpp"
#include "studies/cli/optimise.hpp"
#include "studies/cli/python_module.hpp"
#include "studies/cli/run_metadata.hpp"
#include "studies/cli/settings.hpp"
#include "studies/study.hpp"
#include "studies/study_objective.hpp"
#include "studies/suite.hpp"
#ifdef VSOPT_HAVE_MPI
#include "optimisers/mpi/mpi_plugin.hpp"
#endif

namespace vsopt::cli {
namespace {

using optimisers::Objective;

struct OptimiseArgs {
  std::string study;
  std::string problem;
  // Dynamic-Q by default: the thesis's named successor to LFOPC, it takes every study (bounds and
  // constraints) and needs no library options (optimisers/README.md compares them all).
  std::string optimiser = "dynamic-q";
  long budget = 0;  // 0: the default for studies or problems
  std::uint64_t seed = 1;
  int instance = 1;  // docs/interface.md §10: re-seeds the study's random roads
  std::vector<std::string> settings;
  // scalarisation = "weighted_sum" of a multi-objective study or problem (docs/interface.md §11):
  // one weight per objective, replacing a study's own; empty: the study's.
  std::vector<double> weights;
  std::string out;
  std::string write_vehicle;  // the best design's vehicle file (studies)
  bool json = false;
  bool quiet = false;
  bool record_refusal = false;  // a refused run is a result (suites): write it, exit 0
  bool mpi = false;             // one optimisation over the MPI ranks mpirun or srun started
  // A suite's task (`vsopt suite` passes them): the suite file, recorded with the run, and the
  // SHA-256 of the text the suite was planned from, which the file must still have.
  std::string suite_file;
  std::string suite_sha256;
};

// A progress line on stderr at most every two seconds, so that a long study run shows that it is
// alive and how far it is: an observer of the harness, called as each evaluation is recorded.
class ProgressObserver final : public optimisers::HarnessObserver {
 public:
  explicit ProgressObserver(long budget) : budget_(budget), start_(Clock::now()), last_(start_) {}

  void OnEvaluation(const optimisers::Harness& harness,
                    const optimisers::HistoryRow& row) override {
    if (row.ok && std::isfinite(row.f) && !(row.f >= lowest_f_)) lowest_f_ = row.f;
    const auto now = Clock::now();
    if (now - last_ < std::chrono::seconds(2)) return;
    last_ = now;
    std::cerr << "  [" << FormatNumber(std::chrono::duration<double>(now - start_).count())
              << " s] " << harness.n_evaluations()
              << (budget_ > 0 ? " of " + std::to_string(budget_) : "") << " evaluations, lowest f "
              << FormatNumber(lowest_f_) << '\n';
  }

 private:
  using Clock = std::chrono::steady_clock;
  long budget_;
  Clock::time_point start_;
  Clock::time_point last_;
  double lowest_f_ = std::numeric_limits<double>::infinity();
};

}  // namespace

std::string Family(const std::string& optimiser) {
  return optimiser.substr(0, optimiser.find(':'));
}

void ApplySetting(const std::string& setting, const std::string& family,
                  optimisers::Optimiser& optimiser, optimisers::HarnessOptions& harness) {
  const auto eq = setting.find('=');
  const auto dot = setting.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq) {
    throw std::invalid_argument("optimise: --set " + setting +
                                ": expected PREFIX.KEY=VALUE (e.g. lfopc.delta=0.5)");
  }
  const std::string prefix = setting.substr(0, dot);
  const std::string key = setting.substr(dot + 1, eq - dot - 1);
  const std::string value = setting.substr(eq + 1);
  if (prefix == "harness") {
    optimisers::HarnessTable().Set(harness, key, value);
  } else if (prefix == "stop") {
    optimisers::StoppingTable().Set(harness.stopping, key, value);
  } else if (prefix == family) {
    optimiser.SetOption(key, value);
  } else {
    throw std::invalid_argument("optimise: --set " + setting + ": prefix '" + prefix +
                                "' is neither the optimiser's ('" + family +
                                "') nor 'harness' or 'stop'");
  }
}

namespace {

double RelativeError(double f, double f_star) {
  return std::fabs(f - f_star) / std::max(1.0, std::fabs(f_star));
}

// The other known local solution the run ended at (same 1e-4 relative test as the problem table
// uses for f*), or null.
const optimisers::LocalSolution* ReachedOtherLocalSolution(const optimisers::Summary& s,
                                                           const optimisers::KnownOptimum& known) {
  constexpr double kReached = 1e-4;
  if (RelativeError(s.f_best, known.f) <= kReached) return nullptr;
  for (const optimisers::LocalSolution& local : known.other_local_solutions) {
    if (RelativeError(s.f_best, local.f) <= kReached) return &local;
  }
  return nullptr;
}

nlohmann::ordered_json SummaryJson(const optimisers::Summary& s, const std::string& source_key,
                                   const std::string& source, long budget,
                                   const std::optional<optimisers::KnownOptimum>& known) {
  nlohmann::ordered_json j;
  j[source_key] = source;
  j["optimiser"] = s.optimiser;
  j["seed"] = s.seed;
  j["budget"] = budget;
  for (const optimisers::SummaryField& field : optimisers::SummaryFields()) {
    if (!field.in_json) continue;
    std::visit(
        [&](auto member) {
          using Member = decltype(member);
          if constexpr (std::is_same_v<Member, optimisers::Termination optimisers::Summary::*>) {
            j[std::string(field.json())] = std::string(optimisers::ToString(s.*member));
          } else {
            j[std::string(field.json())] = s.*member;
          }
        },
        field.member);
  }
  if (!s.objective_names.empty()) {  // docs/interface.md §11
    j["objectives"] = s.objective_names;
    if (!s.weights.empty()) j["weights"] = s.weights;
    j["hypervolume"] = s.front.hypervolume;
    j["reference_point"] = s.front.reference_point;
    j["front_points"] = s.front.f.size();
  }
  if (known) {
    j["f_known_optimum"] = known->f;
    j["relative_error"] = RelativeError(s.f_best, known->f);
    if (const optimisers::LocalSolution* local = ReachedOtherLocalSolution(s, *known)) {
      j["reached_local_solution"] = {{"f", local->f}, {"x", local->x}, {"note", local->note}};
    }
  }
  j["options"] = nlohmann::ordered_json::object();
  for (const auto& [key, value] : s.options) j["options"][key] = value;
  j["settings"] = nlohmann::ordered_json::object();
  for (const auto& [key, value] : s.settings) j["settings"][key] = value;
  return j;
}

// python:<module>:<function> (docs/interface.md §12) runs in Debian's python3 through the Python
// module (python3 -m vsopt.optimise_command, the same options) rather than in an interpreter
// embedded here: the executable keeps no libpython dependency, a Python optimiser's crash, leak
// or hang stays in its own process (as a suite's tasks already do), and Python code and the
// command line share one path, vsopt.Run over the same Harness and result-file writer.
int RunPythonOptimiser(const OptimiseArgs& args) {
  if (!args.weights.empty()) {
    throw std::invalid_argument("optimise: --weights is not available for " + args.optimiser +
                                "; a python: optimiser takes a single-objective study or problem "
                                "(docs/interface.md §11, §12)");
  }
  if (!args.write_vehicle.empty()) {
    throw std::invalid_argument("optimise: --write-vehicle is not available for " + args.optimiser +
                                "; write the best design with vsopt evaluate "
                                "--x <x_best> --write-vehicle");
  }
  std::vector<std::string> a;
  if (!args.study.empty()) {
    a.insert(a.end(), {"--study", args.study});
  } else {
    a.insert(a.end(), {"--problem", args.problem});
  }
  a.insert(a.end(), {"--optimiser", args.optimiser, "--seed", std::to_string(args.seed)});
  if (args.instance != 1) a.insert(a.end(), {"--instance", std::to_string(args.instance)});
  if (args.budget > 0) a.insert(a.end(), {"--budget", std::to_string(args.budget)});
  for (const std::string& s : args.settings) a.insert(a.end(), {"--set", s});
  if (!args.suite_file.empty()) a.insert(a.end(), {"--suite-file", args.suite_file});
  if (!args.suite_sha256.empty()) a.insert(a.end(), {"--suite-sha256", args.suite_sha256});
  if (!args.out.empty()) a.insert(a.end(), {"--out", args.out});
  if (args.json) a.push_back("--json");
  if (args.quiet) a.push_back("--quiet");
  if (args.record_refusal) a.push_back("--record-refusal");
  return RunPythonModule("optimise", "vsopt.optimise_command", a);
}

// What a run needs, read and checked before the first evaluation.
struct Prepared {
  std::unique_ptr<optimisers::Optimiser> optimiser;
  std::unique_ptr<Objective> objective;
  const studies::StudyObjective* study_objective = nullptr;  // the same object, for a study
  optimisers::HarnessOptions harness_options;
  std::string source;
  long budget = 0;
  // The files read, with each one's SHA-256 (results/provenance.hpp), recorded when they are
  // read rather than after the run, so that an edit during a long run cannot be misrecorded.
  std::vector<results::InputFile> inputs;
  results::SuiteProvenance suite;  // of a suite's task
};

// --weights for `objective`: one per objective of a multi-objective one, finite, >= 0, not all 0.
std::vector<double> CheckedWeights(const std::vector<double>& weights, const Objective& objective) {
  const std::size_t k = objective.objective_names().size();
  if (k < 2) {
    throw std::invalid_argument("optimise: --weights: " + objective.name() +
                                " has one objective; weights scalarise a multi-objective study "
                                "or problem (docs/interface.md §11)");
  }
  if (weights.size() != k) {
    throw std::invalid_argument("optimise: --weights: " + std::to_string(weights.size()) +
                                " weights for the " + std::to_string(k) + " objectives of " +
                                objective.name());
  }
  double sum = 0.0;
  for (const double w : weights) {
    if (!(std::isfinite(w) && w >= 0.0)) {
      throw std::invalid_argument("optimise: --weights: " + model::FormatShortest(w) +
                                  " is not a finite number >= 0");
    }
    sum += w;
  }
  if (!(sum > 0.0)) throw std::invalid_argument("optimise: --weights: the weights sum to zero");
  return weights;
}

// writes_outputs: this process writes --out and --write-vehicle (not an MPI rank > 0).
Prepared Prepare(const OptimiseArgs& args, bool writes_outputs) {
  if (!args.write_vehicle.empty() && args.study.empty()) {
    throw std::invalid_argument(
        "optimise: --write-vehicle needs a --study (a problem has no vehicle)");
  }
  Prepared p;
  p.optimiser = optimisers::MakeOptimiser(args.optimiser);
  if (!args.study.empty()) {
    studies::Study study = studies::LoadStudy(args.study, args.instance);
    p.harness_options = studies::HarnessOptionsFor(study);
    p.source = study.name;
    auto owned = std::make_unique<studies::StudyObjective>(std::move(study));
    p.study_objective = owned.get();
    p.objective = std::move(owned);
    p.inputs = StudyInputs(p.study_objective->study());
  } else {
    p.objective = optimisers::problems::MakeProblem(args.problem);
    p.source = args.problem;
  }
  if (!args.suite_file.empty()) {
    p.suite = SuiteOfTask({args.suite_file, args.suite_sha256},
                          args.study.empty() ? "problem:" + args.problem : p.source, args.optimiser,
                          args.seed, args.instance, args.settings, p.inputs);
  }
  // Every output is checked before the first evaluation, by the process that writes it (rank 0
  // under --mpi): a run is never lost to an output path it cannot write (a missing or read-only
  // folder, a directory, one of the inputs).
  if (writes_outputs) {
    std::vector<std::filesystem::path> inputs = InputPaths(p.inputs);
    if (!args.out.empty()) RequireOutputFile("--out", args.out, inputs);
    if (!args.write_vehicle.empty()) {
      if (!args.out.empty()) inputs.push_back(args.out);
      RequireOutputFile("--write-vehicle", args.write_vehicle, inputs);
    }
  }
  // A study's weights do not apply to a multi-objective optimiser, nor may --weights.
  if (p.optimiser->capabilities().multi_objective && !args.weights.empty()) {
    throw std::invalid_argument("optimise: --weights scalarise for single-objective optimisers; " +
                                args.optimiser + " takes the objectives as they are");
  }
  if (!args.weights.empty()) p.harness_options.weights = CheckedWeights(args.weights, *p.objective);
  p.harness_options = optimisers::ScalarisedFor(p.optimiser->capabilities(), p.harness_options);
  p.budget = args.budget > 0 ? args.budget
                             : (args.study.empty() ? kDefaultProblemBudget : kDefaultStudyBudget);
  p.harness_options.stopping.max_evaluations = p.budget;
  for (const auto& setting : args.settings) {
    ApplySetting(setting, Family(args.optimiser), *p.optimiser, p.harness_options);
  }
  return p;
}

// The ranks of this process's job as Open MPI's mpirun tells them (0: not under mpirun).
int MpirunRanks() {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  return size ? std::atoi(size) : 0;
}

int RunOptimise(const OptimiseArgs& args) {
  if (args.study.empty() == args.problem.empty()) {
    throw std::invalid_argument("optimise: give exactly one of --study and --problem");
  }
  if (args.instance != 1 && args.study.empty()) {
    throw std::invalid_argument("optimise: --instance needs a --study (a problem has no roads)");
  }
  if (Family(args.optimiser) == "python") {
    if (!args.weights.empty()) {
      throw std::invalid_argument("optimise: --weights scalarises for the built-in optimisers; " +
                                  args.optimiser + " runs in its own Python process");
    }
    if (args.mpi) {
      throw std::invalid_argument("optimise: --mpi runs the built-in optimisers; " +
                                  args.optimiser + " runs in its own Python process");
    }
    return RunPythonOptimiser(args);
  }
  // Under MPI (docs/command_line.md): every rank reads the same input; rank 0 runs the optimiser
  // and writes the file, the others evaluate the batches it sends them.
#ifdef VSOPT_HAVE_MPI
  std::unique_ptr<optimisers::mpi::Ranks> session;
  if (args.mpi) session = optimisers::mpi::StartRanks();
#else
  if (args.mpi) {
    throw std::invalid_argument(
        "optimise: --mpi: this vsopt was built without MPI (apt-get install libopenmpi-dev "
        "openmpi-bin, then configure again; -DVSOPT_MPI=ON requires it)");
  }
#endif
  if (!args.mpi && MpirunRanks() > 1) {
    throw std::invalid_argument(
        "optimise: started as one of " + std::to_string(MpirunRanks()) +
        " MPI ranks without --mpi: each would run the whole optimisation; add --mpi to spread "
        "one optimisation over them");
  }
#ifdef VSOPT_HAVE_MPI
  const bool writes_outputs = !session || session->rank() == 0;
#else
  const bool writes_outputs = true;
#endif
  std::optional<Prepared> prepared;
  std::exception_ptr input_error;
  try {
    prepared.emplace(Prepare(args, writes_outputs));
  } catch (...) {
    input_error = std::current_exception();
  }
#ifdef VSOPT_HAVE_MPI
  // Together or not at all: rank 0 must not wait for a rank that could not read its input, and
  // no rank may evaluate for a rank 0 that cannot write its outputs. A refusing rank says why
  // before the ranks agree to stop: the others then end at once, and mpirun kills the job on the
  // first non-zero exit, which could otherwise come before this rank's message.
  if (session && input_error) {
    const int status = ReportError(input_error);
    session->AllOk(false);
    return status;
  }
  if (session && !session->AllOk(true)) {
    throw std::invalid_argument(
        "optimise --mpi: another rank refused its input or outputs (its "
        "message is above); rank " +
        std::to_string(session->rank()) + " stops too");
  }
#endif
  if (input_error) std::rethrow_exception(input_error);
  auto& [optimiser, objective, study_objective, harness_options, source, budget, inputs, suite] =
      *prepared;
#ifdef VSOPT_HAVE_MPI
  if (session && session->rank() > 0) {
    session->Serve(*objective);
    return 0;
  }
  std::unique_ptr<Objective> distributed;
  if (session) distributed = session->Distribute(*objective);
  const Objective& evaluated =
      distributed ? static_cast<const Objective&>(*distributed) : *objective;
#else
  const Objective& evaluated = *objective;
#endif

  const bool progress = !args.quiet && !args.json && !args.study.empty();
  optimisers::Harness harness(evaluated, harness_options);
  ProgressObserver progress_observer(budget);
  if (progress) harness.AddObserver(progress_observer);
  if (const auto refusal = optimiser->Refusal(harness); refusal && !args.record_refusal) {
    std::cerr << "vsopt: " << args.optimiser << " refuses " << source << ": " << *refusal << '\n';
    return 2;
  }
  if (progress) {
    std::cerr << "optimising " << source << " with " << args.optimiser << " (budget " << budget
              << " evaluations" << (args.mpi ? ", batches over the MPI ranks" : "") << ")\n";
  }
  const optimisers::Summary summary = optimiser->Minimise(harness, args.seed);

  if (!args.out.empty()) {
    results::RunRecord record;
    record.study = args.study.empty() ? "problem:" + args.problem : source;
    record.optimiser = args.optimiser;
    record.seed = args.seed;
    record.instance = args.instance;
    record.run_id = results::MakeRunId(record.study, "", record.optimiser, record.seed,
                                       record.instance, args.weights);
    record.summary = summary;
    record.command_line = results::CommandLine();
    record.inputs = inputs;
    record.known_optimum = objective->known_optimum();
    record.suite = suite;
    results::FileMetadata metadata = RunMetadata();
    metadata.libraries = optimisers::LibraryVersions();
    results::WriteRuns(args.out, metadata, std::span(&record, 1));
    if (!args.json) std::cerr << "wrote " << args.out << '\n';
  }

  if (!args.write_vehicle.empty()) {
    if (summary.x_best.size() == objective->dimension()) {
      WriteDesignVehicle(*study_objective, summary.x_best,
                         "the best design of a " + args.optimiser +
                             " run (f = " + PreciseNumber(summary.f_best) + ")",
                         args.write_vehicle, args.json);
    } else {
      std::cerr << "vsopt: no best design to write to " << args.write_vehicle << '\n';
    }
  }

  const auto known = objective->known_optimum();
  if (args.json) {
    std::cout << SummaryJson(summary, args.study.empty() ? "problem" : "study", source, budget,
                             known)
                     .dump(2)
              << '\n';
  } else {
    std::cout << summary.FullReport();
    if (known) {
      std::cout << "known optimum f* = " << PreciseNumber(known->f) << " (" << known->source
                << "); relative error " << FormatNumber(RelativeError(summary.f_best, known->f))
                << '\n';
      if (const optimisers::LocalSolution* local = ReachedOtherLocalSolution(summary, *known)) {
        std::cout << "f_best is the problem's other known local solution, f = "
                  << PreciseNumber(local->f) << ": " << local->note << '\n';
      }
    }
  }
  return summary.status == optimisers::Termination::kFailure ||
                 summary.status == optimisers::Termination::kEvaluationFailed
             ? 1
             : 0;
}

}  // namespace

std::string OptimiseJson(const optimisers::Summary& summary, const optimisers::Objective& objective,
                         const std::string& source_key, const std::string& source, long budget) {
  return SummaryJson(summary, source_key, source, budget, objective.known_optimum()).dump(2);
}

std::string SettingsHelp(const std::string& prefix,
                         const std::vector<optimisers::OptionInfo>& options) {
  std::string out;
  for (const optimisers::OptionInfo& o : options) {
    out +=
        "  " + prefix + "." + o.key + " = " + o.value + ": " + optimisers::HelpWithValid(o) + "\n";
  }
  return out;
}

void AddOptimise(CLI::App& app, int& status) {
  auto args = std::make_shared<OptimiseArgs>();
  CLI::App* sub = app.add_subcommand(
      "optimise",
      "Run one optimiser on a study or a built-in analytic problem.\n"
      "Settings: --set <optimiser family>.KEY=VALUE (`vsopt list optimisers` lists each\n"
      "optimiser's options), and these (KEY = default: what it is):\n" +
          SettingsHelp("harness", optimisers::HarnessTable().List({})) +
          SettingsHelp("stop", optimisers::StoppingTable().List({})));
  sub->alias("optimize");
  auto* source = sub->add_option_group("source", "what to optimise");
  source->add_option("--study", args->study,
                     "study file (TOML), e.g. studies/thesis/damper_dirt_road.toml");
  source->add_option("--problem", args->problem,
                     "built-in problem (vsopt list problems), e.g. hs071");
  source->require_option(1);
  sub->add_option(
         "--optimiser,--optimizer", args->optimiser,
         "lfopc, dynamic-q, nlopt:<ALGORITHM>, ipopt, ceres[:lm|:dogleg] (vsopt list optimisers), "
         "python:<module>:<function>")
      ->capture_default_str();
  sub->add_option("--budget", args->budget,
                  "evaluations, finite-difference probes included (default: " +
                      std::to_string(kDefaultStudyBudget) + " for studies, " +
                      std::to_string(kDefaultProblemBudget) + " for problems)")
      ->check(WholeNumberIn(1, std::numeric_limits<long>::max()));
  // Seeds are 0 .. 2^63-1 (a run file stores an int64, docs/results_schema.md): a seed
  // of -1 would otherwise become 18446744073709551615.
  sub->add_option("--seed", args->seed, "seed of stochastic optimisers")
      ->check(WholeNumberIn(0, std::numeric_limits<std::int64_t>::max()))
      ->capture_default_str();
  sub->add_option("--instance", args->instance,
                  "re-seed every random road of the study (docs/interface.md §10); 1: the "
                  "road files' own seeds")
      ->check(WholeNumberIn(1, 1 << 30))
      ->capture_default_str();
  sub->add_option("--weights", args->weights,
                  "W1,W2,...: scalarise a multi-objective study or problem by the weighted sum "
                  "of its objectives (one weight each, >= 0), so that a single-objective "
                  "optimiser takes it; replaces the study's weights; the run id ends "
                  "__w<W1>_<W2>...")
      ->delimiter(',');
  sub->add_option("--set", args->settings, "PREFIX.KEY=VALUE, repeatable (e.g. lfopc.delta=0.5)");
  sub->add_option("--out", args->out, "write the run (summary and full history) to this HDF5 file");
  sub->add_option("--write-vehicle", args->write_vehicle,
                  "write the vehicle at the best design as a vehicle file (TOML; studies only)");
  sub->add_flag("--json", args->json, "print one JSON object with the summary");
  sub->add_flag("--quiet", args->quiet, "no progress lines on stderr");
  sub->add_flag("--mpi", args->mpi,
                "one optimisation over the ranks of `mpirun -n K` (or srun --mpi=pmix): rank 0 "
                "runs the optimiser and writes the file, every rank evaluates its share of each "
                "batch (finite-difference probes, populations); the history is the serial run's");
  // What `vsopt suite` passes its tasks.
  sub->add_option("--suite-file", args->suite_file,
                  "(set by vsopt suite) the suite this run is a task of: recorded with the run");
  sub->add_option("--suite-sha256", args->suite_sha256,
                  "(set by vsopt suite) the SHA-256 the suite file must still have");
  sub->add_flag("--record-refusal", args->record_refusal,
                "when the optimiser refuses the problem, write the refused run (status refused, "
                "the reason as its message) and exit 0 instead of 2 (used by `vsopt suite`)");
  sub->callback([args, &status] { status = RunOptimise(*args); });
}

}  // namespace vsopt::cli
