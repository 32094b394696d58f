// The library optimiser families are plug-ins opened on first use (optimisers/family_plugins.hpp),
// and HDF5 is opened for the first file (results/hdf5_api.hpp), Open MPI for `optimise --mpi`
// (optimisers/mpi/mpi_plugin.hpp): a simulation or a study run of our own optimisers without --out
// loads none of NLopt, Ipopt, Ceres, pagmo, HDF5 or Open MPI, a library optimiser loads its own
// family, and a missing plug-in is one line naming its file.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/cli/run_vsopt.hpp"

namespace {

using vsopt::testing::TempDir;
using vsopt::testing::Vsopt;
using vsopt::testing::VsoptResult;

// vsopt with `name=value` in its environment (glibc's loader reads LD_* at start).
VsoptResult VsoptWithEnvironment(const char* name, const std::string& value,
                                 const std::string& arguments) {
  ::setenv(name, value.c_str(), 1);
  VsoptResult r = Vsopt(arguments);
  ::unsetenv(name);
  return r;
}

// The libraries of the families and HDF5 (results/hdf5_api.hpp, opened on the first file), as the
// loader names the files it opens (LD_DEBUG=files).
// Open MPI too (libmpi, opened by `optimise --mpi` alone: optimisers/mpi/mpi_plugin.hpp).
const char* const kFamilyLibraries[] = {
    "libvsopt_nlopt", "libvsopt_ipopt", "libvsopt_ceres", "libvsopt_pagmo", "libnlopt", "libipopt",
    "libceres",       "libpagmo",       "libhdf5",        "libvsopt_mpi",   "libmpi"};

TEST(Plugins, SimulateAndOurOwnOptimisersOpenNoLibraryFamily) {
  const std::string simulate =
      "simulate --vehicle model/vehicles/apc6x6.toml --road model/roads/ditch_bump.toml "
      "--speed 20";
  const std::string lfopc =
      "optimise --study studies/thesis/damper_ditch_bump.toml --optimiser lfopc --budget 3 "
      "--quiet";
  for (const std::string& arguments : {simulate, lfopc}) {
    const VsoptResult r = VsoptWithEnvironment("LD_DEBUG", "files", arguments);
    ASSERT_EQ(r.status, 0) << arguments << "\n" << r.err.substr(0, 2000);
    // The check would pass vacuously if the loader printed nothing: it names the model's own core.
    ASSERT_NE(r.err.find("libvsopt_optimisers.so"), std::string::npos) << r.err.substr(0, 2000);
    for (const char* library : kFamilyLibraries) {
      EXPECT_EQ(r.err.find(library), std::string::npos) << arguments << " loaded " << library;
    }
  }
}

TEST(Plugins, OnlyACec2006ProblemOpensPagmo) {
  // CEC 2006's problems are pagmo's implementation; Hock and Schittkowski's are our own.
  const VsoptResult own = VsoptWithEnvironment(
      "LD_DEBUG", "files", "optimise --problem hs071 --optimiser lfopc --budget 50 --quiet");
  ASSERT_EQ(own.status, 0) << own.err.substr(0, 2000);
  EXPECT_EQ(own.err.find("libvsopt_pagmo"), std::string::npos);
  const VsoptResult cec = VsoptWithEnvironment(
      "LD_DEBUG", "files", "optimise --problem cec2006_g06 --optimiser lfopc --budget 50 --quiet");
  ASSERT_EQ(cec.status, 0) << cec.err.substr(0, 2000);
  EXPECT_NE(cec.err.find("libvsopt_pagmo"), std::string::npos);
}

TEST(Plugins, Hdf5IsOpenedForTheFirstFile) {
  const std::filesystem::path dir = TempDir("vsopt_plugins_");
  const VsoptResult r = VsoptWithEnvironment(
      "LD_DEBUG", "files",
      "simulate --vehicle model/vehicles/apc6x6.toml --road model/roads/ditch_bump.toml "
      "--speed 20 --out '" +
          (dir / "ditch.h5").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err.substr(0, 2000);
  EXPECT_NE(r.err.find("libhdf5"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "ditch.h5"));
  std::filesystem::remove_all(dir);
}

TEST(Plugins, ALibraryOptimiserOpensItsOwnFamilyOnly) {
  const VsoptResult r = VsoptWithEnvironment(
      "LD_DEBUG", "files",
      "optimise --study studies/thesis/damper_ditch_bump.toml --optimiser nlopt:LN_COBYLA "
      "--budget 3 --quiet");
  ASSERT_EQ(r.status, 0) << r.err.substr(0, 2000);
  EXPECT_NE(r.err.find("libvsopt_nlopt.so"), std::string::npos);
  EXPECT_NE(r.err.find("libnlopt"), std::string::npos);
  for (const char* library : {"libvsopt_pagmo", "libpagmo", "libvsopt_ceres", "libvsopt_ipopt"}) {
    EXPECT_EQ(r.err.find(library), std::string::npos) << "loaded " << library;
  }
}

TEST(Plugins, AMissingPluginIsOneLineNamingItsFile) {
  namespace fs = std::filesystem;
  // The core alone in a folder of its own, found first through LD_LIBRARY_PATH: the plug-ins are
  // looked for beside it, where there are none.
  const fs::path dir = TempDir("vsopt_plugins_");
  const fs::path core = fs::path(VSOPT_BINARY).parent_path() / "lib" / "libvsopt_optimisers.so";
  fs::copy_file(core, dir / core.filename());

  const VsoptResult simulate = VsoptWithEnvironment(
      "LD_LIBRARY_PATH", dir.string(),
      "simulate --vehicle model/vehicles/apc6x6.toml --road model/roads/ditch_bump.toml "
      "--speed 20");
  EXPECT_EQ(simulate.status, 0) << simulate.err;  // a simulation needs no plug-in

  const VsoptResult r = VsoptWithEnvironment(
      "LD_LIBRARY_PATH", dir.string(),
      "optimise --study studies/thesis/damper_ditch_bump.toml --optimiser nlopt:LN_COBYLA "
      "--budget 3 --quiet");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find((dir / "libvsopt_nlopt.so").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("could not be loaded"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
  fs::remove_all(dir);
}

}  // namespace
