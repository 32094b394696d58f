#include "studies/cli/cli.hpp"

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "model/input_error.hpp"
#include "studies/cli/commands.hpp"

namespace vsopt::cli {

int ReportError(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    std::cerr << "vsopt: " << e.what() << '\n';
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "vsopt: " << e.what() << '\n';
    return 2;
  } catch (const OutputError& e) {
    // The work was done; its output could not be kept (a full disk): the file and the OS reason.
    std::cerr << "vsopt: " << e.what() << '\n';
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    // A folder removed or made read-only under a running command: the path and the OS reason,
    // not the library's "filesystem error: ..." wording.
    std::cerr << "vsopt: " << (e.path1().empty() ? std::string("(file)") : e.path1().string())
              << ": " << e.code().message() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "vsopt: error: " << e.what() << '\n';
    return 1;
  } catch (...) {
    std::cerr << "vsopt: error: an exception that is not a std::exception\n";
    return 1;
  }
}

int Run(int argc, char** argv) {
  CLI::App app{
      "vsopt: vehicle suspension optimisation with Vehsim2d (a 2-D pitch-plane vehicle model)\n"
      "and LFOPC, Dynamic-Q, NLopt, Ipopt and Ceres. Units are SI except speeds in km/h.\n"
      "Run `vsopt <command> --help` for the options of a command."};
  app.set_version_flag("--version", VSOPT_VERSION);
  app.require_subcommand(0, 1);
  int status = 0;
  AddSimulate(app, status);
  AddEvaluate(app, status);
  AddOptimise(app, status);
  AddSuite(app, status);
  AddMerge(app, status);
  AddCompare(app, status);
  AddReport(app, status);
  AddList(app, status);

  try {
    app.parse(argc, argv);  // runs the chosen command's callback
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "vsopt: " << e.what() << " (see --help)\n";
    return 2;
  } catch (...) {
    return ReportError(std::current_exception());
  }
  if (app.get_subcommands().empty()) std::cout << app.help();
  return status;
}

}  // namespace vsopt::cli
