#define VSOPT_HDF5_API_IMPLEMENTATION
#include "results/hdf5_api.hpp"

#include <dlfcn.h>

#include <stdexcept>
#include <string>

namespace vsopt::results::hdf5 {
namespace {

// dlsym of `name` in `library`, or std::runtime_error naming both.
void* Symbol(void* library, const char* name) {
  void* symbol = dlsym(library, name);
  if (symbol == nullptr) {
    throw std::runtime_error(std::string("HDF5 (") + VSOPT_HDF5_LIBRARY + ") has no " + name +
                             ": not the HDF5 1.10 vsopt was built against");
  }
  return symbol;
}

Api Load() {
  // By its soname (from the build, cmake/Dependencies.cmake): the library the build linked
  // against, and the one a process that links HDF5 itself has already loaded.
  void* library = dlopen(VSOPT_HDF5_LIBRARY, RTLD_NOW | RTLD_LOCAL);
  if (library == nullptr) {
    const char* reason = dlerror();
    throw std::runtime_error(std::string("HDF5 could not be loaded (") +
                             (reason ? reason : VSOPT_HDF5_LIBRARY) +
                             "); install it with: apt-get install libhdf5-103-1");
  }
  Api api;
#define VSOPT_HDF5_FILL_FUNCTION(name) \
  api.name = reinterpret_cast<decltype(api.name)>(Symbol(library, #name));
  // An id from the process's scope first: an executable that links HDF5 itself holds the live copy
  // of each id it references (a copy relocation), which the library's own symbol no longer is.
#define VSOPT_HDF5_FILL_GLOBAL(name)                                \
  api.name = static_cast<const hid_t*>(dlsym(RTLD_DEFAULT, #name)); \
  if (api.name == nullptr) api.name = static_cast<const hid_t*>(Symbol(library, #name));
  VSOPT_HDF5_FUNCTIONS(VSOPT_HDF5_FILL_FUNCTION)
  VSOPT_HDF5_GLOBALS(VSOPT_HDF5_FILL_GLOBAL)
#undef VSOPT_HDF5_FILL_FUNCTION
#undef VSOPT_HDF5_FILL_GLOBAL
  return api;  // the library stays open for the process's life
}

}  // namespace

const Api& Library() {
  static const Api api = Load();
  return api;
}

}  // namespace vsopt::results::hdf5
