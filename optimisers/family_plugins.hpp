#pragma once
// The library optimiser families (NLopt, Ipopt, Ceres, pagmo2) are plug-ins: each is a shared
// object of its own (libvsopt_<family>.so, beside libvsopt_optimisers.so) that is opened the first
// time the family is used, so that a process that never runs one never loads its library. Loading
// them costs a process about 18 ms (pagmo 12 ms of static initialisers and relocations, Ceres 2.7,
// Ipopt 2.3, NLopt 1.2; bench/README.md), as much as the simulation `vsopt simulate` runs.
//
// A binary that has a family's entry point linked in (the sanitized tests build every source into
// one executable; a test linking libvsopt_pagmo.so) uses it as linked; the loader opens nothing.
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "optimisers/optimiser.hpp"

namespace vsopt::optimisers {

namespace problems {
struct ProblemEntry;  // optimisers/problems/analytic.hpp
}

enum class Family { kNlopt, kIpopt, kCeres, kPagmo };

// What a family's plug-in provides. Functions a family does not have are null.
struct FamilyPlugin {
  // A new optimiser of the full name ("nlopt:LD_SLSQP", "ipopt", "ceres:lm", "pagmo:cmaes") with
  // default options; OptionError for a name of the family it does not know, listing the known ones.
  std::unique_ptr<Optimiser> (*make_optimiser)(std::string_view name) = nullptr;
  // Every full name make_optimiser accepts, in the order `vsopt list optimisers` prints them.
  std::vector<std::string> (*optimiser_names)() = nullptr;
  // pagmo only: the exact hypervolume of points strictly below the reference (front.hpp), and the
  // CEC 2006 problems (problems/cec2006.cpp), which are pagmo's implementation.
  double (*hypervolume)(std::span<const std::vector<double>> points,
                        std::span<const double> reference) = nullptr;
  std::vector<problems::ProblemEntry> (*cec2006_problems)() = nullptr;
};

// The plug-in of `family`, opened on the first call (thread-safe). std::runtime_error naming the
// file and the loader's reason when it cannot be opened (a build without the plug-ins: rebuild with
// `cmake --build build`, which builds them beside libvsopt_optimisers.so).
const FamilyPlugin& Plugin(Family family);

}  // namespace vsopt::optimisers

// The entry points, one per plug-in, defined in the family's adapter (extern "C": looked up by
// name in the shared object).
extern "C" {
const vsopt::optimisers::FamilyPlugin* vsopt_plugin_nlopt();
const vsopt::optimisers::FamilyPlugin* vsopt_plugin_ipopt();
const vsopt::optimisers::FamilyPlugin* vsopt_plugin_ceres();
const vsopt::optimisers::FamilyPlugin* vsopt_plugin_pagmo();
}
