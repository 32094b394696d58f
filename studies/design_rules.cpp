#include "studies/design_rules.hpp"

#include "model/vehicle_rules.hpp"

namespace vsopt::studies {

std::optional<std::string> DesignProblem(const model::Vehicle& vehicle) {
  if (auto why = model::Problem(vehicle)) return why;
  return model::PassiveProblem(vehicle);
}

}  // namespace vsopt::studies
