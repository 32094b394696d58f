#include "optimisers/library_versions.hpp"

#include <Eigen/Core>

namespace vsopt::optimisers {

std::vector<std::pair<std::string, std::string>> LibraryVersions() {
  // The library families are plug-ins opened only where used (family_plugins.hpp), so their
  // versions are the ones they were built against, from CMake (optimisers/CMakeLists.txt); Debian
  // pins each library package to the version of its -dev package.
  return {
      {"nlopt", VSOPT_NLOPT_VERSION},
      {"ipopt", VSOPT_IPOPT_VERSION},
      {"ceres", VSOPT_CERES_VERSION},
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                    "." + std::to_string(EIGEN_MINOR_VERSION)},
  };
}

}  // namespace vsopt::optimisers
