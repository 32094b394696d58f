#pragma once
// A benchmark suite file (docs/interface.md §7) and its task list: study x optimiser x seed x
// instance, one
// `vsopt optimise` process per task (docs/development.md: Ipopt's MUMPS is not thread-safe and a
// crash stays in its task), each writing <out>/<run_id>.h5.
//
//   name = "ci"
//   budget = 200                  # evaluations per run (integer >= 1)
//   seeds = [1, 2, 3]             # optional, default [1]; stochastic optimisers run once per
//                                 # seed, deterministic ones once with the first seed
//   instances = [1, 2, 3]         # optional, default [1]: docs/interface.md §10, every study run
//                                 # once per instance with its random roads re-seeded
//                                 # (studies::InstanceSeed); built-in problems once (instance 1)
//   studies = ["../../studies/thesis/damper_ditch_bump.toml", "problem:hs071"]
//                                 # study files relative to the suite file, or built-in problems
//   optimisers = ["lfopc", "nlopt:LN_BOBYQA", "ipopt"]
//   settings = ["lfopc.delta=0.5", "harness.threads=1"]
//                                 # optional: "<family>.KEY=VALUE" go to the optimisers of that
//                                 # family (lfopc, dynamic-q, nlopt, ipopt, ceres), "harness." and
//                                 # "stop." ones to every task
//   weights = [[1, 0], [0.5, 0.5], [0, 1]]
//                                 # optional (docs/interface.md §11): every single-objective
//                                 # optimiser runs each multi-objective study once per row,
//                                 # scalarised by its weighted sum (`optimise --weights`, run
//                                 # ids ending __w1_0); multi-objective optimisers run it once
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "model/input_error.hpp"

namespace vsopt::studies {

struct SuiteTask {
  std::string run_id;                // results::MakeRunId(study, "", optimiser, seed, instance)
  std::string study;                 // the study's name, or "problem:<name>"
  std::filesystem::path study_file;  // absolute; empty for a built-in problem
  std::string problem;               // the built-in problem; empty for a study
  std::string optimiser;
  std::uint64_t seed = 1;
  int instance = 1;
  std::vector<double> weights;  // of a scalarised run (`--weights`); empty: as the study says
  long budget = 0;
  std::vector<std::string> settings;  // the suite's settings that apply to this optimiser
  // The suite file and the SHA-256 of the text it was planned from: the task records both
  // (`optimise --suite-file`, docs/results_schema.md "Provenance") and refuses a changed file.
  std::filesystem::path suite_file;
  std::string suite_sha256;

  // The arguments of `vsopt optimise` (without the program name) that run this task and write
  // its run, refused or not, to `out`.
  std::vector<std::string> OptimiseArguments(const std::filesystem::path& out) const;

  // The task's files in a suite's output folder `dir`: its result <dir>/<run_id>.h5 (the task is
  // done when it exists), and the stdout and stderr of its process, <dir>/.logs/<run_id>.json and
  // .stderr (kept when the task failed).
  std::filesystem::path ResultFile(const std::filesystem::path& dir) const;
  std::filesystem::path StdoutLog(const std::filesystem::path& dir) const;
  std::filesystem::path StderrLog(const std::filesystem::path& dir) const;
};
// The folder of the logs in a suite's output folder.
std::filesystem::path LogFolder(const std::filesystem::path& dir);

struct Suite {
  std::filesystem::path file;
  std::string name;
  long budget = 0;
  std::vector<std::uint64_t> seeds;
  std::vector<int> instances;        // default {1}
  std::vector<std::string> studies;  // as written
  std::vector<std::string> optimisers;
  std::vector<std::string> settings;
  std::string sha256;                        // of the text read
  std::vector<std::vector<double>> weights;  // the weighted-sum sweep; empty: none
  std::vector<SuiteTask> tasks;              // sorted by run id
};

// Reads and checks a suite file and every study file it names (LoadStudy), before any task runs.
// Throws InputError (file, key, reason) for a missing, mistyped or unknown key, a budget < 1, a
// seed outside [0, 2^63), an empty or duplicate list entry, an unknown problem or optimiser, a
// setting not of the form PREFIX.KEY=VALUE or whose prefix is neither harness, stop nor the
// family of a listed optimiser, an optimiser option the optimiser refuses, and two tasks with
// one run id (two study files with one name); a bad study file throws its own InputError.
Suite LoadSuite(const std::filesystem::path& file);
// The same from TOML text; `file` is used in messages and study paths start at base_dir.
Suite ParseSuite(std::string_view toml_text, const std::filesystem::path& file,
                 const std::filesystem::path& base_dir);

// The keys of a suite file alone (name, budget, seeds, instances, studies, optimisers, settings,
// sha256), neither its studies nor its tasks read: what a task records of its suite. InputError
// for a key missing or mistyped.
Suite ParseSuiteKeys(std::string_view toml_text, const std::filesystem::path& file);

// "I/N" (1 <= I <= N): the tasks whose 0-based index in the sorted list is I-1 modulo N, so that
// N processes (a Slurm job array, GNU parallel) given 1/N ... N/N cover every task exactly once.
struct Shard {
  int index = 1;  // 1-based
  int count = 1;
};
Shard ParseShard(std::string_view text);  // std::invalid_argument for a bad text
std::vector<SuiteTask> TasksOfShard(const std::vector<SuiteTask>& tasks, Shard shard);

}  // namespace vsopt::studies
