#include "optimisers/optimiser.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "optimisers/format.hpp"
#include "optimisers/summary_fields.hpp"

namespace vsopt::optimisers {

namespace {

// Significant digits of the numbers in the reports for people (BriefReport, FullReport); messages
// and files take the shortest round-trip text (FormatShortest).
constexpr int kReportDigits = 10;
std::string ReportNumber(double v) { return FormatSignificant(v, kReportDigits); }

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

std::optional<std::string> Optimiser::Refusal(const Harness& harness) const {
  const Capabilities c = capabilities();
  const Objective& objective = harness.objective();
  if (objective.multi_objective() && !c.multi_objective && harness.options().weights.empty()) {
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
  if (harness.n_inequality() > 0 && !c.inequality_constraints) {
    return name() + " does not take inequality constraints (the problem has " +
           std::to_string(harness.n_inequality()) + ")";
  }
  if (harness.n_equality() > 0 && !c.equality_constraints) {
    return name() + " does not take equality constraints (the problem has " +
           std::to_string(harness.n_equality()) + ")";
  }
  if (c.needs_finite_bounds) {
    for (int i = 0; i < harness.dimension(); ++i) {
      if (!std::isfinite(harness.lower()(i)) || !std::isfinite(harness.upper()(i))) {
        return name() + " needs finite bounds on every variable; '" +
               harness.objective().variables()[static_cast<std::size_t>(i)].name + "' has [" +
               FormatShortest(harness.lower()(i)) + ", " + FormatShortest(harness.upper()(i)) + "]";
      }
    }
  }
  return DoRefusal(harness);
}

Summary NewSummary(const Harness& harness, std::string optimiser, std::uint64_t seed) {
  const Objective& objective = harness.objective();
  Summary s;
  s.optimiser = std::move(optimiser);
  s.problem = objective.name();
  s.seed = seed;
  for (const Variable& v : objective.variables()) s.variable_names.push_back(v.name);
  s.lower.assign(harness.lower().data(), harness.lower().data() + harness.dimension());
  s.upper.assign(harness.upper().data(), harness.upper().data() + harness.dimension());
  s.x_initial.assign(harness.initial().data(), harness.initial().data() + harness.dimension());
  s.criterion_names = objective.criterion_names();
  if (objective.multi_objective()) s.objective_names = objective.objective_names();
  s.weights = harness.options().weights;
  s.budget = harness.options().stopping.max_evaluations;
  s.settings = HarnessSettings(harness.options());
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

void FinishSummary(const Harness& harness, Summary* summary) {
  Summary& s = *summary;
  // f_initial: the value at x0 as the harness recorded it (absent only when refused).
  for (const HistoryRow& row : harness.history().rows) {
    if (row.x == s.x_initial) {
      s.f_initial = row.f;
      break;
    }
  }
  if (harness.has_best()) {
    const HistoryRow& b = harness.best();
    s.x_best = b.x;
    s.f_best = b.f;
    s.max_constraint_violation = b.constraint_violation;
    s.criteria_best = b.criteria;
  }
  s.n_evaluations = harness.n_evaluations();
  s.n_gradient_evaluations = harness.n_gradient_evaluations();
  s.n_iterations = harness.iteration();
  s.n_failed_evaluations = harness.n_failed_evaluations();
  s.n_cache_hits = harness.n_cache_hits();
  s.budget_overshoot = harness.budget_overshoot();
  s.evaluation_time_s = harness.evaluation_time_s();
  s.iterations = harness.iterations();
  s.history = harness.history();
  if (harness.objective().multi_objective()) {
    s.front = FrontOf(s.history, harness.options().feasibility_tolerance,
                      harness.objective().reference_point(), s.x_initial);
  }
}

Summary Optimiser::Minimise(Harness& harness, std::uint64_t seed) {
  const auto t0 = std::chrono::steady_clock::now();
  Summary s = NewSummary(harness, name(), seed);
  for (OptionInfo& o : Options()) s.options.emplace_back(std::move(o.key), std::move(o.value));

  if (std::optional<std::string> why = Refusal(harness)) {
    s.status = Termination::kRefused;
    s.message = *why;
  } else {
    try {
      // The initial point is evaluated first so that f_initial is always known; the cache makes
      // the optimiser's own evaluation of x0 free (this costs one evaluation of the budget only
      // for methods that never evaluate x0).
      harness.Evaluate(harness.initial(), EvaluationKind::kValue);
      const Outcome outcome = DoMinimise(harness, seed);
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
  FinishSummary(harness, &s);
  s.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

std::string Summary::BriefReport() const {
  std::string out = optimiser + " on " + problem + ": " + std::string(ToString(status));
  if (status == Termination::kRefused) return out + " (" + message + ")";
  out += ", f_best " + ReportNumber(f_best) + " (initial " + ReportNumber(f_initial) +
         "), violation " + FormatSignificant(max_constraint_violation, 3) + ", " +
         std::to_string(n_evaluations) + " evaluations, " + std::to_string(n_gradient_evaluations) +
         " gradients, " + std::to_string(n_iterations) + " iterations, " +
         FormatSignificant(wall_time_s, 3) + " s";
  return out;
}

std::string Summary::FullReport() const {
  std::ostringstream out;
  out << "optimiser:                " << optimiser << "\n";
  out << "seed:                     " << seed << "\n";
  if (budget >= 0) out << "budget:                   " << budget << " evaluations\n";
  for (const SummaryField& f : SummaryFields()) {
    if (LabelsAnotherField(f)) continue;  // shown with the values it names
    out << f.name << ":" << std::string(f.name.size() < 25 ? 25 - f.name.size() : 1, ' ')
        << FieldText(*this, f, [](double v) { return ReportNumber(v); }) << "\n";
  }
  if (!objective_names.empty()) {
    out << "objectives:               ";
    for (std::size_t i = 0; i < objective_names.size(); ++i) {
      out << (i > 0 ? ", " : "") << objective_names[i];
    }
    if (!weights.empty()) {
      out << " (weighted sum, weights";
      for (const double w : weights) out << " " << ReportNumber(w);
      out << ")";
    }
    out << "\nfront:                    " << front.f.size() << " points, hypervolume "
        << ReportNumber(front.hypervolume) << " from (";
    for (std::size_t i = 0; i < front.reference_point.size(); ++i) {
      out << (i > 0 ? ", " : "") << ReportNumber(front.reference_point[i]);
    }
    out << ")\n";
  }
  if (!options.empty()) {
    out << "options:                 ";
    for (const auto& [key, value] : options) out << " " << key << "=" << value;
    out << "\n";
  }
  // The harness and stopping settings the run resolved, defaults included (what a result file's
  // settings/ group holds), so that a report says what the run was run with.
  if (!settings.empty()) {
    out << "settings:                ";
    for (const auto& [key, value] : settings) out << " " << key << "=" << value;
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
