#include "optimisers/family_plugins.hpp"

#include <dlfcn.h>

#include <array>
#include <mutex>
#include <stdexcept>
#include <string>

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

const FamilyPlugin* Open(const FamilyFile& file) {
  if (file.linked != nullptr) return file.linked();
  const std::string name = file.name;
  const std::string path = OwnFolder() + "libvsopt_" + name + ".so";
  // RTLD_LOCAL: the library's own symbols (and Ipopt's MUMPS with its dummy MPI) stay its own.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* reason = dlerror();
    throw std::runtime_error("the " + name + " optimisers' plug-in could not be loaded (" +
                             (reason ? reason : path) +
                             "); it is built beside libvsopt_optimisers.so by `cmake --build "
                             "build` (docs/development.md)");
  }
  const std::string entry = "vsopt_plugin_" + name;
  auto* make = reinterpret_cast<const FamilyPlugin* (*)()>(dlsym(handle, entry.c_str()));
  if (make == nullptr) {
    throw std::runtime_error(path + " has no entry point " + entry + ": not a vsopt plug-in");
  }
  return make();  // the handle stays open for the process's life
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

}  // namespace vsopt::optimisers
