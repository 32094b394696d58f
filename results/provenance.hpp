#pragma once
// What a run read, recorded with it (docs/results_schema.md, "Provenance"): the command line and,
// for each input file (study, vehicle, roads), its role, path, SHA-256 and text, so that a result
// can be traced to the exact inputs and `compare` can tell runs of different inputs apart.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace vsopt::results {

struct InputFile {
  std::string role;    // "study", "vehicle", "road", "road_table" (a table road's CSV), "suite"
  std::string path;    // as the run resolved it
  std::string sha256;  // of the bytes, lowercase hex (64 digits)
  std::string text;    // the bytes (input files are text)
};

// The suite a run was a task of (written as the group suite/ of the run; the suite file itself is
// one of the run's inputs, role "suite"): the suite's keys as the file gives them (defaults
// filled) and the task's coordinates in it.
struct SuiteProvenance {
  std::string name;  // the suite's name; empty: the run is no suite task
  long budget = 0;
  std::vector<std::int64_t> seeds, instances;
  std::vector<std::string> studies, optimisers, settings;  // as written
  // The task: its study (the run's `study`), optimiser, seed and instance, and the settings it
  // was given (the suite's that apply to its optimiser, and what `suite --jobs` adds).
  std::string task_study, task_optimiser;
  std::int64_t task_seed = 0, task_instance = 1;
  std::vector<std::string> task_settings;

  bool empty() const { return name.empty(); }
  friend bool operator==(const SuiteProvenance&, const SuiteProvenance&) = default;
};

namespace hdf5 {
class Group;
}
struct RunRecord;

// Writes what a run read and was run with into its group `g` (docs/results_schema.md,
// "Provenance"): the attribute budget and the group settings/ (from the summary), inputs/ (the
// command line and the input files), known_optimum/ and suite/, each when the run has it.
void WriteRunProvenance(hdf5::Group& g, const RunRecord& run);
// Reads them back into `run` after its summary fields, each one absent in a file written before
// it existed (then: budget -1, no settings, no known optimum, no suite), and checks them:
// hdf5::Error naming the object for a budget < 0, a setting that is not text or not harness./stop.,
// input columns of different lengths or an input whose sha256 is not that of its text, a
// known_optimum/x of neither 0 nor one value per variable, a suite/ without its keys or without
// the suite file among the inputs.
void ReadRunProvenance(const hdf5::Group& g, RunRecord& run);

// SHA-256 of the bytes as 64 lowercase hex digits (Debian's nettle, FIPS 180-4).
std::string Sha256Hex(std::string_view bytes);

// The file read whole, with its SHA-256; std::runtime_error naming it when it cannot be read.
InputFile RecordInput(std::string role, const std::filesystem::path& file);

// This process's command line (/proc/self/cmdline), arguments with spaces or quotes in single
// quotes, so that it can be pasted into a shell.
std::string CommandLine();

}  // namespace vsopt::results
