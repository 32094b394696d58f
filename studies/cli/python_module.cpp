#include "studies/cli/python_module.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <system_error>

extern char** environ;

namespace vsopt::cli {
namespace {

namespace fs = std::filesystem;

// Debian's interpreter, where setup.sh installs h5py, numpy, pandas, scipy and matplotlib (the
// first python3 on PATH may be another one without them).
constexpr const char* kPython = VSOPT_PYTHON;
constexpr const char* kPackages =
    "python3 python3-h5py python3-numpy python3-pandas python3-scipy python3-matplotlib";

bool HoldsPackage(const fs::path& root) {
  std::error_code ec;
  return fs::is_regular_file(root / "vsopt" / "__init__.py", ec);
}

}  // namespace

fs::path PythonPackageRoot() {
  std::error_code ec;
  const fs::path executable = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && HoldsPackage(executable.parent_path() / "python")) {
    return executable.parent_path() / "python";
  }
  for (const char* root : {VSOPT_PYTHON_BUILD_DIR, VSOPT_PYTHON_SOURCE_DIR}) {
    if (HoldsPackage(root)) return root;
  }
  return {};
}

int RunPythonModule(const std::string& what, const std::string& module,
                    const std::vector<std::string>& arguments) {
  if (::access(kPython, X_OK) != 0) {
    throw std::runtime_error(what + ": " + kPython + " not found; install Debian's Python: " +
                             "apt-get install " + kPackages + " (or run ./setup.sh)");
  }
  const fs::path root = PythonPackageRoot();
  if (root.empty()) {
    throw std::runtime_error(what + ": the Python package vsopt is not found (python/ beside " +
                             "this executable, " + VSOPT_PYTHON_BUILD_DIR + " or " +
                             VSOPT_PYTHON_SOURCE_DIR + "): build the project (./setup.sh build)");
  }
  std::vector<std::string> argv_text = {kPython, "-m", module};
  argv_text.insert(argv_text.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);

  // The environment of this process with the package first on PYTHONPATH.
  std::vector<std::string> env_text;
  std::string python_path = "PYTHONPATH=" + root.string();
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry = *e;
    if (entry.rfind("PYTHONPATH=", 0) == 0) {
      if (entry.size() > 11) python_path.append(":").append(entry, 11, std::string::npos);
    } else if (entry.rfind("MPLBACKEND=", 0) != 0) {
      env_text.push_back(entry);
    }
  }
  env_text.push_back(python_path);
  env_text.push_back("MPLBACKEND=Agg");
  std::vector<char*> env;
  for (std::string& e : env_text) env.push_back(e.data());
  env.push_back(nullptr);

  pid_t pid = 0;
  const int error = ::posix_spawn(&pid, kPython, nullptr, nullptr, argv.data(), env.data());
  if (error != 0) {
    throw std::runtime_error(what + ": cannot start " + kPython + ": " + std::strerror(error));
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::system_error(errno, std::generic_category(), what);
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  throw std::runtime_error(what + ": " + kPython + " -m " + module + " ended by signal " +
                           std::to_string(WTERMSIG(status)));
}

}  // namespace vsopt::cli
