#pragma once
// What `vsopt optimise` shares with the Python module's runs (python/core/module.cpp): the
// default budgets and the --json summary.
#include <string>

#include "optimisers/objective.hpp"
#include "optimisers/optimiser.hpp"

namespace vsopt::cli {

// Budgets when --budget is not given (also those of vsopt.Run and vsopt.optimise): a study
// evaluation is a simulation (tens of ms), a problem evaluation is microseconds.
inline constexpr long kDefaultStudyBudget = 500;
inline constexpr long kDefaultProblemBudget = 20000;

// The JSON object of `optimise --json` (also printed for the Python optimisers' runs): source_key
// "study" or "problem", source its name, the known optimum's error when the objective has one.
std::string OptimiseJson(const optimisers::Summary& summary, const optimisers::Objective& objective,
                         const std::string& source_key, const std::string& source, long budget);

}  // namespace vsopt::cli
