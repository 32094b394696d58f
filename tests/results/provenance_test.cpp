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

}  // namespace
}  // namespace vsopt::results
