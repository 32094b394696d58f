#pragma once
// One function per vsopt subcommand: it registers the subcommand and its options on the CLI11 app
// and a callback that runs it and sets the exit status (as Run describes). Errors in the inputs
// are thrown (vsopt::InputError, std::invalid_argument) and turned into one line by Run.
#include <CLI/CLI.hpp>

namespace vsopt::cli {

void AddSimulate(CLI::App& app, int& status);
void AddList(CLI::App& app, int& status);
void AddEvaluate(CLI::App& app, int& status);
void AddOptimise(CLI::App& app, int& status);
void AddSuite(CLI::App& app, int& status);
void AddMerge(CLI::App& app, int& status);
void AddCompare(CLI::App& app, int& status);
void AddReport(CLI::App& app, int& status);

}  // namespace vsopt::cli
