#pragma once
// Running the built vsopt binary from the tests: exit status and both streams, and a fresh
// temporary folder per test.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace vsopt::testing {

struct VsoptResult {
  int status = -1;
  std::string out;
  std::string err;
};

// Runs vsopt with the arguments (a shell word list) from the source tree, capturing both streams.
inline VsoptResult Vsopt(const std::string& arguments) {
  namespace fs = std::filesystem;
  const fs::path err_file =
      fs::temp_directory_path() / ("vsopt_test_err_" + std::to_string(::getpid()));
  const std::string command = std::string("cd '") + VSOPT_SOURCE_DIR + "' && '" + VSOPT_BINARY +
                              "' " + arguments + " 2>'" + err_file.string() + "'";
  VsoptResult r;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  while (const std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) {
    r.out.append(buffer.data(), n);
  }
  const int raw = ::pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream err(err_file);
  r.err.assign(std::istreambuf_iterator<char>(err), {});
  fs::remove(err_file);
  return r;
}

// An empty folder named after the running test (prefix distinguishes the test files).
inline std::filesystem::path TempDir(const std::string& prefix) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / (prefix + std::to_string(::getpid()) + "_" +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace vsopt::testing
