#include "studies/cli/run_metadata.hpp"

#include <set>

#include "model/road_file.hpp"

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
  std::set<std::filesystem::path> roads, tables;
  for (const studies::StudyCase& c : study.cases) {
    if (!roads.insert(c.road_file).second) continue;
    inputs.push_back(results::RecordInput("road", c.road_file));
    // A table road's CSV is an input too: an edited table changes the road.
    if (const auto table = model::RoadTableFile(c.road_file); table && tables.insert(*table).second)
      inputs.push_back(results::RecordInput("road_table", *table));
  }
  return inputs;
}

std::vector<std::filesystem::path> InputPaths(const std::vector<results::InputFile>& inputs) {
  std::vector<std::filesystem::path> paths;
  for (const results::InputFile& f : inputs) paths.emplace_back(f.path);
  return paths;
}

}  // namespace vsopt::cli
