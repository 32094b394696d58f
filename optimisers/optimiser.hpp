#pragma once
// The optimiser interface, shared stopping criteria, one termination enum and the Summary of a
// run (docs/development.md: Ceres' Solver::Options/Summary, NLopt's stopping struct, Drake's
// SolverBase).
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "optimisers/front.hpp"
#include "optimisers/harness.hpp"
#include "optimisers/options.hpp"

namespace vsopt::optimisers {

struct Capabilities {
  bool needs_gradient = false;          // uses the harness's (exact or finite-difference) gradients
  bool inequality_constraints = false;  // takes g(x) <= 0
  bool equality_constraints = false;    // takes h(x) = 0
  bool respects_bounds = true;          // never evaluates outside [lower, upper]
  bool needs_finite_bounds = false;     // global methods: every variable must have both bounds
  bool stochastic = false;              // results depend on the seed
  // Takes two or more objectives, and only those (docs/interface.md §11); the others take one,
  // or a multi-objective problem scalarised by weights (HarnessOptions::weights).
  bool multi_objective = false;
};
std::string Describe(const Capabilities& capabilities);  // "gradient, ineq, eq, bounds, seeded"
// Weights scalarise for single-objective optimisers (docs/interface.md §11); a multi-objective
// one takes the objectives as they are: `options` without its weights for it, as they are else.
HarnessOptions ScalarisedFor(const Capabilities& capabilities, HarnessOptions options);

// Fields start at sentinels (NaN, -1, kNotRun) so that a half-filled summary is obvious.
struct Summary {
  std::string optimiser;
  std::string problem;
  std::uint64_t seed = 0;
  Termination status = Termination::kNotRun;  // docs/interface.md §6: a run's `status`
  std::string message;

  std::vector<std::string> variable_names;
  std::vector<double> lower, upper, x_initial, x_best;
  double f_initial = std::numeric_limits<double>::quiet_NaN();
  double f_best = std::numeric_limits<double>::quiet_NaN();
  double max_constraint_violation = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> criterion_names;
  std::vector<double> criteria_best;
  // A multi-objective run (docs/interface.md §11): the objectives' names, two or more (empty for
  // a single objective); f_initial and f_best are then the first objective's (HistoryRow::f).
  std::vector<std::string> objective_names;
  // HarnessOptions::weights of a scalarised multi-objective run (empty otherwise).
  std::vector<double> weights;
  // A multi-objective run's non-dominated feasible evaluations and their hypervolume (empty
  // otherwise).
  Front front;

  long n_evaluations = -1;           // every objective evaluation, probes included
  long n_gradient_evaluations = -1;  // gradients asked for (exact or finite-difference)
  long n_iterations = -1;
  long n_failed_evaluations = -1;
  long n_cache_hits = -1;
  long budget_overshoot = 0;  // evaluations past the budget, by optimisers stopped at a boundary
  double wall_time_s = -1.0;
  double evaluation_time_s = -1.0;  // of which inside the objective

  std::vector<std::pair<std::string, std::string>> options;  // every option as used
  // The harness's budget (StoppingCriteria::max_evaluations; 0: none; -1: not recorded, a file
  // written before it was) and every other harness and stopping setting as the run resolved it,
  // defaults included: "harness.<key>" and "stop.<key>" -> value (HarnessTable, StoppingTable),
  // so that a result says exactly what it was run with (docs/results_schema.md, "Provenance").
  long budget = -1;
  std::vector<std::pair<std::string, std::string>> settings;
  std::vector<IterationRecord> iterations;
  History history;  // one row per counted evaluation

  bool succeeded() const { return IsSuccess(status); }
  std::string BriefReport() const;  // one line
  std::string FullReport() const;   // several lines, for people: every field of SummaryFields()
};

// A summary of a run on `harness` by `optimiser` before it starts: the names, the box, the start,
// the budget and the harness's settings (HarnessSettings).
Summary NewSummary(const Harness& harness, std::string optimiser, std::uint64_t seed);
// What the harness knows after the run into `summary`: f_initial, the best point, the counts, the
// times, the iterations and the history (not wall_time_s). Optimiser::Minimise calls it, and so
// do runs driven from outside an Optimiser (the Python module's vsopt.Run, docs/interface.md §13).
void FinishSummary(const Harness& harness, Summary* summary);
// Every harness and stopping setting of `options` but the budget and the weights, as
// "harness.<key>" / "stop.<key>" -> value in table order: what `--set` would set them with.
std::vector<std::pair<std::string, std::string>> HarnessSettings(const HarnessOptions& options);

class Optimiser {
 public:
  virtual ~Optimiser() = default;

  virtual std::string name() const = 0;         // "lfopc", "nlopt:LN_BOBYQA", ...
  virtual std::string description() const = 0;  // one line
  virtual Capabilities capabilities() const = 0;

  // Options by key (validated when set: OptionError), and every option with its value.
  virtual void SetOption(std::string_view key, std::string_view value) = 0;
  virtual std::vector<OptionInfo> Options() const = 0;

  // Why this optimiser cannot take the problem (constraints it does not accept, missing finite
  // bounds, ...), or nullopt when it can.
  std::optional<std::string> Refusal(const Harness& harness) const;

  // Refuses (kRefused, no evaluation) or runs DoMinimise; then fills the summary from the
  // harness: counts, best point, history, times, options. Optimisers never count by themselves.
  Summary Minimise(Harness& harness, std::uint64_t seed);

 protected:
  // Extra refusal reasons beyond the capabilities.
  virtual std::optional<std::string> DoRefusal(const Harness& harness) const;
  // Runs the method on the harness; returns the termination and a message. A BudgetExhausted
  // thrown by the harness ends the run (Minimise catches it: kMaxEvaluations).
  struct Outcome {
    Termination termination = Termination::kNotRun;
    std::string message;
  };
  virtual Outcome DoMinimise(Harness& harness, std::uint64_t seed) = 0;
};

}  // namespace vsopt::optimisers
