#include "results/metadata.hpp"

#include <ctime>

#include "results/hdf5_api.hpp"

namespace vsopt::results {

std::string_view VsoptVersion() { return VSOPT_VERSION; }

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

void WriteFileMetadata(hdf5::File& file, const FileMetadata& metadata, std::string_view content) {
  file.SetInt("schema_version", kSchemaVersion);
  file.SetString("content", content);
  file.SetString("vsopt_version",
                 metadata.vsopt_version.empty() ? VsoptVersion() : metadata.vsopt_version);
  file.SetString("git_commit", metadata.git_commit.empty() ? "unknown" : metadata.git_commit);
  file.SetString("created_utc", metadata.created_utc.empty() ? UtcNow() : metadata.created_utc);
  std::vector<std::pair<std::string, std::string>> libraries = metadata.libraries;
  bool has_hdf5 = false;
  for (const auto& [name, version] : libraries) has_hdf5 = has_hdf5 || name == "hdf5";
  if (!has_hdf5) {
    unsigned major = 0, minor = 0, release = 0;
    H5get_libversion(&major, &minor, &release);
    libraries.emplace_back("hdf5", std::to_string(major) + "." + std::to_string(minor) + "." +
                                       std::to_string(release));
  }
  std::vector<std::string> names;
  for (const auto& [name, version] : libraries) {
    if (name.empty() || name == "schema" || name == "vsopt") {
      throw std::invalid_argument("FileMetadata: bad library name '" + name + "'");
    }
    names.push_back(name);
    file.SetString(name + "_version", version);
  }
  file.SetStrings("libraries", names);
}

FileMetadata ReadFileMetadata(const hdf5::File& file, std::string_view content) {
  if (!file.HasAttribute("schema_version")) {
    throw hdf5::Error(file.file_name(), "/@schema_version", "missing: not a vsopt result file");
  }
  const std::int64_t version = file.GetInt("schema_version");
  if (version != kSchemaVersion) {
    throw hdf5::Error(file.file_name(), "/@schema_version",
                      "version " + std::to_string(version) + ", this build reads version " +
                          std::to_string(kSchemaVersion));
  }
  if (!content.empty()) {
    const std::string found = file.GetString("content");
    if (found != content) {
      throw hdf5::Error(file.file_name(), "/@content",
                        "holds '" + found + "', expected '" + std::string(content) + "'");
    }
  }
  FileMetadata metadata;
  metadata.vsopt_version = file.GetString("vsopt_version");
  metadata.git_commit = file.GetString("git_commit");
  metadata.created_utc = file.GetString("created_utc");
  for (const std::string& name : file.GetStrings("libraries")) {
    metadata.libraries.emplace_back(name, file.GetString(name + "_version"));
  }
  return metadata;
}

}  // namespace vsopt::results
