#include "optimisers/optimiser.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "optimisers/summary_fields.hpp"

namespace vsopt::optimisers {

namespace {

std::string Num(double v, const char* format = "%.10g") {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

}  // namespace

HarnessOptions ScalarisedFor(const Capabilities& capabilities, HarnessOptions options) {
  if (capabilities.multi_objective) options.weights.clear();
  return options;
}

std::string Describe(const Capabilities& c) {
  std::string out = c.needs_gradient ? "gradient" : "derivative-free";
  if (c.inequality_constraints) out += ", ineq";
  if (c.equality_constraints) out += ", eq";
  if (c.respects_bounds) out += ", bounds";
  if (c.needs_finite_bounds) out += ", finite bounds";
  if (c.stochastic) out += ", seeded";
  if (c.multi_objective) out += ", multi-objective";
  return out;
}

std::optional<std::string> Optimiser::DoRefusal(const Harness&) const { return std::nullopt; }

std::optional<std::string> Optimiser::Refusal(const Harness& problem) const {
  const Capabilities c = capabilities();
  const Objective& objective = problem.objective();
  if (objective.multi_objective() && !c.multi_objective && problem.options().weights.empty()) {
    std::string names;
    for (const std::string& n : objective.objective_names())
      names += (names.empty() ? "" : ", ") + n;
    return name() + " minimises one objective and " + objective.name() + " has " +
           std::to_string(objective.objective_names().size()) + " (" + names +
           "): use a multi-objective method (pagmo:nsga2, pagmo:moead, pagmo:nspso, pagmo:maco) "
           "or scalarisation = \"weighted_sum\" with weights (docs/interface.md §11)";
  }
  if (!objective.multi_objective() && c.multi_objective) {
    return name() + " is multi-objective and " + objective.name() + " has one objective";
  }
  if (problem.n_inequality() > 0 && !c.inequality_constraints) {
    return name() + " does not take inequality constraints (the problem has " +
           std::to_string(problem.n_inequality()) + ")";
  }
  if (problem.n_equality() > 0 && !c.equality_constraints) {
    return name() + " does not take equality constraints (the problem has " +
           std::to_string(problem.n_equality()) + ")";
  }
  if (c.needs_finite_bounds) {
    for (int i = 0; i < problem.dimension(); ++i) {
      if (!std::isfinite(problem.lower()(i)) || !std::isfinite(problem.upper()(i))) {
        return name() + " needs finite bounds on every variable; '" +
               problem.objective().variables()[static_cast<std::size_t>(i)].name + "' has [" +
               Num(problem.lower()(i)) + ", " + Num(problem.upper()(i)) + "]";
      }
    }
  }
  return DoRefusal(problem);
}

Summary NewSummary(const Harness& problem, std::string optimiser, std::uint64_t seed) {
  const Objective& objective = problem.objective();
  Summary s;
  s.optimiser = std::move(optimiser);
  s.problem = objective.name();
  s.seed = seed;
  for (const Variable& v : objective.variables()) s.variable_names.push_back(v.name);
  s.lower.assign(problem.lower().data(), problem.lower().data() + problem.dimension());
  s.upper.assign(problem.upper().data(), problem.upper().data() + problem.dimension());
  s.x_initial.assign(problem.initial().data(), problem.initial().data() + problem.dimension());
  s.criterion_names = objective.criterion_names();
  if (objective.multi_objective()) s.objective_names = objective.objective_names();
  s.weights = problem.options().weights;
  s.budget = problem.options().stopping.max_evaluations;
  s.settings = HarnessSettings(problem.options());
  return s;
}

std::vector<std::pair<std::string, std::string>> HarnessSettings(const HarnessOptions& options) {
  std::vector<std::pair<std::string, std::string>> settings;
  for (OptionInfo& o : HarnessTable().List(options)) {
    settings.emplace_back("harness." + o.key, std::move(o.value));
  }
  for (OptionInfo& o : StoppingTable().List(options.stopping)) {
    settings.emplace_back("stop." + o.key, std::move(o.value));
  }
  return settings;
}

void FinishSummary(const Harness& problem, Summary* summary) {
  Summary& s = *summary;
  // f_initial: the value at x0 as the harness recorded it (absent only when refused).
  for (const HistoryRow& row : problem.history().rows) {
    if (row.x == s.x_initial) {
      s.f_initial = row.f;
      break;
    }
  }
  if (problem.has_best()) {
    const HistoryRow& b = problem.best();
    s.x_best = b.x;
    s.f_best = b.f;
    s.max_constraint_violation = b.constraint_violation;
    s.criteria_best = b.criteria;
  }
  s.n_evaluations = problem.n_evaluations();
  s.n_gradient_evaluations = problem.n_gradient_evaluations();
  s.n_iterations = problem.iteration();
  s.n_failed_evaluations = problem.n_failed_evaluations();
  s.n_cache_hits = problem.n_cache_hits();
  s.budget_overshoot = problem.budget_overshoot();
  s.evaluation_time_s = problem.evaluation_time_s();
  s.iterations = problem.iterations();
  s.history = problem.history();
  if (problem.objective().multi_objective()) {
    s.front = FrontOf(s.history, problem.options().feasibility_tolerance,
                      problem.objective().reference_point(), s.x_initial);
  }
}

Summary Optimiser::Minimise(Harness& problem, std::uint64_t seed) {
  const auto t0 = std::chrono::steady_clock::now();
  Summary s = NewSummary(problem, name(), seed);
  for (OptionInfo& o : Options()) s.options.emplace_back(std::move(o.key), std::move(o.value));

  if (std::optional<std::string> why = Refusal(problem)) {
    s.status = Termination::kRefused;
    s.message = *why;
  } else {
    try {
      // The initial point is evaluated first so that f_initial is always known; the cache makes
      // the optimiser's own evaluation of x0 free (this costs one evaluation of the budget only
      // for methods that never evaluate x0).
      problem.Evaluate(problem.initial(), EvaluationKind::kValue);
      const Outcome outcome = DoMinimise(problem, seed);
      s.status = outcome.termination;
      s.message = outcome.message;
      if (s.status == Termination::kNotRun) {
        s.status = Termination::kFailure;
        s.message = name() + ": DoMinimise returned no termination reason";
      }
    } catch (const TimeLimitReached& e) {
      s.status = Termination::kMaxTime;
      s.message = e.what();
    } catch (const BudgetExhausted& e) {
      s.status = Termination::kMaxEvaluations;
      s.message = e.what();
    } catch (const EvaluationAborted& e) {
      s.status = Termination::kEvaluationFailed;
      s.message = std::string("evaluation failed: ") + e.what();
    }
  }
  FinishSummary(problem, &s);
  s.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

std::string Summary::BriefReport() const {
  std::string out = optimiser + " on " + problem + ": " + std::string(ToString(status));
  if (status == Termination::kRefused) return out + " (" + message + ")";
  out += ", f_best " + Num(f_best) + " (initial " + Num(f_initial) + "), violation " +
         Num(max_constraint_violation, "%.3g") + ", " + std::to_string(n_evaluations) +
         " evaluations, " + std::to_string(n_gradient_evaluations) + " gradients, " +
         std::to_string(n_iterations) + " iterations, " + Num(wall_time_s, "%.3g") + " s";
  return out;
}

std::string Summary::FullReport() const {
  std::ostringstream out;
  out << "optimiser:                " << optimiser << "\n";
  out << "seed:                     " << seed << "\n";
  for (const SummaryField& f : SummaryFields()) {
    if (LabelsAnotherField(f)) continue;  // shown with the values it names
    out << f.name << ":" << std::string(f.name.size() < 25 ? 25 - f.name.size() : 1, ' ')
        << FieldText(*this, f, [](double v) { return Num(v); }) << "\n";
  }
  if (!objective_names.empty()) {
    out << "objectives:               ";
    for (std::size_t i = 0; i < objective_names.size(); ++i) {
      out << (i > 0 ? ", " : "") << objective_names[i];
    }
    if (!weights.empty()) {
      out << " (weighted sum, weights";
      for (const double w : weights) out << " " << Num(w);
      out << ")";
    }
    out << "\nfront:                    " << front.f.size() << " points, hypervolume "
        << Num(front.hypervolume) << " from (";
    for (std::size_t i = 0; i < front.reference_point.size(); ++i) {
      out << (i > 0 ? ", " : "") << Num(front.reference_point[i]);
    }
    out << ")\n";
  }
  if (!options.empty()) {
    out << "options:                 ";
    for (const auto& [key, value] : options) out << " " << key << "=" << value;
    out << "\n";
  }
  if (!iterations.empty()) {
    char line[160];
    std::snprintf(line, sizeof line, "%6s %8s %16s %11s %11s  %s\n", "iter", "evals", "f",
                  "violation", "step", "note");
    out << line;
    for (const IterationRecord& r : iterations) {
      std::snprintf(line, sizeof line, "%6ld %8ld %16.9g %11.3g %11.3g  ", r.iteration,
                    r.evaluations, r.f, r.constraint_violation, r.step_norm);
      out << line << r.note << "\n";
    }
  }
  return out.str();
}

}  // namespace vsopt::optimisers
