#pragma once
// Versions of the libraries linked into vsopt, for the HDF5 root attributes (docs/interface.md §6).
#include <string>
#include <utility>
#include <vector>

namespace vsopt::optimisers {

// {"nlopt", "2.7.1"}, {"ipopt", "3.11.9"}, {"ceres", "2.1.0"}, {"eigen", "3.4.0"}: the versions
// vsopt was built against (without opening the plug-ins).
std::vector<std::pair<std::string, std::string>> LibraryVersions();

}  // namespace vsopt::optimisers
