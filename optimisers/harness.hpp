#pragma once
// The harness around every objective: it counts every evaluation (finite-difference probes
// included), enforces the budget, keeps the best point, records one history row per evaluation,
// caches repeated points, applies the failure policy and computes finite-difference gradients.
// Optimisers talk to the problem only through it, so all of them count the same way
// (docs/algorithms.md, "Gradients and counting"; COCO's observer, pagmo's problem wrapper).
#include <Eigen/Dense>
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "optimisers/enum_names.hpp"
#include "optimisers/objective.hpp"
#include "optimisers/options.hpp"
#include "optimisers/stopping.hpp"

namespace vsopt::optimisers {

class FiniteDifferencePlan;

// Why an evaluation was made; a column of the history.
enum class EvaluationKind { kValue, kGradientProbe, kGradientBase, kLineSearch, kSubproblem };
std::string_view ToString(EvaluationKind kind);  // "value", "gradient_probe", ...
std::optional<EvaluationKind> ParseEvaluationKind(std::string_view text);  // inverse of ToString

enum class FailurePolicy {
  kPenalty,  // a failed evaluation returns failure_penalty (and +failure_penalty constraints)
  kAbort,    // a failed evaluation throws EvaluationAborted and ends the run
};
inline constexpr EnumName<FailurePolicy> kFailurePolicyNames[] = {
    {FailurePolicy::kPenalty, "penalty"}, {FailurePolicy::kAbort, "abort"}};
enum class FiniteDifferenceScheme { kForward, kCentral };
inline constexpr EnumName<FiniteDifferenceScheme> kFiniteDifferenceSchemeNames[] = {
    {FiniteDifferenceScheme::kForward, "forward"}, {FiniteDifferenceScheme::kCentral, "central"}};

// How the budget is enforced for the optimiser that is running.
enum class BudgetMode {
  kStrict,             // an evaluation past the budget throws BudgetExhausted (never exceeded)
  kIterationBoundary,  // evaluations go on; the optimiser polls ShouldStop() at its iteration
                       // boundaries and the overshoot is recorded (Ipopt, Ceres)
};

struct HarnessOptions {
  StoppingCriteria stopping;
  FiniteDifferenceScheme fd_scheme = FiniteDifferenceScheme::kForward;
  FailurePolicy failure_policy = FailurePolicy::kPenalty;
  double failure_penalty = 1e10;
  double feasibility_tolerance = 1e-6;  // largest constraint value that counts as feasible
  int threads = 0;                      // for parallel probes; 0: the hardware's cores
  bool cache = true;                    // repeated points are not evaluated (nor counted) again
  // scalarisation = "weighted_sum" (docs/interface.md §11): f is the weighted sum of a
  // multi-objective problem's objectives (WeightedSum), so that single-objective methods take it;
  // one weight per objective, finite, >= 0, not all 0. Empty: f is the first objective.
  std::vector<double> weights;
  // stopping.IsValid and every option of HarnessTable() valid; `why` says which is not.
  bool IsValid(std::string* why) const;
};
// The harness's options but the stopping criteria and the weights, by key: "harness.threads=1".
const OptionTable<HarnessOptions>& HarnessTable();
// sum_i w_i f_i in index order: the one summation of HarnessOptions::weights.
double WeightedSum(std::span<const double> objectives, std::span<const double> weights);

// Thrown by the harness in kStrict mode when the budget (or the time limit) is used up; the
// Optimiser base class catches it and reports kMaxEvaluations / kMaxTime.
class BudgetExhausted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// The time limit (StoppingCriteria::max_time_s) in kStrict mode: Minimise reports kMaxTime.
class TimeLimitReached : public BudgetExhausted {
 public:
  using BudgetExhausted::BudgetExhausted;
};
// Thrown under FailurePolicy::kAbort when an evaluation fails.
class EvaluationAborted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct HistoryRow {
  long index = -1;  // 0-based, in the order evaluations were counted
  std::vector<double> x;
  double f = 0.0;  // as returned to the optimiser (the penalty when failed)
  // Every objective of a multi-objective problem (the penalty each when failed); empty otherwise.
  std::vector<double> objectives;
  // max(0, max g, max |h|, max_i (lower_i - x_i), max_i (x_i - upper_i)): the bounds count, so
  // that a point outside the box (the thesis bound rule lets LFOPC and Dynamic-Q go 2 fd-steps
  // past a bound, docs/algorithms.md) is never a feasible best point.
  double constraint_violation = 0.0;
  std::vector<double> criteria;
  EvaluationKind kind = EvaluationKind::kValue;
  long iteration = 0;   // the optimiser's iteration when the evaluation was made
  double time_s = 0.0;  // since the harness was created
  bool ok = true;
  std::string failure_reason;
};
struct History {
  std::vector<HistoryRow> rows;
};

// Values at a point as the optimiser sees them.
struct PointValues {
  double f = 0.0;
  Eigen::VectorXd objectives;  // of a multi-objective problem (empty otherwise), as HistoryRow's
  Eigen::VectorXd g;           // inequalities, feasible <= 0
  Eigen::VectorXd h;           // equalities, feasible == 0
  Eigen::VectorXd residuals;   // the objective's least-squares residuals (empty when none)
  bool ok = true;
  // max(0, max g, max |h|): the constraints only; the bounds are the optimiser's business (each
  // treats them its own way), so they are left out here, not in HistoryRow::constraint_violation.
  double violation_without_bounds = 0.0;
};
struct PointGradients {
  Eigen::VectorXd df;  // n
  Eigen::MatrixXd dg;  // n_inequality x n
  Eigen::MatrixXd dh;  // n_equality x n
  Eigen::MatrixXd dr;  // n_residuals x n, by finite differences (empty when no residuals)
};

class Harness;

// Sees every counted evaluation as the harness records it (COCO's observer): progress lines on
// the command line, the tests' records of what was evaluated. Called on the harness's thread, in
// the order of the history, once the row and the best point are up to date; an exception from it
// propagates to the optimiser (rows of the same batch after it are not recorded).
class HarnessObserver {
 public:
  virtual ~HarnessObserver() = default;
  virtual void OnEvaluation(const Harness& harness, const HistoryRow& row) = 0;
};

class Harness {
 public:
  // Validates the options (std::invalid_argument naming the option) and the objective's
  // variables (finite initial point inside its bounds, lower <= upper).
  Harness(const Objective& objective, HarnessOptions options);

  // The problem, as every optimiser sees it.
  const Objective& objective() const { return objective_; }
  int dimension() const;
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  const Eigen::VectorXd& initial() const { return initial_; }
  int n_inequality() const;
  int n_equality() const;
  bool has_exact_gradient() const;
  const HarnessOptions& options() const { return options_; }
  const StoppingCriteria& stopping() const { return options_.stopping; }
  // The finite-difference step of variable i at x (the variable's fd_step or the default).
  double FiniteDifferenceStep(int i, double x_i) const;
  // The thesis bound rule (docs/algorithms.md) for LFOPC and Dynamic-Q on studies: x projected onto
  // [lower - 2 delta_i, upper + 2 delta_i], delta_i = FiniteDifferenceStep(i, x_i). Finite
  // differences from a point outside the box probe inward.
  Eigen::VectorXd ClampToBoundAllowance(const Eigen::VectorXd& x) const;

  // One counted evaluation (or a cache hit, not counted). Throws BudgetExhausted in kStrict mode
  // when the budget is used up, EvaluationAborted under kAbort on a failure.
  PointValues Evaluate(const Eigen::VectorXd& x, EvaluationKind kind = EvaluationKind::kValue);
  // Several designs (docs/interface.md §9), values in the order of xs, as Evaluate one by one
  // would give them: each design not in the cache (nor repeated earlier in xs) counts one
  // evaluation, cache hits count none, history rows follow the order of xs. A kConcurrent
  // objective's batch is split over `threads` (each part one Objective::EvaluateBatch); the
  // results do not depend on that. In kStrict mode a batch larger than the budget left is
  // evaluated up to the budget, those designs recorded, and then BudgetExhausted is thrown; in
  // kIterationBoundary mode all are evaluated and the overshoot recorded. Under kAbort the
  // whole batch is recorded and then EvaluationAborted names its first failure.
  std::vector<PointValues> EvaluateBatch(const std::vector<Eigen::VectorXd>& xs,
                                         EvaluationKind kind = EvaluationKind::kValue);
  // Values and first derivatives: the objective's exact gradient when it has one (one gradient
  // evaluation), otherwise finite differences in the harness, every probe counted and logged.
  // Probes are one-sided at a bound so that none leaves [lower, upper]; with a thread-safe
  // objective they run in parallel and the results do not depend on the number of threads.
  PointValues EvaluateWithGradient(const Eigen::VectorXd& x, PointGradients* gradients);

  // Not owned: the observer must outlive the harness's evaluations.
  void AddObserver(HarnessObserver& observer) { observers_.push_back(&observer); }

  // Budget and iteration bookkeeping.
  void set_budget_mode(BudgetMode mode) { budget_mode_ = mode; }
  BudgetMode budget_mode() const { return budget_mode_; }
  long evaluations_left() const;  // LONG_MAX without a budget
  // Why the run should stop now: kMaxEvaluations (the budget is used up), kMaxTime, or
  // kFTargetReached (a feasible point with f <= f_target); kNotRun while it may go on. Optimisers
  // that poll it at their iteration boundaries report this reason.
  Termination StopReason() const;
  bool ShouldStop() const { return StopReason() != Termination::kNotRun; }
  void EndIteration(IterationRecord record);  // increments the iteration counter
  long iteration() const { return iteration_; }

  // Counters and results.
  long n_evaluations() const { return n_evaluations_; }
  long n_gradient_evaluations() const { return n_gradient_evaluations_; }
  long n_failed_evaluations() const { return n_failed_; }
  long n_cache_hits() const { return n_cache_hits_; }
  long budget_overshoot() const;
  double elapsed_s() const;
  double evaluation_time_s() const { return evaluation_time_s_; }
  // The best point seen: feasible (HistoryRow::constraint_violation, bounds included, <=
  // feasibility_tolerance) beats infeasible; among feasible points the lowest f, among
  // infeasible ones the lowest violation. Failed evaluations never are the best.
  bool has_best() const { return best_index_ >= 0; }
  const HistoryRow& best() const;
  const History& history() const { return history_; }
  const std::vector<IterationRecord>& iterations() const { return iterations_; }

 private:
  // (implementation details: cache, counters, clock)
  // kStrict: BudgetExhausted when n_new more evaluations do not fit, TimeLimitReached when the
  // time limit is reached; nothing in kIterationBoundary mode.
  void CheckBudget(long n_new) const;
  void CheckTimeLimit() const;
  std::string BudgetMessage(long n_new) const;
  void Sanitise(Evaluation& e) const;
  // The objective's evaluations of xs[which[j]] (sanitised), seconds[j] the time of each.
  std::vector<Evaluation> Call(const std::vector<Eigen::VectorXd>& xs,
                               std::span<const std::size_t> which,
                               std::vector<double>* seconds) const;
  PointValues ToPointValues(const Evaluation& e) const;
  // Counts one evaluation, appends its history row, updates the best point and the cache.
  PointValues Record(const Eigen::VectorXd& x, std::string key, Evaluation e, EvaluationKind kind,
                     double seconds);
  int BatchThreads() const;  // 1 unless the objective is kConcurrent
  void CheckSize(const Eigen::VectorXd& x, const char* caller) const;  // std::logic_error
  // The entries of xs the objective must see: neither cached nor repeated earlier in xs (every
  // entry when the cache is off). keys (when not null): the cache key of each entry.
  std::vector<std::size_t> NewDesigns(const std::vector<Eigen::VectorXd>& xs,
                                      std::vector<std::string>* keys) const;
  std::optional<Gradient> ExactGradient(const Eigen::VectorXd& x);  // timed; none without one
  void CopyExactGradient(const Gradient& exact, PointGradients* gradients) const;
  FiniteDifferencePlan PlanFiniteDifferences(const Eigen::VectorXd& x) const;
  const Objective& objective_;
  HarnessOptions options_;
  Eigen::VectorXd lower_, upper_, initial_;
  std::vector<int> inequality_index_, equality_index_;
  BudgetMode budget_mode_ = BudgetMode::kStrict;
  long n_evaluations_ = 0;
  long n_gradient_evaluations_ = 0;
  long n_failed_ = 0;
  long n_cache_hits_ = 0;
  long iteration_ = 0;
  long best_index_ = -1;
  double evaluation_time_s_ = 0.0;
  std::chrono::steady_clock::time_point start_;
  History history_;
  std::vector<IterationRecord> iterations_;
  std::unordered_map<std::string, Evaluation> cache_;  // key: the bytes of x
  std::vector<HarnessObserver*> observers_;
};

}  // namespace vsopt::optimisers
