#pragma once
// A study as an optimisers::Objective over the Vehsim2d model.
//
// evaluate(x): apply the targets to a copy of the base vehicle; for each case simulate on the
// case's road (prepared once, at construction) and compute every criterion over the case's
// window (with seeds: on each road realisation, combined by the case's statistic); then
//   objective   = sum over cases c of w_c * sum over terms t (that apply to c) of w_t * C_ct / N_ct
//                 (a multi-objective study, docs/interface.md §11: one such sum per objective over
//                 its own terms, the value being the first)
//   constraints = per (constraint, case), in the harness convention (feasible <= 0) and
//                 dimensionless: (C - upper) / |upper| and (lower - C) / |lower| (without the
//                 division when the bound is 0), named "<case>/<criterion><=<upper>" and
//                 "<case>/<criterion>>=<lower>"
//   criteria    = every criterion of every case, named "<case>/<criterion>"
//   residuals   = sqrt(w_c * w_t * C_ct / N_ct) per (case, term), when every weight is >= 0
// where N_ct = 1, or for a term with normalise = true the criterion's value at the initial
// design, computed once at construction by one evaluation of the initial design.
// An invalid design (DesignProblem), a failed static equilibrium or a diverged simulation is a
// failed Evaluation with the reason, never an exception.
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "model/criteria.hpp"
#include "model/simulation.hpp"
#include "optimisers/objective.hpp"
#include "studies/study.hpp"

namespace vsopt::studies {

// Everything `vsopt evaluate` prints about one design.
struct StudyEvaluation {
  bool ok = false;
  std::string failure_reason;
  double objective = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> objectives;  // a multi-objective study's, in [[objectives]] order (§11)
  std::vector<std::string> constraint_names;
  std::vector<double> constraints;  // feasible <= 0, in constraint_names order
  struct Case {
    std::string name;
    model::Criteria criteria;  // every criterion of the case
  };
  std::vector<Case> cases;  // in study order (empty when the design failed before simulating)
  // Seconds simulated for this design, summed over the cases it ran (a diverged case counts up to
  // its divergence).
  double simulated_time_s = 0.0;
};

class StudyObjective final : public optimisers::Objective {
 public:
  // Prepares every road once and, when a term is normalised, evaluates the initial design (an
  // initial design that fails, or a normalised criterion that is zero there, throws InputError
  // naming the study file).
  explicit StudyObjective(Study study);

  std::string name() const override { return study_.name; }
  const std::vector<optimisers::Variable>& variables() const override { return variables_; }
  const std::vector<optimisers::ConstraintInfo>& constraints() const override {
    return constraint_info_;
  }
  const std::vector<std::string>& criterion_names() const override { return criterion_names_; }
  optimisers::ThreadSafety thread_safety() const override {
    return optimisers::ThreadSafety::kConcurrent;  // Simulate is thread-safe; *this is read-only
  }
  std::size_t n_residuals() const override { return n_residuals_; }
  // A multi-objective study's (docs/interface.md §11): its [[objectives]] names, and the
  // reference point of their `reference` values (empty: the objectives at the initial design).
  const std::vector<std::string>& objective_names() const override { return objective_names_; }
  std::vector<double> reference_point() const override { return reference_point_; }

  const Study& study() const { return study_; }
  const std::vector<StudyCase>& cases() const { return study_.cases; }
  std::vector<double> initial() const { return study_.initial(); }
  // The road of case i (its realisation r when it has seeds) as the simulations see it (shared by
  // cases on the same road file and seed).
  const model::PreparedRoad& prepared_road(std::size_t case_index,
                                           std::size_t realisation = 0) const;
  std::size_t n_prepared_roads() const { return prepared_.size(); }
  // N_ct of term t for case c (1 when the term is not normalised; NaN when t does not apply to c);
  // t counts [[objective]]'s terms, or every [[objectives]]'s terms in file order.
  double normaliser(std::size_t case_index, std::size_t term_index) const;

  // The modified vehicle at x (throws InvalidDesign when a characteristic cannot be built).
  model::Vehicle VehicleAt(std::span<const double> x) const;
  // Called with each case's index and its whole simulation (time histories; with seeds, of the
  // first realisation) as the evaluation simulates it (the buffer is reused afterwards: copy what
  // you keep); `vsopt evaluate --out` writes them.
  using CaseResponse = std::function<void(std::size_t case_index, const model::Response&)>;
  // The full account of one design; never throws for a failed design.
  StudyEvaluation EvaluateStudy(std::span<const double> x, const CaseResponse& keep = {}) const;
  // The full account of several designs, in order, each equal to EvaluateStudy's bit for bit: the
  // designs run in lockstep (model/lockstep.hpp), split into `threads` contiguous parts.
  std::vector<StudyEvaluation> EvaluateStudies(std::span<const std::vector<double>> xs,
                                               int threads = 1) const;

 protected:
  optimisers::Evaluation DoEvaluate(std::span<const double> x) const override;
  // The designs in lockstep (RunBatch): each Evaluation equal to DoEvaluate's bit for bit.
  std::vector<optimisers::Evaluation> DoEvaluateBatch(
      std::span<const std::vector<double>> xs) const override;

 private:
  struct DesignRun;
  DesignRun Run(std::span<const double> x, const CaseResponse& keep = {}) const;
  // Run for several designs, case by case in lockstep; the same runs as Run's, in order.
  std::vector<DesignRun> RunBatch(std::span<const std::vector<double>> xs) const;
  // The design of `x` or why it is invalid (Run's first check).
  std::optional<std::string> DesignAt(std::span<const double> x, model::Vehicle& vehicle) const;
  // "case \"<name>\"" and, for a case with seeds, ", seed <s>" of realisation r (messages).
  std::string CaseName(std::size_t case_index, std::size_t realisation) const;
  // The criteria of case i, or why the design failed there (not finite).
  std::optional<std::string> NonFinite(std::size_t case_index,
                                       const model::Criteria& criteria) const;
  StudyEvaluation Account(DesignRun run) const;
  std::string TermKey(std::size_t t) const;  // "objective[2]", "objectives[1].terms[2]" (messages)
  optimisers::Evaluation Assemble(DesignRun run) const;  // objective, constraints, criteria

  Study study_;
  std::vector<Target> targets_;
  std::vector<optimisers::Variable> variables_;
  std::vector<optimisers::ConstraintInfo> constraint_info_;
  struct ConstraintTerm {
    std::size_t constraint_index;  // into study_.constraints
    std::size_t case_index;
    bool upper;  // true: C <= bound, false: C >= bound
    double bound;
  };
  std::vector<ConstraintTerm> constraint_terms_;
  std::vector<std::string> criterion_names_;
  std::vector<std::unique_ptr<model::PreparedRoad>> prepared_;  // by study_.roads index
  std::vector<model::SimulationOptions> options_;               // per case
  std::vector<std::vector<model::CriteriaPlan>> plans_;         // per case, per realisation
  std::vector<double> durations_;             // s simulated per case and realisation
  std::vector<ObjectiveTerm> terms_;          // every objective's, in file order
  std::vector<std::size_t> term_goal_;        // the objective of each term (0: [[objective]])
  std::vector<std::string> objective_names_;  // [[objectives]]' names; empty: one objective
  std::vector<double> reference_point_;
  std::vector<std::vector<double>> normalisers_;  // [case][term]
  std::size_t n_residuals_ = 0;
};

// A case's criteria over its road realisations (docs/interface.md §10), criterion by criterion:
// the mean, or the mean + k sample standard deviations (n - 1); one realisation is itself.
model::Criteria CombineRealisations(std::span<const model::Criteria> realisations,
                                    CaseStatistic statistic, double k);

// One evaluation of a study at x (default: its initial design) for the command line.
StudyEvaluation EvaluateStudy(const Study& study, std::span<const double> x);

}  // namespace vsopt::studies
