#include "optimisers/ceres/ceres_optimiser.hpp"

#include <ceres/ceres.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "optimisers/adapter_support.hpp"
#include "optimisers/family_plugins.hpp"

namespace vsopt::optimisers {
namespace {

// An objective without residuals went below f_lower, so r = sqrt(f - f_lower) does not exist.
class FBelowLowerBound : public std::domain_error {
 public:
  using std::domain_error::domain_error;
};

using adapters::CallbackError;
using option_text::Format;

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
            "ceres: f = " + Format(v.f) + " below f_lower = " + Format(f_lower_) +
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

// Ceres' names for its trust-region enums (ceres/types.h), as option values.
constexpr EnumName<ceres::TrustRegionStrategyType> kTrustRegionNames[] = {
    {ceres::LEVENBERG_MARQUARDT, "levenberg_marquardt"}, {ceres::DOGLEG, "dogleg"}};
constexpr EnumName<ceres::DoglegType> kDoglegNames[] = {{ceres::TRADITIONAL_DOGLEG, "traditional"},
                                                        {ceres::SUBSPACE_DOGLEG, "subspace"}};

// The Solver::Options we set; unset ones come from the shared stopping criteria.
struct CeresOptions {
  ceres::TrustRegionStrategyType trust_region_strategy = ceres::LEVENBERG_MARQUARDT;
  ceres::DoglegType dogleg_type = ceres::TRADITIONAL_DOGLEG;
  std::optional<long> max_num_iterations;
  std::optional<double> function_tolerance, parameter_tolerance, gradient_tolerance;
  double initial_trust_region_radius = 1e4, max_trust_region_radius = 1e16;  // Ceres' defaults
  bool use_nonmonotonic_steps = false;
  double f_lower = 0.0;
};

const OptionTable<CeresOptions>& CeresTable() {
  using O = CeresOptions;
  static const auto table =
      OptionTable<O>("ceres")
          .AddEnum("trust_region_strategy", &O::trust_region_strategy, "the trust-region step",
                   kTrustRegionNames)
          .AddEnum("dogleg_type", &O::dogleg_type, "the dogleg's subspace", kDoglegNames)
          .Add("max_num_iterations", &O::max_num_iterations,
               "iteration limit (default the shared max_iterations, else 1000)", Range::AtLeast(1),
               "stopping")
          .Add("function_tolerance", &O::function_tolerance,
               "relative decrease of the cost to stop (default the shared f_tolerance_rel)",
               Range::Positive(), "stopping")
          .Add("parameter_tolerance", &O::parameter_tolerance,
               "relative step to stop (default the shared x_tolerance_rel)", Range::Positive(),
               "stopping")
          .Add("gradient_tolerance", &O::gradient_tolerance,
               "max-norm of the projected gradient of 1/2|r|^2 to stop (default the shared "
               "gradient_tolerance)",
               Range::Positive(), "stopping")
          .Add("initial_trust_region_radius", &O::initial_trust_region_radius,
               "initial trust-region radius", Range::Positive())
          .Add("max_trust_region_radius", &O::max_trust_region_radius,
               "largest trust-region radius", Range::Positive())
          .Add("use_nonmonotonic_steps", &O::use_nonmonotonic_steps,
               "accept steps that increase the cost (Ceres' non-monotonic steps)")
          .Add("f_lower", &O::f_lower,
               "a lower bound of f, for objectives without residuals: r = sqrt(f - f_lower)",
               Range::Finite());
  return table;
}

class CeresOptimiser final : public Optimiser {
 public:
  explicit CeresOptimiser(std::string variant) : variant_(std::move(variant)) {
    if (variant_ == "dogleg") options_.trust_region_strategy = ceres::DOGLEG;
  }

  std::string name() const override { return variant_.empty() ? "ceres" : "ceres:" + variant_; }
  std::string description() const override {
    return std::string("Ceres ") + CERES_VERSION_STRING + " trust-region least squares (" +
           (options_.trust_region_strategy == ceres::DOGLEG ? "dogleg" : "Levenberg-Marquardt") +
           "), bounds only";
  }
  Capabilities capabilities() const override {
    Capabilities c;
    c.needs_gradient = true;
    c.respects_bounds = true;  // Ceres projects every trial point onto the bounds
    return c;
  }

  void SetOption(std::string_view key, std::string_view value) override {
    CeresTable().Set(options_, key, value);
  }
  std::vector<OptionInfo> Options() const override { return CeresTable().List(options_); }

 protected:
  Outcome DoMinimise(Harness& harness, std::uint64_t seed) override;

 private:
  std::string variant_;
  CeresOptions options_;
};

Optimiser::Outcome CeresOptimiser::DoMinimise(Harness& harness, std::uint64_t) {
  // Ceres has no evaluation limit: stopped at an iteration boundary, the overshoot recorded.
  adapters::BudgetModeScope scope(harness, BudgetMode::kIterationBoundary);
  const StoppingCriteria& stopping = harness.stopping();
  const int n = harness.dimension();

  std::vector<double> x(harness.initial().data(), harness.initial().data() + n);
  ceres::Problem::Options problem_options;
  ceres::Problem ceres_problem(problem_options);
  auto* cost = new HarnessCostFunction(harness, options_.f_lower);  // owned by ceres_problem
  ceres_problem.AddResidualBlock(cost, nullptr, x.data());
  for (int i = 0; i < n; ++i) {
    if (std::isfinite(harness.lower()[i])) {
      ceres_problem.SetParameterLowerBound(x.data(), i, harness.lower()[i]);
    }
    if (std::isfinite(harness.upper()[i])) {
      ceres_problem.SetParameterUpperBound(x.data(), i, harness.upper()[i]);
    }
  }

  HarnessIterationCallback callback(harness, *cost);
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;  // bounds need it in Ceres 2.1
  const CeresOptions& o = options_;
  options.trust_region_strategy_type = o.trust_region_strategy;
  options.dogleg_type = o.dogleg_type;
  options.linear_solver_type = ceres::DENSE_QR;
  options.num_threads = 1;  // the harness parallelises probes itself
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.max_num_iterations = static_cast<int>(
      o.max_num_iterations.value_or(stopping.max_iterations > 0 ? stopping.max_iterations : 1000));
  options.function_tolerance = o.function_tolerance.value_or(stopping.f_tolerance_rel);
  options.parameter_tolerance = o.parameter_tolerance.value_or(stopping.x_tolerance_rel);
  options.gradient_tolerance = o.gradient_tolerance.value_or(stopping.gradient_tolerance);
  options.initial_trust_region_radius = o.initial_trust_region_radius;
  options.max_trust_region_radius = o.max_trust_region_radius;
  options.use_nonmonotonic_steps = o.use_nonmonotonic_steps;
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
        return {harness.StopReason(), message + " (harness: stop at iteration boundary)"};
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

// The plug-in's entry point (optimisers/family_plugins.hpp): "ceres" or "ceres:<variant>".
extern "C" const vsopt::optimisers::FamilyPlugin* vsopt_plugin_ceres() {
  static const vsopt::optimisers::FamilyPlugin plugin{
      .make_optimiser =
          [](std::string_view name) {
            const std::string_view prefix = "ceres:";
            return vsopt::optimisers::MakeCeresOptimiser(
                name.starts_with(prefix) ? name.substr(prefix.size()) : std::string_view());
          },
      .optimiser_names = vsopt::optimisers::CeresOptimiserNames,
  };
  return &plugin;
}
