#pragma once
// The vsopt command line: one function per subcommand, dispatched by Run.
#include <exception>

namespace vsopt::cli {

// Parses the arguments and runs the subcommand. Returns the exit status: 0 on success, 2 for bad
// input (one line on stderr naming the file, the key and the reason), 1 for other failures.
int Run(int argc, char** argv);

// Prints the one stderr line of a command's error ("vsopt: <reason>") and returns its exit status:
// 2 for bad input, 1 for an output that could not be kept or any other failure.
int ReportError(const std::exception_ptr& error);

}  // namespace vsopt::cli
