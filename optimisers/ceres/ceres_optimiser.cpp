#include "optimisers/ceres/ceres_optimiser.hpp"

#include <ceres/ceres.h>

#include <cmath>
#include <stdexcept>

#include "optimisers/adapter_support.hpp"

namespace vsopt::optimisers {
namespace {

// An objective without residuals went below f_lower, so r = sqrt(f - f_lower) does not exist.
class FBelowLowerBound : public std::domain_error {
 public:
  using std::domain_error::domain_error;
};

using adapters::CallbackError;
using adapters::FormatDouble;
using adapters::ParseBool;
using adapters::ParseDouble;
using adapters::ParseLong;

// The objective as residuals r(x), cost 1/2 |r|^2 (Ceres' convention): the objective's own
// residuals when it has them (their squares sum to f), otherwise one residual
// r = sqrt(f - f_lower) with a declared lower bound f_lower of f. All from the harness; Ceres'
// own numeric differences are not used because they step outside the bounds (docs/algorithms.md).
class HarnessCostFunction final : public ceres::CostFunction {
 public:
  HarnessCostFunction(Harness& harness, double f_lower)
      : harness_(&harness),
        f_lower_(f_lower),
        n_residuals_(static_cast<int>(harness.objective().n_residuals())),
        x_(harness.dimension()) {
    set_num_residuals(n_residuals_ > 0 ? n_residuals_ : 1);
    mutable_parameter_block_sizes()->push_back(harness.dimension());
  }

  const CallbackError& error() const { return error_; }
  long n_failed() const { return n_failed_; }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    if (error_.has_error()) return false;  // nothing more is evaluated after an exception
    try {
      const int n = static_cast<int>(x_.size());
      std::copy(parameters[0], parameters[0] + n, x_.data());
      const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
      const PointValues v =
          want_jacobian ? harness_->EvaluateWithGradient(x_, &gradients_) : harness_->Evaluate(x_);
      if (!v.ok) {  // Ceres shrinks the trust region and tries a shorter step
        ++n_failed_;
        return false;
      }
      if (n_residuals_ > 0) {
        if (v.residuals.size() != n_residuals_) {
          throw std::logic_error(harness_->objective().name() + ": " +
                                 std::to_string(v.residuals.size()) + " residuals, expected " +
                                 std::to_string(n_residuals_));
        }
        std::copy(v.residuals.data(), v.residuals.data() + n_residuals_, residuals);
        if (want_jacobian) {
          for (int r = 0; r < n_residuals_; ++r) {
            for (int i = 0; i < n; ++i) jacobians[0][r * n + i] = gradients_.dr(r, i);
          }
        }
        return true;
      }
      // One residual: cost 1/2 r^2 = (f - f_lower)/2, same minimisers as f.
      if (!(v.f >= f_lower_)) {
        throw FBelowLowerBound(
            "ceres: f = " + FormatDouble(v.f) + " below f_lower = " + FormatDouble(f_lower_) +
            " for an objective without least-squares residuals; set ceres.f_lower to a lower "
            "bound of f");
      }
      const double r = std::sqrt(v.f - f_lower_);
      residuals[0] = r;
      if (want_jacobian) {
        for (int i = 0; i < n; ++i) {
          jacobians[0][i] = r > 0.0 ? gradients_.df[i] / (2.0 * r) : 0.0;
        }
      }
      return true;
    } catch (...) {
      error_.Capture();
      return false;
    }
  }

 private:
  Harness* harness_;
  double f_lower_;
  int n_residuals_;
  // Scratch, reused across calls (Ceres calls Evaluate from one thread: num_threads = 1).
  mutable Eigen::VectorXd x_;
  mutable PointGradients gradients_;
  mutable CallbackError error_;
  mutable long n_failed_ = 0;
};

class HarnessIterationCallback final : public ceres::IterationCallback {
 public:
  HarnessIterationCallback(Harness& harness, const HarnessCostFunction& cost)
      : harness_(harness), cost_(cost) {}
  bool stopped_by_harness() const { return stopped_by_harness_; }

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (cost_.error().has_error()) return ceres::SOLVER_ABORT;
    IterationRecord record;
    record.iteration = s.iteration;
    record.evaluations = harness_.n_evaluations();
    record.f = 2.0 * s.cost;  // Ceres' cost is 1/2 |r|^2 (f - f_lower without residuals)
    record.constraint_violation = 0.0;
    record.step_norm = s.step_norm;
    if (!s.step_is_successful && s.iteration > 0) record.note = "step rejected";
    harness_.EndIteration(std::move(record));
    if (harness_.ShouldStop()) {
      stopped_by_harness_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  Harness& harness_;
  const HarnessCostFunction& cost_;
  bool stopped_by_harness_ = false;
};

constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

class CeresOptimiser final : public Optimiser {
 public:
  explicit CeresOptimiser(std::string variant) : variant_(std::move(variant)) {
    dogleg_ = variant_ == "dogleg";
  }

  std::string name() const override { return variant_.empty() ? "ceres" : "ceres:" + variant_; }
  std::string description() const override {
    return std::string("Ceres ") + CERES_VERSION_STRING + " trust-region least squares (" +
           (dogleg_ ? "dogleg" : "Levenberg-Marquardt") + "), bounds only";
  }
  Capabilities capabilities() const override {
    Capabilities c;
    c.needs_gradient = true;
    c.respects_bounds = true;  // Ceres projects every trial point onto the bounds
    return c;
  }

  void SetOption(std::string_view key, std::string_view value) override {
    const std::string n = name();
    auto positive = [&](double v) {
      if (!(v > 0.0)) {
        throw OptionError(n + ": option '" + std::string(key) + "' must be > 0, got " +
                          std::string(value));
      }
      return v;
    };
    if (key == "trust_region_strategy") {
      if (value == "levenberg_marquardt") {
        dogleg_ = false;
      } else if (value == "dogleg") {
        dogleg_ = true;
      } else {
        throw OptionError(n + ": option 'trust_region_strategy': '" + std::string(value) +
                          "' is not levenberg_marquardt or dogleg");
      }
    } else if (key == "dogleg_type") {
      if (value == "traditional") {
        subspace_dogleg_ = false;
      } else if (value == "subspace") {
        subspace_dogleg_ = true;
      } else {
        throw OptionError(n + ": option 'dogleg_type': '" + std::string(value) +
                          "' is not traditional or subspace");
      }
    } else if (key == "max_num_iterations") {
      const long v = ParseLong(n, key, value);
      if (v <= 0) throw OptionError(n + ": option 'max_num_iterations' must be > 0");
      max_num_iterations_ = v;
    } else if (key == "function_tolerance") {
      function_tolerance_ = positive(ParseDouble(n, key, value));
    } else if (key == "parameter_tolerance") {
      parameter_tolerance_ = positive(ParseDouble(n, key, value));
    } else if (key == "gradient_tolerance") {
      gradient_tolerance_ = positive(ParseDouble(n, key, value));
    } else if (key == "initial_trust_region_radius") {
      initial_radius_ = positive(ParseDouble(n, key, value));
    } else if (key == "max_trust_region_radius") {
      max_radius_ = positive(ParseDouble(n, key, value));
    } else if (key == "use_nonmonotonic_steps") {
      nonmonotonic_ = ParseBool(n, key, value);
    } else if (key == "f_lower") {
      const double v = ParseDouble(n, key, value);
      if (!std::isfinite(v)) throw OptionError(n + ": option 'f_lower' must be finite");
      f_lower_ = v;
    } else {
      std::string known;
      for (const OptionInfo& o : Options()) known += (known.empty() ? "" : ", ") + o.key;
      adapters::ThrowUnknownOption(n, key, known);
    }
  }

  std::vector<OptionInfo> Options() const override {
    auto text = [](double v) { return std::isnan(v) ? std::string("stopping") : FormatDouble(v); };
    return {
        {"trust_region_strategy", dogleg_ ? "dogleg" : "levenberg_marquardt",
         "levenberg_marquardt or dogleg"},
        {"dogleg_type", subspace_dogleg_ ? "subspace" : "traditional", "traditional or subspace"},
        {"max_num_iterations",
         max_num_iterations_ > 0 ? std::to_string(max_num_iterations_) : "stopping",
         "iteration limit (> 0; default the shared max_iterations, else 1000)"},
        {"function_tolerance", text(function_tolerance_),
         "relative decrease of the cost to stop (> 0; default the shared f_tolerance_rel)"},
        {"parameter_tolerance", text(parameter_tolerance_),
         "relative step to stop (> 0; default the shared x_tolerance_rel)"},
        {"gradient_tolerance", text(gradient_tolerance_),
         "max-norm of the projected gradient of 1/2|r|^2 to stop (> 0; default the shared "
         "gradient_tolerance)"},
        {"initial_trust_region_radius", FormatDouble(initial_radius_), "(> 0)"},
        {"max_trust_region_radius", FormatDouble(max_radius_), "(> 0)"},
        {"use_nonmonotonic_steps", nonmonotonic_ ? "true" : "false", "true/false"},
        {"f_lower", FormatDouble(f_lower_),
         "a lower bound of f, for objectives without residuals: r = sqrt(f - f_lower)"},
    };
  }

 protected:
  Outcome DoMinimise(Harness& problem, std::uint64_t seed) override;

 private:
  std::string variant_;
  bool dogleg_ = false;
  bool subspace_dogleg_ = false;
  long max_num_iterations_ = 0;  // 0: from the stopping criteria
  double function_tolerance_ = kUnset, parameter_tolerance_ = kUnset;
  double gradient_tolerance_ = kUnset;
  double initial_radius_ = 1e4, max_radius_ = 1e16;  // Ceres' defaults
  bool nonmonotonic_ = false;
  double f_lower_ = 0.0;
};

Optimiser::Outcome CeresOptimiser::DoMinimise(Harness& problem, std::uint64_t) {
  // Ceres has no evaluation limit: stopped at an iteration boundary, the overshoot recorded.
  adapters::BudgetModeScope scope(problem, BudgetMode::kIterationBoundary);
  const StoppingCriteria& stopping = problem.stopping();
  const int n = problem.dimension();

  std::vector<double> x(problem.initial().data(), problem.initial().data() + n);
  ceres::Problem::Options problem_options;
  ceres::Problem ceres_problem(problem_options);
  auto* cost = new HarnessCostFunction(problem, f_lower_);  // owned by ceres_problem
  ceres_problem.AddResidualBlock(cost, nullptr, x.data());
  for (int i = 0; i < n; ++i) {
    if (std::isfinite(problem.lower()[i])) {
      ceres_problem.SetParameterLowerBound(x.data(), i, problem.lower()[i]);
    }
    if (std::isfinite(problem.upper()[i])) {
      ceres_problem.SetParameterUpperBound(x.data(), i, problem.upper()[i]);
    }
  }

  HarnessIterationCallback callback(problem, *cost);
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;  // bounds need it in Ceres 2.1
  options.trust_region_strategy_type = dogleg_ ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
  options.dogleg_type = subspace_dogleg_ ? ceres::SUBSPACE_DOGLEG : ceres::TRADITIONAL_DOGLEG;
  options.linear_solver_type = ceres::DENSE_QR;
  options.num_threads = 1;  // the harness parallelises probes itself
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.max_num_iterations = static_cast<int>(
      max_num_iterations_ > 0 ? max_num_iterations_
                              : (stopping.max_iterations > 0 ? stopping.max_iterations : 1000));
  options.function_tolerance =
      std::isnan(function_tolerance_) ? stopping.f_tolerance_rel : function_tolerance_;
  options.parameter_tolerance =
      std::isnan(parameter_tolerance_) ? stopping.x_tolerance_rel : parameter_tolerance_;
  options.gradient_tolerance =
      std::isnan(gradient_tolerance_) ? stopping.gradient_tolerance : gradient_tolerance_;
  options.initial_trust_region_radius = initial_radius_;
  options.max_trust_region_radius = max_radius_;
  options.use_nonmonotonic_steps = nonmonotonic_;
  if (stopping.max_time_s > 0.0) options.max_solver_time_in_seconds = stopping.max_time_s;
  options.callbacks.push_back(&callback);
  std::string why;
  if (!options.IsValid(&why)) throw OptionError(name() + ": " + why);

  ceres::Solver::Summary summary;
  ceres::Solve(options, &ceres_problem, &summary);
  try {
    cost->error().RethrowIfAny();
  } catch (const FBelowLowerBound& e) {
    // The residual form does not hold for this objective: a failed run with the reason, and
    // the best point so far, rather than an error of the whole command.
    return {Termination::kFailure, e.what()};
  }

  std::string message = ceres::TerminationTypeToString(summary.termination_type) +
                        std::string(": ") + summary.message;
  if (cost->n_failed() > 0) {
    message += "; " + std::to_string(cost->n_failed()) + " failed evaluations";
  }
  switch (summary.termination_type) {
    case ceres::CONVERGENCE:
      if (summary.message.starts_with("Function tolerance")) {
        return {Termination::kFTolerance, message};
      }
      if (summary.message.starts_with("Gradient tolerance")) {
        return {Termination::kGradientTolerance, message};
      }
      if (summary.message.starts_with("Parameter tolerance")) {
        return {Termination::kXTolerance, message};
      }
      return {Termination::kConverged, message};
    case ceres::NO_CONVERGENCE:
      return {summary.message.find("time") != std::string::npos ? Termination::kMaxTime
                                                                : Termination::kMaxIterations,
              message};
    case ceres::USER_SUCCESS:
      if (callback.stopped_by_harness()) {
        return {problem.StopReason(), message + " (harness: stop at iteration boundary)"};
      }
      return {Termination::kConverged, message};
    default:
      return {Termination::kFailure, message};
  }
}

}  // namespace

std::unique_ptr<Optimiser> MakeCeresOptimiser(std::string_view variant) {
  if (variant != "" && variant != "lm" && variant != "dogleg") {
    throw OptionError("unknown Ceres variant '" + std::string(variant) +
                      "' (known: ceres, ceres:lm, ceres:dogleg)");
  }
  return std::make_unique<CeresOptimiser>(std::string(variant));
}

std::vector<std::string> CeresOptimiserNames() { return {"ceres", "ceres:lm", "ceres:dogleg"}; }

}  // namespace vsopt::optimisers
