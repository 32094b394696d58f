#pragma once
// Output paths and whole numbers of the command line, checked before any work
// (docs/command_line.md, "What is checked before any work"): so that a run is never lost to an
// output it cannot write, or run with a number it misread.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

namespace vsopt::cli {

// InputError (exit status 2) naming the path, the option and the reason when `file` cannot be
// written as an output (model::OutputFileProblem): its folder is missing or not writable, it is a
// directory, or it is one of `inputs` (the files the command reads).
void RequireOutputFile(const std::string& option, const std::filesystem::path& file,
                       const std::vector<std::filesystem::path>& inputs = {});
// The same for a folder of outputs (model::OutputFolderProblem).
void RequireOutputFolder(const std::string& option, const std::filesystem::path& folder);

// A CLI11 check: the value is a whole number (no fraction, no exponent, no overflow) in
// [min, max] ("must be a whole number in [1, 9223372036854775807], got 1e30").
CLI::Validator WholeNumberIn(long long min, long long max);

}  // namespace vsopt::cli
