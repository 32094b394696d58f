#include "optimisers/harness.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <exception>
#include <thread>
#include <unordered_set>

#include "optimisers/finite_difference.hpp"
#include "optimisers/format.hpp"
#include "optimisers/parallel_for.hpp"

namespace vsopt::optimisers {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

std::string KeyOf(const Eigen::VectorXd& x) {
  return std::string(reinterpret_cast<const char*>(x.data()),
                     static_cast<std::size_t>(x.size()) * sizeof(double));
}

}  // namespace

std::string_view ToString(EvaluationKind kind) {
  switch (kind) {
    case EvaluationKind::kValue:
      return "value";
    case EvaluationKind::kGradientProbe:
      return "gradient_probe";
    case EvaluationKind::kGradientBase:
      return "gradient_base";
    case EvaluationKind::kLineSearch:
      return "line_search";
    case EvaluationKind::kSubproblem:
      return "subproblem";
  }
  return "unknown";
}

std::optional<EvaluationKind> ParseEvaluationKind(std::string_view text) {
  for (int i = 0; i <= static_cast<int>(EvaluationKind::kSubproblem); ++i) {
    const auto kind = static_cast<EvaluationKind>(i);
    if (ToString(kind) == text) return kind;
  }
  return std::nullopt;
}

const OptionTable<HarnessOptions>& HarnessTable() {
  using H = HarnessOptions;
  static const auto table =
      OptionTable<H>("harness")
          .AddEnum("fd_scheme", &H::fd_scheme, "finite differences", kFiniteDifferenceSchemeNames)
          .AddEnum("failure_policy", &H::failure_policy, "what a failed evaluation does",
                   kFailurePolicyNames)
          .Add("failure_penalty", &H::failure_penalty,
               "f returned for a failed evaluation under the penalty policy",
               Range::Positive().AndFinite())
          .Add("feasibility_tolerance", &H::feasibility_tolerance,
               "largest constraint value counted as feasible", Range::NonNegative().AndFinite())
          .Add("threads", &H::threads,
               "threads for parallel finite-difference probes (0: every core)", Range::AtLeast(0))
          .Add("cache", &H::cache, "serve repeated points from the cache");
  return table;
}

bool HarnessOptions::IsValid(std::string* why) const {
  if (!stopping.IsValid(why)) return false;
  std::optional<std::string> problem = HarnessTable().Check(*this);
  if (!problem && !weights.empty()) {
    const bool all_zero =
        std::all_of(weights.begin(), weights.end(), [](double w) { return w == 0.0; });
    for (const double w : weights) {
      if (!std::isfinite(w) || w < 0.0) problem = "weights: each must be finite and >= 0";
    }
    if (!problem && all_zero) problem = "weights: not all 0";
  }
  if (problem && why != nullptr) *why = *problem;
  return !problem;
}

double WeightedSum(std::span<const double> objectives, std::span<const double> weights) {
  if (objectives.size() != weights.size()) {
    throw std::logic_error("WeightedSum: " + std::to_string(objectives.size()) +
                           " objectives for " + std::to_string(weights.size()) + " weights");
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < objectives.size(); ++i) sum += weights[i] * objectives[i];
  return sum;
}

Harness::Harness(const Objective& objective, HarnessOptions options)
    : objective_(objective),
      options_(std::move(options)),
      start_(std::chrono::steady_clock::now()) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument(why);
  const auto& vars = objective_.variables();
  const int n = static_cast<int>(vars.size());
  if (n == 0) throw std::invalid_argument(objective_.name() + ": has no variables");
  if (!options_.weights.empty() &&
      options_.weights.size() !=
          (objective_.multi_objective() ? objective_.objective_names().size() : 0)) {
    throw std::invalid_argument(objective_.name() + ": " + std::to_string(options_.weights.size()) +
                                " weights for " +
                                std::to_string(objective_.objective_names().size()) +
                                " objectives (weights scalarise a multi-objective problem)");
  }
  lower_.resize(n);
  upper_.resize(n);
  initial_.resize(n);
  for (int i = 0; i < n; ++i) {
    const Variable& v = vars[static_cast<std::size_t>(i)];
    const std::string what = objective_.name() + ": variable '" + v.name + "': ";
    if (std::isnan(v.lower) || std::isnan(v.upper) || v.lower > v.upper) {
      throw std::invalid_argument(what + "needs lower <= upper, got [" + FormatShortest(v.lower) +
                                  ", " + FormatShortest(v.upper) + "]");
    }
    if (!std::isfinite(v.initial) || v.initial < v.lower || v.initial > v.upper) {
      throw std::invalid_argument(what + "initial value " + FormatShortest(v.initial) +
                                  " must be finite and inside [" + FormatShortest(v.lower) + ", " +
                                  FormatShortest(v.upper) + "]");
    }
    if (!std::isfinite(v.fd_step) || v.fd_step < 0.0) {
      throw std::invalid_argument(what + "fd_step must be finite and >= 0, got " +
                                  FormatShortest(v.fd_step));
    }
    lower_(i) = v.lower;
    upper_(i) = v.upper;
    initial_(i) = v.initial;
  }
  const auto& cons = objective_.constraints();
  for (std::size_t j = 0; j < cons.size(); ++j) {
    (cons[j].kind == ConstraintKind::kInequality ? inequality_index_ : equality_index_)
        .push_back(static_cast<int>(j));
  }
}

int Harness::dimension() const { return static_cast<int>(initial_.size()); }
int Harness::n_inequality() const { return static_cast<int>(inequality_index_.size()); }
int Harness::n_equality() const { return static_cast<int>(equality_index_.size()); }
bool Harness::has_exact_gradient() const { return objective_.has_gradient(); }

double Harness::FiniteDifferenceStep(int i, double x_i) const {
  const double given = objective_.variables().at(static_cast<std::size_t>(i)).fd_step;
  if (given > 0.0) return given;
  // Optimal steps for rounding error ~eps in f: O(sqrt(eps)) forward, O(cbrt(eps)) central
  // (Nocedal and Wright, 2006, section 8.1), scaled by the size of x_i.
  const double scale = std::max(1.0, std::abs(x_i));
  return options_.fd_scheme == FiniteDifferenceScheme::kForward ? std::sqrt(kEps) * scale
                                                                : std::cbrt(kEps) * scale;
}

Eigen::VectorXd Harness::ClampToBoundAllowance(const Eigen::VectorXd& x) const {
  if (x.size() != dimension()) throw std::logic_error("ClampToBoundAllowance: wrong size of x");
  Eigen::VectorXd y = x;
  for (int i = 0; i < dimension(); ++i) {
    const double allowance = 2.0 * FiniteDifferenceStep(i, x(i));
    y(i) = std::clamp(x(i), lower_(i) - allowance, upper_(i) + allowance);
  }
  return y;
}

long Harness::evaluations_left() const {
  const long budget = options_.stopping.max_evaluations;
  if (budget <= 0) return LONG_MAX;
  return std::max(0L, budget - n_evaluations_);
}

long Harness::budget_overshoot() const {
  const long budget = options_.stopping.max_evaluations;
  if (budget <= 0) return 0;
  return std::max(0L, n_evaluations_ - budget);
}

double Harness::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

Termination Harness::StopReason() const {
  const StoppingCriteria& s = options_.stopping;
  if (s.max_evaluations > 0 && n_evaluations_ >= s.max_evaluations) {
    return Termination::kMaxEvaluations;
  }
  if (s.max_time_s > 0.0 && std::isfinite(s.max_time_s) && elapsed_s() >= s.max_time_s) {
    return Termination::kMaxTime;
  }
  if (has_best()) {
    const HistoryRow& b = best();
    if (b.constraint_violation <= options_.feasibility_tolerance && b.f <= s.f_target) {
      return Termination::kFTargetReached;
    }
  }
  return Termination::kNotRun;
}

void Harness::EndIteration(IterationRecord record) {
  record.iteration = iteration_;
  if (record.evaluations < 0) record.evaluations = n_evaluations_;
  iterations_.push_back(std::move(record));
  ++iteration_;
}

const HistoryRow& Harness::best() const {
  if (best_index_ < 0) throw std::logic_error("Harness::best: no successful evaluation yet");
  return history_.rows[static_cast<std::size_t>(best_index_)];
}

std::string Harness::BudgetMessage(long n_new) const {
  return "budget of " + std::to_string(options_.stopping.max_evaluations) +
         " evaluations: " + std::to_string(n_new) + " more needed, " +
         std::to_string(evaluations_left()) + " left";
}

void Harness::CheckTimeLimit() const {
  const double limit = options_.stopping.max_time_s;
  if (limit > 0.0 && std::isfinite(limit) && elapsed_s() >= limit) {
    throw TimeLimitReached("time limit of " + FormatShortest(limit) + " s reached");
  }
}

void Harness::CheckBudget(long n_new) const {
  if (budget_mode_ != BudgetMode::kStrict || n_new <= 0) return;
  if (n_new > evaluations_left()) throw BudgetExhausted(BudgetMessage(n_new));
  CheckTimeLimit();
}

void Harness::Sanitise(Evaluation& e) const {
  if (!e.ok) {
    if (e.failure_reason.empty()) e.failure_reason = "failed (no reason given)";
    return;
  }
  const std::size_t m = objective_.n_residuals();
  if (e.residuals.size() != m) {
    throw std::logic_error(objective_.name() + ": returned " + std::to_string(e.residuals.size()) +
                           " residuals, expected " + std::to_string(m));
  }
  bool finite = std::isfinite(e.value);
  for (double o : e.objectives) finite = finite && std::isfinite(o);
  for (double c : e.constraints) finite = finite && std::isfinite(c);
  for (double r : e.residuals) finite = finite && std::isfinite(r);
  if (!finite) {
    e.ok = false;
    e.failure_reason = "non-finite objective, constraint or residual value";
  }
}

std::vector<Evaluation> Harness::Call(const std::vector<Eigen::VectorXd>& xs,
                                      std::span<const std::size_t> which,
                                      std::vector<double>* seconds) const {
  // Contiguous chunks, one per thread, each one call of the objective's batch: a design's result
  // does not depend on the chunk it falls in (Objective::DoEvaluateBatch), so neither the
  // results nor their order depend on the number of threads.
  const std::size_t n = which.size();
  std::vector<Evaluation> results(n);
  seconds->assign(n, 0.0);
  ParallelParts(n, BatchThreads(), [&](std::size_t begin, std::size_t end) {
    std::vector<std::vector<double>> designs;
    designs.reserve(end - begin);
    for (std::size_t j = begin; j < end; ++j) {
      const Eigen::VectorXd& x = xs[which[j]];
      designs.emplace_back(x.data(), x.data() + x.size());
    }
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<Evaluation> part = objective_.EvaluateBatch(designs);
    const double each =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() /
        static_cast<double>(end - begin);
    for (std::size_t j = begin; j < end; ++j) {
      results[j] = std::move(part[j - begin]);
      (*seconds)[j] = each;
    }
  });
  for (Evaluation& e : results) Sanitise(e);
  return results;
}

PointValues Harness::ToPointValues(const Evaluation& e) const {
  PointValues pv;
  pv.g.resize(n_inequality());
  pv.h.resize(n_equality());
  pv.ok = e.ok;
  const double penalty = options_.failure_penalty;
  if (e.ok) {
    pv.f = options_.weights.empty() ? e.value : WeightedSum(e.objectives, options_.weights);
    pv.objectives = Eigen::Map<const Eigen::VectorXd>(
        e.objectives.data(), static_cast<Eigen::Index>(e.objectives.size()));
    for (int k = 0; k < n_inequality(); ++k) {
      pv.g(k) = e.constraints[static_cast<std::size_t>(inequality_index_[k])];
    }
    for (int k = 0; k < n_equality(); ++k) {
      pv.h(k) = e.constraints[static_cast<std::size_t>(equality_index_[k])];
    }
    pv.residuals = Eigen::Map<const Eigen::VectorXd>(e.residuals.data(),
                                                     static_cast<Eigen::Index>(e.residuals.size()));
  } else {
    // The penalty policy: a failed point looks very bad and very infeasible; the residuals
    // are chosen so that their squares still sum to f.
    pv.f = penalty;
    if (objective_.multi_objective()) {
      pv.objectives = Eigen::VectorXd::Constant(
          static_cast<Eigen::Index>(objective_.objective_names().size()), penalty);
    }
    pv.g.setConstant(penalty);
    pv.h.setConstant(penalty);
    const auto m = static_cast<Eigen::Index>(objective_.n_residuals());
    pv.residuals =
        Eigen::VectorXd::Constant(m, m > 0 ? std::sqrt(penalty / static_cast<double>(m)) : 0.0);
  }
  double violation = 0.0;
  if (pv.g.size() > 0) violation = std::max(violation, pv.g.maxCoeff());
  if (pv.h.size() > 0) violation = std::max(violation, pv.h.cwiseAbs().maxCoeff());
  pv.violation_without_bounds = violation;
  return pv;
}

PointValues Harness::Record(const Eigen::VectorXd& x, std::string key, Evaluation e,
                            EvaluationKind kind, double seconds) {
  PointValues pv = ToPointValues(e);
  HistoryRow row;
  row.index = n_evaluations_;
  row.x.assign(x.data(), x.data() + x.size());
  row.f = pv.f;
  row.objectives.assign(pv.objectives.data(), pv.objectives.data() + pv.objectives.size());
  // The bounds count in the row's violation (and so in the best point), not in pv.
  double violation = pv.violation_without_bounds;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    violation = std::max({violation, lower_(i) - x(i), x(i) - upper_(i)});
  }
  row.constraint_violation = violation;
  row.criteria = e.criteria;
  if (row.criteria.empty() && !objective_.criterion_names().empty()) {
    row.criteria.assign(objective_.criterion_names().size(),
                        std::numeric_limits<double>::quiet_NaN());
  }
  row.kind = kind;
  row.iteration = iteration_;
  row.time_s = elapsed_s();
  row.ok = e.ok;
  row.failure_reason = e.failure_reason;

  ++n_evaluations_;
  if (!e.ok) ++n_failed_;
  evaluation_time_s_ += seconds;
  history_.rows.push_back(std::move(row));
  if (e.ok) {
    const HistoryRow& candidate = history_.rows.back();
    const double tol = options_.feasibility_tolerance;
    bool better = best_index_ < 0;
    if (!better) {
      const HistoryRow& b = best();
      const bool cand_feasible = candidate.constraint_violation <= tol;
      const bool best_feasible = b.constraint_violation <= tol;
      if (cand_feasible != best_feasible) {
        better = cand_feasible;
      } else if (cand_feasible) {
        better = candidate.f < b.f;
      } else {
        better = candidate.constraint_violation < b.constraint_violation;
      }
    }
    if (better) best_index_ = candidate.index;
  }
  if (options_.cache) cache_.emplace(std::move(key), std::move(e));
  for (HarnessObserver* observer : observers_) observer->OnEvaluation(*this, history_.rows.back());
  return pv;
}

void Harness::CheckSize(const Eigen::VectorXd& x, const char* caller) const {
  if (x.size() != dimension()) {
    throw std::logic_error(objective_.name() + ": Harness::" + caller + " got " +
                           std::to_string(x.size()) + " variables, expected " +
                           std::to_string(dimension()));
  }
}

std::vector<std::size_t> Harness::NewDesigns(const std::vector<Eigen::VectorXd>& xs,
                                             std::vector<std::string>* keys) const {
  std::vector<std::string> own_keys;
  if (keys == nullptr) keys = &own_keys;
  keys->resize(xs.size());
  std::vector<std::size_t> which;
  std::unordered_set<std::string> seen;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    (*keys)[k] = KeyOf(xs[k]);
    if (options_.cache && (cache_.count((*keys)[k]) > 0 || !seen.insert((*keys)[k]).second)) {
      continue;
    }
    which.push_back(k);
  }
  return which;
}

PointValues Harness::Evaluate(const Eigen::VectorXd& x, EvaluationKind kind) {
  return EvaluateBatch({x}, kind).front();
}

int Harness::BatchThreads() const {
  if (objective_.thread_safety() != ThreadSafety::kConcurrent) return 1;
  if (options_.threads > 0) return options_.threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

std::vector<PointValues> Harness::EvaluateBatch(const std::vector<Eigen::VectorXd>& xs,
                                                EvaluationKind kind) {
  const std::size_t n = xs.size();
  for (const Eigen::VectorXd& x : xs) CheckSize(x, "Evaluate");
  std::vector<std::string> keys;
  std::vector<std::size_t> to_evaluate = NewDesigns(xs, &keys);
  // kStrict: nothing once the time is up; else as many designs as the budget takes, in order.
  // Those are recorded, then BudgetExhausted says why the rest were not evaluated.
  std::optional<BudgetExhausted> exhausted;
  std::size_t end = n;  // designs [0, end) are evaluated or served from the cache
  if (budget_mode_ == BudgetMode::kStrict && !to_evaluate.empty()) {
    CheckTimeLimit();
    const long left = evaluations_left();
    if (static_cast<long>(to_evaluate.size()) > left) {
      exhausted.emplace(BudgetMessage(static_cast<long>(to_evaluate.size())));
      end = to_evaluate[static_cast<std::size_t>(left)];
      to_evaluate.resize(static_cast<std::size_t>(left));
    }
  }

  std::vector<double> seconds;
  std::vector<Evaluation> results;
  if (!to_evaluate.empty()) results = Call(xs, to_evaluate, &seconds);

  // Recorded in the order of xs, so that the history does not depend on the number of threads;
  // an exception from the objective left the harness as it was.
  std::vector<PointValues> values(n);
  std::optional<std::string> first_failure;
  std::size_t j = 0;  // the next entry of to_evaluate
  for (std::size_t k = 0; k < end; ++k) {
    std::string reason;
    if (j < to_evaluate.size() && to_evaluate[j] == k) {
      reason = results[j].failure_reason;
      values[k] = Record(xs[k], std::move(keys[k]), std::move(results[j]), kind, seconds[j]);
      ++j;
    } else {
      const Evaluation& cached = cache_.at(keys[k]);
      ++n_cache_hits_;
      reason = cached.failure_reason;
      values[k] = ToPointValues(cached);
    }
    if (!values[k].ok && !first_failure) first_failure = std::move(reason);
  }
  if (first_failure && options_.failure_policy == FailurePolicy::kAbort) {
    throw EvaluationAborted(*first_failure);
  }
  if (exhausted) throw *exhausted;
  return values;
}

std::optional<Gradient> Harness::ExactGradient(const Eigen::VectorXd& x) {
  if (!has_exact_gradient()) return std::nullopt;
  const auto t0 = std::chrono::steady_clock::now();
  Gradient g = objective_.EvaluateGradient(std::span<const double>(x.data(), x.size()));
  evaluation_time_s_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return g;
}

void Harness::CopyExactGradient(const Gradient& exact, PointGradients* gradients) const {
  const auto row = [](const std::vector<double>& v) {
    return Eigen::Map<const Eigen::RowVectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  };
  gradients->df = row(exact.value).transpose();
  for (int k = 0; k < n_inequality(); ++k) {
    gradients->dg.row(k) = row(exact.constraints[static_cast<std::size_t>(inequality_index_[k])]);
  }
  for (int k = 0; k < n_equality(); ++k) {
    gradients->dh.row(k) = row(exact.constraints[static_cast<std::size_t>(equality_index_[k])]);
  }
  if (exact.residuals.size() == objective_.n_residuals()) {
    for (std::size_t k = 0; k < exact.residuals.size(); ++k) {
      gradients->dr.row(static_cast<Eigen::Index>(k)) = row(exact.residuals[k]);
    }
  }
}

FiniteDifferencePlan Harness::PlanFiniteDifferences(const Eigen::VectorXd& x) const {
  Eigen::VectorXd steps(x.size());
  for (int i = 0; i < dimension(); ++i) steps(i) = FiniteDifferenceStep(i, x(i));
  return FiniteDifferencePlan(x, lower_, upper_, steps, options_.fd_scheme);
}

PointValues Harness::EvaluateWithGradient(const Eigen::VectorXd& x, PointGradients* gradients) {
  if (gradients == nullptr) throw std::logic_error("EvaluateWithGradient: gradients is null");
  CheckSize(x, "EvaluateWithGradient");
  // The exact gradient first (it costs no function evaluation): then finite differences are
  // needed only for a residual Jacobian it lacks.
  const std::optional<Gradient> exact = ExactGradient(x);
  const std::size_t m = objective_.n_residuals();
  const bool fd_values = !exact;
  const bool fd_residuals = m > 0 && (!exact || exact->residuals.size() != m);
  const FiniteDifferencePlan plan =
      fd_values || fd_residuals ? PlanFiniteDifferences(x) : FiniteDifferencePlan();

  // The base point and every probe within the budget, or none of them.
  std::vector<Eigen::VectorXd> designs = {x};
  designs.insert(designs.end(), plan.probes().begin(), plan.probes().end());
  CheckBudget(static_cast<long>(NewDesigns(designs, nullptr).size()));
  const PointValues base = Evaluate(x, EvaluationKind::kGradientBase);
  const std::vector<PointValues> at_probes =
      EvaluateBatch(plan.probes(), EvaluationKind::kGradientProbe);
  ++n_gradient_evaluations_;

  gradients->df.setZero(dimension());
  gradients->dg.setZero(n_inequality(), dimension());
  gradients->dh.setZero(n_equality(), dimension());
  gradients->dr.setZero(static_cast<Eigen::Index>(m), dimension());
  if (exact) CopyExactGradient(*exact, gradients);
  plan.Assemble(base, at_probes, fd_values, fd_residuals, gradients);
  return base;
}

}  // namespace vsopt::optimisers
