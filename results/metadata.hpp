#pragma once
// The root attributes every vsopt HDF5 file carries (docs/interface.md §6): schema_version,
// vsopt_version, git_commit, created_utc and the versions of the libraries used, plus `content`
// ("simulation" or "runs") so that a reader knows which layout follows.
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "results/hdf5.hpp"

namespace vsopt::results {

inline constexpr std::int64_t kSchemaVersion = 1;

struct FileMetadata {
  std::string vsopt_version;  // empty: this build's (VsoptVersion())
  std::string git_commit;     // empty: written as "unknown"
  std::string created_utc;    // empty: the time of writing, ISO 8601 ("2024-05-01T12:00:00Z")
  // Library name -> version, written as root attributes "<name>_version" and listed in the root
  // attribute `libraries` (hdf5 is always added, from the library linked).
  std::vector<std::pair<std::string, std::string>> libraries;
};

std::string_view VsoptVersion();  // the project version this library was built as
std::string UtcNow();             // ISO 8601 with a Z, to the second

// Writes the root attributes (filling the empty fields as documented) with `content`.
void WriteFileMetadata(hdf5::File& file, const FileMetadata& metadata, std::string_view content);
// Reads them back; checks schema_version (Error when it is missing or not 1) and, when `content`
// is not empty, the file's content.
FileMetadata ReadFileMetadata(const hdf5::File& file, std::string_view content);

}  // namespace vsopt::results
