// vsopt: the command line (docs/interface.md §1). Everything lives in vsopt::cli::Run so that the
// tests can run commands in-process as well as through this binary.
#include "studies/cli/cli.hpp"

int main(int argc, char** argv) { return vsopt::cli::Run(argc, argv); }
