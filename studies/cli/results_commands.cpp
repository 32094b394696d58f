// vsopt merge, compare and report: the run files of suites (docs/interface.md §1, §6, §7).
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "results/compare.hpp"
#include "results/hdf5.hpp"
#include "results/run_file.hpp"
#include "studies/cli/checks.hpp"
#include "studies/cli/commands.hpp"
#include "studies/cli/python_module.hpp"
#include "studies/suite.hpp"

namespace vsopt::cli {
namespace {

namespace fs = std::filesystem;

// The run files of each argument (a file, or every *.h5 below a folder), in argument order; none
// is an error unless allow_none.
std::vector<fs::path> RunFiles(const std::vector<std::string>& arguments, const std::string& what,
                               const fs::path& exclude = {}, bool allow_none = false) {
  std::vector<fs::path> files;
  for (const std::string& a : arguments) {
    if (!fs::exists(a)) throw std::invalid_argument(what + ": no file or folder '" + a + "'");
    for (const fs::path& f : results::RunFilesIn(a)) {
      std::error_code ec;
      if (!exclude.empty() && fs::equivalent(f, exclude, ec)) continue;
      files.push_back(f);
    }
  }
  if (files.empty() && !allow_none) throw std::invalid_argument(what + ": no *.h5 run files found");
  return files;
}

// Every run of the baseline's or the candidate's files (`side`). A file that is not a valid run
// file (docs/results_schema.md, "Validation on read": say a history that disagrees with its
// summary) is refused with its object and reason, and nothing is compared: its runs are not
// what they claim, so neither a pass nor a regression can be told.
std::vector<results::RunRecord> ReadAll(const std::string& argument, const std::string& side) {
  std::vector<results::RunRecord> runs;
  for (const fs::path& f : RunFiles({argument}, "compare")) {
    try {
      auto more = results::ReadRuns(f, false);
      runs.insert(runs.end(), std::make_move_iterator(more.begin()),
                  std::make_move_iterator(more.end()));
    } catch (const results::hdf5::Error& e) {
      throw InputError(
          e.file(), e.key(),
          e.reason() + " (compare: the " + side + " file is refused, nothing compared)");
    }
  }
  return runs;
}

// The tasks of a suite without a run in the files, each with the log its failed or killed
// attempt left in an input folder (SuiteTask::StderrLog), one line each; empty when every task
// has its run.
std::vector<std::string> MissingTasks(const studies::Suite& suite,
                                      const std::vector<fs::path>& files,
                                      const std::vector<std::string>& inputs) {
  std::set<std::string> present;
  for (const fs::path& f : files) {
    for (const results::RunRecord& run : results::ReadRuns(f, false)) present.insert(run.run_id);
  }
  std::vector<std::string> missing;
  for (const studies::SuiteTask& task : suite.tasks) {
    if (present.count(task.run_id) != 0) continue;
    std::string line = task.run_id + ": ";
    fs::path log;
    for (const std::string& input : inputs) {
      const fs::path candidate = task.StderrLog(input);
      if (fs::is_directory(input) && fs::exists(candidate)) log = candidate;
    }
    line += log.empty() ? "not run" : "failed or stopped, its output: " + log.string();
    missing.push_back(line);
  }
  return missing;
}

}  // namespace

void AddMerge(CLI::App& app, int& status) {
  struct Args {
    std::vector<std::string> inputs;
    std::string out;
    std::string suite;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "merge",
      "Merge run files (e.g. the folder of a suite) into one file of the same layout\n"
      "(docs/results_schema.md). With --suite, first check that every task of the suite has its\n"
      "run in the inputs: when some have none, list them on stderr (with the log of a failed\n"
      "one), write nothing and exit with status 1.");
  sub->add_option("inputs", args->inputs, "run files or folders (every *.h5 below them)")
      ->required();
  sub->add_option("--out", args->out, "the merged file (HDF5)")->required();
  sub->add_option("--suite", args->suite,
                  "the suite file the inputs come from (e.g. after a Slurm array)");
  sub->callback([args, &status] {
    // Read before any file: a bad suite file is bad input (exit 2), not a missing run.
    const std::optional<studies::Suite> suite =
        args->suite.empty() ? std::nullopt : std::optional(studies::LoadSuite(args->suite));
    // With the suite, no file at all is every task missing (say, a binary no task could run).
    const std::vector<fs::path> files =
        RunFiles(args->inputs, "merge", args->out, suite.has_value());
    RequireOutputFile("--out", args->out, files);
    if (suite) {
      const std::vector<std::string> missing = MissingTasks(*suite, files, args->inputs);
      if (!missing.empty()) {
        std::cerr << "merge: " << missing.size() << " of " << suite->tasks.size() << " tasks of "
                  << args->suite << " have no run in the inputs:\n";
        for (const std::string& line : missing) std::cerr << "  " << line << '\n';
        std::cerr << "merge: nothing written to " << args->out
                  << "; run the suite again on the same folder (finished tasks are skipped), "
                     "or merge without --suite to keep what there is\n";
        status = 1;
        return;
      }
    }
    results::MergeRunFiles(files, args->out);
    std::cerr << "merged " << files.size() << " file" << (files.size() == 1 ? "" : "s") << " into "
              << args->out << (suite ? ", every task of " + args->suite : std::string()) << '\n';
    status = 0;
  });
}

void AddCompare(CLI::App& app, int& status) {
  struct Args {
    std::string baseline, candidate;
    results::CompareTolerances tolerances;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "compare",
      "Compare a candidate's runs with a baseline's, run by run id (the CI gate): prints a\n"
      "markdown table. A regression: f_best worse, more evaluations, a best point turned\n"
      "infeasible, a worse status (converged -> max_evaluations, -> failure), a run refused or\n"
      "missing. Runs whose inputs (SHA-256) or settings (budget, options, harness./stop.) differ\n"
      "from the baseline's are not compared and listed apart; what the baseline does not record\n"
      "is unknown, not differing. Improvements are listed. Exit status 0 when every run passes,\n"
      "1 otherwise, 2 for a file that is not a valid run file.");
  sub->add_option("baseline", args->baseline, "run file or folder of the baseline")->required();
  sub->add_option("candidate", args->candidate, "run file or folder of the candidate")->required();
  sub->add_option("--f-relative", args->tolerances.f_relative,
                  "f_best may exceed the baseline's by f_relative * |f_base| + f_absolute")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--f-absolute", args->tolerances.f_absolute, "see --f-relative")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--evaluations-factor", args->tolerances.evaluations_factor,
                  "n_evaluations may be at most this times the baseline's")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--feasibility-tolerance", args->tolerances.feasibility_tolerance,
                  "largest constraint violation of the best point counted as feasible")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option(
         "--rank-sum-level", args->tolerances.rank_sum_level,
         "gate stochastic optimisers at this level (e.g. 0.05; default: off): the runs\n"
         "of one (study, case, optimiser, instance) over --min-seeds seeds or more in both\n"
         "files are judged as samples: f_best by a one-sided Wilcoxon rank-sum test,\n"
         "Holm-adjusted over the groups; n_evaluations by the medians")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--min-seeds", args->tolerances.min_seeds,
                  "seeds a group needs in both files for --rank-sum-level")
      ->check(CLI::Range(2, 1000000))
      ->capture_default_str();
  sub->callback([args, &status] {
    results::Comparison c =
        results::CompareRuns(ReadAll(args->baseline, "baseline"),
                             ReadAll(args->candidate, "candidate"), args->tolerances);
    c.baseline_name = args->baseline;
    c.candidate_name = args->candidate;
    std::cout << c.Table();
    status = c.passed ? 0 : 1;
  });
}

void AddReport(CLI::App& app, int& status) {
  struct Args {
    std::string path, html, csv, title;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "report",
      "Markdown tables of the runs of a file or of a suite's folder: one table per study, a row\n"
      "per run sorted by f_best. --html DIR makes a static page instead (DIR/index.html: the\n"
      "tables, runtime distributions, ERT, data and performance profiles, fixed budgets, tests\n"
      "between optimisers, fronts, provenance); --csv DIR writes tidy CSV tables (runs.csv,\n"
      "history.csv). Both run Debian's python3 with the vsopt Python package (python/vsopt).");
  sub->add_option("file", args->path, "run file, or folder of run files")->required();
  sub->add_option("--html", args->html, "folder of the HTML page (index.html), made if missing");
  sub->add_option("--csv", args->csv, "folder of the CSV tables, made if missing");
  sub->add_option("--title", args->title, "title of the HTML page (default: the file's name)");
  sub->callback([args, &status] {
    if (!fs::exists(args->path))
      throw std::invalid_argument("report: no file or folder '" + args->path + "'");
    if (!args->html.empty()) RequireOutputFolder("--html", args->html);
    if (!args->csv.empty()) RequireOutputFolder("--csv", args->csv);
    if (!args->html.empty() || !args->csv.empty()) {
      std::vector<std::string> arguments = {args->path};
      for (const auto& [flag, value] : {std::pair<std::string, std::string>{"--html", args->html},
                                        {"--csv", args->csv},
                                        {"--title", args->title}}) {
        if (!value.empty()) arguments.insert(arguments.end(), {flag, value});
      }
      status = RunPythonModule("report", "vsopt.report", arguments);
      return;
    }
    if (!fs::is_directory(args->path)) {
      std::cout << results::ReportRuns(args->path);
      status = 0;
      return;
    }
    // A folder: its files merged into a temporary file named after the folder.
    const fs::path dir = fs::absolute(args->path).lexically_normal();
    const std::string name = (dir.has_filename() ? dir : dir.parent_path()).filename().string();
    const fs::path tmp = fs::temp_directory_path() / ("vsopt_report_" + std::to_string(::getpid()));
    fs::create_directories(tmp);
    const fs::path merged = tmp / (name + ".h5");
    try {
      results::MergeRunFiles(RunFiles({args->path}, "report"), merged);
      std::cout << results::ReportRuns(merged);
    } catch (...) {
      fs::remove_all(tmp);
      throw;
    }
    fs::remove_all(tmp);
    status = 0;
  });
}

}  // namespace vsopt::cli
