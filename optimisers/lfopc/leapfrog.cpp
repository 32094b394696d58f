#include "optimisers/lfopc/leapfrog.hpp"

#include <cmath>
#include <stdexcept>

namespace vsopt::optimisers::lfopc {

std::string_view ToString(VelocityAveraging averaging) {
  return NameOf(kVelocityAveragingNames, averaging);
}
std::string_view ToString(ReversalCounting counting) {
  return NameOf(kReversalCountingNames, counting);
}

bool WithinRelativeTolerances(const Eigen::VectorXd& x_old, const Eigen::VectorXd& x, double f_old,
                              double f, double x_tol, double f_tol) {
  if (!(x_tol > 0.0) || !(f_tol > 0.0)) return false;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (std::abs(x[i] - x_old[i]) > x_tol * std::abs(x[i])) return false;
  }
  return std::abs(f - f_old) <= f_tol * std::abs(f);
}

std::string_view ToString(LeapFrogStop stop) {
  switch (stop) {
    case LeapFrogStop::kGradient:
      return "gradient";
    case LeapFrogStop::kStep:
      return "step";
    case LeapFrogStop::kMaxSteps:
      return "max_steps";
    case LeapFrogStop::kObserver:
      return "stopped";
    case LeapFrogStop::kTolerance:
      return "relative tolerances";
  }
  return "?";
}

std::string_view ToString(Phase2Rule rule) { return NameOf(kPhase2RuleNames, rule); }

const OptionTable<LeapFrogOptions>& LeapFrogTable() {
  using L = LeapFrogOptions;
  static const auto table =
      OptionTable<L>("lfopc")
          .Add("dt", &L::time_step, "initial time step Δt of LFOP; Snyman: 0.5",
               Range::Positive().AndFinite())
          .Add("delta", &L::max_step, "largest step δ, scaled variables; Snyman: 1",
               Range::Positive().AndFinite())
          .Add("m", &L::reversals_before_halving, "reversals before Δt is halved; Snyman: 3",
               Range::AtLeast(1))
          .Add("delta1", &L::time_step_growth, "time-step growth δ1; Snyman: 0.001",
               Range{0.0, 1.0, false, true})
          .Add("eps", &L::gradient_tolerance,
               "gradient-norm tolerance ε of each phase; Snyman: 1e-5", Range::NonNegative())
          .Add("step_tolerance", &L::step_tolerance,
               "stop a phase at a step below it, scaled; 0: off", Range::NonNegative())
          .Add("max_steps", &L::max_steps, "gradient evaluations per phase", Range::AtLeast(1))
          .AddEnum("velocity_averaging", &L::halving_averaging,
                   "velocity after Δt halving; quarter is the published rule",
                   kVelocityAveragingNames)
          .AddEnum("reversal_counting", &L::reversal_counting,
                   "reversals for Δt halving; consecutive is the published rule",
                   kReversalCountingNames)
          .Add("halve_on_unstable_reversal", &L::halve_on_unstable_reversal,
               "halve Δt when ‖v‖ grows at a reversal (ours, see README)");
  return table;
}

const OptionTable<PenaltyOptions>& PenaltyTable() {
  using P = PenaltyOptions;
  static const auto table =
      OptionTable<P>("lfopc")
          .Include("", &P::leap_frog, LeapFrogTable())
          .Add("mu0", &P::mu0, "penalty parameter of phase 0; Snyman: 1e2",
               Range::Positive().AndFinite())
          .Add("mu1", &P::mu1, "penalty parameter of phases 1 and 2; Snyman: 1e4",
               Range::Positive().AndFinite())
          .Require(
              "mu1", [](const P& p) { return p.mu0 <= p.mu1; }, "needs mu0 <= mu1")
          .Add("phase1_step_factor", &P::phase1_step_factor, "phase-1 step limit / δ; ours: 1e-2",
               Range{0.0, 1.0, true, false})
          .Add("phase2_step_factor", &P::phase2_step_factor, "phase-2 step limit / δ; ours: 1e-3",
               Range{0.0, 1.0, true, false})
          .AddEnum("phase2", &P::phase2, "when phase 2 runs", kPhase2RuleNames);
  return table;
}

bool LeapFrogOptions::IsValid(std::string* why) const {
  const std::optional<std::string> problem = LeapFrogTable().Check(*this);
  if (problem && why != nullptr) *why = *problem;
  return !problem;
}

bool PenaltyOptions::IsValid(std::string* why) const {
  std::optional<std::string> problem = PenaltyTable().Check(*this);
  if (!problem && !(x_tolerance_rel >= 0.0 && f_tolerance_rel >= 0.0)) {
    problem = "relative tolerances must be >= 0";
  }
  if (problem && why != nullptr) *why = *problem;
  return !problem;
}

namespace {

// Holds x inside the region and drops the outward velocity of every held variable.
void Hold(const HoldRegion& hold, Eigen::VectorXd* x, Eigen::VectorXd* v) {
  if (hold.empty()) return;
  for (Eigen::Index i = 0; i < x->size(); ++i) {
    if ((*x)[i] < hold.lower[i]) {
      (*x)[i] = hold.lower[i];
      if (v && (*v)[i] < 0.0) (*v)[i] = 0.0;
    } else if ((*x)[i] > hold.upper[i]) {
      (*x)[i] = hold.upper[i];
      if (v && (*v)[i] > 0.0) (*v)[i] = 0.0;
    }
  }
}

// Drops the outward velocity of every variable held at the edge of the region. Applied to the
// new velocity too: an outward component there is never a motion, and left in it would count as
// kinetic energy in the interference test (step 6), so a held particle would never be damped.
void DropOutward(const HoldRegion& hold, const Eigen::VectorXd& x, Eigen::VectorXd* v) {
  if (hold.empty()) return;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (x[i] <= hold.lower[i] && (*v)[i] < 0.0) (*v)[i] = 0.0;
    if (x[i] >= hold.upper[i] && (*v)[i] > 0.0) (*v)[i] = 0.0;
  }
}

// ‖a‖ without the components that push a held variable further out: at the edge of the hold
// region those are balanced by the hold, not by the potential (a KKT point of the held problem),
// so the gradient test is on the projected gradient. Without this a phase whose penalty minimum
// lies beyond the hold never meets ε and runs to max_steps.
double FreeNorm(const HoldRegion& hold, const Eigen::VectorXd& x, const Eigen::VectorXd& a) {
  if (hold.empty()) return a.norm();
  double sum = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (x[i] <= hold.lower[i] && a[i] < 0.0) continue;
    if (x[i] >= hold.upper[i] && a[i] > 0.0) continue;
    sum += a[i] * a[i];
  }
  return std::sqrt(sum);
}

}  // namespace

// The numbered steps follow Snyman (2005), section 6.2 (LFOP1(b)); see docs/algorithms.md.
LeapFrogResult MinimiseLeapFrog(const GradientFunction& gradient, const Eigen::VectorXd& x0,
                                const LeapFrogOptions& options, const HoldRegion& hold,
                                const StepObserver& observer) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("LFOP options: " + why);
  const Eigen::Index n = x0.size();
  if (!hold.empty() && (hold.lower.size() != n || hold.upper.size() != n)) {
    throw std::invalid_argument("LFOP: hold region has the wrong size");
  }
  const double averaging = options.halving_averaging == VelocityAveraging::kQuarter ? 4.0 : 2.0;
  const bool consecutive = options.reversal_counting == ReversalCounting::kConsecutive;

  LeapFrogResult result;
  // Step 1.
  Eigen::VectorXd x = x0;
  Hold(hold, &x, nullptr);
  Eigen::VectorXd a(n), a_new(n), v(n), v_new(n), x_new(n), x_prev(n), v_prev(n), x_mid(n);
  gradient(x, &a);
  a = -a;
  result.steps = 1;
  auto finish = [&](const Eigen::VectorXd& at, const Eigen::VectorXd& acceleration,
                    LeapFrogStop stop) {
    result.x = at;
    result.gradient = -acceleration;
    result.stop = stop;
    return result;
  };
  if (FreeNorm(hold, x, a) <= options.gradient_tolerance) {
    return finish(x, a, LeapFrogStop::kGradient);
  }
  double dt = options.time_step;
  v = 0.5 * a * dt;
  x_prev = x;
  v_prev = v;
  int i = 0, j = 2, s = 0;
  double p = 1.0;

  while (true) {
    // Step 2: the step limit and the time-step control.
    const double v_norm = v.norm();
    if (v_norm * dt > options.max_step) {
      v *= options.max_step / (v_norm * dt);
      if (s >= options.reversals_before_halving) {
        dt /= 2.0;
        x = 0.5 * (x + x_prev);
        v = (v + v_prev) / averaging;
        s = 0;
      }
    } else {
      p += options.time_step_growth;
      dt *= p;
    }
    // Step 3: one leap-frog step.
    x_new = x + v * dt;
    Hold(hold, &x_new, &v);
    double step_norm = (x_new - x).norm();
    if (result.steps >= options.max_steps) return finish(x, a, LeapFrogStop::kMaxSteps);
    gradient(x_new, &a_new);
    a_new = -a_new;
    ++result.steps;
    v_new = v + a_new * dt;
    DropOutward(hold, x_new, &v_new);

    // Steps 4-6, repeated at the midpoint after an energy interference.
    while (true) {
      const bool reversal = a_new.dot(a) <= 0.0;
      if (reversal) {
        ++s;
        p = 1.0;
      } else if (consecutive) {
        s = 0;
      }
      if (observer && !observer(x_new, step_norm)) {
        return finish(x_new, a_new, LeapFrogStop::kObserver);
      }
      if (FreeNorm(hold, x_new, a_new) <= options.gradient_tolerance) {
        return finish(x_new, a_new, LeapFrogStop::kGradient);
      }
      if (step_norm < options.step_tolerance) return finish(x_new, a_new, LeapFrogStop::kStep);
      const bool faster = v_new.norm() > v.norm();
      const bool unstable = faster && reversal && options.halve_on_unstable_reversal;
      if (faster && !unstable) {  // still going downhill: next step
        i = 0;
        x_prev = x;
        v_prev = v;
        x = x_new;
        v = v_new;
        a = a_new;
        break;
      }
      // Interference: the kinetic energy fell, f rose along the step; go back halfway and
      // bleed the velocity (Snyman 1983): x_{k+2} = (x_{k+1} + x_k)/2, then k ← k + 1.
      if (unstable) dt /= 2.0;
      x_mid = 0.5 * (x_new + x);
      ++i;
      x_prev = x;
      v_prev = v;
      x = x_new;
      if (i <= j) {
        v = (v_new + v) / 4.0;
      } else {
        v.setZero();
        j = 1;
      }
      a = a_new;
      x_new = x_mid;
      Hold(hold, &x_new, &v);
      step_norm = (x_new - x).norm();
      if (result.steps >= options.max_steps) return finish(x, a, LeapFrogStop::kMaxSteps);
      gradient(x_new, &a_new);
      a_new = -a_new;
      ++result.steps;
      v_new = v + a_new * dt;
      DropOutward(hold, x_new, &v_new);
    }
  }
}

namespace {

// Gradient of the penalty function at x for one phase, from the problem's values.
class Penalty {
 public:
  Penalty(const ConstrainedFunction& function, ConstrainedValues* values)
      : function_(function), values_(values) {}
  void set_phase(int phase, double mu, const std::vector<int>* active) {
    phase_ = phase;
    mu_ = mu;
    active_ = active;
  }
  // P at the last point evaluated (the values Gradient left behind).
  double Value() const {
    const ConstrainedValues& c = *values_;
    double p = phase_ < 2 ? c.f : 0.0;
    if (phase_ < 2) {
      for (Eigen::Index j = 0; j < c.g.size(); ++j) {
        if (c.g[j] > 0.0) p += mu_ * c.g[j] * c.g[j];
      }
    } else {
      for (int j : *active_) p += mu_ * c.g[j] * c.g[j];
    }
    for (Eigen::Index k = 0; k < c.h.size(); ++k) p += mu_ * c.h[k] * c.h[k];
    return p;
  }
  void Gradient(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) const {
    function_(x, values_);
    const ConstrainedValues& c = *values_;
    if (phase_ < 2) {
      *gradient = c.df;
      for (Eigen::Index j = 0; j < c.g.size(); ++j) {
        if (c.g[j] > 0.0) *gradient += (2.0 * mu_ * c.g[j]) * c.dg.row(j).transpose();
      }
    } else {
      gradient->setZero(x.size());
      for (int j : *active_) *gradient += (2.0 * mu_ * c.g[j]) * c.dg.row(j).transpose();
    }
    for (Eigen::Index k = 0; k < c.h.size(); ++k) {
      *gradient += (2.0 * mu_ * c.h[k]) * c.dh.row(k).transpose();
    }
  }

 private:
  const ConstrainedFunction& function_;
  ConstrainedValues* values_;
  int phase_ = 0;
  double mu_ = 0.0;
  const std::vector<int>* active_ = nullptr;
};

}  // namespace

PenaltyResult MinimisePenalty(const ConstrainedFunction& function, const Eigen::VectorXd& x0,
                              const PenaltyOptions& options, const HoldRegion& hold,
                              const PhaseObserver& observer) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("LFOPC options: " + why);
  ConstrainedValues values;
  Penalty penalty(function, &values);
  PenaltyResult result;
  std::vector<int> active;

  const bool tolerances = options.x_tolerance_rel > 0.0 && options.f_tolerance_rel > 0.0;
  auto run = [&](int phase, const Eigen::VectorXd& start) {
    penalty.set_phase(phase, phase == 0 ? options.mu0 : options.mu1, &active);
    // The relative-tolerance test runs on the points the observer sees, each against the one
    // before it (the first one against nothing).
    Eigen::VectorXd previous_x;
    double previous_p = 0.0;
    int calm_steps = 0;
    bool tolerance_met = false;
    StepObserver step_observer;
    if (observer || tolerances) {
      step_observer = [&, phase](const Eigen::VectorXd& x, double step) {
        if (observer && !observer(phase, x, step)) return false;
        if (!tolerances) return true;
        const double p = penalty.Value();
        const bool calm =
            previous_x.size() == x.size() &&
            WithinRelativeTolerances(previous_x, x, previous_p, p, options.x_tolerance_rel,
                                     options.f_tolerance_rel);
        calm_steps = calm ? calm_steps + 1 : 0;
        previous_x = x;
        previous_p = p;
        tolerance_met = calm_steps >= options.leap_frog.reversals_before_halving;
        return !tolerance_met;
      };
    }
    // Phases 1 and 2 start next to their minimum (README.md): a smaller step limit.
    LeapFrogOptions lf = options.leap_frog;
    if (phase == 1) lf.max_step *= options.phase1_step_factor;
    if (phase == 2) lf.max_step *= options.phase2_step_factor;
    LeapFrogResult r = MinimiseLeapFrog(
        [&penalty](const Eigen::VectorXd& x, Eigen::VectorXd* g) { penalty.Gradient(x, g); }, start,
        lf, hold, step_observer);
    if (tolerance_met) r.stop = LeapFrogStop::kTolerance;  // the phase converged, go on
    result.steps[phase] = r.steps;
    result.last_phase = phase;
    result.stop = r.stop;
    result.x = r.x;
    return r;
  };

  LeapFrogResult r0 = run(0, x0);
  if (r0.stop == LeapFrogStop::kObserver) return result;
  LeapFrogResult r1 = run(1, r0.x);
  // The values at the phase-1 result: LFOP's last gradient evaluation was made there.
  function(r1.x, &values);
  for (Eigen::Index j = 0; j < values.g.size(); ++j) {
    if (values.g[j] > 0.0) active.push_back(static_cast<int>(j));
  }
  result.active_inequalities = active;
  result.multiplier_g = (2.0 * options.mu1) * values.g.cwiseMax(0.0);
  result.multiplier_h = (2.0 * options.mu1) * values.h;
  if (r1.stop == LeapFrogStop::kObserver) return result;

  const std::size_t n_active = active.size() + static_cast<std::size_t>(values.h.size());
  bool phase2 = false;
  switch (options.phase2) {
    case Phase2Rule::kNever:
      break;
    case Phase2Rule::kWhenActive:
      phase2 = n_active > 0;
      break;
    case Phase2Rule::kWhenActiveAtLeastN:
      phase2 = n_active >= static_cast<std::size_t>(x0.size());
      break;
  }
  if (phase2) run(2, r1.x);
  return result;
}

}  // namespace vsopt::optimisers::lfopc
