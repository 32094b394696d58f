#include "optimisers/library_adapters.hpp"

#include "optimisers/family_plugins.hpp"

namespace vsopt::optimisers {

std::unique_ptr<Optimiser> MakeLibraryOptimiser(std::string_view name) {
  if (name.starts_with("nlopt:")) return Plugin(Family::kNlopt).make_optimiser(name);
  if (name == "ipopt") return Plugin(Family::kIpopt).make_optimiser(name);
  if (name == "ceres" || name.starts_with("ceres:")) {
    return Plugin(Family::kCeres).make_optimiser(name);
  }
  return nullptr;
}

std::vector<std::string> LibraryOptimiserNames() {
  std::vector<std::string> names;
  for (Family family : {Family::kNlopt, Family::kIpopt, Family::kCeres}) {
    for (std::string& n : Plugin(family).optimiser_names()) names.push_back(std::move(n));
  }
  return names;
}

}  // namespace vsopt::optimisers
