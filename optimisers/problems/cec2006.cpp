// The 24 constrained problems of the CEC 2006 special session (J.J. Liang, T.P. Runarsson,
// E. Mezura-Montes, M. Clerc, P.N. Suganthan, C.A. Coello Coello and K. Deb, "Problem Definitions
// and Evaluation Criteria for the CEC 2006 Special Session on Constrained Real-Parameter
// Optimization", Technical Report, Nanyang Technological University, 2006), evaluated by pagmo2's
// implementation (pagmo/problems/cec2006.hpp, adapted from the session's C code), so that every
// constrained method is measured on a table nobody here wrote (docs/test_problems.md).
#include <pagmo/problems/cec2006.hpp>

#include <cstdio>

#include "optimisers/problems/analytic.hpp"

namespace vsopt::optimisers::problems {
namespace {

// f(x*) of the best known solutions, as the report's Table 1 gives them (to its digits). g20's best
// known point is slightly infeasible (no feasible solution is known).
constexpr double kPublishedOptimum[24] = {
    -15.0000000000,   -0.8036191042,   -1.0005001000,   -30665.5386717834, 5126.4967140071,
    -6961.8138755802, 24.3062090681,   -0.0958250415,   680.6300573745,    7049.2480205286,
    0.7499000000,     -1.0000000000,   0.0539415140,    -47.7648884595,    961.7150222899,
    -1.9051552586,    8853.5396748064, -0.8660254038,   32.6555929502,     0.2049794002,
    193.7245100697,   236.4309755040,  -400.0551000000, -5.5080132716};

std::string Id(unsigned k) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "cec2006_g%02u", k);
  return buffer;
}

std::string Name(char prefix, std::size_t j) {
  std::string s(1, prefix);
  s += std::to_string(j + 1);
  return s;
}

class Cec2006Problem final : public RecordedProblem {
 public:
  Cec2006Problem(unsigned k, CallRecord* record) : RecordedProblem(record), k_(k), udp_(k) {
    const auto [lower, upper] = udp_.get_bounds();
    for (std::size_t i = 0; i < lower.size(); ++i) {
      Variable v;
      v.name = "x";
      v.name += std::to_string(i + 1);  // not "x" + ...: GCC 12's false -Wrestrict
      v.lower = lower[i];
      v.upper = upper[i];
      v.initial = 0.5 * (lower[i] + upper[i]);  // the session gives no start: the box's centre
      variables_.push_back(std::move(v));
    }
    // pagmo's order, kept: the equalities h1.., then the inequalities g1.. (g <= 0 feasible).
    for (std::size_t j = 0; j < udp_.get_nec(); ++j) {
      constraints_.push_back({Name('h', j), ConstraintKind::kEquality});
    }
    for (std::size_t j = 0; j < udp_.get_nic(); ++j) {
      constraints_.push_back({Name('g', j), ConstraintKind::kInequality});
    }
  }
  std::string name() const override { return Id(k_); }
  const std::vector<Variable>& variables() const override { return variables_; }
  const std::vector<ConstraintInfo>& constraints() const override { return constraints_; }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConcurrent; }
  std::optional<KnownOptimum> known_optimum() const override {
    KnownOptimum o;
    o.f = kPublishedOptimum[k_ - 1];
    o.x = udp_.best_known();
    o.source =
        "Liang et al. (2006), CEC 2006 constrained optimisation, Table 1 (f); x* from pagmo2's "
        "cec2006";
    return o;
  }

 protected:
  Evaluation DoEvaluate(std::span<const double> x) const override {
    CountEvaluation();
    const pagmo::vector_double f = udp_.fitness(pagmo::vector_double(x.begin(), x.end()));
    Evaluation e;
    e.value = f[0];
    e.constraints.assign(f.begin() + 1, f.end());
    return e;
  }

 private:
  unsigned k_;
  pagmo::cec2006 udp_;
  std::vector<Variable> variables_;
  std::vector<ConstraintInfo> constraints_;
};

}  // namespace

std::vector<ProblemEntry> Cec2006Problems() {
  std::vector<ProblemEntry> out;
  for (unsigned k = 1; k <= 24; ++k) {
    const pagmo::cec2006 udp(k);
    char description[128];
    std::snprintf(description, sizeof description,
                  "CEC 2006 g%02u: %zu variables, %zu equalities, %zu inequalities (Liang et al. "
                  "2006)",
                  k, udp.get_bounds().first.size(), static_cast<std::size_t>(udp.get_nec()),
                  static_cast<std::size_t>(udp.get_nic()));
    out.push_back(
        {{Id(k), description}, [k](const MakeOptions& options) -> std::unique_ptr<Objective> {
           return std::make_unique<Cec2006Problem>(k, options.record);
         }});
  }
  return out;
}

}  // namespace vsopt::optimisers::problems
