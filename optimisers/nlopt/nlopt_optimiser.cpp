#include "optimisers/nlopt/nlopt_optimiser.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "optimisers/adapter_support.hpp"
#include "optimisers/family_plugins.hpp"

namespace vsopt::optimisers {
namespace {

using adapters::CallbackError;
using adapters::PointCache;

// The algorithms we adapt, with what NLopt's documentation says they take (NLopt manual,
// "NLopt Algorithms"). Bounds are taken by all of them; the global ones need them finite.
struct AlgorithmInfo {
  std::string_view name;
  nlopt_algorithm id;
  Capabilities capabilities;
  std::string_view description;
};

constexpr Capabilities Caps(bool gradient, bool ineq, bool eq, bool finite_bounds,
                            bool stochastic) {
  Capabilities c;
  c.needs_gradient = gradient;
  c.inequality_constraints = ineq;
  c.equality_constraints = eq;
  c.respects_bounds = true;
  c.needs_finite_bounds = finite_bounds;
  c.stochastic = stochastic;
  return c;
}

// clang-format off
const AlgorithmInfo kAlgorithms[] = {
  {"LN_BOBYQA", NLOPT_LN_BOBYQA, Caps(false, false, false, false, false),
   "Powell's BOBYQA: bound-constrained quadratic-model trust region, derivative-free"},
  {"LN_COBYLA", NLOPT_LN_COBYLA, Caps(false, true, true, false, false),
   "Powell's COBYLA: linear-approximation trust region, derivative-free, constraints"},
  {"LN_NELDERMEAD", NLOPT_LN_NELDERMEAD, Caps(false, false, false, false, false),
   "Nelder-Mead simplex with bounds, derivative-free"},
  {"LN_SBPLX", NLOPT_LN_SBPLX, Caps(false, false, false, false, false),
   "Rowan's Subplex (Nelder-Mead on subspaces), derivative-free"},
  {"LN_PRAXIS", NLOPT_LN_PRAXIS, Caps(false, false, false, false, true),
   "Brent's principal-axis method, derivative-free, random restarts (seeded)"},
  {"LD_SLSQP", NLOPT_LD_SLSQP, Caps(true, true, true, false, false),
   "Kraft's SLSQP: sequential quadratic programming with BFGS, constraints"},
  {"LD_MMA", NLOPT_LD_MMA, Caps(true, true, false, false, false),
   "Svanberg's method of moving asymptotes, inequality constraints"},
  {"LD_CCSAQ", NLOPT_LD_CCSAQ, Caps(true, true, false, false, false),
   "Svanberg's CCSA with quadratic approximations, inequality constraints"},
  {"LD_LBFGS", NLOPT_LD_LBFGS, Caps(true, false, false, false, false),
   "Luksan's limited-memory BFGS with bounds"},
  {"LD_TNEWTON_PRECOND_RESTART", NLOPT_LD_TNEWTON_PRECOND_RESTART,
   Caps(true, false, false, false, false),
   "Luksan's preconditioned truncated Newton with restarts, bounds"},
  {"GN_DIRECT_L", NLOPT_GN_DIRECT_L, Caps(false, false, false, true, false),
   "Gablonsky-Kelley locally biased DIRECT, global, deterministic"},
  {"GN_CRS2_LM", NLOPT_GN_CRS2_LM, Caps(false, false, false, true, true),
   "Kaelo-Ali controlled random search with local mutation, global (seeded)"},
  {"GN_ISRES", NLOPT_GN_ISRES, Caps(false, true, true, true, true),
   "Runarsson-Yao improved stochastic ranking evolution strategy, global, constraints (seeded)"},
  {"GN_ESCH", NLOPT_GN_ESCH, Caps(false, false, false, true, true),
   "da Silva Santos' evolutionary algorithm, global, stops only at the budget (seeded)"},
};
// clang-format on

// Local methods AUGLAG may wrap: they only see the bounds (AUGLAG puts every constraint in the
// penalty), so any bound-taking local method will do.
constexpr std::string_view kAuglagLocals[] = {
    "LN_BOBYQA", "LN_COBYLA", "LN_NELDERMEAD", "LN_SBPLX", "LN_PRAXIS",
    "LD_SLSQP",  "LD_MMA",    "LD_CCSAQ",      "LD_LBFGS", "LD_TNEWTON_PRECOND_RESTART"};
constexpr std::string_view kDefaultAuglagLocal = "LN_BOBYQA";

const AlgorithmInfo* FindAlgorithm(std::string_view name) {
  for (const AlgorithmInfo& a : kAlgorithms) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

std::string KnownAlgorithms() {
  std::string s;
  for (const AlgorithmInfo& a : kAlgorithms) s += std::string(a.name) + ", ";
  return s + "AUGLAG[:<LOCAL>]";
}

// The options of every method; AUGLAG's also `local` and its tolerances. Unset tolerances come
// from the shared stopping criteria when the run starts (or from the outer method's).
struct NloptOptions {
  std::optional<double> ftol_rel, xtol_rel, stopval;
  double ftol_abs = 0.0, xtol_abs = 0.0, initial_step = 0.0, constraint_tol = 0.0;
  long maxeval = 0, population = 0, vector_storage = 0;
  std::string local;  // AUGLAG's local method
  std::optional<double> local_ftol_rel, local_xtol_rel;
  adapters::XScaling x_scaling = adapters::XScaling::kNone;
};

OptionTable<NloptOptions> MakeTable(std::string owner, bool auglag) {
  using O = NloptOptions;
  OptionTable<O> t(std::move(owner));
  t.Add("ftol_rel", &O::ftol_rel,
        "relative change of f to stop (default the shared f_tolerance_rel)", Range::NonNegative(),
        "stopping")
      .Add("xtol_rel", &O::xtol_rel,
           "relative change of x to stop (default the shared x_tolerance_rel)",
           Range::NonNegative(), "stopping")
      .Add("ftol_abs", &O::ftol_abs, "absolute change of f to stop (0: off)", Range::NonNegative())
      .Add("xtol_abs", &O::xtol_abs,
           "absolute change of every x_i to stop, in the units of x (0: off)", Range::NonNegative())
      .Add("stopval", &O::stopval, "stop when f <= stopval (default the f target)", Range::Any(),
           "stopping")
      .Add("maxeval", &O::maxeval,
           "NLopt's own objective-call limit (0: the budget); the harness enforces the budget",
           Range::AtLeast(0))
      .Add("initial_step", &O::initial_step,
           "initial step of derivative-free methods, in the units of x (0: NLopt's choice)",
           Range::NonNegative())
      .Add("population", &O::population, "population of CRS2, ISRES, ESCH (0: NLopt's default)",
           Range::AtLeast(0))
      .Add("vector_storage", &O::vector_storage,
           "stored updates of LBFGS, TNEWTON, MMA/CCSAQ (0: NLopt's default)", Range::AtLeast(0))
      .Add("constraint_tol", &O::constraint_tol, "tolerance NLopt allows on each constraint",
           Range::NonNegative())
      .AddEnum("x_scaling", &O::x_scaling,
               "variables as NLopt sees them: none, or x0 (each divided by the power of two "
               "nearest |x0_i|)",
               adapters::kXScalingNames);
  if (auglag) {
    t.Add("local", &O::local, "the local method inside AUGLAG",
          std::vector<std::string>(std::begin(kAuglagLocals), std::end(kAuglagLocals)))
        .Add("local_ftol_rel", &O::local_ftol_rel,
             "ftol_rel of the local method (default: as the outer)", Range::NonNegative(),
             "ftol_rel")
        .Add("local_xtol_rel", &O::local_xtol_rel,
             "xtol_rel of the local method (default: as the outer)", Range::NonNegative(),
             "xtol_rel");
  }
  return t;
}

// The table of `info`'s method (nullptr: AUGLAG).
const OptionTable<NloptOptions>& TableFor(const AlgorithmInfo* info) {
  static const std::map<std::string_view, OptionTable<NloptOptions>> tables = [] {
    std::map<std::string_view, OptionTable<NloptOptions>> m;
    for (const AlgorithmInfo& a : kAlgorithms) {
      m.emplace(a.name, MakeTable("nlopt:" + std::string(a.name), false));
    }
    m.emplace("AUGLAG", MakeTable("nlopt:AUGLAG", true));
    return m;
  }();
  return tables.at(info != nullptr ? info->name : "AUGLAG");
}

const char* ResultName(nlopt_result r) {
  const char* s = nlopt_result_to_string(r);
  return s != nullptr ? s : "UNKNOWN";
}

// Everything a callback needs; `opt` is the handle to force-stop (NLopt passes a force stop on
// to the subsidiary optimiser of AUGLAG).
struct CallbackContext {
  Harness* harness = nullptr;
  nlopt_opt opt = nullptr;
  PointCache* cache = nullptr;
  CallbackError error;
  long objective_calls = 0;
};

double ObjectiveCallback(unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<CallbackContext*>(data);
  if (c->error.has_error()) {
    nlopt_force_stop(c->opt);
    return std::numeric_limits<double>::infinity();
  }
  try {
    double f = 0.0;
    if (grad != nullptr) {
      const PointGradients& d = c->cache->Gradients(x);
      std::copy(d.df.data(), d.df.data() + n, grad);
      f = c->cache->values().f;
    } else {
      f = c->cache->Values(x).f;
    }
    ++c->objective_calls;
    // NLopt has no iterations of its own: one objective call is one iteration.
    IterationRecord record;
    record.iteration = c->harness->iteration();
    record.evaluations = c->harness->n_evaluations();
    record.f = f;
    record.constraint_violation = c->cache->values().violation_without_bounds;
    c->harness->EndIteration(std::move(record));
    return f;
  } catch (...) {
    c->error.Capture();
    nlopt_force_stop(c->opt);
    return std::numeric_limits<double>::infinity();
  }
}

template <bool kInequality>
void ConstraintCallback(unsigned m, double* result, unsigned n, const double* x, double* grad,
                        void* data) {
  auto* c = static_cast<CallbackContext*>(data);
  if (c->error.has_error()) {
    nlopt_force_stop(c->opt);
    std::fill(result, result + m, std::numeric_limits<double>::infinity());
    return;
  }
  try {
    if (grad != nullptr) {
      const PointGradients& d = c->cache->Gradients(x);
      const Eigen::MatrixXd& jac = kInequality ? d.dg : d.dh;
      for (unsigned i = 0; i < m; ++i) {
        for (unsigned j = 0; j < n; ++j) grad[i * n + j] = jac(i, j);
      }
    }
    const PointValues& v = grad != nullptr ? c->cache->values() : c->cache->Values(x);
    const Eigen::VectorXd& values = kInequality ? v.g : v.h;
    std::copy(values.data(), values.data() + m, result);
  } catch (...) {
    c->error.Capture();
    nlopt_force_stop(c->opt);
    std::fill(result, result + m, std::numeric_limits<double>::infinity());
  }
}

struct OptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};
using OptHandle = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptDeleter>;

class NloptOptimiser final : public Optimiser {
 public:
  // `info` nullptr: AUGLAG around `local`.
  NloptOptimiser(const AlgorithmInfo* info, std::string local) : info_(info) {
    options_.local = std::move(local);
  }

  std::string name() const override {
    return info_ != nullptr ? "nlopt:" + std::string(info_->name)
                            : "nlopt:AUGLAG:" + options_.local;
  }
  std::string description() const override {
    if (info_ != nullptr) return "NLopt " + std::string(info_->description);
    return "NLopt augmented Lagrangian (all constraints penalised) around " + options_.local +
           " for the bounds";
  }
  Capabilities capabilities() const override {
    if (info_ != nullptr) return info_->capabilities;
    Capabilities c = FindAlgorithm(options_.local)->capabilities;
    c.inequality_constraints = true;
    c.equality_constraints = true;
    return c;
  }

  void SetOption(std::string_view key, std::string_view value) override {
    TableFor(info_).Set(options_, key, value);
  }
  std::vector<OptionInfo> Options() const override { return TableFor(info_).List(options_); }

 protected:
  std::optional<std::string> DoRefusal(const Harness& harness) const override {
    const bool global = info_ != nullptr && info_->name.starts_with("GN_");
    const StoppingCriteria& s = harness.stopping();
    if (global && s.max_evaluations <= 0 && s.max_time_s <= 0.0 && options_.maxeval <= 0) {
      return name() + " stops only at an evaluation or time limit (it ignores ftol, xtol and " +
             "stopval): give it a budget";
    }
    return std::nullopt;
  }
  Outcome DoMinimise(Harness& harness, std::uint64_t seed) override;

 private:
  void Configure(nlopt_opt opt, const Harness& harness, const adapters::VariableScale& scale,
                 bool local) const;

  const AlgorithmInfo* info_;  // nullptr: AUGLAG
  NloptOptions options_;
};

void NloptOptimiser::Configure(nlopt_opt opt, const Harness& harness,
                               const adapters::VariableScale& scale, bool local) const {
  const StoppingCriteria& s = harness.stopping();
  const NloptOptions& o = options_;
  double ftol = o.ftol_rel.value_or(s.f_tolerance_rel);
  double xtol = o.xtol_rel.value_or(s.x_tolerance_rel);
  if (local) {
    ftol = o.local_ftol_rel.value_or(ftol);
    xtol = o.local_xtol_rel.value_or(xtol);
  }
  nlopt_set_ftol_rel(opt, ftol);
  nlopt_set_xtol_rel(opt, xtol);
  nlopt_set_ftol_abs(opt, o.ftol_abs);
  // xtol_abs and initial_step are in the units of x; NLopt's are those of its variables.
  const Eigen::VectorXd xtol_abs =
      scale.ToLibrary(Eigen::VectorXd::Constant(harness.dimension(), o.xtol_abs));
  nlopt_set_xtol_abs(opt, xtol_abs.data());
  if (o.initial_step > 0.0) {
    const Eigen::VectorXd step =
        scale.ToLibrary(Eigen::VectorXd::Constant(harness.dimension(), o.initial_step));
    nlopt_set_initial_step(opt, step.data());
  }
  if (o.vector_storage > 0) nlopt_set_vector_storage(opt, static_cast<unsigned>(o.vector_storage));
  if (o.population > 0) nlopt_set_population(opt, static_cast<unsigned>(o.population));
}

Optimiser::Outcome NloptOptimiser::DoMinimise(Harness& harness, std::uint64_t seed) {
  const int n = harness.dimension();
  const StoppingCriteria& s = harness.stopping();
  const nlopt_algorithm id = info_ != nullptr ? info_->id : NLOPT_AUGLAG;
  OptHandle opt(nlopt_create(id, static_cast<unsigned>(n)));
  if (!opt) throw std::runtime_error(name() + ": nlopt_create failed");

  const adapters::VariableScale scale(harness, options_.x_scaling);
  PointCache cache(harness, &scale);
  CallbackContext context;
  context.harness = &harness;
  context.opt = opt.get();
  context.cache = &cache;

  const Eigen::VectorXd lower = scale.ToLibrary(harness.lower());
  const Eigen::VectorXd upper = scale.ToLibrary(harness.upper());
  nlopt_set_lower_bounds(opt.get(), lower.data());
  nlopt_set_upper_bounds(opt.get(), upper.data());
  nlopt_set_min_objective(opt.get(), ObjectiveCallback, &context);
  Configure(opt.get(), harness, scale, /*local=*/false);
  const double stopval = options_.stopval.value_or(s.f_target);
  if (stopval > -kInfinity) nlopt_set_stopval(opt.get(), stopval);
  if (s.max_time_s > 0.0) nlopt_set_maxtime(opt.get(), s.max_time_s);
  // NLopt's maxeval counts objective calls, each of which costs one evaluation or a gradient (up
  // to 2n + 1 with central differences); the harness's kStrict budget is the hard limit.
  long maxeval = options_.maxeval;
  bool maxeval_is_budget = false;
  if (maxeval <= 0) {
    maxeval = s.max_evaluations;
    maxeval_is_budget = maxeval > 0;
  }
  if (s.max_iterations > 0 && (maxeval <= 0 || s.max_iterations < maxeval)) {
    maxeval = s.max_iterations;
    maxeval_is_budget = false;
  }
  if (maxeval > 0) {
    nlopt_set_maxeval(opt.get(),
                      static_cast<int>(std::min<long>(maxeval, std::numeric_limits<int>::max())));
  }

  std::vector<double> tol_g(harness.n_inequality(), options_.constraint_tol);
  std::vector<double> tol_h(harness.n_equality(), options_.constraint_tol);
  if (!tol_g.empty()) {
    nlopt_add_inequality_mconstraint(opt.get(), static_cast<unsigned>(tol_g.size()),
                                     ConstraintCallback<true>, &context, tol_g.data());
  }
  if (!tol_h.empty()) {
    nlopt_add_equality_mconstraint(opt.get(), static_cast<unsigned>(tol_h.size()),
                                   ConstraintCallback<false>, &context, tol_h.data());
  }
  if (info_ == nullptr) {
    OptHandle local(nlopt_create(FindAlgorithm(options_.local)->id, static_cast<unsigned>(n)));
    Configure(local.get(), harness, scale, /*local=*/true);
    nlopt_set_local_optimizer(opt.get(), local.get());  // NLopt keeps a copy
  }

  // NLopt's random generator is per thread: seed it for every run (stochastic or not, harmless).
  nlopt_srand(static_cast<unsigned long>(seed));
  harness.set_budget_mode(BudgetMode::kStrict);

  const Eigen::VectorXd y0 = scale.ToLibrary(harness.initial());
  std::vector<double> x(y0.data(), y0.data() + n);
  double f = 0.0;
  const nlopt_result r = nlopt_optimize(opt.get(), x.data(), &f);
  // A BudgetExhausted, EvaluationAborted or any other exception from a callback: re-thrown now
  // that NLopt has returned (the harness keeps the best point).
  context.error.RethrowIfAny();

  const std::string code = ResultName(r);
  switch (r) {
    case NLOPT_SUCCESS:
      return {Termination::kConverged, code};
    case NLOPT_STOPVAL_REACHED:
      return {Termination::kFTargetReached, code};
    case NLOPT_FTOL_REACHED:
      return {Termination::kFTolerance, code};
    case NLOPT_XTOL_REACHED:
      return {Termination::kXTolerance, code};
    case NLOPT_MAXEVAL_REACHED:
      // NLopt also counts the calls the harness answers from its cache (not evaluations), so
      // its maxeval, set to the budget, can be reached first: still the budget.
      return {maxeval_is_budget || (s.max_evaluations > 0 && harness.evaluations_left() <= 0)
                  ? Termination::kMaxEvaluations
                  : Termination::kMaxIterations,
              code + " (" + std::to_string(context.objective_calls) + " objective calls)"};
    case NLOPT_MAXTIME_REACHED:
      return {Termination::kMaxTime, code};
    case NLOPT_ROUNDOFF_LIMITED:
      // SLSQP reports this after converging when its line search can no longer decrease f
      // (docs/algorithms.md): the point is kept, the status recorded.
      return {Termination::kConverged, code + ": roundoff-limited, result kept"};
    default:
      return {Termination::kFailure, code + (nlopt_get_errmsg(opt.get()) != nullptr
                                                 ? std::string(": ") + nlopt_get_errmsg(opt.get())
                                                 : std::string())};
  }
}

}  // namespace

std::unique_ptr<Optimiser> MakeNloptOptimiser(std::string_view algorithm) {
  if (algorithm == "AUGLAG") {
    return std::make_unique<NloptOptimiser>(nullptr, std::string(kDefaultAuglagLocal));
  }
  if (algorithm.starts_with("AUGLAG:")) {
    auto optimiser = std::make_unique<NloptOptimiser>(nullptr, std::string(kDefaultAuglagLocal));
    optimiser->SetOption("local", algorithm.substr(7));
    return optimiser;
  }
  const AlgorithmInfo* info = FindAlgorithm(algorithm);
  if (info == nullptr) {
    throw OptionError("unknown NLopt algorithm '" + std::string(algorithm) +
                      "' (known: " + KnownAlgorithms() + ")");
  }
  return std::make_unique<NloptOptimiser>(info, "");
}

std::vector<std::string> NloptOptimiserNames() {
  std::vector<std::string> names;
  for (const AlgorithmInfo& a : kAlgorithms) names.push_back("nlopt:" + std::string(a.name));
  names.push_back("nlopt:AUGLAG:LN_BOBYQA");
  names.push_back("nlopt:AUGLAG:LD_LBFGS");
  return names;
}

}  // namespace vsopt::optimisers

// The plug-in's entry point (optimisers/family_plugins.hpp).
extern "C" const vsopt::optimisers::FamilyPlugin* vsopt_plugin_nlopt() {
  static const vsopt::optimisers::FamilyPlugin plugin{
      .make_optimiser =
          [](std::string_view name) {
            return vsopt::optimisers::MakeNloptOptimiser(
                name.substr(std::string_view("nlopt:").size()));
          },
      .optimiser_names = vsopt::optimisers::NloptOptimiserNames,
  };
  return &plugin;
}
