#pragma once
// Optimisation results (docs/interface.md §6): one file per task, merged into one suite file (§7).
//
// /                      root attributes of metadata.hpp, content = "runs"
// /runs/<run_id>         attributes study, case, optimiser, seed (int64), the provenance of the
//                        file the run was written in (vsopt_version, git_commit, created_utc),
//                        and every scalar of optimisers::SummaryFields() (status, message,
//                        f_best, ...: int64, float64 or string; status a kTerminationNames name)
//   the vectors of SummaryFields(): variable_names, criterion_names (strings), lower, upper,
//   x_initial, x_best, criteria_best (float64; x_best and criteria_best NaN when there is no
//   best point)
//   options/             one string attribute per option, key -> value as used
//   budget (attribute), settings/, inputs/, known_optimum/, suite/: the run's provenance
//                        (provenance.hpp, docs/results_schema.md), each absent in older files
//   history/             one row per counted evaluation, in order; n_evaluations == rows
//     f (float64; a multi-objective run's rows x objectives with attribute `names`, §11),
//     constraint_violation, time_s (float64), x (rows x variables), iteration (int64),
//     kind (strings: optimisers::ToString(EvaluationKind): value, gradient_probe, ...),
//     ok (int64, 1 or 0), failure_reason (strings, "" when ok),
//     criteria (rows x criteria, float64, NaN where a failed evaluation has none; its attribute
//     `names` holds the column names)
//   iterations/          one row per optimiser iteration: iteration, evaluations (int64), f,
//                        constraint_violation, step_norm (float64), note (strings)
//
// Strings are variable-length UTF-8 (hdf5.hpp): in h5py, attributes read as str and string
// datasets as bytes; `h5["runs/<id>/history/kind"].asstr()[:]` gives str, ready for pandas.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "optimisers/optimiser.hpp"
#include "results/metadata.hpp"
#include "results/provenance.hpp"

namespace vsopt::results {

struct RunRecord {
  std::string run_id;      // unique in a file: an HDF5 name (no '/', not "." or "..")
  std::string study;       // study name, or "problem:<name>" for a built-in problem
  std::string case_name;   // the road case ("" when the study sums its cases or has none)
  std::string optimiser;   // as given on the command line ("nlopt:LN_BOBYQA")
  std::uint64_t seed = 0;  // < 2^63 (stored as int64)
  int instance = 1;        // the suite instance (docs/interface.md §10): >= 1; 1 when not stored
  optimisers::Summary summary;
  // Read back only: where the run was written (the root attributes of its original file).
  std::string vsopt_version, git_commit, created_utc;
  // What the run read (provenance.hpp), written as the group inputs/ when not empty; read back
  // as recorded (empty for files written before it existed).
  std::string command_line;
  std::vector<InputFile> inputs;
  // A built-in problem's published optimum (optimisers::Objective::known_optimum), written as
  // the group known_optimum/ when set; read back as recorded.
  std::optional<optimisers::KnownOptimum> known_optimum;
  // The suite the run was a task of (empty: none), written as the group suite/.
  SuiteProvenance suite;
};

// A stable run id: study, case (when not empty), optimiser, seed, instance (when not 1) and the
// weights a run was given to scalarise a multi-objective study (when any; docs/interface.md §11)
// joined by "__", with '/' and white space replaced by '_'
// ("damper-dirt__dirt-40__nlopt:LN_BOBYQA__s1", "damper-dirt__lfopc__s1__i3",
// "tradeoff__lfopc__s1__w0.25_0.75").
std::string MakeRunId(std::string_view study, std::string_view case_name,
                      std::string_view optimiser, std::uint64_t seed, int instance = 1,
                      std::span<const double> weights = {});
// The weights of a run id, "0.25_0.75" (each the shortest decimal that reads back as it).
std::string WeightsText(std::span<const double> weights, char separator = '_');

// Writes the runs into one new file, atomically. Everything is checked before the file exists:
// std::invalid_argument for a bad or duplicate run id or a seed >= 2^63, std::logic_error when
// n_evaluations differs from the number of history rows or a size does not match the variables.
void WriteRuns(const std::filesystem::path& path, const FileMetadata& metadata,
               std::span<const RunRecord> runs);

// Every run of a file, in run-id order; without the history and iterations when with_history is
// false (compare and report need the summary only). hdf5::Error names the object on bad input.
std::vector<RunRecord> ReadRuns(const std::filesystem::path& path, bool with_history = true);
FileMetadata ReadRunsMetadata(const std::filesystem::path& path);

// The result files of a suite: `path` itself when it is a file, else every *.h5 file below it,
// in sorted order.
std::vector<std::filesystem::path> RunFilesIn(const std::filesystem::path& path);

// Joins result files into one new file (atomically) by copying each /runs/<run_id> group whole.
// Refuses (hdf5::Error naming both files and the run id) a run id found twice, and files that are
// not schema-1 run files. The root of the output: vsopt_version and git_commit of the inputs
// ("mixed" when they differ), the libraries of the first input, created_utc now, merged_files
// (the number of inputs).
void MergeRunFiles(std::span<const std::filesystem::path> inputs,
                   const std::filesystem::path& output);

}  // namespace vsopt::results
