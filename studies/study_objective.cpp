#include "studies/study_objective.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "model/lockstep.hpp"
#include "optimisers/parallel_for.hpp"
#include "studies/design_rules.hpp"

namespace vsopt::studies {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool Applies(const ObjectiveTerm& term, const StudyCase& c) {
  return !term.case_name || *term.case_name == c.name;
}

}  // namespace

model::Criteria CombineRealisations(std::span<const model::Criteria> realisations,
                                    CaseStatistic statistic, double k) {
  if (realisations.empty()) throw std::invalid_argument("CombineRealisations: no realisation");
  if (realisations.size() == 1) return realisations.front();
  model::Criteria out = realisations.front();
  const auto n = static_cast<double>(realisations.size());
  for (std::size_t j = 0; j < out.values.size(); ++j) {
    double sum = 0.0;
    for (const model::Criteria& c : realisations) sum += c.values.at(j);
    const double mean = sum / n;
    double value = mean;
    if (statistic == CaseStatistic::kMeanPlusStd) {
      double squares = 0.0;
      for (const model::Criteria& c : realisations) {
        squares += (c.values[j] - mean) * (c.values[j] - mean);
      }
      value += k * std::sqrt(squares / (n - 1.0));
    }
    out.values[j] = value;
  }
  return out;
}

// One design through every case: its criteria per case, or why it failed.
struct StudyObjective::DesignRun {
  bool ok = false;
  std::string failure_reason;
  std::vector<model::Criteria> criteria;  // per case
  double simulated_time_s = 0.0;
};

StudyObjective::StudyObjective(Study study) : study_(std::move(study)) {
  const std::string file = study_.file.string();
  // Every objective's terms in one list, each with its objective's index (one objective, 0, for
  // [[objective]]).
  terms_ = study_.objective;
  term_goal_.assign(terms_.size(), 0);
  for (std::size_t k = 0; k < study_.objectives.size(); ++k) {
    const NamedObjective& o = study_.objectives[k];
    objective_names_.push_back(o.name);
    if (o.reference) reference_point_.push_back(*o.reference);
    terms_.insert(terms_.end(), o.terms.begin(), o.terms.end());
    term_goal_.insert(term_goal_.end(), o.terms.size(), k);
  }
  for (const auto& v : study_.variables) {
    targets_.push_back(v.target);
    variables_.push_back(v.variable);
  }
  // Roads: prepared once here for every evaluation (the envelope of a disc tyre is the costly
  // part); cases on the same road file share one.
  for (const auto& road : study_.roads) {
    prepared_.push_back(std::make_unique<model::PreparedRoad>(road, study_.vehicle));
  }
  // Each case's run length, window and criteria, fixed for every evaluation: their errors (a window
  // holding no sample of the run) are the study's and are thrown here, before any simulation.
  const int n_axles = static_cast<int>(study_.vehicle.axles.size());
  for (std::size_t i = 0; i < study_.cases.size(); ++i) {
    const StudyCase& c = study_.cases[i];
    model::SimulationOptions options;
    options.dt_s = study_.dt_s;
    options.output_every = study_.output_every;
    options.duration_s = c.duration_s;
    options_.push_back(options);
    durations_.push_back(
        model::SimulatedDuration(prepared_road(i), model::KmhToMps(c.speed_kmh), options));
    std::vector<model::CriteriaPlan> plans;
    for (std::size_t r = 0; r < c.road_indices.size(); ++r) {
      plans.push_back(model::PlanCriteria(n_axles, prepared_road(i, r),
                                          model::KmhToMps(c.speed_kmh), options, {c.window, {}}));
    }
    plans_.push_back(std::move(plans));
  }
  const auto catalogue = model::CriteriaCatalogue(n_axles);
  for (const auto& c : study_.cases) {
    for (const auto& info : catalogue) criterion_names_.push_back(c.name + "/" + info.name);
  }
  for (std::size_t k = 0; k < study_.constraints.size(); ++k) {
    const StudyConstraint& sc = study_.constraints[k];
    for (std::size_t i = 0; i < study_.cases.size(); ++i) {
      const std::string& case_name = study_.cases[i].name;
      if (sc.case_name && *sc.case_name != case_name) continue;
      if (sc.upper) {
        constraint_terms_.push_back({k, i, true, *sc.upper});
        constraint_info_.push_back({fmt::format("{}/{}<={}", case_name, sc.criterion, *sc.upper),
                                    optimisers::ConstraintKind::kInequality});
      }
      if (sc.lower) {
        constraint_terms_.push_back({k, i, false, *sc.lower});
        constraint_info_.push_back({fmt::format("{}/{}>={}", case_name, sc.criterion, *sc.lower),
                                    optimisers::ConstraintKind::kInequality});
      }
    }
  }
  // Residuals: one per (case, term that applies) when every product of weights is >= 0, so that
  // their squares are the terms of the objective (of a single-objective study only).
  bool all_nonnegative = objective_names_.empty();
  std::size_t pairs = 0;
  for (const auto& c : study_.cases) {
    for (const auto& t : terms_) {
      if (!Applies(t, c)) continue;
      ++pairs;
      if (c.weight < 0.0 || t.weight < 0.0) all_nonnegative = false;
    }
  }
  n_residuals_ = all_nonnegative ? pairs : 0;

  // Normalisers: one evaluation of the initial design when any term asks for them.
  normalisers_.assign(study_.cases.size(), std::vector<double>(terms_.size(), kNaN));
  bool any_normalised = false;
  for (std::size_t i = 0; i < study_.cases.size(); ++i) {
    for (std::size_t t = 0; t < terms_.size(); ++t) {
      if (!Applies(terms_[t], study_.cases[i])) continue;
      normalisers_[i][t] = 1.0;
      any_normalised = any_normalised || terms_[t].normalise;
    }
  }
  if (any_normalised) {
    const std::vector<double> x0 = study_.initial();
    const DesignRun initial = Run(x0);
    if (!initial.ok) {
      throw InputError(
          file, "objective",
          "normalise needs the initial design, which failed: " + initial.failure_reason);
    }
    for (std::size_t i = 0; i < study_.cases.size(); ++i) {
      for (std::size_t t = 0; t < terms_.size(); ++t) {
        const ObjectiveTerm& term = terms_[t];
        if (!term.normalise || !Applies(term, study_.cases[i])) continue;
        const double n = initial.criteria[i].Get(term.criterion);
        if (!(std::isfinite(n) && n > 0.0)) {
          throw InputError(file, TermKey(t) + ".normalise",
                           term.criterion + " is " + fmt::format("{}", n) + " in case \"" +
                               study_.cases[i].name +
                               "\" at the initial design; cannot normalise by it");
        }
        normalisers_[i][t] = n;
      }
    }
  }
}

const model::PreparedRoad& StudyObjective::prepared_road(std::size_t case_index,
                                                         std::size_t realisation) const {
  return *prepared_.at(study_.cases.at(case_index).road_indices.at(realisation));
}

double StudyObjective::normaliser(std::size_t case_index, std::size_t term_index) const {
  return normalisers_.at(case_index).at(term_index);
}

std::string StudyObjective::TermKey(std::size_t t) const {
  if (study_.objectives.empty()) return "objective[" + std::to_string(t + 1) + "]";
  std::size_t first = 0;  // the index in terms_ of the first term of t's objective
  while (term_goal_[first] != term_goal_[t]) ++first;
  return "objectives[" + std::to_string(term_goal_[t] + 1) + "].terms[" +
         std::to_string(t - first + 1) + "]";
}

model::Vehicle StudyObjective::VehicleAt(std::span<const double> x) const {
  return ApplyTargets(study_.vehicle, targets_, x);
}

std::optional<std::string> StudyObjective::DesignAt(std::span<const double> x,
                                                    model::Vehicle& vehicle) const {
  try {
    vehicle = VehicleAt(x);
  } catch (const InvalidDesign& e) {
    return std::string("invalid design: ") + e.what();
  }
  if (auto why = DesignProblem(vehicle)) return "invalid design: " + *why;
  return std::nullopt;
}

std::string StudyObjective::CaseName(std::size_t case_index, std::size_t realisation) const {
  const StudyCase& c = study_.cases[case_index];
  std::string what = "case \"" + c.name + "\"";
  if (!c.seeds.empty()) what += ", seed " + std::to_string(c.seeds[realisation]);
  return what;
}

std::optional<std::string> StudyObjective::NonFinite(std::size_t case_index,
                                                     const model::Criteria& criteria) const {
  for (std::size_t k = 0; k < criteria.values.size(); ++k) {
    if (!std::isfinite(criteria.values[k])) {
      return "case \"" + study_.cases[case_index].name + "\": " + criteria.names[k] +
             " is not finite";
    }
  }
  return std::nullopt;
}

StudyObjective::DesignRun StudyObjective::Run(std::span<const double> x,
                                              const CaseResponse& keep) const {
  DesignRun out;
  model::Vehicle vehicle;
  if (auto why = DesignAt(x, vehicle)) {
    out.failure_reason = std::move(*why);
    return out;
  }
  out.criteria.reserve(study_.cases.size());
  for (std::size_t i = 0; i < study_.cases.size(); ++i) {
    const StudyCase& c = study_.cases[i];
    std::vector<model::Criteria> realisations;
    for (std::size_t r = 0; r < c.road_indices.size(); ++r) {
      // The criteria stream as the case runs: no time history unless `keep` wants it (the first
      // realisation's).
      std::optional<model::Response> history;
      if (keep && r == 0) history.emplace();
      try {
        realisations.push_back(
            model::SimulateCriteria(vehicle, prepared_road(i, r), model::KmhToMps(c.speed_kmh),
                                    options_[i], plans_[i][r], history ? &*history : nullptr));
      } catch (const model::SimulationDiverged& e) {
        out.simulated_time_s += e.time_s();
        out.failure_reason = CaseName(i, r) + ": simulation diverged: " + e.what();
        return out;
      } catch (const std::invalid_argument& e) {
        // The study's settings and the criteria's were checked at construction (plans_), so
        // what is left is the design: a vehicle without a static equilibrium.
        out.failure_reason = CaseName(i, r) + ": " + e.what();
        return out;
      }
      out.simulated_time_s += durations_[i];
      if (history) keep(i, *history);
    }
    out.criteria.push_back(CombineRealisations(realisations, c.statistic, c.k));
    if (auto why = NonFinite(i, out.criteria.back())) {
      out.failure_reason = std::move(*why);
      return out;
    }
  }
  out.ok = true;
  return out;
}

std::vector<StudyObjective::DesignRun> StudyObjective::RunBatch(
    std::span<const std::vector<double>> xs) const {
  // A lockstep vector costs about 1.6 scalar runs here (AVX-512) whatever its lanes carry
  // (bench/README.md): one design runs the scalar loop, with the same values.
  if (xs.size() < 2) {
    std::vector<DesignRun> few;
    for (const std::vector<double>& x : xs) few.push_back(Run(x));
    return few;
  }
  // Likewise one design past the last full vector (17 probes of a thread: 16 in two vectors and
  // one scalar, instead of a third vector holding one).
  const std::size_t tail = xs.size() % model::LockstepLanes();
  if (tail == 1) {
    std::vector<DesignRun> out = RunBatch(xs.first(xs.size() - tail));
    out.push_back(Run(xs.back()));
    return out;
  }
  std::vector<DesignRun> out(xs.size());
  std::vector<model::Vehicle> vehicles(xs.size());
  std::vector<std::size_t> running;  // designs that have not failed, in order
  for (std::size_t k = 0; k < xs.size(); ++k) {
    if (auto why = DesignAt(xs[k], vehicles[k])) {
      out[k].failure_reason = std::move(*why);
      continue;
    }
    out[k].criteria.reserve(study_.cases.size());
    running.push_back(k);
  }
  // Case by case (and realisation by realisation), as Run: a design that fails a case runs no
  // later one.
  std::vector<std::vector<model::Criteria>> realisations(xs.size());
  for (std::size_t i = 0; i < study_.cases.size() && !running.empty(); ++i) {
    const StudyCase& c = study_.cases[i];
    for (std::size_t k : running) realisations[k].clear();
    for (std::size_t rz = 0; rz < c.road_indices.size() && !running.empty(); ++rz) {
      std::vector<const model::Vehicle*> batch;
      batch.reserve(running.size());
      for (std::size_t k : running) batch.push_back(&vehicles[k]);
      const std::vector<model::LockstepResult> results = model::SimulateLockstep(
          batch, prepared_road(i, rz), model::KmhToMps(c.speed_kmh), options_[i], plans_[i][rz]);
      std::vector<std::size_t> still;
      still.reserve(running.size());
      for (std::size_t j = 0; j < running.size(); ++j) {
        DesignRun& o = out[running[j]];
        const model::LockstepResult& r = results[j];
        switch (r.status) {
          case model::LockstepResult::Status::kOk:
            o.simulated_time_s += durations_[i];
            realisations[running[j]].push_back(r.criteria);
            still.push_back(running[j]);
            break;
          case model::LockstepResult::Status::kDiverged:
            o.simulated_time_s += r.diverged_at_s;
            o.failure_reason = CaseName(i, rz) + ": simulation diverged: " + r.message;
            break;
          case model::LockstepResult::Status::kInvalid:
            o.failure_reason = CaseName(i, rz) + ": " + r.message;
            break;
        }
      }
      running = std::move(still);
    }
    std::vector<std::size_t> still;
    still.reserve(running.size());
    for (std::size_t k : running) {
      DesignRun& o = out[k];
      o.criteria.push_back(CombineRealisations(realisations[k], c.statistic, c.k));
      if (auto why = NonFinite(i, o.criteria.back())) {
        o.failure_reason = std::move(*why);
      } else {
        still.push_back(k);
      }
    }
    running = std::move(still);
  }
  for (std::size_t k : running) out[k].ok = true;
  return out;
}

StudyEvaluation StudyObjective::EvaluateStudy(std::span<const double> x,
                                              const CaseResponse& keep) const {
  if (x.size() != dimension()) {
    throw std::logic_error(name() + ": EvaluateStudy got " + std::to_string(x.size()) +
                           " variables, expected " + std::to_string(dimension()));
  }
  return Account(Run(x, keep));
}

std::vector<StudyEvaluation> StudyObjective::EvaluateStudies(
    std::span<const std::vector<double>> xs, int threads) const {
  for (const std::vector<double>& x : xs) {
    if (x.size() != dimension()) {
      throw std::logic_error(name() + ": EvaluateStudies got " + std::to_string(x.size()) +
                             " variables, expected " + std::to_string(dimension()));
    }
  }
  std::vector<StudyEvaluation> out(xs.size());
  optimisers::ParallelParts(xs.size(), threads, [&](std::size_t begin, std::size_t end) {
    std::vector<DesignRun> runs = RunBatch(xs.subspan(begin, end - begin));
    for (std::size_t k = 0; k < runs.size(); ++k) out[begin + k] = Account(std::move(runs[k]));
  });
  return out;
}

StudyEvaluation StudyObjective::Account(DesignRun run) const {
  StudyEvaluation out;
  out.simulated_time_s = run.simulated_time_s;
  const optimisers::Evaluation e = Assemble(std::move(run));
  out.ok = e.ok;
  out.failure_reason = e.failure_reason;
  for (const auto& info : constraint_info_) out.constraint_names.push_back(info.name);
  if (!e.ok) return out;
  out.objective = e.value;
  out.objectives = e.objectives;
  out.constraints = e.constraints;
  const std::size_t per_case = criterion_names_.size() / study_.cases.size();
  for (std::size_t i = 0; i < study_.cases.size(); ++i) {
    StudyEvaluation::Case c;
    c.name = study_.cases[i].name;
    for (std::size_t k = 0; k < per_case; ++k) {
      const std::string& full = criterion_names_[i * per_case + k];
      c.criteria.names.push_back(full.substr(c.name.size() + 1));
      c.criteria.values.push_back(e.criteria[i * per_case + k]);
    }
    out.cases.push_back(std::move(c));
  }
  return out;
}

optimisers::Evaluation StudyObjective::DoEvaluate(std::span<const double> x) const {
  return Assemble(Run(x));
}

std::vector<optimisers::Evaluation> StudyObjective::DoEvaluateBatch(
    std::span<const std::vector<double>> xs) const {
  std::vector<DesignRun> runs = RunBatch(xs);
  std::vector<optimisers::Evaluation> out;
  out.reserve(runs.size());
  for (DesignRun& run : runs) out.push_back(Assemble(std::move(run)));
  return out;
}

optimisers::Evaluation StudyObjective::Assemble(DesignRun run) const {
  if (!run.ok) return optimisers::Evaluation::Failed(std::move(run.failure_reason));
  optimisers::Evaluation e;
  std::vector<double> goals(std::max<std::size_t>(1, objective_names_.size()), 0.0);
  if (n_residuals_ > 0) e.residuals.reserve(n_residuals_);
  for (std::size_t i = 0; i < study_.cases.size(); ++i) {
    const StudyCase& c = study_.cases[i];
    for (std::size_t t = 0; t < terms_.size(); ++t) {
      const ObjectiveTerm& term = terms_[t];
      if (!Applies(term, c)) continue;
      const double scaled = run.criteria[i].Get(term.criterion) / normalisers_[i][t];
      const double contribution = c.weight * term.weight * scaled;
      goals[term_goal_[t]] += contribution;
      if (n_residuals_ > 0) e.residuals.push_back(std::sqrt(std::max(0.0, contribution)));
    }
  }
  e.value = goals.front();  // a multi-objective study's value is its first objective (§11)
  if (!objective_names_.empty()) e.objectives = std::move(goals);
  e.constraints.reserve(constraint_terms_.size());
  for (const ConstraintTerm& ct : constraint_terms_) {
    const double v =
        run.criteria[ct.case_index].Get(study_.constraints[ct.constraint_index].criterion);
    const double excess = ct.upper ? v - ct.bound : ct.bound - v;
    e.constraints.push_back(ct.bound != 0.0 ? excess / std::abs(ct.bound) : excess);
  }
  e.criteria.reserve(criterion_names_.size());
  const auto catalogue = criterion_names_.size() / study_.cases.size();
  for (std::size_t i = 0; i < study_.cases.size(); ++i) {
    const std::string& case_name = study_.cases[i].name;
    for (std::size_t k = 0; k < catalogue; ++k) {
      const std::string& full = criterion_names_[i * catalogue + k];
      const std::string_view bare = std::string_view(full).substr(case_name.size() + 1);
      // ComputeCriteria returns catalogue order; look up by name only if it does not.
      const model::Criteria& cr = run.criteria[i];
      e.criteria.push_back(k < cr.names.size() && cr.names[k] == bare ? cr.values[k]
                                                                      : cr.Get(bare));
    }
  }
  return e;
}

StudyEvaluation EvaluateStudy(const Study& study, std::span<const double> x) {
  return StudyObjective(study).EvaluateStudy(x);
}

}  // namespace vsopt::studies
