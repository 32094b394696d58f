#pragma once
// Runs a module of the pure-Python package `vsopt` (python/vsopt, docs/interface.md §13) under
// Debian's python3, as `vsopt report --html` does with vsopt.report.
#include <filesystem>
#include <string>
#include <vector>

namespace vsopt::cli {

// Where the package is: <folder of this executable>/python when it holds vsopt/__init__.py (the
// build tree: build/vsopt beside build/python), else the build tree this executable was built
// in, else the source tree's python/. Empty when none holds it.
std::filesystem::path PythonPackageRoot();

// Runs `python3 -m <module> <arguments>` with the package root first on PYTHONPATH and
// matplotlib's Agg backend, stdout and stderr passed through, and returns its exit status.
// std::runtime_error, naming the Debian packages to install, when the interpreter or the package
// is missing (`what`: the command, for the message).
int RunPythonModule(const std::string& what, const std::string& module,
                    const std::vector<std::string>& arguments);

}  // namespace vsopt::cli
