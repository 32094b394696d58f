#include "optimisers/library_versions.hpp"

#include <nlopt.h>

#include <IpoptConfig.h>
#include <ceres/version.h>
#include <Eigen/Core>

namespace vsopt::optimisers {

std::vector<std::pair<std::string, std::string>> LibraryVersions() {
  int major = 0, minor = 0, bugfix = 0;
  nlopt_version(&major, &minor, &bugfix);
  return {
      {"nlopt", std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix)},
      {"ipopt", IPOPT_VERSION},
      {"ceres", CERES_VERSION_STRING},
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                    "." + std::to_string(EIGEN_MINOR_VERSION)},
  };
}

}  // namespace vsopt::optimisers
