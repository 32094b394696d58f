#include "results/run_file.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "results/compare.hpp"
#include "tests/results/raw_hdf5.hpp"

namespace vsopt::results {
namespace {

using optimisers::EvaluationKind;
using optimisers::HistoryRow;
using optimisers::Termination;
using ::testing::ElementsAre;
using testing::FreshDir;
using ::testing::HasSubstr;
using testing::RawFile;

// A run of `rows` evaluations on two variables and two criteria, filled by hand; its best point,
// f_best and counts are those of its history, as optimisers::FinishSummary makes them (the reader
// refuses a summary that disagrees with its history).
RunRecord MakeRun(const std::string& study, const std::string& optimiser, std::uint64_t seed,
                  std::size_t rows) {
  RunRecord run;
  run.study = study;
  run.case_name = "dirt-40";
  run.optimiser = optimiser;
  run.seed = seed;
  run.run_id = MakeRunId(run.study, run.case_name, run.optimiser, run.seed);
  optimisers::Summary& s = run.summary;
  s.optimiser = optimiser;
  s.problem = study;
  s.seed = seed;
  s.status = Termination::kXTolerance;
  s.message = "x step below 1e-8";
  s.variable_names = {"damper_bump", "spring_scale"};
  s.lower = {0.1, 0.5};
  s.upper = {3.0, std::numeric_limits<double>::infinity()};
  s.x_initial = {1.0, 1.0};
  s.f_initial = 2.5;
  s.criterion_names = {"wk_rms_driver_acceleration", "max_tyre_force"};
  s.n_evaluations = static_cast<long>(rows);
  s.n_gradient_evaluations = 3;
  s.n_iterations = 4;
  s.n_cache_hits = 2;
  s.budget_overshoot = 0;
  s.wall_time_s = 0.75;
  s.evaluation_time_s = 0.5;
  s.options = {{"delta", "0.5"}, {"max_step", "0.1"}};
  const EvaluationKind kinds[] = {EvaluationKind::kValue, EvaluationKind::kGradientProbe,
                                  EvaluationKind::kGradientBase, EvaluationKind::kLineSearch,
                                  EvaluationKind::kSubproblem};
  for (std::size_t i = 0; i < rows; ++i) {
    HistoryRow r;
    r.index = static_cast<long>(i);
    r.x = {1.0 - 0.01 * static_cast<double>(i), 1.0 + 0.02 * static_cast<double>(i)};
    r.f = 2.5 - 0.1 * static_cast<double>(i) + 0.001 * static_cast<double>(seed);
    r.constraint_violation = i % 3 == 0 ? 0.0 : 0.5;
    r.criteria = {r.f, 1e5 - static_cast<double>(i)};
    r.kind = kinds[i % 5];
    r.iteration = static_cast<long>(i / 2);
    r.time_s = 0.01 * static_cast<double>(i);
    if (i == 2) {  // a failed evaluation without criteria
      r.ok = false;
      r.failure_reason = "simulation diverged";
      r.criteria.clear();
      r.f = 1e10;
    }
    s.history.rows.push_back(r);
  }
  // The best: the successful row of no violation with the lowest f (the last with i % 3 == 0).
  s.n_failed_evaluations = 0;
  const HistoryRow* best = nullptr;
  for (const HistoryRow& r : s.history.rows) {
    if (!r.ok) ++s.n_failed_evaluations;
    if (r.ok && r.constraint_violation == 0.0 && (best == nullptr || r.f < best->f)) best = &r;
  }
  if (best != nullptr) {
    s.x_best = best->x;
    s.f_best = best->f;
    s.max_constraint_violation = best->constraint_violation;
    s.criteria_best = best->criteria;
  }
  s.iterations = {{0, 1, 2.5, 0.0, 0.0, "start"}, {1, 3, 2.3, 0.0, 0.05, "move limit 0.05"}};
  return run;
}

FileMetadata MakeMetadata(const std::string& commit = "deadbeef") {
  FileMetadata m;
  m.git_commit = commit;
  m.libraries = {{"nlopt", "2.7.1"}, {"ipopt", "3.11.9"}};
  return m;
}

TEST(RunFileTest, RunIdsAreStable) {
  EXPECT_EQ(MakeRunId("problem:hs071", "", "nlopt:LN_BOBYQA", 3),
            "problem:hs071__nlopt:LN_BOBYQA__s3");
  EXPECT_EQ(MakeRunId("a/b c", "x", "lfopc", 0), "a_b_c__x__lfopc__s0");
  // Instance 1 (docs/interface.md §10) is the id without an instance, as in files before them.
  EXPECT_EQ(MakeRunId("hard", "", "lfopc", 2, 1), "hard__lfopc__s2");
  EXPECT_EQ(MakeRunId("hard", "", "lfopc", 2, 3), "hard__lfopc__s2__i3");
}

TEST(RunFileTest, LayoutOfInterfaceSection6) {
  const auto path = FreshDir() / "runs.h5";
  const RunRecord run = MakeRun("damper-dirt", "lfopc", 1, 7);
  WriteRuns(path, MakeMetadata(), std::vector<RunRecord>{run});

  RawFile raw(path);
  ASSERT_TRUE(raw.ok());
  EXPECT_EQ(raw.AttributeInt("/", "schema_version"), 1);
  for (const char* name : {"vsopt_version", "git_commit", "created_utc", "nlopt_version",
                           "ipopt_version", "hdf5_version"}) {
    EXPECT_EQ(raw.AttributeClass("/", name), H5T_STRING) << name;
  }
  const std::string g = "/runs/" + run.run_id;
  EXPECT_EQ(raw.Type(g), H5O_TYPE_GROUP);
  for (const char* name : {"study", "case", "optimiser", "status"}) {
    EXPECT_EQ(raw.AttributeClass(g, name), H5T_STRING) << name;
  }
  for (const char* name : {"seed", "n_evaluations", "n_iterations", "n_gradient_evaluations"}) {
    EXPECT_EQ(raw.AttributeClass(g, name), H5T_INTEGER) << name;
  }
  for (const char* name : {"f_initial", "f_best", "wall_time_s"}) {
    EXPECT_EQ(raw.AttributeClass(g, name), H5T_FLOAT) << name;
  }
  EXPECT_EQ(raw.AttributeInt(g, "n_evaluations"), 7);
  EXPECT_EQ(raw.AttributeDouble(g, "f_best"), run.summary.f_best);
  EXPECT_EQ(raw.DatasetClass(g + "/variable_names"), H5T_STRING);
  for (const char* name : {"variable_names", "lower", "upper", "x_initial", "x_best"}) {
    EXPECT_THAT(raw.Shape(g + "/" + name), ElementsAre(2)) << name;
  }
  const std::string h = g + "/history/";
  for (const char* name : {"f", "iteration", "kind", "constraint_violation", "ok"}) {
    EXPECT_THAT(raw.Shape(h + name), ElementsAre(7)) << name;
  }
  EXPECT_THAT(raw.Shape(h + "x"), ElementsAre(7, 2));
  EXPECT_THAT(raw.Shape(h + "criteria"), ElementsAre(7, 2));
  EXPECT_EQ(raw.AttributeClass(h + "criteria", "names"), H5T_STRING);
  EXPECT_EQ(raw.DatasetClass(h + "kind"), H5T_STRING);
  EXPECT_EQ(raw.DatasetClass(h + "iteration"), H5T_INTEGER);
  // Row 3 of x, row-major, as the C API reads it.
  const std::vector<double> x = raw.Doubles(h + "x");
  EXPECT_EQ(x[6], 1.0 - 0.03);
  EXPECT_EQ(x[7], 1.0 + 0.06);
  // The failed row's criteria are NaN.
  const std::vector<double> criteria = raw.Doubles(h + "criteria");
  EXPECT_TRUE(std::isnan(criteria[4]) && std::isnan(criteria[5]));
}

TEST(RunFileTest, RoundTripsEveryField) {
  const auto path = FreshDir() / "runs.h5";
  const std::vector<RunRecord> in = {MakeRun("damper-dirt", "lfopc", 1, 7),
                                     MakeRun("problem:hs071", "nlopt:LN_BOBYQA", 2, 1)};
  WriteRuns(path, MakeMetadata(), in);
  const FileMetadata metadata = ReadRunsMetadata(path);
  EXPECT_EQ(metadata.git_commit, "deadbeef");
  EXPECT_EQ(metadata.vsopt_version, VsoptVersion());
  ASSERT_EQ(metadata.libraries.size(), 3u);
  EXPECT_EQ(metadata.libraries[1], (std::pair<std::string, std::string>{"ipopt", "3.11.9"}));

  const std::vector<RunRecord> out = ReadRuns(path);
  ASSERT_EQ(out.size(), 2u);  // in run-id order: "damper..." < "problem..."
  for (std::size_t i = 0; i < 2; ++i) {
    const RunRecord& a = in[i];
    const RunRecord& b = out[i];
    const optimisers::Summary& s = a.summary;
    const optimisers::Summary& t = b.summary;
    EXPECT_EQ(b.run_id, a.run_id);
    EXPECT_EQ(b.study, a.study);
    EXPECT_EQ(b.case_name, a.case_name);
    EXPECT_EQ(b.optimiser, a.optimiser);
    EXPECT_EQ(b.seed, a.seed);
    EXPECT_EQ(b.git_commit, "deadbeef");
    EXPECT_EQ(b.created_utc, metadata.created_utc);
    EXPECT_EQ(t.optimiser, s.optimiser);
    EXPECT_EQ(t.problem, s.problem);
    EXPECT_EQ(t.seed, s.seed);
    EXPECT_EQ(t.status, s.status);
    EXPECT_EQ(t.message, s.message);
    EXPECT_EQ(t.variable_names, s.variable_names);
    EXPECT_EQ(t.lower, s.lower);
    EXPECT_EQ(t.upper, s.upper);
    EXPECT_EQ(t.x_initial, s.x_initial);
    EXPECT_EQ(t.x_best, s.x_best);
    EXPECT_EQ(t.f_initial, s.f_initial);
    EXPECT_EQ(t.f_best, s.f_best);
    EXPECT_EQ(t.max_constraint_violation, s.max_constraint_violation);
    EXPECT_EQ(t.criterion_names, s.criterion_names);
    EXPECT_EQ(t.criteria_best, s.criteria_best);
    EXPECT_EQ(t.n_evaluations, s.n_evaluations);
    EXPECT_EQ(t.n_gradient_evaluations, s.n_gradient_evaluations);
    EXPECT_EQ(t.n_iterations, s.n_iterations);
    EXPECT_EQ(t.n_failed_evaluations, s.n_failed_evaluations);
    EXPECT_EQ(t.n_cache_hits, s.n_cache_hits);
    EXPECT_EQ(t.budget_overshoot, s.budget_overshoot);
    EXPECT_EQ(t.wall_time_s, s.wall_time_s);
    EXPECT_EQ(t.evaluation_time_s, s.evaluation_time_s);
    EXPECT_EQ(t.options, s.options);
    ASSERT_EQ(t.history.rows.size(), s.history.rows.size());
    for (std::size_t r = 0; r < s.history.rows.size(); ++r) {
      const HistoryRow& p = s.history.rows[r];
      const HistoryRow& q = t.history.rows[r];
      EXPECT_EQ(q.index, p.index);
      EXPECT_EQ(q.x, p.x);
      EXPECT_EQ(q.f, p.f);
      EXPECT_EQ(q.constraint_violation, p.constraint_violation);
      if (p.criteria.empty()) {
        ASSERT_EQ(q.criteria.size(), 2u);
        EXPECT_TRUE(std::isnan(q.criteria[0]) && std::isnan(q.criteria[1]));
      } else {
        EXPECT_EQ(q.criteria, p.criteria);
      }
      EXPECT_EQ(q.kind, p.kind);
      EXPECT_EQ(q.iteration, p.iteration);
      EXPECT_EQ(q.time_s, p.time_s);
      EXPECT_EQ(q.ok, p.ok);
      EXPECT_EQ(q.failure_reason, p.failure_reason);
    }
    ASSERT_EQ(t.iterations.size(), s.iterations.size());
    for (std::size_t k = 0; k < s.iterations.size(); ++k) {
      EXPECT_EQ(t.iterations[k].iteration, s.iterations[k].iteration);
      EXPECT_EQ(t.iterations[k].evaluations, s.iterations[k].evaluations);
      EXPECT_EQ(t.iterations[k].f, s.iterations[k].f);
      EXPECT_EQ(t.iterations[k].step_norm, s.iterations[k].step_norm);
      EXPECT_EQ(t.iterations[k].note, s.iterations[k].note);
    }
  }
  // Without the history, the summary only.
  const std::vector<RunRecord> brief = ReadRuns(path, false);
  EXPECT_TRUE(brief[0].summary.history.rows.empty());
  EXPECT_EQ(brief[0].summary.n_evaluations, 7);
}

// docs/interface.md §11: a multi-objective run's history/f is rows x objectives with the
// objectives' `names`; read back, each row has every objective and f the first.
TEST(RunFileTest, MultiObjectiveHistoryHasOneColumnPerObjective) {
  const auto dir = FreshDir();
  const auto path = dir / "mo.h5";
  RunRecord run = MakeRun("problem:zdt1", "pagmo:nsga2", 1, 7);
  optimisers::Summary& s = run.summary;
  s.objective_names = {"f1", "f2"};
  for (HistoryRow& r : s.history.rows) r.objectives = {r.f, r.ok ? 3.0 - r.f : r.f};
  s.front = optimisers::FrontOf(s.history, 0.0, {4.0, 4.0}, s.x_initial);
  WriteRuns(path, MakeMetadata(), std::vector<RunRecord>{run});

  {  // closed before ReadRuns opens the file
    RawFile raw(path);
    const std::string h = "/runs/" + run.run_id + "/history/";
    EXPECT_THAT(raw.Shape(h + "f"), ElementsAre(7, 2));
    EXPECT_EQ(raw.AttributeClass(h + "f", "names"), H5T_STRING);
    const std::vector<double> f = raw.Doubles(h + "f");
    EXPECT_EQ(f[2 * 3], s.history.rows[3].f);
    EXPECT_EQ(f[2 * 3 + 1], 3.0 - s.history.rows[3].f);
  }
  for (const bool with_history : {true, false}) {
    const std::vector<RunRecord> back = ReadRuns(path, with_history);
    ASSERT_EQ(back.size(), 1u);
    EXPECT_EQ(back[0].summary.objective_names, s.objective_names);
    if (!with_history) continue;
    ASSERT_EQ(back[0].summary.history.rows.size(), 7u);
    for (std::size_t i = 0; i < 7; ++i) {
      EXPECT_EQ(back[0].summary.history.rows[i].objectives, s.history.rows[i].objectives) << i;
      EXPECT_EQ(back[0].summary.history.rows[i].f, s.history.rows[i].objectives[0]) << i;
    }
  }
  // A single-objective run has neither: history/f one value per row.
  const auto one = dir / "so.h5";
  WriteRuns(one, MakeMetadata(), std::vector<RunRecord>{MakeRun("a", "lfopc", 1, 3)});
  { EXPECT_THAT(RawFile(one).Shape("/runs/a__dirt-40__lfopc__s1/history/f"), ElementsAre(3)); }
  EXPECT_TRUE(ReadRuns(one)[0].summary.objective_names.empty());
  EXPECT_TRUE(ReadRuns(one)[0].summary.history.rows[0].objectives.empty());

  // Rows without every objective are refused before the file exists.
  s.history.rows[4].objectives.pop_back();
  EXPECT_THROW(WriteRuns(dir / "bad.h5", MakeMetadata(), std::vector<RunRecord>{run}),
               std::logic_error);
}

// The front group of docs/interface.md §11, checked against a front worked by hand: MakeRun's
// feasible rows are 0, 3 and 6 (i % 3 == 0), with objectives (f, 3 - f) for f = 2.501, 2.201,
// 1.901; none dominates another, and from (4, 4) their hypervolume is the sum of three slabs,
// 2.099 * 2.901 + 1.799 * 0.3 + 1.499 * 0.3 = 7.078599.
TEST(RunFileTest, MultiObjectiveFrontIsWrittenReadAndChecked) {
  const auto dir = FreshDir();
  const auto path = dir / "front.h5";
  RunRecord run = MakeRun("problem:zdt1", "pagmo:nsga2", 1, 7);
  optimisers::Summary& s = run.summary;
  s.objective_names = {"f1", "f2"};
  for (HistoryRow& r : s.history.rows) r.objectives = {r.f, r.ok ? 3.0 - r.f : r.f};
  s.front = optimisers::FrontOf(s.history, 0.0, {4.0, 4.0}, s.x_initial);
  ASSERT_EQ(s.front.f.size(), 3u);
  EXPECT_NEAR(s.front.hypervolume, 7.078599, 1e-12);
  WriteRuns(path, MakeMetadata(), std::vector<RunRecord>{run});
  const std::string g = "/runs/" + run.run_id + "/front/";
  {
    RawFile raw(path);
    EXPECT_THAT(raw.Shape(g + "f"), ElementsAre(3, 2));
    EXPECT_THAT(raw.Shape(g + "x"), ElementsAre(3, 2));
    const std::vector<double> f = raw.Doubles(g + "f");
    // Sorted by the first objective: row 6 first, its objectives as written.
    EXPECT_NEAR(f[0], 1.901, 1e-12);
    EXPECT_EQ(f[0], s.history.rows[6].objectives[0]);
    EXPECT_EQ(f[1], s.history.rows[6].objectives[1]);
  }
  for (const bool with_history : {true, false}) {
    const optimisers::Summary back = ReadRuns(path, with_history).at(0).summary;
    EXPECT_EQ(back.front.f, s.front.f);
    EXPECT_EQ(back.front.x, s.front.x);
    EXPECT_EQ(back.front.hypervolume, s.front.hypervolume);
    EXPECT_THAT(back.front.reference_point, ElementsAre(4.0, 4.0));
    EXPECT_TRUE(back.weights.empty());
  }
  // The report's row: the least f1 on the front is 1.901 (row 6), the least f2 3 - 2.501 = 0.499
  // (row 0).
  EXPECT_THAT(
      ReportRuns(path),
      HasSubstr("| pagmo:nsga2 | 1 | x_tolerance | 7.0786 | 3 | (1.901, 0.499) | (4, 4) |"));

  // A hypervolume changed after writing is refused on reading, naming it.
  {
    hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t front = H5Oopen(file, g.c_str(), H5P_DEFAULT);
    hid_t a = H5Aopen(front, "hypervolume", H5P_DEFAULT);
    const double negative = -1.0;
    ASSERT_GE(H5Awrite(a, H5T_NATIVE_DOUBLE, &negative), 0);
    H5Aclose(a);
    H5Oclose(front);
    H5Fclose(file);
  }
  try {
    ReadRuns(path, false);
    FAIL() << "no exception";
  } catch (const hdf5::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("front@hypervolume"));
  }
}

// A multi-objective run scalarised by weights (docs/interface.md §11): the optimiser minimised
// the weighted sum, which history/weighted_sum keeps row by row; f_best is its best, and the
// reader gives it back as each row's f, the objectives beside it.
TEST(RunFileTest, ScalarisedRunKeepsItsWeightsAndWeightedSum) {
  const auto path = FreshDir() / "ws.h5";
  RunRecord run = MakeRun("problem:zdt1", "lfopc", 1, 7);
  optimisers::Summary& s = run.summary;
  s.objective_names = {"f1", "f2"};
  s.weights = {0.25, 0.75};
  for (HistoryRow& r : s.history.rows) {
    r.objectives = {r.f, 2.0 * r.f};  // so the weighted sum is 1.75 f: the same best row
    if (r.ok) r.f = 0.25 * r.objectives[0] + 0.75 * r.objectives[1];
  }
  s.f_best = s.history.rows[6].f;  // the best feasible row, as in MakeRun
  s.front = optimisers::FrontOf(s.history, 0.0, {}, s.x_initial);
  WriteRuns(path, MakeMetadata(), std::vector<RunRecord>{run});
  {
    RawFile raw(path);
    EXPECT_THAT(raw.Shape("/runs/" + run.run_id + "/history/weighted_sum"), ElementsAre(7));
  }
  const optimisers::Summary back = ReadRuns(path).at(0).summary;
  EXPECT_THAT(back.weights, ElementsAre(0.25, 0.75));
  EXPECT_EQ(back.f_best, s.f_best);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(back.history.rows[i].f, s.history.rows[i].f) << i;
    EXPECT_EQ(back.history.rows[i].objectives, s.history.rows[i].objectives) << i;
  }
  // One front point: the objectives (f, 2 f) of the feasible rows lie on a line, so the lowest
  // dominates the others.
  EXPECT_EQ(back.front.f.size(), 1u);
  s.weights = {1.0};
  EXPECT_THROW(
      WriteRuns(path.parent_path() / "bad.h5", MakeMetadata(), std::vector<RunRecord>{run}),
      std::logic_error);
}

TEST(RunFileTest, HistoryRowsMustEqualNEvaluations) {
  const auto dir = FreshDir();
  RunRecord run = MakeRun("s", "lfopc", 1, 5);
  run.summary.n_evaluations = 6;
  try {
    WriteRuns(dir / "r.h5", MakeMetadata(), std::vector<RunRecord>{run});
    FAIL() << "no exception";
  } catch (const std::logic_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("n_evaluations is 6 but the history has 5 rows"));
  }
  run.summary.n_evaluations = 5;
  run.summary.history.rows[1].x.pop_back();
  EXPECT_THROW(WriteRuns(dir / "r.h5", MakeMetadata(), std::vector<RunRecord>{run}),
               std::logic_error);
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "a refused write leaves no file at all";
}

TEST(RunFileTest, RefusesBadAndDuplicateRunIds) {
  const auto dir = FreshDir();
  RunRecord run = MakeRun("s", "lfopc", 1, 1);
  run.run_id = "a/b";
  EXPECT_THROW(WriteRuns(dir / "r.h5", MakeMetadata(), std::vector<RunRecord>{run}),
               std::invalid_argument);
  const RunRecord same = MakeRun("s", "lfopc", 1, 1);
  EXPECT_THROW(WriteRuns(dir / "r.h5", MakeMetadata(), std::vector<RunRecord>{same, same}),
               std::invalid_argument);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(RunFileTest, ReaderChecksTheHistoryLength) {
  // A file whose n_evaluations attribute was changed after writing is refused on reading.
  const auto path = FreshDir() / "r.h5";
  const RunRecord run = MakeRun("s", "lfopc", 1, 4);
  WriteRuns(path, MakeMetadata(), std::vector<RunRecord>{run});
  {
    hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    // H5Aopen_by_name + H5Awrite fails in HDF5 1.10.8 ("can't locate open attribute"): open the
    // group first.
    hid_t group = H5Oopen(file, ("/runs/" + run.run_id).c_str(), H5P_DEFAULT);
    hid_t a = H5Aopen(group, "n_evaluations", H5P_DEFAULT);
    ASSERT_GE(a, 0);
    const long long wrong = 9;
    ASSERT_GE(H5Awrite(a, H5T_NATIVE_LLONG, &wrong), 0);
    H5Aclose(a);
    H5Oclose(group);
    H5Fclose(file);
  }
  EXPECT_THROW(ReadRuns(path), hdf5::Error);
  // The summaries alone are checked as strictly (compare and report read them; issue 10).
  EXPECT_THROW(ReadRuns(path, false), hdf5::Error);
}

TEST(RunFileTest, InstanceIsAnAttributeAndOneWhenAbsent) {
  const auto path = FreshDir() / "i.h5";
  RunRecord second = MakeRun("s", "lfopc", 1, 2);
  second.instance = 2;
  second.run_id = MakeRunId(second.study, second.case_name, second.optimiser, second.seed, 2);
  const RunRecord first = MakeRun("s", "lfopc", 1, 2);
  WriteRuns(path, MakeMetadata(), std::vector<RunRecord>{first, second});
  {
    RawFile raw(path);
    ASSERT_TRUE(raw.ok());
    EXPECT_EQ(raw.AttributeInt("/runs/" + second.run_id, "instance"), 2);
    EXPECT_EQ(raw.AttributeInt("/runs/" + first.run_id, "instance"), 1);
  }
  auto runs = ReadRuns(path);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].run_id, first.run_id);
  EXPECT_EQ(runs[1].run_id, first.run_id + "__i2");
  EXPECT_EQ(runs[0].instance, 1);
  EXPECT_EQ(runs[1].instance, 2);
  // A file written before instances has no attribute: its runs are instance 1.
  {
    hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    hid_t group = H5Oopen(file, ("/runs/" + second.run_id).c_str(), H5P_DEFAULT);
    ASSERT_GE(H5Adelete(group, "instance"), 0);
    H5Oclose(group);
    H5Fclose(file);
  }
  runs = ReadRuns(path);
  EXPECT_EQ(runs[1].instance, 1);
  // An instance below 1 is refused before the file exists.
  second.instance = 0;
  EXPECT_THROW(WriteRuns(FreshDir() / "bad.h5", MakeMetadata(), std::vector<RunRecord>{second}),
               std::invalid_argument);
}

TEST(RunFileTest, MergeJoinsTaskFiles) {
  const auto dir = FreshDir();
  std::filesystem::create_directories(dir / "tasks" / "sub");
  const RunRecord a = MakeRun("s", "lfopc", 1, 3);
  const RunRecord b = MakeRun("s", "dynamic-q", 1, 4);
  const RunRecord c = MakeRun("s", "nlopt:LN_BOBYQA", 2, 5);
  WriteRuns(dir / "tasks" / "a.h5", MakeMetadata("c1"), std::vector<RunRecord>{a});
  WriteRuns(dir / "tasks" / "sub" / "bc.h5", MakeMetadata("c2"), std::vector<RunRecord>{b, c});
  std::ofstream(dir / "tasks" / "notes.txt") << "not a result file";
  const std::vector<std::filesystem::path> inputs = RunFilesIn(dir / "tasks");
  ASSERT_EQ(inputs.size(), 2u);
  MergeRunFiles(inputs, dir / "merged.h5");

  const FileMetadata metadata = ReadRunsMetadata(dir / "merged.h5");
  EXPECT_EQ(metadata.git_commit, "mixed");
  const std::vector<RunRecord> runs = ReadRuns(dir / "merged.h5");
  ASSERT_EQ(runs.size(), 3u);
  std::vector<std::string> ids;
  for (const RunRecord& r : runs) ids.push_back(r.run_id);
  std::vector<std::string> expected = {a.run_id, b.run_id, c.run_id};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(ids, expected);
  for (const RunRecord& r : runs) {
    const RunRecord& original = r.run_id == a.run_id ? a : r.run_id == b.run_id ? b : c;
    EXPECT_EQ(r.summary.history.rows.size(), original.summary.history.rows.size());
    EXPECT_EQ(r.summary.f_best, original.summary.f_best);
    EXPECT_EQ(r.git_commit, r.run_id == a.run_id ? "c1" : "c2");  // provenance kept per run
  }
  RawFile raw(dir / "merged.h5");
  EXPECT_EQ(raw.AttributeInt("/", "merged_files"), 2);
}

TEST(RunFileTest, MergeRefusesDuplicateRunIds) {
  const auto dir = FreshDir();
  const RunRecord a = MakeRun("s", "lfopc", 1, 3);
  WriteRuns(dir / "one.h5", MakeMetadata(), std::vector<RunRecord>{a});
  WriteRuns(dir / "two.h5", MakeMetadata(), std::vector<RunRecord>{a});
  const std::vector<std::filesystem::path> inputs = {dir / "one.h5", dir / "two.h5"};
  try {
    MergeRunFiles(inputs, dir / "merged.h5");
    FAIL() << "no exception";
  } catch (const hdf5::Error& e) {
    EXPECT_EQ(e.file(), (dir / "two.h5").string());
    EXPECT_EQ(e.key(), "/runs/" + a.run_id);
    EXPECT_THAT(e.what(), HasSubstr("duplicate run id"));
    EXPECT_THAT(e.what(), HasSubstr((dir / "one.h5").string()));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "merged.h5"));
}

// h5py (Debian's python3-h5py) reads what we write: attributes as str, string datasets as bytes
// (str through .asstr()), numbers as numpy arrays of the right shape.
TEST(RunFileTest, H5pyReadsTheFile) {
  if (std::system("/usr/bin/python3 -c 'import h5py' >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "python3 with h5py is not available";
  }
  const auto dir = FreshDir();
  const RunRecord run = MakeRun("damper-dirt", "lfopc", 1, 7);
  WriteRuns(dir / "runs.h5", MakeMetadata(), std::vector<RunRecord>{run});
  const std::string script = R"PY(
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r") as h:
    assert h.attrs["schema_version"] == 1
    assert isinstance(h.attrs["git_commit"], str) and h.attrs["git_commit"] == "deadbeef"
    g = h["runs"][sys.argv[2]]
    assert g.attrs["study"] == "damper-dirt", g.attrs["study"]
    assert g.attrs["status"] == "x_tolerance"
    assert g.attrs["n_evaluations"] == 7 and g.attrs["seed"] == 1
    assert list(g["variable_names"].asstr()[:]) == ["damper_bump", "spring_scale"]
    assert g["x_best"][:].tolist() == g["history"]["x"][6].tolist()
    assert np.isinf(g["upper"][1])
    hist = g["history"]
    assert hist["x"].shape == (7, 2) and hist["x"].dtype == np.float64
    assert hist["x"][3, 1] == 1.0 + 0.06
    kinds = hist["kind"].asstr()[:].tolist()
    assert kinds[:3] == ["value", "gradient_probe", "gradient_base"], kinds
    assert list(hist["criteria"].attrs["names"]) == ["wk_rms_driver_acceleration", "max_tyre_force"]
    assert hist["ok"][:].tolist() == [1, 1, 0, 1, 1, 1, 1]
    assert dict(g["options"].attrs) == {"delta": "0.5", "max_step": "0.1"}
print("ok")
)PY";
  const auto script_path = dir / "check.py";
  std::ofstream(script_path) << script;
  const std::string command = "/usr/bin/python3 " + script_path.string() + " " +
                              (dir / "runs.h5").string() + " '" + run.run_id + "' > " +
                              (dir / "out.txt").string() + " 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream out(dir / "out.txt");
  const std::string text((std::istreambuf_iterator<char>(out)), {});
  EXPECT_EQ(status, 0) << text;
  EXPECT_EQ(text, "ok\n");
}

}  // namespace
}  // namespace vsopt::results
