#include "optimisers/dynamic_q/dynamic_q.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>

#include "optimisers/lfopc/lfopc.hpp"
#include "optimisers/lfopc/scaled_problem.hpp"

namespace vsopt::optimisers::dynamic_q {

std::string_view ToString(NegativeCurvature treatment) {
  return NameOf(kNegativeCurvatureNames, treatment);
}

const OptionTable<DynamicQOptions>& DynamicQTable() {
  using D = DynamicQOptions;
  static const auto table =
      OptionTable<D>("dynamic-q")
          .Add("move_limit", &D::move_limit, "initial ρ as a fraction of the scaled box diagonal",
               Range::Positive().AndFinite())
          .Add("free_width_factor", &D::free_width_factor,
               "box width of an unbounded variable, in units of max(1, |x0_i|)", Range::Positive())
          .Add("reduction", &D::reduction, "ρ factor after a rejected step", Range::Open(0.0, 1.0))
          .Add("growth", &D::growth, "ρ factor after an accepted step on the move limit; ours: 2",
               Range::AtLeast(1.0).AndFinite())
          .Add("memory", &D::memory, "accepted merits a step is compared with; 1: monotone",
               Range::AtLeast(1))
          .AddEnum("negative_curvature", &D::negative_curvature,
                   "negative curvature estimates; keep logs them", kNegativeCurvatureNames)
          .Add("diagonal", &D::diagonal, "one curvature per variable (Groenwold et al. 2007)")
          .Add("curvature_from_rejected", &D::curvature_from_rejected,
               "a rejected point updates the curvatures at x^k")
          .Add("merit_factor", &D::merit_factor,
               "L1 merit weight over the largest multiplier estimate", Range::AtLeast(1.0))
          .Add("step_tolerance", &D::step_tolerance,
               "stop when the step (scaled) and the f change are small", Range::NonNegative())
          .Add("f_tolerance_rel", &D::f_tolerance_rel, "relative f change for the stop",
               Range::NonNegative())
          .Add("max_iterations", &D::max_iterations,
               "subproblems, one true evaluation each; 0: max(1000, 500 n)", Range::AtLeast(0))
          .Add("box_scaling", &D::box_scaling,
               "scale variables by their box width where it is finite")
          .Add("bound_rule", &D::bound_rule,
               "hold iterates within 2 fd steps outside the bounds (thesis)")
          // The subproblem's LFOPC; sub.delta is a fraction of ρ.
          .Include("sub.", &D::subproblem, lfopc::PenaltyTable());
  return table;
}

std::string DynamicQ::description() const {
  return "Dynamic-Q: LFOPC on successive spherical quadratic approximations (Snyman & Hay 2002)";
}

Capabilities DynamicQ::capabilities() const {
  Capabilities c;
  c.needs_gradient = true;
  c.inequality_constraints = true;
  c.equality_constraints = true;
  c.respects_bounds = false;  // bounds are subproblem constraints; the bound rule holds 2 fd steps
  return c;
}

void DynamicQ::SetOption(std::string_view key, std::string_view value) {
  DynamicQTable().Set(options_, key, value);
}

namespace {

// Curvature of φ at z^k from a second point y = z^k + dz (Snyman & Hay 2002):
// c = 2 [φ(y) − φ(z^k) − ∇φ(z^k)·dz] / ‖dz‖²; diagonal: c_i = (∂_iφ(y) − ∂_iφ(z^k)) / dz_i.
// Returns the number of negative estimates met (before the treatment).
int Curvature(double phi_k, const Eigen::VectorXd& grad_k, double phi_y,
              const Eigen::VectorXd& grad_y, const Eigen::VectorXd& dz, bool diagonal,
              NegativeCurvature treatment, Eigen::Block<Eigen::MatrixXd, 1, Eigen::Dynamic> c) {
  const double d2 = dz.squaredNorm();
  if (!(d2 > 0.0)) return 0;
  const double spherical = 2.0 * (phi_y - phi_k - grad_k.dot(dz)) / d2;
  int negative = 0;
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    double ci = spherical;
    if (diagonal && std::abs(dz[i]) > 1e-8 * std::sqrt(d2)) {
      ci = (grad_y[i] - grad_k[i]) / dz[i];
    }
    if (ci < 0.0) {
      ++negative;
      if (treatment == NegativeCurvature::kZero) ci = 0.0;
      if (treatment == NegativeCurvature::kAbs) ci = -ci;
    }
    c[i] = ci;
  }
  return negative;
}

// Curvatures of f (row 0), the inequalities (rows 1..) and the equalities (after them) at z^k,
// from a second point. Bound rows are linear: curvature 0.
int UpdateCurvatures(const lfopc::ConstrainedValues& at, const lfopc::ConstrainedValues& other,
                     const Eigen::VectorXd& dz, int n_true_inequality, const DynamicQOptions& o,
                     Eigen::MatrixXd* c) {
  int negative =
      Curvature(at.f, at.df, other.f, other.df, dz, o.diagonal, o.negative_curvature, c->row(0));
  for (int j = 0; j < n_true_inequality; ++j) {
    negative +=
        Curvature(at.g[j], at.dg.row(j).transpose(), other.g[j], other.dg.row(j).transpose(), dz,
                  o.diagonal, o.negative_curvature, c->row(1 + j));
  }
  const int base = 1 + static_cast<int>(at.g.size());
  for (Eigen::Index k = 0; k < at.h.size(); ++k) {
    negative +=
        Curvature(at.h[k], at.dh.row(k).transpose(), other.h[k], other.dh.row(k).transpose(), dz,
                  o.diagonal, o.negative_curvature, c->row(base + k));
  }
  return negative;
}

double Violation(const lfopc::ConstrainedValues& v) {
  double s = 0.0;
  for (Eigen::Index j = 0; j < v.g.size(); ++j) s += std::max(0.0, v.g[j]);
  for (Eigen::Index k = 0; k < v.h.size(); ++k) s += std::abs(v.h[k]);
  return s;
}

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

}  // namespace

Optimiser::Outcome DynamicQ::DoMinimise(Harness& harness, std::uint64_t /*seed*/) {
  harness.set_budget_mode(BudgetMode::kStrict);
  const DynamicQOptions& o = options_;
  lfopc::ScaledProblem problem(harness, o.box_scaling, o.bound_rule);
  const int n = problem.dimension();
  const int n_true_g = harness.n_inequality();
  const int n_g = problem.n_inequality();
  const int n_h = problem.n_equality();

  // The move limit: a fraction of the diagonal of the scaled box (README.md).
  double diagonal2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double width = (harness.upper()[i] - harness.lower()[i]) / problem.scale()[i];
    diagonal2 += std::isfinite(width) ? width * width
                                      : std::pow(o.free_width_factor *
                                                     std::max(1.0, std::abs(harness.initial()[i])) /
                                                     problem.scale()[i],
                                                 2);
  }
  double rho = o.move_limit * std::sqrt(diagonal2);

  Eigen::VectorXd z = problem.ToScaled(harness.initial());
  lfopc::ConstrainedValues current, trial;
  problem.Evaluate(z, &current);
  double current_violation = problem.last().violation_without_bounds;
  Eigen::MatrixXd curvature = Eigen::MatrixXd::Zero(1 + n_g + n_h, n);  // zero at k = 0
  double merit_weight = 0.0;
  auto merit = [&](const lfopc::ConstrainedValues& v) { return v.f + merit_weight * Violation(v); };

  // The approximate subproblem in d = z − z^k, with the move limit as its last inequality,
  // normalised so that its gradient has unit norm on the sphere.
  auto subproblem = [&](const Eigen::VectorXd& d, lfopc::ConstrainedValues* c) {
    const Eigen::VectorXd d2 = d.cwiseProduct(d);
    c->f = current.f + current.df.dot(d) + 0.5 * curvature.row(0).dot(d2);
    c->df = current.df + curvature.row(0).transpose().cwiseProduct(d);
    c->g.resize(n_g + 1);
    c->dg.resize(n_g + 1, n);
    for (int j = 0; j < n_g; ++j) {
      c->g[j] = current.g[j] + current.dg.row(j).dot(d) + 0.5 * curvature.row(1 + j).dot(d2);
      c->dg.row(j) = current.dg.row(j) + curvature.row(1 + j).cwiseProduct(d.transpose());
    }
    c->g[n_g] = (d.squaredNorm() - rho * rho) / (2.0 * rho);
    c->dg.row(n_g) = d.transpose() / rho;
    c->h.resize(n_h);
    c->dh.resize(n_h, n);
    for (int k = 0; k < n_h; ++k) {
      c->h[k] = current.h[k] + current.dh.row(k).dot(d) + 0.5 * curvature.row(1 + n_g + k).dot(d2);
      c->dh.row(k) = current.dh.row(k) + curvature.row(1 + n_g + k).cwiseProduct(d.transpose());
    }
  };

  // Default: 500 per variable, at least 1000 (README.md: rosenbrock10 needs about 4000).
  const long own_limit = o.max_iterations > 0 ? o.max_iterations : std::max(1000L, 500L * n);
  const long max_iterations = harness.stopping().max_iterations > 0
                                  ? std::min(own_limit, harness.stopping().max_iterations)
                                  : own_limit;
  // The non-monotone rule only without general constraints (with them it let hs023 wander off to
  // another local minimum); bounds are exact in the subproblem.
  const int memory = n_true_g == 0 && n_h == 0 ? o.memory : 1;
  std::deque<double> recent;  // merits of the accepted iterates before the current one
  for (long iteration = 0; iteration < max_iterations; ++iteration) {
    lfopc::PenaltyOptions sub = o.subproblem;
    sub.leap_frog.max_step = o.subproblem.leap_frog.max_step * rho;
    const lfopc::PenaltyResult s =
        lfopc::MinimisePenalty(subproblem, Eigen::VectorXd::Zero(n), sub);
    double largest = 0.0;
    for (int j = 0; j < n_g; ++j) largest = std::max(largest, s.multiplier_g[j]);
    for (int k = 0; k < n_h; ++k) largest = std::max(largest, std::abs(s.multiplier_h[k]));
    merit_weight = std::max(merit_weight, o.merit_factor * largest);

    Eigen::VectorXd z_trial = z + s.x;
    const lfopc::HoldRegion& hold = problem.hold();
    if (!hold.empty()) z_trial = z_trial.cwiseMax(hold.lower).cwiseMin(hold.upper);
    const Eigen::VectorXd dz = z_trial - z;
    problem.Evaluate(z_trial, &trial);
    const double trial_violation = problem.last().violation_without_bounds;
    const double step = dz.norm();
    double reference = merit(current);
    for (double m : recent) reference = std::max(reference, m);
    const bool accepted = merit(trial) <= reference;

    IterationRecord record;
    record.iteration = harness.iteration();
    record.note = Format("rho %.3g", rho);
    int negative = 0;
    bool converged = false;
    bool shared_converged = false;
    if (accepted) {
      const double f_change = std::abs(trial.f - current.f) / std::max(1.0, std::abs(current.f));
      const double old_f = current.f;
      // The curvatures at the new iterate, from the previous one (Snyman & Hay 2002).
      negative = UpdateCurvatures(trial, current, -dz, n_true_g, o, &curvature);
      recent.push_back(merit(current));
      while (static_cast<int>(recent.size()) > memory - 1) recent.pop_front();
      std::swap(current, trial);
      z = z_trial;
      current_violation = trial_violation;
      record.note += ", accepted";
      converged = step <= o.step_tolerance && f_change <= o.f_tolerance_rel;
      // Or the shared tolerances (stop.x_tolerance_rel, stop.f_tolerance_rel; a study sets them
      // in its [stop] table), in NLopt's per-component sense and both at once, as Dynamic-Q's
      // own test: at their defaults (1e-8, 1e-10) this is never looser than the own test.
      shared_converged =
          !converged && lfopc::WithinRelativeTolerances(
                            problem.ToOriginal(z - dz), problem.ToOriginal(z), old_f, current.f,
                            harness.stopping().x_tolerance_rel, harness.stopping().f_tolerance_rel);
      if (step >= 0.99 * rho) rho *= o.growth;
    } else {
      record.note += ", rejected";
      if (o.curvature_from_rejected) {
        negative = UpdateCurvatures(current, trial, dz, n_true_g, o, &curvature);
      }
      rho *= o.reduction;
    }
    record.note += Format(", c_f %.4g", curvature(0, 0));
    if (negative > 0) {
      record.note += ", " + std::to_string(negative) + " negative curvature " +
                     std::string(ToString(o.negative_curvature));
    }
    record.evaluations = harness.n_evaluations();
    record.f = current.f;
    record.constraint_violation = current_violation;
    record.step_norm = step;
    harness.EndIteration(std::move(record));
    if (converged) {
      return {Termination::kConverged, "step and relative f change below tolerance after " +
                                           std::to_string(iteration + 1) + " iterations"};
    }
    if (shared_converged) {
      return {Termination::kXTolerance,
              "relative changes of x and f below stop.x_tolerance_rel and stop.f_tolerance_rel "
              "after " +
                  std::to_string(iteration + 1) + " iterations"};
    }
    if (rho < o.step_tolerance) {
      return {Termination::kXTolerance, "move limit " + Format("%.3g", rho) +
                                            " below the step tolerance after " +
                                            std::to_string(iteration + 1) + " iterations"};
    }
    if (harness.ShouldStop()) {
      return {harness.StopReason(), "stopped by the harness"};
    }
  }
  return {Termination::kMaxIterations, std::to_string(max_iterations) + " iterations"};
}

}  // namespace vsopt::optimisers::dynamic_q
