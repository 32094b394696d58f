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

// Our own problems, made without opening pagmo's plug-in (about 12 ms of a problem run's process):
// Hock and Schittkowski's and the classics, and ZDT's.
const std::vector<ProblemEntry>& SingleObjective() {
  static const std::vector<ProblemEntry> own = [] {
    std::vector<ProblemEntry> out = HockSchittkowskiProblems();
    for (ProblemEntry& e : ClassicProblems()) out.push_back(std::move(e));
    return out;
  }();
  return own;
}
const std::vector<ProblemEntry>& Zdt() {
  static const std::vector<ProblemEntry> zdt = ZdtProblems();
  return zdt;
}
// CEC 2006's, pagmo's implementation, in its plug-in.
const std::vector<ProblemEntry>& Cec2006() {
  static const std::vector<ProblemEntry> cec = Plugin(Family::kPagmo).cec2006_problems();
  return cec;
}

// The entry of `name`, looking in our own tables before CEC 2006's; null for an unknown name.
const ProblemEntry* Find(std::string_view name) {
  for (const auto* table : {&SingleObjective(), &Zdt()}) {
    for (const ProblemEntry& e : *table) {
      if (e.info.name == name) return &e;
    }
  }
  for (const ProblemEntry& e : Cec2006()) {
    if (e.info.name == name) return &e;
  }
  return nullptr;
}

}  // namespace

std::vector<ProblemInfo> ListProblems() {
  std::vector<ProblemInfo> out;
  for (const auto* table : {&SingleObjective(), &Cec2006(), &Zdt()}) {
    for (const ProblemEntry& e : *table) out.push_back(e.info);
  }
  return out;
}

std::unique_ptr<Objective> MakeProblem(std::string_view name, const MakeOptions& options) {
  if (const ProblemEntry* e = Find(name)) return e->make(options);
  std::string known;
  for (const ProblemInfo& p : ListProblems()) known += (known.empty() ? "" : ", ") + p.name;
  throw std::invalid_argument("unknown problem '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace vsopt::optimisers::problems
