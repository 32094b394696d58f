#pragma once
// The pure algorithm cores of LFOP and LFOPC, independent of the Harness (Dynamic-Q calls them on
// its analytic subproblems). Sources: Snyman (1982) Appl. Math. Modelling 6:449-462; Snyman
// (1983) Appl. Math. Modelling 7:216-218 (LFOP1(b)); Snyman (2000) Comput. Math. Appl.
// 40:1085-1096 (LFOPC); Snyman (2005) Practical Mathematical Optimization, ch. 6.
// The variables are whatever the caller passes: the callers work in scaled variables.
#include <Eigen/Dense>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "optimisers/enum_names.hpp"
#include "optimisers/options.hpp"

namespace vsopt::optimisers::lfopc {

// How the velocity is averaged when the time step is halved (step 2 of LFOP): published /4,
// unconfirmed against /2 (docs/algorithms.md).
enum class VelocityAveraging { kQuarter, kHalf };
inline constexpr EnumName<VelocityAveraging> kVelocityAveragingNames[] = {
    {VelocityAveraging::kQuarter, "quarter"}, {VelocityAveraging::kHalf, "half"}};
std::string_view ToString(VelocityAveraging averaging);

// How the reversals s that trigger the halving of Δt are counted. kConsecutive is the published
// rule as restated (a step without reversal resets s); kCumulative resets s only when Δt is
// halved, which is needed on a stiff penalty wall, where the trajectory reverses once per bounce
// and never m times in a row (see README.md).
enum class ReversalCounting { kConsecutive, kCumulative };
inline constexpr EnumName<ReversalCounting> kReversalCountingNames[] = {
    {ReversalCounting::kConsecutive, "consecutive"}, {ReversalCounting::kCumulative, "cumulative"}};
std::string_view ToString(ReversalCounting counting);

// LFOP parameters at the published defaults (Snyman 1983, 2005).
struct LeapFrogOptions {
  double time_step = 0.5;            // Δt, initial
  double max_step = 1.0;             // δ, largest step ‖v‖Δt
  int reversals_before_halving = 3;  // m: consecutive reversals before Δt is halved
  double time_step_growth = 0.001;   // δ1: p ← p + δ1, Δt ← pΔt after an unlimited step
  double gradient_tolerance = 1e-5;  // ε: stop when ‖∇f‖ ≤ ε
  double step_tolerance = 1e-9;  // stop when one step ‖x_{k+1} − x_k‖ is below it (0: off)
  long max_steps = 20000;        // gradient evaluations of one minimisation
  VelocityAveraging halving_averaging = VelocityAveraging::kQuarter;
  ReversalCounting reversal_counting = ReversalCounting::kConsecutive;
  // A reversal (a_{k+1}·a_k <= 0) at which ‖v‖ grows is a leap-frog instability (at a turning
  // point the kinetic energy is least): halve Δt and treat the step as an interference. Not in
  // the published rules; without it a stiff penalty wall keeps kicking the particle back (README).
  bool halve_on_unstable_reversal = true;
  bool IsValid(std::string* why) const;  // LeapFrogTable().Check
};
// The options of LFOP, their ranges and help (options.hpp): `vsopt list optimisers`, --set lfopc.*.
const OptionTable<LeapFrogOptions>& LeapFrogTable();

// ∇f at x into *gradient (sized by the callee). May throw to end the run (BudgetExhausted).
using GradientFunction = std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd* gradient)>;
// Called after every step with the new point and the step length; returning false stops LFOP.
using StepObserver = std::function<bool(const Eigen::VectorXd& x, double step_norm)>;

// The bound rule of the thesis (docs/algorithms.md): no iterate goes below hold_lower or above
// hold_upper; a held variable stays there and its outward velocity is dropped. Empty: no rule.
struct HoldRegion {
  Eigen::VectorXd lower, upper;
  bool empty() const { return lower.size() == 0; }
};

// The shared relative-change test (stop.x_tolerance_rel, f_tolerance_rel; ours for LFOPC's
// phases and Dynamic-Q's steps): every |x_i - x_old_i| <= x_tol |x_i| and |f - f_old| <=
// f_tol |f|, with x and f the new values; false when either tolerance is 0 (off).
bool WithinRelativeTolerances(const Eigen::VectorXd& x_old, const Eigen::VectorXd& x, double f_old,
                              double f, double x_tol, double f_tol);

// kTolerance: a phase of MinimisePenalty met PenaltyOptions' relative tolerances.
enum class LeapFrogStop { kGradient, kStep, kMaxSteps, kObserver, kTolerance };
std::string_view ToString(LeapFrogStop stop);

struct LeapFrogResult {
  Eigen::VectorXd x;
  Eigen::VectorXd gradient;  // at x
  long steps = 0;            // gradient evaluations, the first one included
  LeapFrogStop stop = LeapFrogStop::kMaxSteps;
};

// LFOP: the trajectory of a unit mass in the potential f, started at rest at x0, integrated by
// leap-frog with the step limit, time-step control and energy-interference rules of LFOP1(b).
LeapFrogResult MinimiseLeapFrog(const GradientFunction& gradient, const Eigen::VectorXd& x0,
                                const LeapFrogOptions& options, const HoldRegion& hold = {},
                                const StepObserver& observer = {});

// Values and first derivatives of a constrained problem, g(x) <= 0, h(x) = 0.
struct ConstrainedValues {
  double f = 0.0;
  Eigen::VectorXd g, h;
  Eigen::VectorXd df;
  Eigen::MatrixXd dg, dh;  // [constraint][variable]
};
using ConstrainedFunction = std::function<void(const Eigen::VectorXd& x, ConstrainedValues* out)>;

// When phase 2 (the active-constraint penalty alone) runs; unconfirmed (docs/algorithms.md).
enum class Phase2Rule {
  kNever,
  kWhenActive,          // the active set (violated at the phase-1 result) is not empty
  kWhenActiveAtLeastN,  // at least as many active constraints as variables
};
inline constexpr EnumName<Phase2Rule> kPhase2RuleNames[] = {
    {Phase2Rule::kNever, "never"},
    {Phase2Rule::kWhenActive, "when_active"},
    {Phase2Rule::kWhenActiveAtLeastN, "when_active_at_least_n"}};
std::string_view ToString(Phase2Rule rule);

struct PenaltyOptions {
  LeapFrogOptions leap_frog;
  double mu0 = 1e2;  // penalty parameter of phase 0
  double mu1 = 1e4;  // of phases 1 and 2
  Phase2Rule phase2 = Phase2Rule::kWhenActive;
  // Step limits of phases 1 and 2 as fractions of δ (ours, not published; README.md): phase 1
  // starts O(λ/μ0) from its minimum on a 100× stiffer penalty, and a full-δ first step there
  // throws the particle across the design space, after which it crawls back at the stability
  // limit of the stiff wall (hs010: 20000 steps). Phase 2 corrects only the O(λ/μ1) offset
  // normal to the active constraints; a large step lets it slide to another point of their
  // intersection (hs023: from (1, 1) to (0, 0)).
  double phase1_step_factor = 1e-2;
  double phase2_step_factor = 1e-3;
  // Relative tolerances (ours; the harness's shared stop.x_tolerance_rel and f_tolerance_rel):
  // a phase ends when m = reversals_before_halving consecutive steps each change every x_i by
  // at most x_tolerance_rel |x_i| and the penalty function P by at most f_tolerance_rel |P|.
  // 0 turns the test off (the default: Dynamic-Q's analytic subproblems).
  double x_tolerance_rel = 0.0;
  double f_tolerance_rel = 0.0;
  bool IsValid(std::string* why) const;  // PenaltyTable().Check, and both tolerances >= 0
};
// LeapFrogTable's options, then the penalty's (not the tolerances: they are the harness's).
const OptionTable<PenaltyOptions>& PenaltyTable();

struct PenaltyResult {
  Eigen::VectorXd x;
  // Inequalities violated at the phase-1 result (the active set); equalities are always active.
  std::vector<int> active_inequalities;
  // Multiplier estimates from the phase-1 result: 2 μ1 max(0, g_j) and 2 μ1 h_k.
  Eigen::VectorXd multiplier_g, multiplier_h;
  long steps[3] = {0, 0, 0};  // gradient evaluations per phase
  int last_phase = -1;
  LeapFrogStop stop = LeapFrogStop::kMaxSteps;  // of the last phase that ran
};

// Called after every LFOP step: the phase (0, 1, 2), the point and the step length; the last
// ConstrainedValues evaluated are the ones at x. Returning false stops the run.
using PhaseObserver = std::function<bool(int phase, const Eigen::VectorXd& x, double step_norm)>;

// LFOPC (Snyman 2000): LFOP on P(x; μ) = f + μ Σ h² + μ Σ_{g>0} g², phase 0 with μ0 from x0,
// phase 1 with μ1 from the phase-0 result, phase 2 on μ1 (Σ_{active} g² + Σ h²) alone.
PenaltyResult MinimisePenalty(const ConstrainedFunction& function, const Eigen::VectorXd& x0,
                              const PenaltyOptions& options, const HoldRegion& hold = {},
                              const PhaseObserver& observer = {});

}  // namespace vsopt::optimisers::lfopc
