#pragma once
// Ceres Solver 2.1 (S. Agarwal, K. Mierle et al., http://ceres-solver.org) behind the common
// Optimiser interface: the objective as a bound-constrained nonlinear least-squares problem,
// solved by Ceres' TRUST_REGION minimiser (Levenberg-Marquardt or dogleg), every residual and
// Jacobian from the harness (bounded finite differences, counted). `ceres` and `ceres:lm` are
// Levenberg-Marquardt, `ceres:dogleg` is Powell's dogleg. See README.md beside this file.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "optimisers/optimiser.hpp"

namespace vsopt::optimisers {

// `variant`: "" (as "lm"), "lm" or "dogleg"; OptionError otherwise.
std::unique_ptr<Optimiser> MakeCeresOptimiser(std::string_view variant);
std::vector<std::string> CeresOptimiserNames();

}  // namespace vsopt::optimisers
