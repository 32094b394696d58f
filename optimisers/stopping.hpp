#pragma once
// One stopping-criteria struct, one termination enum and the per-iteration record, shared by every
// optimiser (NLopt's stopping struct, Ceres' TerminationType).
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "optimisers/enum_names.hpp"
#include "optimisers/options.hpp"

namespace vsopt::optimisers {

// One struct of stopping criteria for every optimiser; zero or infinite means "not used". Set by
// `--set stop.KEY=VALUE`, a study's [stop] table and a suite's settings, all through
// StoppingTable() (the budget, max_evaluations, by --budget or the suite's budget).
struct StoppingCriteria {
  long max_evaluations = 0;  // the budget, enforced by the harness (0: none)
  long max_iterations = 0;
  double max_time_s = 0.0;
  double f_target = -std::numeric_limits<double>::infinity();  // stop when f <= f_target
  double f_tolerance_rel = 1e-10;    // relative change of f between iterations
  double x_tolerance_rel = 1e-8;     // relative change of x between iterations
  double gradient_tolerance = 1e-6;  // norm of the (projected) gradient, where an optimiser uses it
  // max_evaluations >= 0 and every option of StoppingTable() valid; `why` says which is not
  // ("stop: x_tolerance_rel: must be finite, >= 0, got -1").
  bool IsValid(std::string* why) const;
};

// Every stopping criterion but the budget, by key: "stop.max_time_s=60", [stop] max_time_s = 60.
const OptionTable<StoppingCriteria>& StoppingTable();

enum class Termination {
  kNotRun,     // sentinel: the summary was never filled
  kConverged,  // the optimiser's own convergence test
  kFTolerance,
  kXTolerance,
  kGradientTolerance,
  kFTargetReached,
  kMaxEvaluations,  // the harness's budget
  kMaxIterations,
  kMaxTime,
  kRefused,           // the optimiser cannot take this problem (reason in the message)
  kEvaluationFailed,  // a failed evaluation under the abort policy
  kFailure,           // the optimiser itself failed (a library error code, ...)
};
// The names of docs/interface.md §6 (a run's `status` in the result file and in --json).
inline constexpr EnumName<Termination> kTerminationNames[] = {
    {Termination::kNotRun, "not_run"},
    {Termination::kConverged, "converged"},
    {Termination::kFTolerance, "f_tolerance"},
    {Termination::kXTolerance, "x_tolerance"},
    {Termination::kGradientTolerance, "gradient_tolerance"},
    {Termination::kFTargetReached, "f_target_reached"},
    {Termination::kMaxEvaluations, "max_evaluations"},
    {Termination::kMaxIterations, "max_iterations"},
    {Termination::kMaxTime, "max_time"},
    {Termination::kRefused, "refused"},
    {Termination::kEvaluationFailed, "evaluation_failed"},
    {Termination::kFailure, "failure"},
};
std::string_view ToString(Termination termination);  // "converged", "max_evaluations", ...
// The inverse of ToString (for results read back from files); nullopt for an unknown text.
std::optional<Termination> ParseTermination(std::string_view text);
bool IsSuccess(Termination termination);  // converged, a tolerance or the f target

struct IterationRecord {
  long iteration = -1;
  long evaluations = -1;                                // harness count at the end of the iteration
  double f = std::numeric_limits<double>::quiet_NaN();  // the optimiser's current point
  // At the optimiser's current point, as it measures it: the constraints only (most take
  // PointValues::violation_without_bounds; Ipopt its inf_pr), not the bounds as HistoryRow's.
  double constraint_violation = std::numeric_limits<double>::quiet_NaN();
  double step_norm = std::numeric_limits<double>::quiet_NaN();
  std::string note;  // e.g. "phase 1", "move limit 0.05", "negative curvature kept"
};

}  // namespace vsopt::optimisers
