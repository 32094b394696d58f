#pragma once
// The vsopt command line: one function per subcommand, dispatched by Run.
namespace vsopt::cli {

// Parses the arguments and runs the subcommand. Returns the exit status: 0 on success, 2 for bad
// input (one line on stderr naming the file, the key and the reason), 1 for other failures.
int Run(int argc, char** argv);

}  // namespace vsopt::cli
