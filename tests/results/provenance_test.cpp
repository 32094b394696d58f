// The provenance of a run (results/provenance.hpp): SHA-256 against the FIPS 180-2 examples and
// coreutils' sha256sum, and the inputs group written and read back.
#include "results/provenance.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "results/run_file.hpp"
#include "tests/results/raw_hdf5.hpp"

namespace vsopt::results {
namespace {

// FIPS 180-2, appendix B (SHA-256 examples) and the empty message.
TEST(Provenance, Sha256OfTheStandardsExamples) {
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

// A shipped vehicle file: its digest as coreutils' sha256sum computes it, its text unchanged.
TEST(Provenance, RecordInputAgreesWithSha256sum) {
  const std::string file = std::string(VSOPT_SOURCE_DIR) + "/model/vehicles/car.toml";
  const InputFile input = RecordInput("vehicle", file);
  FILE* pipe = ::popen(("sha256sum '" + file + "'").c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::array<char, 65> digest{};
  ASSERT_EQ(std::fread(digest.data(), 1, 64, pipe), 64u);
  ::pclose(pipe);
  EXPECT_EQ(input.sha256, std::string(digest.data()));
  std::ifstream in(file, std::ios::binary);
  EXPECT_EQ(input.text, std::string(std::istreambuf_iterator<char>(in), {}));
  EXPECT_EQ(input.role, "vehicle");
  EXPECT_THROW(RecordInput("road", "/nonexistent/road.toml"), std::runtime_error);
}

TEST(Provenance, TheInputsGroupIsWrittenAndReadBack) {
  const auto dir = testing::FreshDir();
  RunRecord run;
  run.study = "problem:hs071";
  run.optimiser = "lfopc";
  run.seed = 1;
  run.run_id = MakeRunId(run.study, "", run.optimiser, run.seed);
  run.summary.optimiser = "lfopc";
  run.summary.f_best = std::numeric_limits<double>::quiet_NaN();
  run.summary.n_evaluations = 0;
  run.summary.n_failed_evaluations = 0;
  run.command_line = "vsopt optimise --problem hs071 --out 'a b.h5'";
  run.inputs = {{"study", "s.toml", Sha256Hex("x"), "x"}, {"road", "r.toml", Sha256Hex(""), ""}};
  WriteRuns(dir / "r.h5", {}, std::vector<RunRecord>{run});
  const RunRecord back = ReadRuns(dir / "r.h5").at(0);
  EXPECT_EQ(back.command_line, run.command_line);
  ASSERT_EQ(back.inputs.size(), 2u);
  EXPECT_EQ(back.inputs[0].sha256, Sha256Hex("x"));
  EXPECT_EQ(back.inputs[1].role, "road");
  EXPECT_EQ(back.inputs[1].text, "");
  // A run without provenance (a file written before it existed) has no inputs group.
  run.command_line.clear();
  run.inputs.clear();
  WriteRuns(dir / "old.h5", {}, std::vector<RunRecord>{run});
  EXPECT_TRUE(ReadRuns(dir / "old.h5").at(0).inputs.empty());
}

// A refused run of hs071 (no history), the smallest valid run, with its provenance filled.
RunRecord ProvenanceRun() {
  RunRecord run;
  run.study = "problem:hs071";
  run.optimiser = "lfopc";
  run.seed = 3;
  run.instance = 1;
  run.run_id = MakeRunId(run.study, "", run.optimiser, run.seed);
  run.summary.optimiser = "lfopc";
  run.summary.status = optimisers::Termination::kRefused;
  run.summary.f_best = std::numeric_limits<double>::quiet_NaN();
  run.summary.n_evaluations = 0;
  run.summary.n_failed_evaluations = 0;
  run.summary.variable_names = {"x1", "x2", "x3", "x4"};
  run.summary.lower = run.summary.upper = run.summary.x_initial = {1, 1, 1, 1};
  run.summary.budget = 250;
  run.summary.settings = {{"harness.fd_scheme", "central"}, {"stop.max_time_s", "60"}};
  run.command_line = "vsopt suite --suite ci.toml --out x";
  run.inputs = {
      {"suite", "/b/ci.toml", Sha256Hex("name = \"ci\"\n"), "name = \"ci\"\n"},
      {"road_table", "/b/t.csv", Sha256Hex("distance_m,height_m\n"), "distance_m,height_m\n"}};
  run.known_optimum = optimisers::KnownOptimum{
      17.0140173, {1.0, 4.743, 3.82115, 1.37941}, "Hock and Schittkowski (1981), problem 71", {}};
  run.suite.name = "ci";
  run.suite.budget = 100;
  run.suite.seeds = {1, 2};
  run.suite.instances = {1};
  run.suite.studies = {"problem:hs071"};
  run.suite.optimisers = {"lfopc", "ipopt"};
  run.suite.settings = {"lfopc.delta=0.5", "harness.threads=1"};
  run.suite.task_study = "problem:hs071";
  run.suite.task_optimiser = "lfopc";
  run.suite.task_seed = 3;
  run.suite.task_instance = 1;
  run.suite.task_settings = {"lfopc.delta=0.5", "harness.threads=1"};
  return run;
}

TEST(Provenance, BudgetSettingsKnownOptimumAndSuiteAreWrittenAndReadBack) {
  const auto dir = testing::FreshDir();
  const RunRecord run = ProvenanceRun();
  WriteRuns(dir / "p.h5", {}, std::vector<RunRecord>{run});
  // The layout, read with the raw C API.
  {
    const testing::RawFile raw(dir / "p.h5");
    const std::string g = "/runs/" + run.run_id;
    EXPECT_EQ(raw.AttributeInt(g, "budget"), 250);
    EXPECT_EQ(raw.AttributeClass(g + "/settings", "harness.fd_scheme"), H5T_STRING);
    EXPECT_EQ(raw.AttributeDouble(g + "/known_optimum", "f"), 17.0140173);
    EXPECT_EQ(raw.Doubles(g + "/known_optimum/x"), run.known_optimum->x);
    EXPECT_EQ(raw.AttributeInt(g + "/suite", "budget"), 100);
    EXPECT_EQ(raw.AttributeInt(g + "/suite", "task_seed"), 3);
    EXPECT_EQ(raw.DatasetClass(g + "/suite/settings"), H5T_STRING);
  }
  const RunRecord back = ReadRuns(dir / "p.h5").at(0);
  EXPECT_EQ(back.summary.budget, 250);
  EXPECT_EQ(back.summary.settings, run.summary.settings);
  ASSERT_TRUE(back.known_optimum.has_value());
  EXPECT_EQ(back.known_optimum->f, run.known_optimum->f);
  EXPECT_EQ(back.known_optimum->x, run.known_optimum->x);
  EXPECT_EQ(back.known_optimum->source, run.known_optimum->source);
  EXPECT_EQ(back.suite, run.suite);
  ASSERT_EQ(back.inputs.size(), 2u);
  EXPECT_EQ(back.inputs[1].role, "road_table");

  // A file written before these existed: budget -1, nothing else.
  RunRecord old = run;
  old.summary.budget = -1;
  old.summary.settings.clear();
  old.known_optimum.reset();
  old.suite = {};
  old.inputs.clear();
  WriteRuns(dir / "old.h5", {}, std::vector<RunRecord>{old});
  const RunRecord old_back = ReadRuns(dir / "old.h5").at(0);
  EXPECT_EQ(old_back.summary.budget, -1);
  EXPECT_TRUE(old_back.summary.settings.empty());
  EXPECT_FALSE(old_back.known_optimum.has_value());
  EXPECT_TRUE(old_back.suite.empty());
}

// Each defect of the provenance is refused on read, naming the object and the reason (a negative
// budget, which the writer cannot write, is a case of the hostile corpus: tests/hostile/result).
TEST(Provenance, DefectiveProvenanceIsRefusedOnRead) {
  const auto dir = testing::FreshDir();
  struct Case {
    std::string name;
    void (*edit)(RunRecord&);
    std::string object, reason;
  };
  const Case cases[] = {
      {"setting", [](RunRecord& r) { r.summary.settings.emplace_back("lfopc.delta", "1"); },
       "/settings@lfopc.delta", "not a harness. or stop. setting"},
      {"sha", [](RunRecord& r) { r.inputs[1].text += "0,0\n"; }, "/inputs/sha256",
       "entry 1 (road_table /b/t.csv) is not the SHA-256 of its text"},
      {"known_x", [](RunRecord& r) { r.known_optimum->x.pop_back(); }, "/known_optimum/x",
       "has 3 values for the 4 variable_names"},
      {"suite_file", [](RunRecord& r) { r.inputs.erase(r.inputs.begin()); }, "/inputs",
       "hold no suite file"},
      {"suite_budget", [](RunRecord& r) { r.suite.budget = 0; }, "/suite@budget", "not >= 1"},
  };
  for (const Case& c : cases) {
    RunRecord run = ProvenanceRun();
    c.edit(run);
    const auto file = dir / (c.name + ".h5");
    WriteRuns(file, {}, std::vector<RunRecord>{run});
    try {
      ReadRuns(file, false);
      ADD_FAILURE() << c.name << ": read without complaint";
    } catch (const hdf5::Error& e) {
      EXPECT_EQ(e.key(), "/runs/" + run.run_id + c.object) << c.name;
      EXPECT_NE(std::string(e.reason()).find(c.reason), std::string::npos)
          << c.name << ": " << e.what();
    }
    // merge refuses it too, and writes nothing.
    const std::vector<std::filesystem::path> inputs{file};
    EXPECT_THROW(MergeRunFiles(inputs, dir / (c.name + "_merged.h5")), hdf5::Error) << c.name;
    EXPECT_FALSE(std::filesystem::exists(dir / (c.name + "_merged.h5"))) << c.name;
  }
}

}  // namespace
}  // namespace vsopt::results
