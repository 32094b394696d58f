#include "optimisers/lfopc/lfopc.hpp"

#include <string>

#include "optimisers/lfopc/scaled_problem.hpp"

namespace vsopt::optimisers::lfopc {

const OptionTable<LfopcOptions>& LfopcTable() {
  static const auto table = OptionTable<LfopcOptions>("lfopc")
                                .Include("", &LfopcOptions::penalty, PenaltyTable())
                                .Add("box_scaling", &LfopcOptions::box_scaling,
                                     "scale variables by their box width where it is finite")
                                .Add("bound_rule", &LfopcOptions::bound_rule,
                                     "hold iterates within 2 fd steps outside the bounds (thesis)");
  return table;
}

std::string Lfopc::description() const {
  return "LFOPC: leap-frog dynamic trajectory method on a three-phase penalty (Snyman 2000)";
}

Capabilities Lfopc::capabilities() const {
  Capabilities c;
  c.needs_gradient = true;
  c.inequality_constraints = true;
  c.equality_constraints = true;
  c.respects_bounds = false;  // bounds are penalised; the bound rule keeps within 2 fd steps
  return c;
}

void Lfopc::SetOption(std::string_view key, std::string_view value) {
  LfopcTable().Set(options_, key, value);
}

Optimiser::Outcome Lfopc::DoMinimise(Harness& harness, std::uint64_t /*seed*/) {
  harness.set_budget_mode(BudgetMode::kStrict);
  ScaledProblem problem(harness, options_.box_scaling, options_.bound_rule);
  const long max_iterations = harness.stopping().max_iterations;
  bool iteration_limit = false, harness_stop = false;
  int current_phase = -1;
  auto observer = [&](int phase, const Eigen::VectorXd&, double step) {
    IterationRecord record;
    record.iteration = harness.iteration();
    record.evaluations = harness.n_evaluations();
    record.f = problem.last().f;
    record.constraint_violation = problem.last().violation_without_bounds;
    record.step_norm = step;  // scaled variables
    if (phase != current_phase) record.note = "phase " + std::to_string(phase);
    current_phase = phase;
    harness.EndIteration(std::move(record));
    if (max_iterations > 0 && harness.iteration() >= max_iterations) {
      iteration_limit = true;
      return false;
    }
    if (harness.ShouldStop()) {
      harness_stop = true;
      return false;
    }
    return true;
  };
  const Eigen::VectorXd z0 = problem.ToScaled(harness.initial());
  // The shared relative tolerances (stop.x_tolerance_rel, f_tolerance_rel; a study's [stop]) end
  // each phase, not the run (PenaltyOptions).
  PenaltyOptions penalty = options_.penalty;
  penalty.x_tolerance_rel = harness.stopping().x_tolerance_rel;
  penalty.f_tolerance_rel = harness.stopping().f_tolerance_rel;
  PenaltyResult r = MinimisePenalty(
      [&problem](const Eigen::VectorXd& z, ConstrainedValues* c) { problem.Evaluate(z, c); }, z0,
      penalty, problem.hold(), observer);

  std::string message = "steps per phase " + std::to_string(r.steps[0]) + "/" +
                        std::to_string(r.steps[1]) + "/" + std::to_string(r.steps[2]) +
                        ", active inequalities " + std::to_string(r.active_inequalities.size()) +
                        ", last phase " + std::to_string(r.last_phase) + " stopped on " +
                        std::string(ToString(r.stop));
  if (iteration_limit) return {Termination::kMaxIterations, message};
  if (harness_stop) {
    return {harness.StopReason(), message};
  }
  switch (r.stop) {
    case LeapFrogStop::kGradient:
      return {Termination::kGradientTolerance, message};
    case LeapFrogStop::kStep:
    case LeapFrogStop::kTolerance:
      return {Termination::kXTolerance, message};
    case LeapFrogStop::kMaxSteps:
      return {Termination::kMaxIterations, message};
    case LeapFrogStop::kObserver:
      break;
  }
  return {Termination::kFailure, message};
}

}  // namespace vsopt::optimisers::lfopc
