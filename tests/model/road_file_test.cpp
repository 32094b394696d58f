// Road files (docs/interface.md §3): the shipped cases load, and bad input is refused with an
// InputError naming the file and the key.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "model/road_file.hpp"
#include "model/road_generators.hpp"

namespace vsopt::model {
namespace {

const std::filesystem::path kRoads = std::filesystem::path(VSOPT_SOURCE_DIR) / "model" / "roads";

TEST(RoadFileTest, ShippedDirtRoadIsTheSeedOneDirtRoad) {
  const RoadProfile road = LoadRoad(kRoads / "dirt_road.toml");
  EXPECT_EQ(road.heights_m(), MakeDirtRoad(DirtRoadSpec{}).heights_m());
  EXPECT_NEAR(road.end_m(), 1000.0, 1e-9);
  EXPECT_FALSE(road.description().empty());
}

TEST(RoadFileTest, ShippedObstacles) {
  const RoadProfile ditch = LoadRoad(kRoads / "ditch_bump.toml");
  EXPECT_NEAR(ditch.Height(20.75), -0.2, 1e-12);
  EXPECT_EQ(ditch.Height(19.9), 0.0);
  EXPECT_NEAR(ditch.Height(21.6), 0.0, 1e-15);
  EXPECT_NEAR(ditch.end_m(), 51.5, 1e-9);
  const RoadProfile bump = LoadRoad(kRoads / "half_round_bump.toml");
  EXPECT_NEAR(bump.Height(20.2), 0.2, 1e-12);
  EXPECT_EQ(bump.Height(19.99), 0.0);
  EXPECT_NEAR(bump.end_m(), 50.4, 1e-9);
}

// A seed given to LoadRoad replaces a random road's own (docs/interface.md §10: case seeds and
// instances): the generator with that seed; roads that are not random ignore it.
TEST(RoadFileTest, AGivenSeedReplacesTheFilesAndRoadSeedReadsIt) {
  EXPECT_EQ(RoadSeed(kRoads / "dirt_road.toml"), std::optional<std::uint64_t>(1));
  EXPECT_EQ(RoadSeed(kRoads / "belgian_paving.toml"), std::optional<std::uint64_t>(1));
  EXPECT_EQ(RoadSeed(kRoads / "ditch_bump.toml"), std::nullopt);
  EXPECT_EQ(RoadSeed(kRoads / "example_table.toml"), std::nullopt);
  DirtRoadSpec dirt;
  dirt.seed = 7;
  EXPECT_EQ(LoadRoad(kRoads / "dirt_road.toml", 7).heights_m(), MakeDirtRoad(dirt).heights_m());
  EXPECT_EQ(LoadRoad(kRoads / "dirt_road.toml", 1).heights_m(),
            LoadRoad(kRoads / "dirt_road.toml").heights_m());
  BelgianPavingSpec paving;
  paving.seed = 3;
  EXPECT_EQ(LoadRoad(kRoads / "belgian_paving.toml", 3).heights_m(),
            MakeBelgianPaving(paving).heights_m());
  EXPECT_EQ(LoadRoad(kRoads / "ditch_bump.toml", 5).heights_m(),
            LoadRoad(kRoads / "ditch_bump.toml").heights_m());
  // An ISO 8608 road file with its own seed 4: the file's seed, or the given one.
  const std::string iso = "type = \"iso8608\"\nclass = \"C\"\nlength = 100.0\nseed = 4\n";
  Iso8608Spec spec;
  spec.gd_n0_m3 = Iso8608ClassGdN0('C');
  spec.length_m = 100.0;
  spec.seed = 4;
  EXPECT_EQ(ParseRoad(iso, "iso.toml", kRoads).heights_m(), MakeIso8608(spec).heights_m());
  spec.seed = 9;
  EXPECT_EQ(ParseRoad(iso, "iso.toml", kRoads, 9).heights_m(), MakeIso8608(spec).heights_m());
}

TEST(RoadFileTest, ShippedBelgianPaving) {
  const RoadProfile road = LoadRoad(kRoads / "belgian_paving.toml");
  EXPECT_EQ(road.heights_m(), MakeBelgianPaving(BelgianPavingSpec{}).heights_m());
  EXPECT_DOUBLE_EQ(road.spacing_m(), 0.005);
  EXPECT_NEAR(road.end_m(), 500.0, 1e-9);
}

TEST(RoadFileTest, ShippedExampleTableIsReadRelativeToTheRoadFile) {
  const RoadProfile road = LoadRoad(kRoads / "example_table.toml");
  // example_table.csv: a 0.1 m plateau from 1.5 to 2.5 m with 0.5 m ramps, a 0.05 m dip at
  // 5.25 m, 10 m lead-in.
  EXPECT_EQ(road.Height(5.0), 0.0);
  EXPECT_NEAR(road.Height(11.0), 0.0, 1e-12);
  EXPECT_NEAR(road.Height(11.25), 0.05, 1e-12);
  EXPECT_NEAR(road.Height(12.0), 0.1, 1e-12);
  EXPECT_NEAR(road.Height(12.75), 0.05, 1e-12);
  EXPECT_NEAR(road.Height(15.25), -0.05, 1e-12);
  EXPECT_NEAR(road.Height(15.125), -0.025, 1e-12);
  EXPECT_NEAR(road.Height(25.0), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(road.spacing_m(), 0.25);  // the smallest point spacing
  EXPECT_GE(road.end_m(), 38.0 - 1e-9);
}

TEST(RoadFileTest, Iso8608KeysReachTheGenerator) {
  const RoadProfile road = ParseRoad(R"(
type = "iso8608"
class = "C"
waviness = 2.5
length = 100
seed = 7
n_min = 0.05
n_max = 5.0
lead_in = 3.0
spacing = 0.02
)",
                                     "road.toml", ".");
  Iso8608Spec spec;
  spec.gd_n0_m3 = 256e-6;
  spec.waviness = 2.5;
  spec.length_m = 100.0;
  spec.seed = 7;
  spec.n_min = 0.05;
  spec.n_max = 5.0;
  spec.lead_in_m = 3.0;
  spec.spacing_m = 0.02;
  EXPECT_EQ(road.heights_m(), MakeIso8608(spec).heights_m());
  const RoadProfile by_gd =
      ParseRoad("type = \"iso8608\"\ngd_n0 = 256e-6\nlength = 100\nseed = 7\n", "r.toml", ".");
  const RoadProfile by_class =
      ParseRoad("type = \"iso8608\"\nclass = \"C\"\nlength = 100\nseed = 7\n", "r.toml", ".");
  EXPECT_EQ(by_gd.heights_m(), by_class.heights_m());
}

// A directory of its own for the CSV cases.
class RoadFileRefusalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("vsopt_road_file_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  void WriteCsv(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }

  // Expects ParseRoad to refuse `toml` with an InputError naming "road.toml" and `key`, whose
  // message contains `words`.
  void ExpectRefused(const std::string& toml, const std::string& key, const std::string& words) {
    try {
      ParseRoad(toml, "road.toml", dir_);
      ADD_FAILURE() << "accepted:\n" << toml;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "road.toml");
      EXPECT_EQ(e.key(), key) << e.what();
      const std::string what = e.what();
      EXPECT_NE(what.find("road.toml"), std::string::npos) << what;
      EXPECT_NE(what.find(key), std::string::npos) << what;
      EXPECT_NE(what.find(words), std::string::npos) << what;
    }
  }

  std::filesystem::path dir_;
};

TEST_F(RoadFileRefusalTest, MissingType) { ExpectRefused("length = 10.0\n", "type", "missing"); }

TEST_F(RoadFileRefusalTest, UnknownTypeListsTheKnownOnes) {
  ExpectRefused("type = \"cobbles\"\n", "type",
                "iso8608, dirt_road, belgian_paving, ditch, half_round, table");
}

TEST_F(RoadFileRefusalTest, TypeOfWrongType) { ExpectRefused("type = 3\n", "type", "string"); }

TEST_F(RoadFileRefusalTest, MissingClass) {
  ExpectRefused("type = \"iso8608\"\nlength = 100.0\n", "class", "missing");
}

TEST_F(RoadFileRefusalTest, MissingDitchDepth) {
  ExpectRefused("type = \"ditch\"\nlength = 1.5\n", "depth", "missing");
}

TEST_F(RoadFileRefusalTest, MissingHalfRoundHeight) {
  ExpectRefused("type = \"half_round\"\n", "height", "missing");
}

TEST_F(RoadFileRefusalTest, MissingTableFile) {
  ExpectRefused("type = \"table\"\n", "file", "missing");
}

TEST_F(RoadFileRefusalTest, LengthOfWrongType) {
  ExpectRefused("type = \"dirt_road\"\nlength = \"long\"\n", "length", "number");
}

TEST_F(RoadFileRefusalTest, SeedNotAnInteger) {
  ExpectRefused("type = \"dirt_road\"\nseed = 1.5\n", "seed", "integer");
}

TEST_F(RoadFileRefusalTest, NegativeSeed) {
  ExpectRefused("type = \"dirt_road\"\nseed = -1\n", "seed", ">= 0");
}

TEST_F(RoadFileRefusalTest, NanLength) {
  ExpectRefused("type = \"iso8608\"\nclass = \"B\"\nlength = nan\n", "length", "finite");
}

TEST_F(RoadFileRefusalTest, NegativeDepth) {
  ExpectRefused("type = \"ditch\"\ndepth = -0.2\nlength = 1.5\n", "depth", "> 0");
}

TEST_F(RoadFileRefusalTest, NegativeSpacing) {
  ExpectRefused("type = \"half_round\"\nheight = 0.2\nspacing = -0.002\n", "spacing", "> 0");
}

TEST_F(RoadFileRefusalTest, NegativeLeadIn) {
  ExpectRefused("type = \"ditch\"\ndepth = 0.2\nlength = 1.5\nlead_in = -1.0\n", "lead_in", ">= 0");
}

TEST_F(RoadFileRefusalTest, NegativeRunOut) {
  ExpectRefused("type = \"half_round\"\nheight = 0.2\nrun_out = -5\n", "run_out", ">= 0");
}

TEST_F(RoadFileRefusalTest, UnknownClassLetter) {
  ExpectRefused("type = \"iso8608\"\nclass = \"J\"\n", "class", "A, B, C, D, E, F, G, H");
}

TEST_F(RoadFileRefusalTest, ClassAndGdBoth) {
  ExpectRefused("type = \"iso8608\"\nclass = \"C\"\ngd_n0 = 256e-6\n", "gd_n0", "not both");
}

TEST_F(RoadFileRefusalTest, BandInverted) {
  ExpectRefused("type = \"iso8608\"\nclass = \"C\"\nn_min = 2.0\nn_max = 1.0\n", "n_min",
                "below n_max");
}

TEST_F(RoadFileRefusalTest, SpacingTooCoarseForNMax) {
  ExpectRefused("type = \"iso8608\"\nclass = \"C\"\nspacing = 0.06\n", "spacing", "aliasing");
}

TEST_F(RoadFileRefusalTest, TooManySamples) {
  ExpectRefused("type = \"dirt_road\"\nlength = 1e7\n", "length", "samples");
}

TEST_F(RoadFileRefusalTest, UnknownKeyIsATypo) {
  ExpectRefused("type = \"dirt_road\"\nlenght = 500.0\n", "lenght", "unknown key");
}

TEST_F(RoadFileRefusalTest, KeyOfAnotherType) {
  ExpectRefused("type = \"half_round\"\nheight = 0.2\ndepth = 0.1\n", "depth", "unknown key");
}

TEST_F(RoadFileRefusalTest, PavingJitterSwallowsTheSett) {
  ExpectRefused("type = \"belgian_paving\"\npitch = 0.05\npitch_jitter = 0.04\n", "pitch_jitter",
                "joint_width");
}

TEST_F(RoadFileRefusalTest, SyntaxError) {
  ExpectRefused("type = \"ditch\n", "line 1, column 14", "TOML syntax error: ");
}

// Each kind of refusal of the one reader (model/toml_reader.hpp), in the form of every input file.
TEST_F(RoadFileRefusalTest, EveryKindOfRefusalNamesTheKey) {
  ExpectRefused("type = \"ditch\"\ndepth = 0.2\n", "length", "missing");
  ExpectRefused("type = \"ditch\"\ndepth = 0.2\nlength = [1]\n", "length",
                "must be a number, got an array");
  ExpectRefused("type = \"ditch\"\ndepth = 0.2\nlength = 1.5\nspacing = 0\n", "spacing",
                "must be > 0, got 0");
  ExpectRefused("type = \"ditch\"\ndepth = 0.2\nlength = 1.5\nrunout = 1\n", "runout",
                "unknown key (known: type, depth, length, lead_in, run_out, spacing)");
  ExpectRefused("type = \"iso8608\"\nclass = \"C\"\nseed = 2.0\n", "seed",
                "must be an integer, got a float");
}

TEST_F(RoadFileRefusalTest, CsvMissing) {
  ExpectRefused("type = \"table\"\nfile = \"absent.csv\"\n", "file", "absent.csv");
}

TEST_F(RoadFileRefusalTest, CsvBadHeader) {
  WriteCsv("bad_header.csv", "x,z\n0,0\n1,0\n");
  ExpectRefused("type = \"table\"\nfile = \"bad_header.csv\"\n", "file",
                "bad_header.csv' line 1: the header must be 'distance_m,height_m'");
}

TEST_F(RoadFileRefusalTest, CsvDistanceNotIncreasingNamesTheLine) {
  WriteCsv("back.csv", "distance_m,height_m\n0,0\n1,0.1\n1,0.2\n2,0\n");
  ExpectRefused("type = \"table\"\nfile = \"back.csv\"\n", "file",
                "back.csv' line 4: distance must be strictly increasing");
}

TEST_F(RoadFileRefusalTest, CsvNotANumberNamesTheLine) {
  WriteCsv("word.csv", "distance_m,height_m\n0,0\n1,high\n");
  ExpectRefused("type = \"table\"\nfile = \"word.csv\"\n", "file", "word.csv' line 3");
}

TEST_F(RoadFileRefusalTest, CsvOnePoint) {
  WriteCsv("one.csv", "distance_m,height_m\n0,0\n");
  ExpectRefused("type = \"table\"\nfile = \"one.csv\"\n", "file", "at least two points");
}

TEST_F(RoadFileRefusalTest, CsvGoodTableIsAccepted) {
  WriteCsv("good.csv", "distance_m,height_m\r\n0,0.5\r\n0.5,0.6\r\n\r\n1.0,0.5\r\n");
  const RoadProfile road =
      ParseRoad("type = \"table\"\nfile = \"good.csv\"\nlead_in = 2.0\n", "road.toml", dir_);
  EXPECT_NEAR(road.Height(2.5), 0.1, 1e-12);
  EXPECT_NEAR(road.Height(2.25), 0.05, 1e-12);
  EXPECT_NEAR(road.Height(1.0), 0.0, 1e-12);
}

// A CSV saved by an editor that writes a UTF-8 byte-order mark reads as the same table.
TEST_F(RoadFileRefusalTest, CsvWithAByteOrderMarkIsTheSameTable) {
  const std::string rows = "distance_m,height_m\n0,0.5\n0.5,0.6\n1.0,0.5\n";
  WriteCsv("plain.csv", rows);
  WriteCsv("bom.csv", "\xEF\xBB\xBF" + rows);
  const RoadProfile plain = ParseRoad("type = \"table\"\nfile = \"plain.csv\"\n", "r.toml", dir_);
  const RoadProfile bom = ParseRoad("type = \"table\"\nfile = \"bom.csv\"\n", "r.toml", dir_);
  EXPECT_EQ(plain.heights_m(), bom.heights_m());
  EXPECT_EQ(plain.spacing_m(), bom.spacing_m());
}

// Too many samples name the key to change: the longest part, or the spacing given finer than the
// type's default; a road of the same length at the default spacing is accepted.
TEST_F(RoadFileRefusalTest, TooManySamplesNameTheKeyToChange) {
  ExpectRefused("type = \"half_round\"\nheight = 0.2\nlead_in = 1e9\n", "lead_in", "samples");
  ExpectRefused("type = \"ditch\"\ndepth = 0.2\nlength = 1.5\nrun_out = 1e9\n", "run_out",
                "samples");
  ExpectRefused("type = \"iso8608\"\nclass = \"C\"\nlead_in = 1e9\n", "lead_in", "samples");
  ExpectRefused("type = \"ditch\"\ndepth = 0.2\nlength = 1.5\nspacing = 1e-9\n", "spacing",
                "samples");
  WriteCsv("t.csv", "distance_m,height_m\n0,0\n1,0.1\n");
  ExpectRefused("type = \"table\"\nfile = \"t.csv\"\nlead_in = 1e9\n", "lead_in", "samples");
  // 10^7 samples exactly at the default 2 mm: 20 km in all.
  EXPECT_NO_THROW(
      ParseRoad("type = \"ditch\"\ndepth = 0.2\nlength = 1.5\nlead_in = 9998.5\n"
                "run_out = 10000.0\n",
                "road.toml", dir_));
}

TEST_F(RoadFileRefusalTest, CsvThatIsNotARegularFileIsRefusedAsSuch) {
  std::filesystem::create_directories(dir_ / "folder.csv");
  ExpectRefused("type = \"table\"\nfile = \"folder.csv\"\n", "file", "is a directory");
  WriteCsv("utf16.csv", std::string("\xFF\xFE", 2) + "d\0");
  ExpectRefused("type = \"table\"\nfile = \"utf16.csv\"\n", "file", "UTF-16");
}

TEST(RoadFileTest, LoadRoadNamesAMissingFile) {
  try {
    LoadRoad("/nonexistent/road.toml");
    ADD_FAILURE() << "accepted a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/road.toml");
    EXPECT_EQ(e.key(), "(file)");
    EXPECT_EQ(e.reason(), "the road file does not exist");
  }
}

}  // namespace
}  // namespace vsopt::model
