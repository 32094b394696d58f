#include "studies/cli/run_metadata.hpp"

#include <set>

namespace vsopt::cli {

// Defined in the file cmake/GitCommit.cmake writes at every build.
extern const char* const kGitCommit;

results::FileMetadata RunMetadata() {
  results::FileMetadata metadata;
  metadata.git_commit = kGitCommit;
  return metadata;
}

std::vector<results::InputFile> StudyInputs(const studies::Study& study) {
  std::vector<results::InputFile> inputs;
  inputs.push_back(results::RecordInput("study", study.file));
  inputs.push_back(results::RecordInput("vehicle", study.vehicle_file));
  std::set<std::filesystem::path> roads;
  for (const studies::StudyCase& c : study.cases) {
    if (roads.insert(c.road_file).second)
      inputs.push_back(results::RecordInput("road", c.road_file));
  }
  return inputs;
}

std::vector<std::filesystem::path> InputPaths(const std::vector<results::InputFile>& inputs) {
  std::vector<std::filesystem::path> paths;
  for (const results::InputFile& f : inputs) paths.emplace_back(f.path);
  return paths;
}

}  // namespace vsopt::cli
