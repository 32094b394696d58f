#include "studies/cli/run_metadata.hpp"

namespace vsopt::cli {

// Defined in the file cmake/GitCommit.cmake writes at every build.
extern const char* const kGitCommit;

results::FileMetadata RunMetadata() {
  results::FileMetadata metadata;
  metadata.git_commit = kGitCommit;
  return metadata;
}

}  // namespace vsopt::cli
