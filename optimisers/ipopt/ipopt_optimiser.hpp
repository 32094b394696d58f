#pragma once
// Ipopt 3.11.9 (A. Waechter and L.T. Biegler, "On the implementation of an interior-point filter
// line-search algorithm for large-scale nonlinear programming", Math. Prog. 106 (2006) 25-57)
// behind the common Optimiser interface, as `ipopt`. See README.md beside this file.
#include <memory>

#include "optimisers/optimiser.hpp"

namespace vsopt::optimisers {

std::unique_ptr<Optimiser> MakeIpoptOptimiser();

}  // namespace vsopt::optimisers
