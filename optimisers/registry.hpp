#pragma once
// Every optimiser by name (docs/interface.md §1): lfopc, dynamic-q, nlopt:<ALGORITHM>, ipopt,
// ceres[:variant].
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "optimisers/optimiser.hpp"

namespace vsopt::optimisers {

// A new optimiser with default options; throws OptionError for an unknown name, listing the
// known ones.
std::unique_ptr<Optimiser> MakeOptimiser(std::string_view name);
// Every name MakeOptimiser accepts, in the order `vsopt list optimisers` prints them.
std::vector<std::string> OptimiserNames();

}  // namespace vsopt::optimisers
