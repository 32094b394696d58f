#include "optimisers/problems/problems.hpp"

#include <stdexcept>

#include "optimisers/family_plugins.hpp"
#include "optimisers/problems/analytic.hpp"

namespace vsopt::optimisers::problems {

std::vector<Variable> Vars(const std::vector<std::array<double, 3>>& lower_upper_initial) {
  std::vector<Variable> out;
  for (std::size_t i = 0; i < lower_upper_initial.size(); ++i) {
    const auto& [lower, upper, initial] = lower_upper_initial[i];
    Variable v;
    v.name = "x";
    v.name += std::to_string(i + 1);
    v.lower = lower;
    v.upper = upper;
    v.initial = initial;
    out.push_back(std::move(v));
  }
  return out;
}

std::vector<ConstraintInfo> Cons(const std::vector<ConstraintKind>& kinds) {
  std::vector<ConstraintInfo> out;
  int n_g = 0, n_h = 0;
  for (ConstraintKind k : kinds) {
    const bool ineq = k == ConstraintKind::kInequality;
    std::string name(ineq ? "g" : "h");
    name += std::to_string(ineq ? ++n_g : ++n_h);
    out.push_back({std::move(name), k});
  }
  return out;
}

namespace {

// Every problem but CEC 2006's, whose implementation is pagmo's: making one of these does not
// open pagmo's plug-in (about 12 ms of a problem run's process).
const std::vector<ProblemEntry>& OwnProblems() {
  static const std::vector<ProblemEntry> own = [] {
    std::vector<ProblemEntry> out = HockSchittkowskiProblems();
    for (ProblemEntry& e : ClassicProblems()) out.push_back(std::move(e));
    for (ProblemEntry& e : ZdtProblems()) out.push_back(std::move(e));
    return out;
  }();
  return own;
}

// Every problem, in listing order (CEC 2006 before ZDT).
const std::vector<ProblemEntry>& All() {
  static const std::vector<ProblemEntry> all = [] {
    std::vector<ProblemEntry> out = HockSchittkowskiProblems();
    for (ProblemEntry& e : ClassicProblems()) out.push_back(std::move(e));
    for (ProblemEntry& e : Plugin(Family::kPagmo).cec2006_problems()) out.push_back(std::move(e));
    for (ProblemEntry& e : ZdtProblems()) out.push_back(std::move(e));
    return out;
  }();
  return all;
}

}  // namespace

std::vector<ProblemInfo> ListProblems() {
  std::vector<ProblemInfo> out;
  for (const ProblemEntry& e : All()) out.push_back(e.info);
  return out;
}

std::unique_ptr<Objective> MakeProblem(std::string_view name, const MakeOptions& options) {
  for (const ProblemEntry& e : OwnProblems()) {
    if (e.info.name == name) return e.make(options);
  }
  for (const ProblemEntry& e : All()) {
    if (e.info.name == name) return e.make(options);
  }
  std::string known;
  for (const ProblemEntry& e : All()) known += (known.empty() ? "" : ", ") + e.info.name;
  throw std::invalid_argument("unknown problem '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace vsopt::optimisers::problems
