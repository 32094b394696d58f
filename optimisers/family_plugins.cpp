#include "optimisers/family_plugins.hpp"

#include <dlfcn.h>

#include <array>
#include <mutex>
#include <stdexcept>
#include <string>

#include "optimisers/mpi/mpi_plugin.hpp"

// Weak: null where the entry point is not linked into this binary (the usual case), so that the
// plug-in is opened instead; the linked one where it is (family_plugins.hpp).
#pragma weak vsopt_plugin_nlopt
#pragma weak vsopt_plugin_ipopt
#pragma weak vsopt_plugin_ceres
#pragma weak vsopt_plugin_pagmo

namespace vsopt::optimisers {
namespace {

struct FamilyFile {
  const char* name;                 // "pagmo": libvsopt_pagmo.so, entry vsopt_plugin_pagmo
  const FamilyPlugin* (*linked)();  // the entry point linked into this binary, or null
};

FamilyFile FileOf(Family family) {
  switch (family) {
    case Family::kNlopt:
      return {"nlopt", vsopt_plugin_nlopt};
    case Family::kIpopt:
      return {"ipopt", vsopt_plugin_ipopt};
    case Family::kCeres:
      return {"ceres", vsopt_plugin_ceres};
    case Family::kPagmo:
      return {"pagmo", vsopt_plugin_pagmo};
  }
  throw std::logic_error("Plugin: unknown family");
}

// The folder of the shared object this code is in (libvsopt_optimisers.so, or the executable it
// is linked into): the plug-ins are built and installed beside it.
std::string OwnFolder() {
  static const char anchor = 0;
  Dl_info info{};
  if (dladdr(&anchor, &info) == 0 || info.dli_fname == nullptr) return "";
  const std::string path = info.dli_fname;
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? "" : path.substr(0, slash + 1);
}

// libvsopt_<name>.so beside the core, and its entry point `entry`; the handle stays open for the
// process's life. `what` names the plug-in in the error ("the nlopt optimisers' plug-in").
void* OpenEntry(const std::string& name, const std::string& entry, int flags,
                const std::string& what) {
  const std::string path = OwnFolder() + "libvsopt_" + name + ".so";
  void* handle = dlopen(path.c_str(), flags);
  if (handle == nullptr) {
    const char* reason = dlerror();
    throw std::runtime_error(what + " could not be loaded (" + (reason ? reason : path) +
                             "); it is built beside libvsopt_optimisers.so by `cmake --build "
                             "build` (docs/development.md)");
  }
  void* symbol = dlsym(handle, entry.c_str());
  if (symbol == nullptr) {
    throw std::runtime_error(path + " has no entry point " + entry + ": not a vsopt plug-in");
  }
  return symbol;
}

const FamilyPlugin* Open(const FamilyFile& file) {
  if (file.linked != nullptr) return file.linked();
  const std::string name = file.name;
  // RTLD_LOCAL: the library's own symbols (and Ipopt's MUMPS with its dummy MPI) stay its own.
  auto* make = reinterpret_cast<const FamilyPlugin* (*)()>(OpenEntry(
      name, "vsopt_plugin_" + name, RTLD_NOW | RTLD_LOCAL, "the " + name + " optimisers' plug-in"));
  return make();
}

}  // namespace

const FamilyPlugin& Plugin(Family family) {
  static std::mutex mutex;
  static std::array<const FamilyPlugin*, 4> plugins{};
  const std::lock_guard lock(mutex);
  const FamilyPlugin*& plugin = plugins.at(static_cast<std::size_t>(family));
  if (plugin == nullptr) plugin = Open(FileOf(family));
  return *plugin;
}

namespace mpi {

std::unique_ptr<Ranks> StartRanks() {
  // RTLD_GLOBAL: Open MPI opens components of its own that look up libmpi's symbols globally.
  // Ipopt's sequential MUMPS (in the ipopt plug-in's dependencies) defines dummy MPI_Init,
  // MPI_Comm_rank and MPI_Finalize of its own; the session starts before any optimiser is made,
  // so MUMPS binds to Open MPI as well, as it did when vsopt linked Open MPI.
  static const auto start = reinterpret_cast<Ranks* (*)()>(
      OpenEntry("mpi", "vsopt_plugin_mpi_start", RTLD_NOW | RTLD_GLOBAL, "the MPI plug-in"));
  return std::unique_ptr<Ranks>(start());
}

}  // namespace mpi

}  // namespace vsopt::optimisers
