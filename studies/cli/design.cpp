#include "studies/cli/design.hpp"

#include <iostream>

#include "model/vehicle_file.hpp"
#include "studies/cli/format.hpp"
#include "studies/cli/run_metadata.hpp"
#include "studies/study_objective.hpp"

namespace vsopt::cli {

std::string DesignText(const std::vector<optimisers::Variable>& variables,
                       const std::vector<double>& x) {
  std::string design;
  for (std::size_t i = 0; i < x.size() && i < variables.size(); ++i) {
    design += (i ? "," : "") + variables[i].name + "=" + PreciseNumber(x[i]);
  }
  return design;
}

void WriteDesignVehicle(const studies::StudyObjective& objective, const std::vector<double>& x,
                        const std::string& what, const std::filesystem::path& file, bool quiet) {
  const studies::Study& study = objective.study();
  const std::string header = "Written by vsopt " + std::string(VSOPT_VERSION) + " (commit " +
                             RunMetadata().git_commit + "): " + what + " of study " + study.name +
                             " (" + study.file.string() + "),\n" +
                             DesignText(objective.variables(), x) + ", from " +
                             study.vehicle_file.lexically_normal().string() + ".";
  model::WriteVehicle(file, objective.VehicleAt(x), header);
  if (!quiet) std::cerr << "wrote " << file.string() << '\n';
}

std::string VariableList(const std::vector<optimisers::Variable>& variables) {
  std::string list;
  for (const auto& v : variables) list += (list.empty() ? "" : ", ") + v.name;
  return list;
}

}  // namespace vsopt::cli
