#include "studies/cli/run_metadata.hpp"

#include <set>
#include <stdexcept>

#include "model/input_error.hpp"
#include "model/input_file.hpp"
#include "model/road_file.hpp"
#include "studies/suite.hpp"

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

results::SuiteProvenance SuiteOfTask(const SuiteTaskFile& suite_file, const std::string& study,
                                     const std::string& optimiser, std::uint64_t seed, int instance,
                                     const std::vector<std::string>& settings,
                                     std::vector<results::InputFile>& inputs) {
  if (const auto why = model::InputFileProblem(suite_file.file)) {
    throw InputError(suite_file.file, "--suite-file", "the suite file " + *why);
  }
  results::InputFile file = results::RecordInput("suite", suite_file.file);
  if (!suite_file.sha256.empty() && file.sha256 != suite_file.sha256) {
    throw std::invalid_argument("optimise: --suite-file " + suite_file.file +
                                ": changed since the suite started (sha256 " + file.sha256 +
                                ", planned from " + suite_file.sha256 + ")");
  }
  const studies::Suite suite = studies::ParseSuiteKeys(file.text, suite_file.file);
  inputs.push_back(std::move(file));
  results::SuiteProvenance p;
  p.name = suite.name;
  p.budget = suite.budget;
  for (const std::uint64_t s : suite.seeds) p.seeds.push_back(static_cast<std::int64_t>(s));
  for (const int i : suite.instances) p.instances.push_back(i);
  p.studies = suite.studies;
  p.optimisers = suite.optimisers;
  p.settings = suite.settings;
  p.task_study = study;
  p.task_optimiser = optimiser;
  p.task_seed = static_cast<std::int64_t>(seed);
  p.task_instance = instance;
  p.task_settings = settings;
  return p;
}

std::vector<std::filesystem::path> InputPaths(const std::vector<results::InputFile>& inputs) {
  std::vector<std::filesystem::path> paths;
  for (const results::InputFile& f : inputs) paths.emplace_back(f.path);
  return paths;
}

}  // namespace vsopt::cli
