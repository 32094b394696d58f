#pragma once
// The adapters of the library optimisers (NLopt, Ipopt, Ceres) behind the common Optimiser
// interface, by name (docs/interface.md §1). The registry asks here for every name it does not own.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "optimisers/optimiser.hpp"

namespace vsopt::optimisers {

// A new library optimiser with default options, or nullptr when `name` is none of
// nlopt:<ALGORITHM>, nlopt:AUGLAG[:<LOCAL>], ipopt, ceres, ceres:lm, ceres:dogleg.
// An "nlopt:" name with an algorithm we do not adapt throws OptionError listing the known ones.
std::unique_ptr<Optimiser> MakeLibraryOptimiser(std::string_view name);
// Every name MakeLibraryOptimiser accepts by default, in the order `vsopt list optimisers` prints.
std::vector<std::string> LibraryOptimiserNames();

}  // namespace vsopt::optimisers
