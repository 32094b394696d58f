#pragma once
// Where the files this build writes come from.
#include "results/metadata.hpp"

namespace vsopt::cli {

// The root attributes of every file this build writes: version, commit, library versions.
results::FileMetadata RunMetadata();

}  // namespace vsopt::cli
