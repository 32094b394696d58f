#include "studies/cli/cli.hpp"

#include <CLI/CLI.hpp>
#include <iostream>

namespace vsopt::cli {

int Run(int argc, char** argv) {
  CLI::App app{"vsopt: vehicle suspension optimisation with Vehsim2d"};
  app.set_version_flag("--version", VSOPT_VERSION);
  app.require_subcommand(0, 1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (app.get_subcommands().empty()) std::cout << app.help();
  return 0;
}

}  // namespace vsopt::cli
