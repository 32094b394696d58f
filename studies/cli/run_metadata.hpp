#pragma once
// Where the files this build writes come from.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "results/metadata.hpp"
#include "results/provenance.hpp"
#include "studies/study.hpp"

namespace vsopt::cli {

// The root attributes of every file this build writes: version, commit, library versions.
results::FileMetadata RunMetadata();

// The files a study run reads, each with its role, path, SHA-256 and text (the study, its vehicle,
// each road once, each table road's CSV once), recorded when the study is loaded so that an edit
// during a long run cannot be misrecorded; std::runtime_error naming a file that cannot be read.
std::vector<results::InputFile> StudyInputs(const studies::Study& study);

// The suite file a suite's task was started with (`optimise --suite-file`, `--suite-sha256`: the
// digest the suite was planned from, empty: not checked).
struct SuiteTaskFile {
  std::string file;
  std::string sha256;
};

// The suite a task belongs to, as its file says now, with the task's study (its record name),
// optimiser, seed, instance and settings; the suite file is appended to `inputs`. InputError for
// a file that cannot be read or parsed; std::invalid_argument when its digest is not the one the
// suite was planned from (edited while the suite runs: the run would be misrecorded).
results::SuiteProvenance SuiteOfTask(const SuiteTaskFile& suite_file, const std::string& study,
                                     const std::string& optimiser, std::uint64_t seed, int instance,
                                     const std::vector<std::string>& settings,
                                     std::vector<results::InputFile>& inputs);

// Their paths: what no output of the run may overwrite (RequireOutputFile).
std::vector<std::filesystem::path> InputPaths(const std::vector<results::InputFile>& inputs);

}  // namespace vsopt::cli
