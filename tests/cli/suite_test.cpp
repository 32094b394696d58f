// The benchmark-suite commands end to end (docs/interface.md §1, §7): `vsopt suite` (task list, one
// process per task, resume, shards, refusals), `merge`, `compare` and `report`; and the task plan
// of studies/suite.hpp.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "model/input_error.hpp"
#include "optimisers/front.hpp"
#include "results/compare.hpp"
#include "results/run_file.hpp"
#include "studies/suite.hpp"
#include "tests/cli/run_vsopt.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;

using Result = vsopt::testing::VsoptResult;
using vsopt::testing::Vsopt;

fs::path TempDir() { return vsopt::testing::TempDir("vsopt_suite_"); }

void Write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

// The rows of the markdown tables that are runs (not headers or rules).
std::size_t TableRows(const std::string& markdown) {
  std::size_t n = 0;
  std::istringstream in(markdown);
  for (std::string line; std::getline(in, line);) {
    n += line.rfind("| ", 0) == 0 && line.rfind("| optimiser |", 0) != 0;
  }
  return n;
}

std::string Quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// The run ids of the result files in a folder.
std::set<std::string> RunIdsIn(const fs::path& dir) {
  std::set<std::string> ids;
  for (const fs::path& f : vsopt::results::RunFilesIn(dir)) ids.insert(f.stem().string());
  return ids;
}

// Two problems x two optimisers. ceres takes no constraints: it refuses hs035 (one linear
// inequality) and runs rosenbrock2 (unconstrained); lfopc takes both. Both are deterministic,
// so the seeds list gives one run each, with its first seed.
constexpr const char* kTinySuite = R"(
name = "tiny"
budget = 40
seeds = [7, 8]
studies = ["problem:rosenbrock2", "problem:hs035"]
optimisers = ["lfopc", "ceres"]
)";

const std::set<std::string> kTinyRunIds = {"problem:hs035__ceres__s7", "problem:hs035__lfopc__s7",
                                           "problem:rosenbrock2__ceres__s7",
                                           "problem:rosenbrock2__lfopc__s7"};

TEST(Suite, PlanRunsDeterministicOptimisersOnceAndStochasticOnesPerSeed) {
  // LN_PRAXIS is seeded (random restarts); BOBYQA is not.
  const auto suite = vsopt::studies::ParseSuite(R"(
name = "plan"
budget = 30
seeds = [4, 9]
studies = ["problem:hs071", "damper_ditch_bump.toml"]
optimisers = ["nlopt:LN_PRAXIS", "nlopt:LN_BOBYQA", "lfopc"]
settings = ["nlopt.xtol_rel=1e-3", "lfopc.delta=0.5", "stop.max_time_s=60"]
)",
                                                fs::path("plan.toml"),
                                                fs::path(VSOPT_SOURCE_DIR) / "studies/thesis");
  std::vector<std::string> ids;
  for (const auto& t : suite.tasks) ids.push_back(t.run_id);
  const std::vector<std::string> expected = {"damper-ditch-bump__lfopc__s4",
                                             "damper-ditch-bump__nlopt:LN_BOBYQA__s4",
                                             "damper-ditch-bump__nlopt:LN_PRAXIS__s4",
                                             "damper-ditch-bump__nlopt:LN_PRAXIS__s9",
                                             "problem:hs071__lfopc__s4",
                                             "problem:hs071__nlopt:LN_BOBYQA__s4",
                                             "problem:hs071__nlopt:LN_PRAXIS__s4",
                                             "problem:hs071__nlopt:LN_PRAXIS__s9"};
  EXPECT_EQ(ids, expected);
  for (const auto& t : suite.tasks) {
    EXPECT_EQ(t.budget, 30);
    // The family's own settings and the shared ones, nothing of another family.
    const std::string own = t.optimiser == "lfopc" ? "lfopc.delta=0.5" : "nlopt.xtol_rel=1e-3";
    EXPECT_EQ(t.settings, (std::vector<std::string>{own, "stop.max_time_s=60"})) << t.run_id;
    if (t.problem.empty()) {
      EXPECT_TRUE(t.study_file.is_absolute());
      EXPECT_TRUE(fs::exists(t.study_file));
    } else {
      EXPECT_EQ(t.problem, "hs071");
    }
  }
}

// Instances (docs/interface.md §10): every study task once per instance, run ids with __i<k> for
// k != 1, --instance passed to the task; a built-in problem has no road and runs once.
TEST(Suite, InstancesMultiplyTheStudyTasksAndNameThemInTheRunId) {
  const auto suite = vsopt::studies::ParseSuite(R"(
name = "inst"
budget = 30
seeds = [4]
instances = [1, 3]
studies = ["problem:hs071", "damper_dirt_road.toml"]
optimisers = ["lfopc"]
)",
                                                fs::path("inst.toml"),
                                                fs::path(VSOPT_SOURCE_DIR) / "studies/thesis");
  std::vector<std::string> ids;
  for (const auto& t : suite.tasks) ids.push_back(t.run_id);
  EXPECT_EQ(ids, (std::vector<std::string>{"damper-dirt-road__lfopc__s4",
                                           "damper-dirt-road__lfopc__s4__i3",
                                           "problem:hs071__lfopc__s4"}));
  const auto args = suite.tasks[1].OptimiseArguments("x.h5");
  const auto at = std::find(args.begin(), args.end(), "--instance");
  ASSERT_NE(at, args.end());
  EXPECT_EQ(*(at + 1), "3");
  const auto first = suite.tasks[0].OptimiseArguments("x.h5");
  EXPECT_EQ(std::find(first.begin(), first.end(), "--instance"), first.end());
}

// A weighted-sum sweep (docs/interface.md §11) end to end on ZDT1 (f1 = x1, f2 = g (1 - sqrt(f1 /
// g)), g >= 1 with g = 1 on the front): BOBYQA runs once per row, NSGA-II once; weight (1, 0) is
// f1 alone, whose minimum is 0 at x1 = 0; (0, 1) is f2 alone, whose minimum is 0 at x1 = 1, g = 1.
TEST(Suite, AWeightsSweepRunsEachSingleObjectiveMethodOncePerRowAndReportsTheFronts) {
  const fs::path dir = TempDir();
  Write(dir / "sweep.toml", R"(
name = "sweep"
budget = 400
studies = ["problem:zdt1"]
optimisers = ["nlopt:LN_BOBYQA", "pagmo:nsga2"]
weights = [[1, 0], [0.5, 0.5], [0, 1]]
)");
  const auto plan = vsopt::studies::LoadSuite(dir / "sweep.toml");
  std::set<std::string> ids;
  for (const auto& t : plan.tasks) ids.insert(t.run_id);
  const std::set<std::string> expected = {
      "problem:zdt1__nlopt:LN_BOBYQA__s1__w0.5_0.5", "problem:zdt1__nlopt:LN_BOBYQA__s1__w0_1",
      "problem:zdt1__nlopt:LN_BOBYQA__s1__w1_0", "problem:zdt1__pagmo:nsga2__s1"};
  EXPECT_EQ(ids, expected);
  const fs::path out = dir / "out";
  Result r =
      Vsopt("suite --suite " + Quoted(dir / "sweep.toml") + " --out " + Quoted(out) + " --jobs 2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(RunIdsIn(out), expected);
  for (const std::string& id : expected) {
    const auto run = vsopt::results::ReadRuns(out / (id + ".h5")).at(0);
    const auto& s = run.summary;
    EXPECT_NE(s.status, vsopt::optimisers::Termination::kRefused) << id << ": " << s.message;
    EXPECT_EQ(s.objective_names, (std::vector<std::string>{"f1", "f2"})) << id;
    EXPECT_FALSE(s.front.empty()) << id;
    if (id.find("nsga2") != std::string::npos) {
      EXPECT_TRUE(s.weights.empty());
      continue;
    }
    ASSERT_EQ(s.weights.size(), 2u) << id;
    // f is the weighted sum of the objectives, row by row.
    for (const auto& row : s.history.rows) {
      if (!row.ok) continue;
      EXPECT_DOUBLE_EQ(row.f, s.weights[0] * row.objectives[0] + s.weights[1] * row.objectives[1])
          << id;
    }
    if (s.weights[1] == 0.0) {
      EXPECT_LT(s.f_best, 1e-6) << id << ": f1 alone, minimum 0";
    }
    if (s.weights[0] == 0.0) {
      EXPECT_LT(s.f_best, 1e-3) << id << ": f2 alone, minimum 0";
    }
  }
  r = Vsopt("merge " + Quoted(out) + " --out " + Quoted(dir / "all.h5"));
  ASSERT_EQ(r.status, 0) << r.err;
  r = Vsopt("report " + Quoted(dir / "all.h5"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("objectives: f1, f2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| nlopt:LN_BOBYQA | 1 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| 0.5, 0.5 |"), std::string::npos) << r.out;
  EXPECT_EQ(TableRows(r.out), 4u) << r.out;
  fs::remove_all(dir);
}

// The shipped fronts of the trade-off study (results/reference/tradeoff.h5, made by
// bench/suites/tradeoff.toml): every run of the suite is there and reads back checked, with the
// study's three objectives and reference point; each stored hypervolume is that of its stored
// front; a run that minimised one objective alone (weights 1 0 0, 0 1 0, 0 0 1) has its f_best
// as the least value of that objective on its front (the least is never dominated).
TEST(Suite, ShippedTradeOffFrontsAreReadAndReported) {
  const fs::path source(VSOPT_SOURCE_DIR);
  const auto suite = vsopt::studies::LoadSuite(source / "bench/suites/tradeoff.toml");
  const fs::path file = source / "results/reference/tradeoff.h5";
  const auto runs = vsopt::results::ReadRuns(file, false);
  std::set<std::string> ids, planned;
  for (const auto& t : suite.tasks) planned.insert(t.run_id);
  for (const auto& run : runs) ids.insert(run.run_id);
  EXPECT_EQ(ids, planned);
  for (const auto& run : runs) {
    const auto& s = run.summary;
    EXPECT_EQ(s.objective_names, (std::vector<std::string>{"comfort", "tyre_force", "travel"}));
    EXPECT_EQ(s.front.reference_point, (std::vector<double>{4.5, 4.5, 4.5})) << run.run_id;
    ASSERT_FALSE(s.front.empty()) << run.run_id;
    EXPECT_GT(s.front.hypervolume, 0.0) << run.run_id;
    EXPECT_NEAR(vsopt::optimisers::Hypervolume(s.front.f, s.front.reference_point),
                s.front.hypervolume, 1e-12 * s.front.hypervolume)
        << run.run_id;
    for (std::size_t k = 0; k < 3; ++k) {
      std::vector<double> alone(3, 0.0);
      alone[k] = 1.0;
      if (s.weights != alone) continue;
      double least = s.front.f[0][k];
      for (const auto& point : s.front.f) least = std::min(least, point[k]);
      EXPECT_EQ(s.f_best, least) << run.run_id;
    }
  }
  const Result r = Vsopt("report " + Quoted(file));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("objectives: comfort, tyre_force, travel"), std::string::npos) << r.out;
  EXPECT_EQ(TableRows(r.out), planned.size()) << r.out;
  // Each run's row gives the least value of each objective on its front, worked out here from the
  // stored front (the report's 6 significant digits).
  for (const auto& run : runs) {
    std::string cell = "(";
    for (std::size_t k = 0; k < 3; ++k) {
      double least = run.summary.front.f[0][k];
      for (const auto& point : run.summary.front.f) least = std::min(least, point[k]);
      char text[32];
      std::snprintf(text, sizeof text, "%.6g", least);
      cell += (k > 0 ? ", " : "") + std::string(text);
    }
    cell += ")";
    EXPECT_NE(r.out.find(" | " + std::to_string(run.summary.front.f.size()) + " | " + cell + " | "),
              std::string::npos)
        << run.run_id << " " << cell;
  }
}

// The CI subset of the hard suite (bench/suites/hard_ci.toml) end to end: every task's file, its
// instance recorded, and instance 2 on another realisation of the dirt road (another f at the same
// initial design).
TEST(Suite, HardSuiteCiSubsetRunsEveryInstanceOnItsOwnRoad) {
  const fs::path dir = TempDir();
  const fs::path suite_file = fs::path(VSOPT_SOURCE_DIR) / "bench/suites/hard_ci.toml";
  const Result r =
      Vsopt("suite --suite " + Quoted(suite_file) + " --out " + Quoted(dir / "out") + " --jobs 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto suite = vsopt::studies::LoadSuite(suite_file);
  std::map<int, double> f_initial;  // of the chapter-4 study, per instance
  for (const auto& t : suite.tasks) {
    const auto runs = vsopt::results::ReadRuns(dir / "out" / (t.run_id + ".h5"));
    ASSERT_EQ(runs.size(), 1u) << t.run_id;
    EXPECT_EQ(runs[0].instance, t.instance) << t.run_id;
    EXPECT_GT(runs[0].summary.n_evaluations, 0) << t.run_id;
    if (t.study == "thesis-ch4-damper") f_initial[t.instance] = runs[0].summary.f_initial;
  }
  ASSERT_EQ(f_initial.size(), 2u);
  EXPECT_GT(std::abs(f_initial[1] - f_initial[2]), 1e-3 * f_initial[1]);
  fs::remove_all(dir);
}

TEST(Suite, ShardsCoverEveryTaskExactlyOnce) {
  std::vector<vsopt::studies::SuiteTask> tasks(11);
  for (std::size_t i = 0; i < tasks.size(); ++i) tasks[i].run_id = "t" + std::to_string(i);
  std::multiset<std::string> seen;
  for (int i = 1; i <= 3; ++i) {
    const auto shard = vsopt::studies::ParseShard(std::to_string(i) + "/3");
    for (const auto& t : vsopt::studies::TasksOfShard(tasks, shard)) seen.insert(t.run_id);
  }
  EXPECT_EQ(seen.size(), tasks.size());
  for (const auto& t : tasks) EXPECT_EQ(seen.count(t.run_id), 1u) << t.run_id;
  for (const char* bad : {"0/2", "3/2", "2", "a/b", "1/0", "1/2x", "-1/2"}) {
    EXPECT_THROW(vsopt::studies::ParseShard(bad), std::invalid_argument) << bad;
  }
}

TEST(Suite, RunsOneFilePerTaskRecordsRefusalsAndResumes) {
  const fs::path dir = TempDir();
  Write(dir / "tiny.toml", kTinySuite);
  const fs::path out = dir / "out";
  Result r =
      Vsopt("suite --suite " + Quoted(dir / "tiny.toml") + " --out " + Quoted(out) + " --jobs 2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(RunIdsIn(out), kTinyRunIds);
  std::map<std::string, fs::file_time_type> written;
  for (const std::string& id : kTinyRunIds) {
    const fs::path file = out / (id + ".h5");
    written[id] = fs::last_write_time(file);
    const auto runs = vsopt::results::ReadRuns(file);
    ASSERT_EQ(runs.size(), 1u) << id;
    const auto& run = runs[0];
    EXPECT_EQ(run.run_id, id);
    EXPECT_EQ(run.seed, 7u) << "deterministic: the first seed";
    EXPECT_EQ(static_cast<long>(run.summary.history.rows.size()), run.summary.n_evaluations);
    EXPECT_NE(r.err.find(id), std::string::npos) << "a progress line per task: " << r.err;
    if (id == "problem:hs035__ceres__s7") {
      EXPECT_EQ(run.summary.status, vsopt::optimisers::Termination::kRefused);
      EXPECT_NE(run.summary.message.find("inequality"), std::string::npos) << run.summary.message;
      EXPECT_EQ(run.summary.n_evaluations, 0);
    } else {
      EXPECT_NE(run.summary.status, vsopt::optimisers::Termination::kRefused) << id;
      EXPECT_GT(run.summary.n_evaluations, 0) << id;
      // The budget of the suite reached the run (overshoot: optimisers stopped at a boundary).
      EXPECT_LE(run.summary.n_evaluations, 40 + run.summary.budget_overshoot) << id;
    }
  }

  // Everything is there: a second run starts no task and rewrites no file.
  r = Vsopt("suite --suite " + Quoted(dir / "tiny.toml") + " --out " + Quoted(out) + " --jobs 2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("4 already done, running 0"), std::string::npos) << r.err;
  for (const std::string& id : kTinyRunIds) {
    EXPECT_EQ(fs::last_write_time(out / (id + ".h5")), written[id]) << id;
    EXPECT_EQ(r.err.find(id), std::string::npos) << "no progress line for a done task";
  }

  // A missing file is the only task run again.
  fs::remove(out / "problem:rosenbrock2__lfopc__s7.h5");
  r = Vsopt("suite --suite " + Quoted(dir / "tiny.toml") + " --out " + Quoted(out));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(RunIdsIn(out), kTinyRunIds);
  EXPECT_NE(r.err.find("[1/1] problem:rosenbrock2__lfopc__s7"), std::string::npos) << r.err;
  EXPECT_EQ(fs::last_write_time(out / "problem:hs035__lfopc__s7.h5"),
            written["problem:hs035__lfopc__s7"]);
  fs::remove_all(dir);
}

TEST(Suite, ShardsMergeReportAndCompare) {
  const fs::path dir = TempDir();
  Write(dir / "tiny.toml", kTinySuite);
  for (const char* shard : {"1/2", "2/2"}) {
    const Result r =
        Vsopt("suite --suite " + Quoted(dir / "tiny.toml") + " --out " +
              Quoted(dir / ("shard" + std::string(1, shard[0]))) + " --shard " + shard);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  // The shards are disjoint and together the whole task list.
  const auto a = RunIdsIn(dir / "shard1"), b = RunIdsIn(dir / "shard2");
  EXPECT_EQ(a.size() + b.size(), kTinyRunIds.size());
  std::set<std::string> both = a;
  both.insert(b.begin(), b.end());
  EXPECT_EQ(both, kTinyRunIds);

  const fs::path merged = dir / "merged.h5";
  Result r = Vsopt("merge " + Quoted(dir / "shard1") + " " + Quoted(dir / "shard2") + " --out " +
                   Quoted(merged));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto runs = vsopt::results::ReadRuns(merged);
  std::set<std::string> merged_ids;
  for (const auto& run : runs) merged_ids.insert(run.run_id);
  EXPECT_EQ(merged_ids, kTinyRunIds);
  EXPECT_EQ(runs.size(), kTinyRunIds.size());

  // With --suite: both shards are the whole suite; one alone is not (its missing tasks never
  // ran), and a bad suite file is bad input.
  r = Vsopt("merge " + Quoted(dir / "shard1") + " " + Quoted(dir / "shard2") + " --suite " +
            Quoted(dir / "tiny.toml") + " --out " + Quoted(dir / "checked.h5"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(vsopt::results::ReadRuns(dir / "checked.h5").size(), kTinyRunIds.size());
  r = Vsopt("merge " + Quoted(dir / "shard1") + " --suite " + Quoted(dir / "tiny.toml") +
            " --out " + Quoted(dir / "partial.h5"));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find(std::to_string(b.size()) + " of 4 tasks of "), std::string::npos) << r.err;
  for (const std::string& id : b) {
    EXPECT_NE(r.err.find("  " + id + ": not run\n"), std::string::npos) << id << r.err;
  }
  for (const std::string& id : a) EXPECT_EQ(r.err.find(id), std::string::npos) << id << r.err;
  EXPECT_FALSE(fs::exists(dir / "partial.h5"));
  fs::create_directories(dir / "empty");  // an array none of whose tasks wrote a run
  r = Vsopt("merge " + Quoted(dir / "empty") + " --suite " + Quoted(dir / "tiny.toml") + " --out " +
            Quoted(dir / "partial.h5"));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("4 of 4 tasks of "), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "partial.h5"));
  Write(dir / "bad.toml", "name = \"bad\"\n");
  r = Vsopt("merge " + Quoted(dir / "shard1") + " --suite " + Quoted(dir / "bad.toml") + " --out " +
            Quoted(dir / "partial.h5"));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("bad.toml: "), std::string::npos) << r.err;

  // The report: a table per problem with a row per run (optimiser, seed, status).
  r = Vsopt("report " + Quoted(merged));
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* text :
       {"## problem:hs035", "## problem:rosenbrock2", "| ceres | 7 | refused", "| lfopc | 7 |"}) {
    EXPECT_NE(r.out.find(text), std::string::npos) << text << " in\n" << r.out;
  }
  EXPECT_EQ(TableRows(r.out), kTinyRunIds.size()) << r.out;
  // A folder is reported as one file named after it.
  r = Vsopt("report " + Quoted(dir / "shard1"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("# shard1.h5"), std::string::npos) << r.out;
  EXPECT_EQ(TableRows(r.out), a.size()) << r.out;

  // A file against itself passes; a worse candidate fails.
  r = Vsopt("compare " + Quoted(merged) + " " + Quoted(merged));
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("problem:hs035__lfopc__s7"), std::string::npos) << r.out;
  std::vector<vsopt::results::RunRecord> worse = runs;
  bool edited = false;
  for (auto& run : worse) {
    if (run.run_id == "problem:rosenbrock2__lfopc__s7") {
      // Far beyond 1e-6 relative; every row with it, so that the history agrees.
      run.summary.f_best = run.summary.f_best + 1.0;
      run.summary.f_initial = run.summary.f_initial + 1.0;
      for (auto& row : run.summary.history.rows) row.f += 1.0;
      edited = true;
    }
  }
  ASSERT_TRUE(edited);
  const fs::path worse_file = dir / "worse.h5";
  vsopt::results::WriteRuns(worse_file, vsopt::results::ReadRunsMetadata(merged), worse);
  r = Vsopt("compare " + Quoted(merged) + " " + Quoted(worse_file));
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.out.find(vsopt::results::VerdictName(vsopt::results::Verdict::kWorseF)),
            std::string::npos)
      << r.out;
  // ... unless the tolerance allows it.
  r = Vsopt("compare " + Quoted(merged) + " " + Quoted(worse_file) + " --f-absolute 2");
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  fs::remove_all(dir);
}

TEST(Suite, BadSuiteFilesAreRefusedBeforeAnyTaskNamingFileAndKey) {
  const fs::path dir = TempDir();
  const std::string good_head = "name = \"bad\"\nbudget = 10\n";
  struct Case {
    std::string text;
    std::string key;
    std::string reason;  // its start
  };
  const std::vector<Case> cases = {
      {good_head + "studies = [\"problem:hs035\"]\noptimisers = [\"lfopc\", \"no_such\"]\n",
       "optimisers[2]", "unknown optimiser 'no_such'"},
      {good_head + "studies = [\"missing.toml\"]\noptimisers = [\"lfopc\"]\n", "studies[1]",
       "the study file '"},
      {good_head + "studies = [\"problem:hs035\", \"problem:nope\"]\noptimisers = [\"lfopc\"]\n",
       "studies[2]", "unknown problem 'nope'"},
      {"name = \"bad\"\nbudget = 0\nstudies = [\"problem:hs035\"]\noptimisers = [\"lfopc\"]\n",
       "budget", "must be >= 1, got 0"},
      {good_head + "studies = [\"problem:hs035\"]\noptimisers = [\"lfopc\"]\nseed = [1]\n", "seed",
       "unknown key (known: name, description, budget, seeds, instances, studies, optimisers, "
       "settings, weights)"},
      {good_head + "studies = [\"problem:hs035\"]\noptimisers = [\"lfopc\"]\n"
                   "settings = [\"ipopt.tol=1e-6\"]\n",
       "settings[1]", "'ipopt.tol=1e-6': prefix 'ipopt' is neither harness, stop nor the family"},
      {good_head + "studies = [\"problem:hs035\"]\noptimisers = [\"lfopc\"]\n"
                   "settings = [\"lfopc.no_such_option=1\"]\n",
       "settings[1]", "lfopc: no_such_option: unknown option"},
      {good_head + "studies = [\"problem:hs035\"]\noptimisers = [\"lfopc\"]\n"
                   "settings = [\"stop.max_time_s=1\", \"harness.threads=-3\"]\n",
       "settings[2]", "harness: threads: must be >= 0, got -3"},
      {good_head + "studies = \"problem:hs035\"\noptimisers = [\"lfopc\"]\n", "studies",
       "must be an array of strings, got a string"},
      {good_head + "optimisers = [\"lfopc\"]\n", "studies", "missing"},
      {good_head + "studies = [\"problem:hs035\", \"problem:hs035\"]\noptimisers = [\"lfopc\"]\n",
       "studies[2]", "\"problem:hs035\" is listed twice (first at studies[1])"},
      {good_head + "seeds = [1, -2]\nstudies = [\"problem:hs035\"]\noptimisers = [\"lfopc\"]\n",
       "seeds[2]", "must be >= 0, got -2"},
  };
  for (const Case& c : cases) {
    Write(dir / "bad.toml", c.text);
    const Result r =
        Vsopt("suite --suite " + Quoted(dir / "bad.toml") + " --out " + Quoted(dir / "out"));
    EXPECT_EQ(r.status, 2) << c.text << r.err;
    EXPECT_NE(r.err.find("bad.toml: " + c.key + ": " + c.reason), std::string::npos)
        << c.text << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << "nothing ran: " << c.text;
  }
  // A bad study file names itself, also when it is the last of the list.
  Write(dir / "study.toml", "name = \"broken\"\n");
  Write(dir / "bad.toml", good_head +
                              "studies = [\"problem:hs035\", \"study.toml\"]\n"
                              "optimisers = [\"lfopc\"]\n");
  const Result r =
      Vsopt("suite --suite " + Quoted(dir / "bad.toml") + " --out " + Quoted(dir / "out"));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("study.toml: "), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  // Two entries giving one run id.
  const std::string ditch =
      std::string(VSOPT_SOURCE_DIR) + "/studies/thesis/damper_ditch_bump.toml";
  const std::string same =
      std::string(VSOPT_SOURCE_DIR) + "/studies/../studies/thesis/damper_ditch_bump.toml";
  Write(dir / "bad.toml",
        good_head + "studies = [\"" + ditch + "\", \"" + same + "\"]\noptimisers = [\"lfopc\"]\n");
  const Result twice =
      Vsopt("suite --suite " + Quoted(dir / "bad.toml") + " --out " + Quoted(dir / "out"));
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.err.find("bad.toml: studies[2]: "), std::string::npos) << twice.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_EQ(
      Vsopt("suite --suite bench/suites/ci.toml --out " + Quoted(dir / "out") + " --shard 3/2")
          .status,
      2);
  fs::remove_all(dir);
}

TEST(Suite, AFailedTaskIsReportedWithItsStderrAndTheOthersRun) {
  // A task that fails without writing a run: tests/cli/data/failing_study.toml, whose normalised
  // objective `optimise` refuses as bad input (exit 2) when it evaluates the initial design. The
  // suite plans without simulating, so the failure happens in the task. Checked directly first.
  const fs::path dir = TempDir();
  const fs::path failing = fs::path(VSOPT_SOURCE_DIR) / "tests/cli/data/failing_study.toml";
  const Result direct =
      Vsopt("optimise --study " + Quoted(failing) +
            " --optimiser ceres --budget 50 --quiet --out " + Quoted(dir / "direct.h5"));
  ASSERT_NE(direct.status, 0) << direct.err;
  ASSERT_FALSE(fs::exists(dir / "direct.h5"));
  Write(dir / "fail.toml", "name = \"fail\"\nbudget = 50\nstudies = [\"" + failing.string() +
                               "\", \"problem:rosenbrock2\"]\noptimisers = [\"ceres\"]\n");
  const Result r = Vsopt("suite --suite " + Quoted(dir / "fail.toml") + " --out " +
                         Quoted(dir / "out") + " --jobs 1");
  EXPECT_EQ(r.status, 1) << r.err;
  const auto at = r.err.find("failing__ceres__s1 ");
  ASSERT_NE(at, std::string::npos) << r.err;
  const std::string line = r.err.substr(at, r.err.find('\n', at) - at);
  EXPECT_NE(line.find("FAILED (exit status " + std::to_string(direct.status) + ")"),
            std::string::npos)
      << line;
  // Its stderr, as the direct run printed it.
  const std::string first_line = direct.err.substr(0, direct.err.find('\n'));
  EXPECT_NE(r.err.find("    | " + first_line), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 failed"), std::string::npos) << r.err;
  // The task after it ran; the failed one is missing, so a rerun tries it again.
  EXPECT_EQ(RunIdsIn(dir / "out"), std::set<std::string>{"problem:rosenbrock2__ceres__s1"});
  const Result again =
      Vsopt("suite --suite " + Quoted(dir / "fail.toml") + " --out " + Quoted(dir / "out"));
  EXPECT_EQ(again.status, 1);
  EXPECT_NE(again.err.find("1 already done, running 1"), std::string::npos) << again.err;
  // merge --suite names the failed task and its log, and writes nothing.
  const Result merge = Vsopt("merge " + Quoted(dir / "out") + " --suite " +
                             Quoted(dir / "fail.toml") + " --out " + Quoted(dir / "merged.h5"));
  EXPECT_EQ(merge.status, 1) << merge.err;
  EXPECT_NE(merge.err.find("1 of 2 tasks of "), std::string::npos) << merge.err;
  const std::string log = (dir / "out" / ".logs" / "failing__ceres__s1.stderr").string();
  EXPECT_NE(merge.err.find("  failing__ceres__s1: failed or stopped, its output: " + log),
            std::string::npos)
      << merge.err;
  std::ifstream log_file(log);
  const std::string log_text((std::istreambuf_iterator<char>(log_file)), {});
  EXPECT_NE(log_text.find(first_line), std::string::npos) << log_text;
  EXPECT_FALSE(fs::exists(dir / "merged.h5"));
  fs::remove_all(dir);
}

// Each kind of refusal of the one reader (model/toml_reader.hpp) in a suite file: file, key path
// (list entries 1-based, as every input file's) and reason.
TEST(Suite, EveryKindOfRefusalNamesTheKeyPath) {
  const std::string head = "name = \"s\"\nstudies = [\"problem:hs035\"]\n";
  struct Case {
    std::string text, key, reason;
  };
  for (const Case& c : std::vector<Case>{
           {head + "budget = 10\n", "optimisers", "missing"},
           {head + "optimisers = [\"lfopc\"]\nbudget = 1.5\n", "budget",
            "must be an integer, got a float"},
           {head + "optimisers = [\"lfopc\"]\nbudget = 10\nseeds = [3, 3]\n", "seeds[2]",
            "3 is listed twice (first at seeds[1])"},
           {head + "optimisers = [\"lfopc\", \"\"]\nbudget = 10\n", "optimisers[2]",
            "must not be empty"},
           {head + "optimisers = [\"lfopc\"]\nbudget = 10\nsetting = []\n", "setting",
            "unknown key (known: name, description, budget, seeds, instances, studies, optimisers, "
            "settings, weights)"},
           {head + "optimisers = [\"lfopc\"]\nbudget = 10\nweights = [[1, 0], [0, 0]]\n",
            "weights[2]", "the weights sum to zero"},
           {head + "optimisers = [\"lfopc\"]\nbudget = 10\nweights = [[1, -1]]\n", "weights[1][2]",
            "must be"},
           {head + "optimisers = [\"lfopc\"]\nbudget = 10\nweights = [[1, 1], [1, 1]]\n",
            "weights[2]", "listed twice"},
           {head + "optimisers = [\"lfopc\"]\nbudget = 10\nweights = [1, 1]\n", "weights[1]",
            "must be an array of numbers"},
           {"name = \"s\"\nstudies = [\"problem:zdt1\"]\noptimisers = [\"lfopc\"]\nbudget = 10\n"
            "weights = [[1, 0, 0]]\n",
            "weights[1]", "3 weights for the 2 objectives of 'problem:zdt1'"},
           {head + "optimisers = [\"lfopc\"]\nbudget = 10\ninstances = [0]\n", "instances[1]",
            "must be"},
           {head + "optimisers = [\"lfopc\"\nbudget = 10\n", "line 4, column 1",
            "TOML syntax error: "},
       }) {
    try {
      vsopt::studies::ParseSuite(c.text, "s.toml", ".");
      ADD_FAILURE() << "accepted:\n" << c.text;
    } catch (const vsopt::InputError& e) {
      EXPECT_EQ(e.file(), "s.toml");
      EXPECT_EQ(e.key(), c.key) << e.what();
      EXPECT_EQ(e.reason().rfind(c.reason, 0), 0u) << e.what();
    }
  }
  try {
    vsopt::studies::LoadSuite("/nonexistent/suite.toml");
    ADD_FAILURE() << "read a missing file";
  } catch (const vsopt::InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/suite.toml");
    EXPECT_EQ(e.key(), "(file)");
    EXPECT_EQ(e.reason(), "the suite file does not exist");
  }
}

// The processes whose parent is `parent` (from /proc/<pid>/stat: pid (comm) state ppid ...).
std::vector<pid_t> ChildrenOf(pid_t parent) {
  std::vector<pid_t> children;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string text((std::istreambuf_iterator<char>(stat)), {});
    const auto paren = text.rfind(')');
    if (paren == std::string::npos) continue;
    std::istringstream rest(text.substr(paren + 1));
    std::string state;
    pid_t ppid = 0;
    if (rest >> state >> ppid && ppid == parent) children.push_back(std::stoi(name));
  }
  return children;
}

TEST(Suite, SigtermStopsTheRunningTaskStartsNoMoreAndLeavesNothingBehind) {
  // What scancel, a Slurm time limit or `kill` does to an array task: the suite's running task
  // must end with it (not run on and write its run after the suite, and the job, have ended),
  // and the tasks after it must not start. Three runs of a few seconds each, one at a time.
  const fs::path dir = TempDir();
  Write(dir / "slow.toml", "name = \"slow\"\nbudget = 150\nstudies = [\"" +
                               std::string(VSOPT_SOURCE_DIR) +
                               "/studies/thesis/damper_ditch_bump.toml\"]\noptimisers = "
                               "[\"lfopc\", \"dynamic-q\", \"ipopt\"]\n");
  const fs::path out = dir / "out", err = dir / "suite.stderr";
  std::vector<std::string> words = {
      VSOPT_BINARY, "suite",      "--suite", (dir / "slow.toml").string(),
      "--out",      out.string(), "--jobs",  "1"};
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t suite = 0;
  ASSERT_EQ(posix_spawn(&suite, VSOPT_BINARY, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  // The first task has started when the suite has made its log files and its process.
  std::vector<pid_t> tasks;
  for (int i = 0; i < 600 && tasks.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (fs::exists(out / ".logs")) tasks = ChildrenOf(suite);
  }
  ASSERT_EQ(tasks.size(), 1u) << "no running task seen";
  ASSERT_EQ(::kill(suite, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(suite, &status, 0), suite);
  std::ifstream err_file(err);
  const std::string text((std::istreambuf_iterator<char>(err_file)), {});
  ASSERT_TRUE(WIFEXITED(status)) << text;
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << text;
  // The task is gone (its pid no longer exists: the suite reaped it), no run was written, and
  // the suite says so.
  EXPECT_EQ(::kill(tasks[0], 0), -1);
  EXPECT_EQ(errno, ESRCH);
  EXPECT_TRUE(RunIdsIn(out).empty());
  for (const char* line : {"stopping the 1 running task, starting no more", "stopped after",
                           "(1 stopped, 2 not started)"}) {
    EXPECT_NE(text.find(line), std::string::npos) << line << " in\n" << text;
  }
  fs::remove_all(dir);
}

// Whether the process exists and is not a zombie (an orphan's zombie may wait for a reaper).
bool Alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), {});
  const auto paren = text.rfind(')');
  return paren != std::string::npos && text.size() > paren + 2 && text[paren + 2] != 'Z';
}

TEST(Suite, ASecondSuiteOnTheSameFolderSkipsATaskThatRunsEvenAfterAKillOfTheFirstSuite) {
  // One slow task (tens of seconds: it is stopped long before its end). While it runs, a second
  // suite on the same folder must not run it too, nor remove its temporaries, and must say which
  // process runs it; after a kill of the first suite alone (SIGKILL: its task lives on), a
  // resumed suite must not start it again either.
  const fs::path dir = TempDir();
  Write(dir / "slow.toml", "name = \"slow\"\nbudget = 3000\nstudies = [\"" +
                               std::string(VSOPT_SOURCE_DIR) +
                               "/studies/thesis/damper_ditch_bump.toml\"]\noptimisers = "
                               "[\"lfopc\"]\n");
  const fs::path out = dir / "out";
  std::vector<std::string> words = {
      VSOPT_BINARY, "suite", "--suite", (dir / "slow.toml").string(), "--out", out.string()};
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, (dir / "first.stderr").c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t first = 0;
  ASSERT_EQ(posix_spawn(&first, VSOPT_BINARY, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  std::vector<pid_t> tasks;
  for (int i = 0; i < 600 && tasks.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (fs::exists(out / ".logs")) tasks = ChildrenOf(first);
  }
  ASSERT_EQ(tasks.size(), 1u) << "no running task seen";
  const std::string suite_args =
      "suite --suite " + Quoted(dir / "slow.toml") + " --out " + Quoted(out);
  const std::string held = "skipped: running in process " + std::to_string(tasks[0]);

  const Result second = Vsopt(suite_args);
  EXPECT_EQ(second.status, 1) << second.err;
  EXPECT_NE(second.err.find(held), std::string::npos) << second.err;
  EXPECT_NE(second.err.find("1 skipped (running in another process)"), std::string::npos)
      << second.err;
  EXPECT_TRUE(Alive(tasks[0]));

  // The first suite killed alone: its task keeps running, and keeps its lock.
  ASSERT_EQ(::kill(first, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(first, &status, 0), first);
  ASSERT_TRUE(Alive(tasks[0]));
  const Result resumed = Vsopt(suite_args);
  EXPECT_EQ(resumed.status, 1) << resumed.err;
  EXPECT_NE(resumed.err.find(held), std::string::npos) << resumed.err;

  ::kill(tasks[0], SIGTERM);
  for (int i = 0; i < 300 && Alive(tasks[0]); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_FALSE(Alive(tasks[0]));
  EXPECT_TRUE(RunIdsIn(out).empty());
  fs::remove_all(dir);
}

TEST(Suite, OnAFullDiskEachFailedTaskKeepsItsReasonAndNothingHalfWrittenStays) {
  // A 64 KiB tmpfs filled before the suite starts: no task can write its result or its log.
  // Each FAILED line must still carry the task's own message (kept by the suite in memory, not
  // only in the log it could not write), and no temporary or empty log may be left.
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a tmpfs needs root";
  const fs::path dir = TempDir();
  const fs::path disk = dir / "full";
  fs::create_directories(disk);
  const std::string mount = "mount -t tmpfs -o size=64k tmpfs " + Quoted(disk) + " 2>/dev/null";
  if (std::system(mount.c_str()) != 0) {
    fs::remove_all(dir);
    GTEST_SKIP() << "mounting a tmpfs is not allowed here";
  }
  struct Unmount {  // also when an assertion ends the test early
    fs::path disk, dir;
    ~Unmount() {
      std::system(("umount '" + disk.string() + "'").c_str());
      fs::remove_all(dir);
    }
  } unmount{disk, dir};
  const fs::path out = disk / "out";
  fs::create_directories(out / ".logs");
  {
    std::ofstream filler(disk / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    while (filler.write(block.data(), block.size())) {
    }
  }
  Write(dir / "two.toml",
        "name = \"two\"\nbudget = 200\nstudies = [\"problem:hs071\", \"problem:rosenbrock2\"]\n"
        "optimisers = [\"lfopc\"]\n");
  const Result r = Vsopt("suite --suite " + Quoted(dir / "two.toml") + " --out " + Quoted(out));
  EXPECT_EQ(r.status, 1) << r.err;
  for (const std::string id : {"problem:hs071__lfopc__s1", "problem:rosenbrock2__lfopc__s1"}) {
    const std::string result = (out / (id + ".h5")).string();
    const auto at = r.err.find("] " + id + " ");
    ASSERT_NE(at, std::string::npos) << r.err;
    const std::string line = r.err.substr(at, r.err.find('\n', at) - at);
    EXPECT_NE(line.find("  FAILED (exit status 1)"), std::string::npos) << line;
    EXPECT_NE(r.err.find("could not be kept in " + (out / ".logs" / (id + ".stderr")).string() +
                         " (No space left on device)"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("    | vsopt: " + result + ": cannot write"), std::string::npos) << r.err;
  }
  EXPECT_NE(r.err.find("0 of 2 tasks recorded, 2 failed"), std::string::npos) << r.err;
  // Left behind: the folders and the tasks' lock files (empty: the disk took no pid), nothing
  // else: no temporary, no empty log, no result.
  std::vector<std::string> left;
  for (const auto& entry : fs::recursive_directory_iterator(out)) {
    if (entry.is_regular_file() && entry.path().extension() != ".lock") {
      left.push_back(entry.path().string());
    }
  }
  EXPECT_TRUE(left.empty()) << left.front();
}

// Every suite under bench/suites reads, plans tasks and is named as its file.
TEST(Suite, ShippedSuitesAreValid) {
  std::size_t n = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(VSOPT_SOURCE_DIR) / "bench/suites")) {
    if (entry.path().extension() != ".toml") continue;
    const auto suite = vsopt::studies::LoadSuite(entry.path());
    EXPECT_EQ(suite.name, entry.path().stem().string());
    EXPECT_FALSE(suite.tasks.empty()) << entry.path();
    ++n;
  }
  EXPECT_GE(n, 11u);  // ci, constrained, hard, hard_2core, hard_ci, pagmo, pagmo_studies,
                      // problems, python, thesis, tradeoff
}

}  // namespace
