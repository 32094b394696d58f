#pragma once
// Dynamic-Q (Snyman and Hay 2002; Snyman 2005, ch. 6): LFOPC applied to successive spherical
// quadratic approximations of the objective and of every constraint, within a move limit
// ‖x − x^k‖ <= ρ. The subproblems are analytic and solved by the LFOPC core (no evaluations);
// one true evaluation with gradient per iteration.
#include <string>

#include "optimisers/lfopc/leapfrog.hpp"
#include "optimisers/optimiser.hpp"

namespace vsopt::optimisers::dynamic_q {

// What to do with a negative curvature estimate (unconfirmed; docs/algorithms.md).
enum class NegativeCurvature { kKeep, kZero, kAbs };
inline constexpr EnumName<NegativeCurvature> kNegativeCurvatureNames[] = {
    {NegativeCurvature::kKeep, "keep"},
    {NegativeCurvature::kZero, "zero"},
    {NegativeCurvature::kAbs, "abs"}};
std::string_view ToString(NegativeCurvature treatment);

struct DynamicQOptions {
  lfopc::PenaltyOptions subproblem;  // LFOPC on the approximate subproblem
  // Initial move limit as a fraction of the diagonal of the scaled design box; a variable with
  // an infinite bound counts with a width of free_width_factor * max(1, |x0_i|).
  double move_limit = 0.1;
  double free_width_factor = 10.0;
  double reduction = 0.5;  // ρ ← reduction * ρ when a step makes the merit function worse
  // ρ ← growth * ρ after an accepted step that used the whole move limit (ours, not published:
  // a trust-region rule; with reduction only, ρ ratchets down in a curved valley and the
  // spherical model crawls along it, README.md). 1: the published rule.
  double growth = 2.0;
  // A step is accepted when its merit is not above the largest of the last `memory` accepted
  // merits (ours, not published: the non-monotone rule of Grippo, Lampariello and Lucidi 1986 as
  // Raydan 1997 uses it for Barzilai-Borwein steps, which the spherical model's steps are on an
  // unconstrained problem). Used only without general constraints; 1: the monotone rule.
  int memory = 10;
  NegativeCurvature negative_curvature = NegativeCurvature::kKeep;
  bool diagonal = false;  // one curvature per variable (Groenwold, Etman, Snyman, Rooda 2007)
  bool curvature_from_rejected = true;  // a rejected trial point updates the curvatures at x^k
  // Merit for constrained problems: f + r Σ (max(0, g) + |h|), r = max(r, merit_factor · the
  // largest multiplier estimate of the subproblem's phase 1).
  double merit_factor = 2.0;
  double step_tolerance = 1e-7;   // ‖z^{k+1} − z^k‖, scaled variables
  double f_tolerance_rel = 1e-9;  // |f^{k+1} − f^k| / max(1, |f^k|)
  // Subproblems (one true evaluation each); 0: max(1000, 500 n) for n variables (ours): the
  // spherical model learns one curvature per step, so its iterations grow with n (README.md).
  long max_iterations = 0;
  bool box_scaling = true;
  bool bound_rule = true;
};
// Dynamic-Q's own options, then lfopc::PenaltyTable's under "sub.": --set dynamic-q.*.
const OptionTable<DynamicQOptions>& DynamicQTable();

class DynamicQ final : public Optimiser {
 public:
  std::string name() const override { return "dynamic-q"; }
  std::string description() const override;
  Capabilities capabilities() const override;
  void SetOption(std::string_view key, std::string_view value) override;
  std::vector<OptionInfo> Options() const override { return DynamicQTable().List(options_); }
  const DynamicQOptions& options() const { return options_; }

 protected:
  Outcome DoMinimise(Harness& harness, std::uint64_t seed) override;

 private:
  DynamicQOptions options_;
};

}  // namespace vsopt::optimisers::dynamic_q
