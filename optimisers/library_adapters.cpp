#include "optimisers/library_adapters.hpp"

#include "optimisers/ceres/ceres_optimiser.hpp"
#include "optimisers/ipopt/ipopt_optimiser.hpp"
#include "optimisers/nlopt/nlopt_optimiser.hpp"

namespace vsopt::optimisers {

std::unique_ptr<Optimiser> MakeLibraryOptimiser(std::string_view name) {
  if (name.starts_with("nlopt:")) return MakeNloptOptimiser(name.substr(6));
  if (name == "ipopt") return MakeIpoptOptimiser();
  if (name == "ceres") return MakeCeresOptimiser("");
  if (name.starts_with("ceres:")) return MakeCeresOptimiser(name.substr(6));
  return nullptr;
}

std::vector<std::string> LibraryOptimiserNames() {
  std::vector<std::string> names = NloptOptimiserNames();
  names.push_back("ipopt");
  for (std::string& n : CeresOptimiserNames()) names.push_back(std::move(n));
  return names;
}

}  // namespace vsopt::optimisers
