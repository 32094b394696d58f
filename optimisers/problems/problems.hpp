#pragma once
// The analytic test problems with known optima (docs/test_problems.md): Hock and Schittkowski
// (1981) and the unconstrained classics, each an Objective with exact first derivatives, and the
// CEC 2006 constrained set (pagmo2's implementation, no exact derivatives), run by every optimiser
// (NLopt testfuncs, Drake optimization_examples), and the multi-objective ZDT1-3 with known fronts.
#include <atomic>
#include <memory>
#include <mutex>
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
// kExact: the problem's exact first derivatives (automatic differentiation); kNone: has_gradient()
// is false, so that the harness differentiates it by finite differences, as it does a simulation.
enum class Gradients { kExact, kNone };
// The problem's own record of how it was called, kept by the problem itself and so independent of
// the harness (as pagmo's problem::get_fevals): tests check the harness's counts against it.
struct CallRecord {
  std::atomic<long> evaluations = 0;     // of f (not of its exact gradient)
  std::mutex mutex;                      // guards batch_sizes
  std::vector<std::size_t> batch_sizes;  // the size of each EvaluateBatch, in the order of calls
};
struct MakeOptions {
  Gradients gradients = Gradients::kExact;
  CallRecord* record = nullptr;  // when set, the problem records its calls there
};
// A new instance; std::invalid_argument for an unknown name, listing the known ones.
std::unique_ptr<Objective> MakeProblem(std::string_view name, const MakeOptions& options = {});
inline std::unique_ptr<Objective> MakeProblem(std::string_view name, Gradients gradients) {
  return MakeProblem(name, MakeOptions{.gradients = gradients});
}

}  // namespace vsopt::optimisers::problems
