#pragma once
// The analytic test problems with known optima (docs/test_problems.md): Hock and Schittkowski
// (1981) and the unconstrained classics, each an Objective with exact first derivatives, and the
// CEC 2006 constrained set (pagmo2's implementation, no exact derivatives), run by every optimiser
// (NLopt testfuncs, Drake optimization_examples), and the multi-objective ZDT1-3 with known fronts.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "optimisers/objective.hpp"

namespace vsopt::optimisers::problems {

struct ProblemInfo {
  std::string name;         // "hs071"
  std::string description;  // one line
};

// Every problem MakeProblem knows, in the order `vsopt list problems` prints them.
std::vector<ProblemInfo> ListProblems();
// A new instance; std::invalid_argument for an unknown name, listing the known ones.
std::unique_ptr<Objective> MakeProblem(std::string_view name);

}  // namespace vsopt::optimisers::problems
