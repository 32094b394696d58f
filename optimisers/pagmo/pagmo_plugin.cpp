// The pagmo plug-in's entry point (optimisers/family_plugins.hpp): the pagmo: optimisers, pagmo's
// exact hypervolume (for the fronts of optimisers/front.hpp) and the CEC 2006 problems, which are
// pagmo's implementation; everything that needs libpagmo, so that only this shared object links it.
#include <pagmo/types.hpp>
#include <pagmo/utils/hypervolume.hpp>

#include "optimisers/family_plugins.hpp"
#include "optimisers/pagmo/pagmo_optimiser.hpp"
#include "optimisers/problems/analytic.hpp"

namespace vsopt::optimisers {
namespace {

// The points are already those strictly below the reference (Hypervolume in front.cpp).
double PagmoHypervolume(std::span<const std::vector<double>> points,
                        std::span<const double> reference) {
  const std::vector<pagmo::vector_double> inside(points.begin(), points.end());
  return pagmo::hypervolume(inside, /*verify=*/true)
      .compute(pagmo::vector_double(reference.begin(), reference.end()));
}

}  // namespace
}  // namespace vsopt::optimisers

extern "C" const vsopt::optimisers::FamilyPlugin* vsopt_plugin_pagmo() {
  static const vsopt::optimisers::FamilyPlugin plugin{
      .make_optimiser = [](std::string_view name) -> std::unique_ptr<vsopt::optimisers::Optimiser> {
        return std::make_unique<vsopt::optimisers::PagmoOptimiser>(
            name.substr(std::string_view("pagmo:").size()));
      },
      .optimiser_names = vsopt::optimisers::PagmoOptimiserNames,
      .hypervolume = vsopt::optimisers::PagmoHypervolume,
      .cec2006_problems = vsopt::optimisers::problems::Cec2006Problems,
  };
  return &plugin;
}
