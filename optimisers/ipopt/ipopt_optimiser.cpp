#include "optimisers/ipopt/ipopt_optimiser.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>
#include <vector>

#include "optimisers/adapter_support.hpp"
#include "optimisers/family_plugins.hpp"

namespace vsopt::optimisers {
namespace {

using adapters::CallbackError;
using adapters::PointCache;
using Ipopt::Index;
using Ipopt::Number;

// Ipopt 3.11 runs sequential MUMPS, which is not thread-safe (docs/algorithms.md): one solve at a
// time in the process. Also guards the scratch application used to validate options.
std::mutex& IpoptMutex() {
  static std::mutex mutex;
  return mutex;
}

// Checks `key=value` against Ipopt's own registered options (no output, nothing set):
// BadOptionValue for an unknown option or a value Ipopt would reject (the table words it).
void ValidateIpoptOption(std::string_view key, std::string_view value) {
  std::lock_guard<std::mutex> lock(IpoptMutex());
  static Ipopt::SmartPtr<Ipopt::IpoptApplication> scratch =
      new Ipopt::IpoptApplication(/*create_console_out=*/false);
  const std::string k(key), v(option_text::Trim(value));
  Ipopt::SmartPtr<const Ipopt::RegisteredOption> option = scratch->RegOptions()->GetOption(k);
  if (!Ipopt::IsValid(option)) {
    throw BadOptionValue("unknown option (not an Ipopt " IPOPT_VERSION " option)");
  }
  switch (option->Type()) {
    case Ipopt::OT_Number:
      if (!option->IsValidNumberSetting(option_text::ParseDouble(v))) {
        throw BadOptionValue("outside Ipopt's valid range, got " + v);
      }
      return;
    case Ipopt::OT_Integer: {
      const long i = option_text::ParseLong(v);
      if (i < std::numeric_limits<Index>::min() || i > std::numeric_limits<Index>::max() ||
          !option->IsValidIntegerSetting(static_cast<Index>(i))) {
        throw BadOptionValue("outside Ipopt's valid range, got " + v);
      }
      return;
    }
    case Ipopt::OT_String:
      if (!option->IsValidStringSetting(v)) {
        throw BadOptionValue("not one of Ipopt's settings, got '" + v + "'");
      }
      return;
    default:
      throw BadOptionValue("an Ipopt option of unknown type");
  }
}

// Ipopt's options as set: no vsopt-level ones, every Ipopt option passed on by name (checked
// when set by ValidateIpoptOption, applied with the type Ipopt registered for it).
struct IpoptOptions {
  OptionTable<IpoptOptions>::Settings settings = {
      {"print_level", "0"},  // quiet; --set ipopt.print_level=5 to see
      {"sb", "yes"},         // no banner
      // Ipopt 3.11 has no Hessian finite differences and we supply none.
      {"hessian_approximation", "limited-memory"},
      // Default 1e-8 relaxes the bounds, so Ipopt would evaluate outside them
      // (docs/algorithms.md).
      {"bound_relax_factor", "0"},
  };
  // vsopt's own, beside Ipopt's: the variables as Ipopt sees them (adapter_support.hpp).
  adapters::XScaling x_scaling = adapters::XScaling::kNone;
  bool IsSet(std::string_view key) const {
    return std::any_of(settings.begin(), settings.end(),
                       [&](const auto& setting) { return setting.first == key; });
  }
};

const OptionTable<IpoptOptions>& IpoptTable() {
  static const auto table =
      OptionTable<IpoptOptions>("ipopt")
          .AddEnum("x_scaling", &IpoptOptions::x_scaling,
                   "variables as Ipopt sees them: none, or x0 (each divided by the power of two "
                   "nearest |x0_i|); vsopt's, not Ipopt's",
                   adapters::kXScalingNames)
          .PassThrough(&IpoptOptions::settings, "text",
                       "Ipopt option (any Ipopt " IPOPT_VERSION
                       " option can be set as ipopt.<name>)",
                       ValidateIpoptOption);
  return table;
}

// The problem as Ipopt's TNLP: constraints g(x) <= 0 (g_l = -inf, g_u = 0) first, then h(x) = 0,
// dense Jacobian, no Hessian (limited-memory BFGS), all values and gradients from the harness.
class HarnessTnlp final : public Ipopt::TNLP {
 public:
  HarnessTnlp(Harness& harness, adapters::XScaling x_scaling)
      : harness_(harness), scale_(harness, x_scaling), cache_(harness, &scale_) {}

  const CallbackError& error() const { return error_; }
  bool stopped_by_harness() const { return stopped_by_harness_; }
  long n_failed_callbacks() const { return n_failed_callbacks_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = harness_.dimension();
    m = harness_.n_inequality() + harness_.n_equality();
    nnz_jac_g = n * m;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    // Infinite bounds stay infinite: Ipopt treats anything beyond nlp_*_bound_inf (1e19) as none.
    const Eigen::VectorXd lower = scale_.ToLibrary(harness_.lower());
    const Eigen::VectorXd upper = scale_.ToLibrary(harness_.upper());
    for (Index i = 0; i < n; ++i) {
      x_l[i] = lower[i];
      x_u[i] = upper[i];
    }
    const Index n_g = harness_.n_inequality();
    for (Index j = 0; j < m; ++j) {
      g_l[j] = j < n_g ? -kInfinity : 0.0;
      g_u[j] = 0.0;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;  // we supply x only
    const Eigen::VectorXd y0 = scale_.ToLibrary(harness_.initial());
    std::copy(y0.data(), y0.data() + n, x);
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj_value) override {
    return Guard([&] {
      const PointValues& v = Values(x);
      obj_value = v.f;
      return v.ok;
    });
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    return Guard([&] {
      const PointGradients& d = Gradients(x);
      std::copy(d.df.data(), d.df.data() + n, grad_f);
      return cache_.values().ok;
    });
  }

  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    return Guard([&] {
      const PointValues& v = Values(x);
      const Index n_g = harness_.n_inequality();
      for (Index j = 0; j < m; ++j) g[j] = j < n_g ? v.g[j] : v.h[j - n_g];
      return v.ok;
    });
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* i_row, Index* j_col,
                  Number* values) override {
    if (values == nullptr) {  // the structure: dense, row-major
      for (Index j = 0; j < m; ++j) {
        for (Index i = 0; i < n; ++i) {
          i_row[j * n + i] = j;
          j_col[j * n + i] = i;
        }
      }
      return true;
    }
    return Guard([&] {
      const PointGradients& d = Gradients(x);
      const Index n_g = harness_.n_inequality();
      for (Index j = 0; j < m; ++j) {
        for (Index i = 0; i < n; ++i) {
          values[j * n + i] = j < n_g ? d.dg(j, i) : d.dh(j - n_g, i);
        }
      }
      return cache_.values().ok;
    });
  }

  void finalize_solution(Ipopt::SolverReturn, Index, const Number*, const Number*, const Number*,
                         Index, const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {}  // the harness has the best

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj_value, Number inf_pr,
                             Number, Number, Number d_norm, Number, Number, Number, Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    if (error_.has_error()) return false;
    try {
      IterationRecord record;
      record.iteration = iter;
      record.evaluations = harness_.n_evaluations();
      record.f = obj_value;
      record.constraint_violation = inf_pr;
      record.step_norm = d_norm;
      if (mode == Ipopt::RestorationPhaseMode) record.note = "restoration phase";
      harness_.EndIteration(std::move(record));
      if (harness_.ShouldStop()) {
        stopped_by_harness_ = true;
        return false;
      }
      return true;
    } catch (...) {
      error_.Capture();
      return false;
    }
  }

 private:
  // Every callback: after an exception nothing is evaluated any more (Ipopt is told the
  // evaluation failed, and the next intermediate_callback stops it); an exception never crosses
  // into Ipopt, which would swallow it (it catches everything as NonIpopt_Exception_Thrown).
  template <typename F>
  bool Guard(F&& body) {
    if (error_.has_error()) return false;
    try {
      const bool ok = body();
      if (!ok) ++n_failed_callbacks_;
      return ok;
    } catch (...) {
      error_.Capture();
      return false;
    }
  }
  // Ipopt 3.11 first asks for the gradient at x0 itself (gradient-based scaling, on the bounds
  // when x0 is), then iterates strictly inside them (bound_push, bound_relax_factor = 0).
  const PointValues& Values(const Number* x) { return cache_.Values(x); }
  const PointGradients& Gradients(const Number* x) { return cache_.Gradients(x); }

  Harness& harness_;
  adapters::VariableScale scale_;  // before cache_, which points to it
  PointCache cache_;
  CallbackError error_;
  bool stopped_by_harness_ = false;
  long n_failed_callbacks_ = 0;
};

std::string StatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "status " + std::to_string(static_cast<int>(s));
}

class IpoptOptimiser final : public Optimiser {
 public:
  std::string name() const override { return "ipopt"; }
  std::string description() const override {
    return "Ipopt " IPOPT_VERSION
           " interior-point filter line search, L-BFGS Hessian, constraints, stops at iterations";
  }
  Capabilities capabilities() const override {
    Capabilities c;
    c.needs_gradient = true;
    c.inequality_constraints = true;
    c.equality_constraints = true;
    c.respects_bounds = true;  // with bound_relax_factor = 0 (checked in the tests)
    return c;
  }

  void SetOption(std::string_view key, std::string_view value) override {
    IpoptTable().Set(options_, key, value);
  }
  std::vector<OptionInfo> Options() const override { return IpoptTable().List(options_); }

 protected:
  Outcome DoMinimise(Harness& harness, std::uint64_t seed) override;

 private:
  IpoptOptions options_;
};

Optimiser::Outcome IpoptOptimiser::DoMinimise(Harness& harness, std::uint64_t) {
  // Ipopt has no evaluation limit (docs/algorithms.md): evaluations go on past the budget and the
  // intermediate callback stops it at the next iteration; the harness records the overshoot.
  adapters::BudgetModeScope scope(harness, BudgetMode::kIterationBoundary);
  const StoppingCriteria& stopping = harness.stopping();

  std::lock_guard<std::mutex> lock(IpoptMutex());
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication();
  Ipopt::SmartPtr<Ipopt::OptionsList> options = app->Options();
  // Each setting with the type Ipopt registered for it (ValidateIpoptOption checked it exists).
  auto apply = [&](const std::string& key, const std::string& value) {
    const Ipopt::SmartPtr<const Ipopt::RegisteredOption> option = app->RegOptions()->GetOption(key);
    bool ok = false;
    if (Ipopt::IsValid(option) && option->Type() == Ipopt::OT_Number) {
      ok = options->SetNumericValue(key, option_text::ParseDouble(value));
    } else if (Ipopt::IsValid(option) && option->Type() == Ipopt::OT_Integer) {
      ok = options->SetIntegerValue(key, static_cast<Index>(option_text::ParseLong(value)));
    } else {
      ok = options->SetStringValue(key, value);
    }
    if (!ok) throw OptionError("ipopt", key, "Ipopt rejected '" + value + "'");
  };
  if (stopping.max_iterations > 0 && !options_.IsSet("max_iter")) {
    apply("max_iter", std::to_string(stopping.max_iterations));
  }
  if (stopping.max_time_s > 0.0 && !options_.IsSet("max_cpu_time")) {
    apply("max_cpu_time", option_text::Format(stopping.max_time_s));
  }
  for (const auto& [key, value] : options_.settings) apply(key, value);
  // "" : no ipopt.opt file is read from the working directory.
  Ipopt::ApplicationReturnStatus status = app->Initialize("");
  if (status != Ipopt::Solve_Succeeded) {
    throw OptionError("ipopt: initialisation failed (" + StatusName(status) + ")");
  }

  Ipopt::SmartPtr<HarnessTnlp> tnlp = new HarnessTnlp(harness, options_.x_scaling);
  status = app->OptimizeTNLP(Ipopt::GetRawPtr(tnlp));
  tnlp->error().RethrowIfAny();

  std::string message = StatusName(status);
  if (tnlp->n_failed_callbacks() > 0) {
    message += "; " + std::to_string(tnlp->n_failed_callbacks()) +
               " callbacks reported failed evaluations";
  }
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
    case Ipopt::Feasible_Point_Found:
      return {Termination::kConverged, message};
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return {Termination::kXTolerance, message};
    case Ipopt::User_Requested_Stop:
      if (tnlp->stopped_by_harness()) {
        return {harness.StopReason(), message + " (harness: stop at iteration boundary)"};
      }
      return {Termination::kFailure, message};
    case Ipopt::Maximum_Iterations_Exceeded:
      return {Termination::kMaxIterations, message};
    case Ipopt::Maximum_CpuTime_Exceeded:
      return {Termination::kMaxTime, message};
    case Ipopt::Invalid_Option:
      throw OptionError("ipopt: " + message);
    default:
      return {Termination::kFailure, message};
  }
}

}  // namespace

std::unique_ptr<Optimiser> MakeIpoptOptimiser() { return std::make_unique<IpoptOptimiser>(); }

}  // namespace vsopt::optimisers

// The plug-in's entry point (optimisers/family_plugins.hpp).
extern "C" const vsopt::optimisers::FamilyPlugin* vsopt_plugin_ipopt() {
  static const vsopt::optimisers::FamilyPlugin plugin{
      .make_optimiser = [](std::string_view) { return vsopt::optimisers::MakeIpoptOptimiser(); },
      .optimiser_names = [] { return std::vector<std::string>{"ipopt"}; },
  };
  return &plugin;
}
