#pragma once
// Where the files this build writes come from.
#include <filesystem>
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

// Their paths: what no output of the run may overwrite (RequireOutputFile).
std::vector<std::filesystem::path> InputPaths(const std::vector<results::InputFile>& inputs);

}  // namespace vsopt::cli
