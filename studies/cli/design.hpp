#pragma once
// A study's design as text and as a vehicle file.
#include <filesystem>
#include <string>
#include <vector>

#include "optimisers/objective.hpp"

namespace vsopt::studies {
class StudyObjective;
}  // namespace vsopt::studies

namespace vsopt::cli {

// "damper_bump, damper_rebound"
std::string VariableList(const std::vector<optimisers::Variable>& variables);
// "name=value,..." of a design, values to 10 digits.
std::string DesignText(const std::vector<optimisers::Variable>& variables,
                       const std::vector<double>& x);
// Writes the study's vehicle at design x as a vehicle file (model::WriteVehicle), headed by where
// it came from (`what`: "the best design of a dynamic-q run", ...); says so on stderr unless quiet.
void WriteDesignVehicle(const studies::StudyObjective& objective, const std::vector<double>& x,
                        const std::string& what, const std::filesystem::path& file, bool quiet);

}  // namespace vsopt::cli
