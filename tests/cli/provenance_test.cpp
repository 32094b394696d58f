// The provenance a run records through the command line (docs/results_schema.md, "Provenance"):
// the budget and every harness and stop setting as resolved, a built-in problem's known optimum,
// a table road's CSV, a suite task's suite; and `vsopt compare` on files that differ in one of
// them, in the status, or in nothing but an improvement.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "results/run_file.hpp"
#include "tests/cli/run_vsopt.hpp"

namespace {

namespace fs = std::filesystem;

using vsopt::testing::Vsopt;

fs::path TempDir() { return vsopt::testing::TempDir("vsopt_provenance_"); }

std::string Quoted(const fs::path& p) { return "'" + p.string() + "'"; }

void Write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

// coreutils' sha256sum of a file: the independent digest.
std::string Sha256sum(const fs::path& file) {
  FILE* pipe = ::popen(("sha256sum " + Quoted(file)).c_str(), "r");
  std::array<char, 65> digest{};
  const std::size_t n = pipe == nullptr ? 0 : std::fread(digest.data(), 1, 64, pipe);
  if (pipe != nullptr) ::pclose(pipe);
  return n == 64 ? std::string(digest.data()) : "";
}

vsopt::results::RunRecord OnlyRun(const fs::path& file) {
  std::vector<vsopt::results::RunRecord> runs = vsopt::results::ReadRuns(file, true);
  EXPECT_EQ(runs.size(), 1u) << file;
  return runs.empty() ? vsopt::results::RunRecord{} : runs.front();
}

std::map<std::string, std::string> Settings(const vsopt::results::RunRecord& run) {
  return {run.summary.settings.begin(), run.summary.settings.end()};
}

const fs::path kSource = VSOPT_SOURCE_DIR;

TEST(Provenance, OptimiseRecordsBudgetSettingsAndTheKnownOptimum) {
  const fs::path dir = TempDir();
  const auto r = Vsopt(
      "optimise --problem hs071 --optimiser lfopc --budget 60 --set "
      "harness.fd_scheme=central --set stop.max_time_s=30 --quiet --out " +
      Quoted(dir / "run.h5"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto run = OnlyRun(dir / "run.h5");
  EXPECT_EQ(run.summary.budget, 60);
  const auto settings = Settings(run);
  // As set, and the defaults of docs/command_line.md for the rest.
  EXPECT_EQ(settings.at("harness.fd_scheme"), "central");
  EXPECT_EQ(settings.at("stop.max_time_s"), "30");
  EXPECT_EQ(settings.at("harness.failure_policy"), "penalty");
  EXPECT_EQ(std::stod(settings.at("harness.failure_penalty")), 1e10);
  EXPECT_EQ(std::stod(settings.at("stop.x_tolerance_rel")), 1e-8);
  EXPECT_EQ(settings.at("harness.cache"), "true");
  for (const char* key : {"harness.feasibility_tolerance", "harness.threads", "stop.max_iterations",
                          "stop.f_target", "stop.f_tolerance_rel", "stop.gradient_tolerance"}) {
    EXPECT_EQ(settings.count(key), 1u) << key;
  }
  EXPECT_EQ(settings.size(), 12u);
  // Hock and Schittkowski (1981), problem 71: f* = 17.0140173 at (1, 4.743, 3.82115, 1.37941).
  ASSERT_TRUE(run.known_optimum.has_value());
  EXPECT_EQ(run.known_optimum->f, 17.0140173);
  ASSERT_EQ(run.known_optimum->x.size(), 4u);
  EXPECT_NEAR(run.known_optimum->x[1], 4.743, 1e-3);
  EXPECT_NE(run.known_optimum->source.find("Hock"), std::string::npos);

  // What the file records, the report and the JSON print: the budget and every setting.
  const std::string same =
      "optimise --problem hs071 --optimiser lfopc --budget 60 --set harness.fd_scheme=central "
      "--set stop.max_time_s=30";
  const auto report = Vsopt(same + " --quiet");
  ASSERT_EQ(report.status, 0) << report.err;
  EXPECT_NE(report.out.find("\nbudget:                   60 evaluations\n"), std::string::npos)
      << report.out;
  const std::size_t line = report.out.find("\nsettings: ");
  ASSERT_NE(line, std::string::npos) << report.out;
  const std::string printed = report.out.substr(line, report.out.find('\n', line + 1) - line);
  for (const auto& [key, value] : settings) {
    EXPECT_NE(printed.find(" " + key + "=" + value), std::string::npos) << key << printed;
  }
  const auto json = Vsopt(same + " --json");
  ASSERT_EQ(json.status, 0) << json.err;
  const auto j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j.at("budget"), 60);
  std::map<std::string, std::string> from_json;
  for (const auto& [key, value] : j.at("settings").items()) from_json[key] = value;
  EXPECT_EQ(from_json, settings);
  fs::remove_all(dir);
}

// A study on a table road records the road file and its CSV, each with sha256sum's digest.
TEST(Provenance, AStudyOnATableRoadRecordsTheCsv) {
  const fs::path dir = TempDir();
  const fs::path road = kSource / "model/roads/example_table.toml";
  const fs::path csv = kSource / "model/roads/example_table.csv";
  Write(dir / "table.toml", "name = \"table-study\"\nvehicle = \"" +
                                (kSource / "model/vehicles/car.toml").string() +
                                "\"\n[[cases]]\nname = \"table-30\"\nroad = \"" + road.string() +
                                "\"\nspeed_kmh = 30.0\n"
                                "[[variables]]\nname = \"damper\"\n"
                                "target = \"axles[*].damper.bump_scale\"\n"
                                "lower = 0.5\nupper = 2.0\ninitial = 1.0\n"
                                "[[objective]]\ncriterion = \"wk_rms_driver_acceleration\"\n");
  const auto r =
      Vsopt("optimise --study " + Quoted(dir / "table.toml") +
            " --optimiser nlopt:LN_BOBYQA --budget 3 --quiet --out " + Quoted(dir / "run.h5"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto run = OnlyRun(dir / "run.h5");
  std::map<std::string, vsopt::results::InputFile> by_role;
  for (const auto& f : run.inputs) by_role[f.role] = f;
  ASSERT_EQ(by_role.count("road_table"), 1u);
  EXPECT_EQ(fs::path(by_role["road_table"].path), csv);
  EXPECT_EQ(by_role["road_table"].sha256, Sha256sum(csv));
  EXPECT_EQ(by_role["road"].sha256, Sha256sum(road));
  EXPECT_FALSE(run.known_optimum.has_value());  // a study has none
  fs::remove_all(dir);
}

// A suite's tasks record the suite file (its digest and text), its keys and the task's
// coordinates and settings; a task whose suite file changed since the suite started is refused.
TEST(Provenance, SuiteTasksRecordTheirSuite) {
  const fs::path dir = TempDir();
  const std::string text =
      "name = \"prov\"\nbudget = 30\nseeds = [5]\nstudies = [\"problem:hs035\"]\n"
      "optimisers = [\"lfopc\", \"nlopt:LN_COBYLA\"]\nsettings = [\"lfopc.delta=0.5\", "
      "\"stop.max_iterations=400\"]\n";
  Write(dir / "prov.toml", text);
  auto r = Vsopt("suite --suite " + Quoted(dir / "prov.toml") + " --out " + Quoted(dir / "out") +
                 " --jobs 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto run = OnlyRun(dir / "out/problem:hs035__lfopc__s5.h5");
  const vsopt::results::SuiteProvenance& suite = run.suite;
  EXPECT_EQ(suite.name, "prov");
  EXPECT_EQ(suite.budget, 30);
  EXPECT_EQ(suite.seeds, std::vector<std::int64_t>{5});
  EXPECT_EQ(suite.instances, std::vector<std::int64_t>{1});
  EXPECT_EQ(suite.studies, std::vector<std::string>{"problem:hs035"});
  EXPECT_EQ(suite.optimisers, (std::vector<std::string>{"lfopc", "nlopt:LN_COBYLA"}));
  EXPECT_EQ(suite.settings,
            (std::vector<std::string>{"lfopc.delta=0.5", "stop.max_iterations=400"}));
  EXPECT_EQ(suite.task_study, "problem:hs035");
  EXPECT_EQ(suite.task_optimiser, "lfopc");
  EXPECT_EQ(suite.task_seed, 5);
  // The suite's settings for lfopc, and the one thread per task of --jobs 2.
  EXPECT_EQ(suite.task_settings,
            (std::vector<std::string>{"lfopc.delta=0.5", "stop.max_iterations=400",
                                      "harness.threads=1"}));
  EXPECT_EQ(run.summary.budget, 30);
  EXPECT_EQ(Settings(run).at("stop.max_iterations"), "400");
  EXPECT_EQ(Settings(run).at("harness.threads"), "1");
  const vsopt::results::InputFile* file = nullptr;
  for (const auto& f : run.inputs) file = f.role == "suite" ? &f : file;
  ASSERT_NE(file, nullptr);
  EXPECT_EQ(file->sha256, Sha256sum(dir / "prov.toml"));
  EXPECT_EQ(file->text, text);
  // The COBYLA task has its own optimiser and not lfopc's setting.
  const auto cobyla = OnlyRun(dir / "out/problem:hs035__nlopt:LN_COBYLA__s5.h5");
  EXPECT_EQ(cobyla.suite.task_optimiser, "nlopt:LN_COBYLA");
  EXPECT_EQ(cobyla.suite.task_settings,
            (std::vector<std::string>{"stop.max_iterations=400", "harness.threads=1"}));

  // A task started with the digest of another text: refused before any work, naming the option.
  r = Vsopt("optimise --problem hs035 --optimiser lfopc --quiet --suite-file " +
            Quoted(dir / "prov.toml") + " --suite-sha256 " + std::string(64, '0') + " --out " +
            Quoted(dir / "edited.h5"));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--suite-file"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("changed since the suite started"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "edited.h5"));
  fs::remove_all(dir);
}

// `vsopt compare` on a real run and edited copies of it: one setting differs (not compared,
// named, exit 1), a worse status (a regression, exit 1), a better one (listed, exit 0), and a
// history that disagrees with its summary (the file refused, exit 2, saying so).
TEST(Provenance, CompareJudgesSettingsStatusAndImprovements) {
  const fs::path dir = TempDir();
  const fs::path base = dir / "base.h5";
  auto r = Vsopt("optimise --problem hs071 --optimiser nlopt:LD_SLSQP --budget 80 --quiet --out " +
                 Quoted(base));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto run = OnlyRun(base);
  ASSERT_TRUE(run.summary.succeeded()) << run.summary.BriefReport();
  const auto write = [&](const std::string& name, const vsopt::results::RunRecord& edited) {
    vsopt::results::WriteRuns(dir / name, vsopt::results::ReadRunsMetadata(base),
                              std::vector<vsopt::results::RunRecord>{edited});
    return dir / name;
  };
  const auto compare = [&](const fs::path& b, const fs::path& c) {
    return Vsopt("compare " + Quoted(b) + " " + Quoted(c));
  };

  r = compare(base, base);
  EXPECT_EQ(r.status, 0) << r.out;

  auto edited = run;
  for (auto& [key, value] : edited.summary.settings) {
    if (key == "stop.f_tolerance_rel") value = "1e-05";
  }
  r = compare(base, write("setting.h5", edited));
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("DIFFERENT_SETTINGS"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("stop.f_tolerance_rel: 1e-10 -> 1e-05"), std::string::npos) << r.out;

  edited = run;
  edited.summary.status = vsopt::optimisers::Termination::kMaxEvaluations;
  const fs::path budget_status = write("status.h5", edited);
  r = compare(base, budget_status);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("WORSE_STATUS"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(std::string(vsopt::optimisers::ToString(run.summary.status)) +
                       " -> max_evaluations"),
            std::string::npos)
      << r.out;

  // The other way round: an improvement, listed with how to refresh the baseline.
  r = compare(budget_status, base);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("Improvements: 1 run"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("vsopt merge " + base.string() + " --out " + budget_status.string()),
            std::string::npos)
      << r.out;

  // A summary the history does not have: refused, nothing compared.
  edited = run;
  edited.summary.f_best -= 1.0;
  r = compare(base, write("disagrees.h5", edited));
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("disagrees.h5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("f_best"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the candidate file is refused, nothing compared"), std::string::npos)
      << r.err;
  fs::remove_all(dir);
}

}  // namespace
