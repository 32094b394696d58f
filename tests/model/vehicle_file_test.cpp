#include "model/vehicle_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "model_test_util.hpp"

namespace vsopt::model {
namespace {

const std::string kFile = "test_vehicle.toml";

// A valid two-axle vehicle; each test breaks one thing in it.
const std::string kValid = R"(
name = "test"
[body]
mass = 1500.0
pitch_inertia = 1800
[driver]
x = 0.5
[[axles]]
x = 1.2
unsprung_mass = 80.0
[axles.spring]
compression = [0.0, 0.1]
force = [0.0, 4.0e3]
[axles.damper]
velocity = [-1.0, 1.0]
force = [-3.0e3, 3.0e3]
[axles.tyre]
deflection = [0.0, 0.1]
force = [0.0, 40.0e3]
model = "point"
[[axles]]
x = -1.0
unsprung_mass = 70.0
[axles.spring]
compression = [0.0, 0.1, 0.2]
force = [0.0, 3.0e3, 7.0e3]
[axles.damper]
velocity = [-1.0, 1.0]
force = [-2.5e3, 2.5e3]
[axles.tyre]
deflection = [0.0, 0.1]
force = [0.0, 35.0e3]
model = "disc"
radius = 0.3
[axles.arm]
length = 0.5
pivot_height = 0.1
)";

// kValid with the first occurrence of `from` after `after` replaced by `to`.
std::string Edit(const std::string& from, const std::string& to, const std::string& after = "") {
  std::string text = kValid;
  const auto start = after.empty() ? 0 : text.find(after);
  const auto at = text.find(from, start);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

void ExpectRefused(const std::string& text, const std::string& key, const std::string& reason) {
  try {
    ParseVehicle(text, kFile);
    ADD_FAILURE() << "accepted; expected " << key << ": " << reason;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kFile);
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_THAT(e.reason(), ::testing::HasSubstr(reason)) << e.what();
    EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr(kFile + ": " + key));
  }
}

TEST(VehicleFile, ReadsTheValidFile) {
  const Vehicle v = ParseVehicle(kValid, kFile);
  EXPECT_EQ(v.name, "test");
  EXPECT_DOUBLE_EQ(v.pitch_inertia_kg_m2, 1800.0);  // an integer is a number too
  ASSERT_EQ(v.axles.size(), 2u);
  EXPECT_DOUBLE_EQ(v.axles[1].spring(0.15), 5.0e3);
  EXPECT_EQ(v.axles[0].tyre.model, TyreModel::kPoint);
  EXPECT_EQ(v.axles[1].tyre.model, TyreModel::kDisc);
  EXPECT_DOUBLE_EQ(v.axles[1].tyre.radius_m, 0.3);
  ASSERT_TRUE(v.axles[1].arm.has_value());
  EXPECT_DOUBLE_EQ(v.axles[1].arm->pivot_height_m, 0.1);
  EXPECT_FALSE(v.axles[0].arm.has_value());
  EXPECT_FALSE(v.axles[0].bump_stop.has_value());
}

TEST(VehicleFile, ReadsEveryShippedVehicle) {
  for (const char* name : {"apc6x6", "utility4x4", "truck8x8", "car", "linear_2axle"}) {
    const Vehicle v = testing::Shipped(name);
    EXPECT_EQ(v.name, name);
    EXPECT_FALSE(Problem(v).has_value());
  }
  const Vehicle apc = testing::Shipped("apc6x6");
  EXPECT_EQ(apc.axles.size(), 3u);
  EXPECT_DOUBLE_EQ(apc.axles[2].bump_stop->y().back(), 520e3);
}

void ExpectSameCurve(const Characteristic& a, const Characteristic& b, const std::string& what) {
  EXPECT_EQ(a.x(), b.x()) << what;
  EXPECT_EQ(a.y(), b.y()) << what;
}

// Written and read back, a vehicle is the same bit for bit: every shipped one, and one whose
// numbers have no short decimal form (scaled by 1/3, as a study's design would be).
TEST(VehicleFile, WrittenVehiclesReadBackTheSame) {
  std::vector<Vehicle> vehicles;
  for (const char* name : {"apc6x6", "utility4x4", "truck8x8", "car", "linear_2axle"}) {
    vehicles.push_back(testing::Shipped(name));
  }
  Vehicle odd = testing::Shipped("apc6x6");
  odd.name = "apc6x6 \"odd\" \\ design";
  odd.axles[1].damper = Characteristic(odd.axles[1].damper.x(), [&] {
    std::vector<double> y = odd.axles[1].damper.y();
    for (double& f : y) f /= 3.0;
    return y;
  }());
  odd.axles[2].tyre.damping_n_s_per_m = 1234.5678901234567;
  odd.body_mass_kg = 13600.0 + 1.0 / 7.0;
  vehicles.push_back(odd);

  for (const Vehicle& v : vehicles) {
    SCOPED_TRACE(v.name);
    const std::string text = FormatVehicle(v, "written by a test\nsecond line");
    EXPECT_EQ(text.rfind("# written by a test\n# second line\n", 0), 0u) << text;
    const Vehicle r = ParseVehicle(text, "written.toml");
    EXPECT_EQ(r.name, v.name);
    EXPECT_EQ(r.description, v.description);
    EXPECT_EQ(r.body_mass_kg, v.body_mass_kg);
    EXPECT_EQ(r.pitch_inertia_kg_m2, v.pitch_inertia_kg_m2);
    EXPECT_EQ(r.driver_x_m, v.driver_x_m);
    ASSERT_EQ(r.axles.size(), v.axles.size());
    for (std::size_t k = 0; k < v.axles.size(); ++k) {
      const Axle &a = v.axles[k], &b = r.axles[k];
      const std::string axle = "axle " + std::to_string(k + 1);
      EXPECT_EQ(b.x_m, a.x_m) << axle;
      EXPECT_EQ(b.unsprung_mass_kg, a.unsprung_mass_kg) << axle;
      ExpectSameCurve(a.spring, b.spring, axle + " spring");
      ExpectSameCurve(a.damper, b.damper, axle + " damper");
      ExpectSameCurve(a.tyre.force, b.tyre.force, axle + " tyre");
      ASSERT_EQ(a.bump_stop.has_value(), b.bump_stop.has_value()) << axle;
      if (a.bump_stop) ExpectSameCurve(*a.bump_stop, *b.bump_stop, axle + " bump stop");
      EXPECT_EQ(b.tyre.model, a.tyre.model) << axle;
      EXPECT_EQ(b.tyre.radius_m, a.tyre.radius_m) << axle;
      EXPECT_EQ(b.tyre.damping_n_s_per_m, a.tyre.damping_n_s_per_m) << axle;
      ASSERT_EQ(a.arm.has_value(), b.arm.has_value()) << axle;
      if (a.arm) {
        EXPECT_EQ(b.arm->length_m, a.arm->length_m) << axle;
        EXPECT_EQ(b.arm->pivot_height_m, a.arm->pivot_height_m) << axle;
      }
    }
  }
}

TEST(VehicleFile, WriteVehicleNamesAFileItCannotWrite) {
  try {
    WriteVehicle("/nonexistent-folder/v.toml", testing::Shipped("car"));
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("/nonexistent-folder/v.toml"));
  }
}

TEST(VehicleFile, MissingKey) {
  ExpectRefused(Edit("mass = 1500.0\n", ""), "body.mass", "missing");
}
TEST(VehicleFile, MissingTable) {
  ExpectRefused(Edit("[axles.damper]\nvelocity = [-1.0, 1.0]\nforce = [-3.0e3, 3.0e3]\n", ""),
                "axles[1].damper", "missing");
}
TEST(VehicleFile, WrongType) {
  ExpectRefused(Edit("mass = 1500.0", "mass = \"heavy\""), "body.mass", "must be a number");
}
TEST(VehicleFile, WrongTypeInArray) {
  ExpectRefused(Edit("force = [0.0, 4.0e3]", "force = [0.0, \"4\"]"), "axles[1].spring.force[2]",
                "must be a number, got a string");
}
TEST(VehicleFile, NonIncreasingBreakpoints) {
  ExpectRefused(Edit("compression = [0.0, 0.1, 0.2]", "compression = [0.0, 0.2, 0.2]"),
                "axles[2].spring.compression[3]",
                "must be greater than the value before it (0.2), got 0.2");
}
TEST(VehicleFile, ArraysOfDifferentLengths) {
  ExpectRefused(Edit("force = [-3.0e3, 3.0e3]", "force = [-3.0e3, 0.0, 3.0e3]"),
                "axles[1].damper.force", "must have 2 values (as many as velocity), got 3");
}
TEST(VehicleFile, FewerThanTwoPoints) {
  ExpectRefused(
      Edit("deflection = [0.0, 0.1]\nforce = [0.0, 40.0e3]", "deflection = [0.0]\nforce = [0.0]"),
      "axles[1].tyre.deflection", "must have at least 2 values, got 1");
}
TEST(VehicleFile, NegativeMass) {
  ExpectRefused(Edit("unsprung_mass = 70.0", "unsprung_mass = -70.0"), "axles[2].unsprung_mass",
                "must be > 0, got -70");
}
TEST(VehicleFile, ZeroMass) {
  ExpectRefused(Edit("mass = 1500.0", "mass = 0.0"), "body.mass", "must be > 0, got 0");
}
TEST(VehicleFile, NanValue) {
  ExpectRefused(Edit("pitch_inertia = 1800", "pitch_inertia = nan"), "body.pitch_inertia",
                "must be finite, got nan");
}
TEST(VehicleFile, InfInArray) {
  ExpectRefused(Edit("force = [0.0, 35.0e3]", "force = [0.0, inf]"), "axles[2].tyre.force[2]",
                "must be finite, got inf");
}
TEST(VehicleFile, NoAxles) {
  std::string text = "axles = []\n" + kValid.substr(0, kValid.find("[[axles]]"));
  ExpectRefused(text, "axles", "must have 1 to 4 [[axles]] tables, got 0");
}
TEST(VehicleFile, MoreThanFourAxles) {
  const std::string axle = kValid.substr(kValid.find("[[axles]]"));
  std::string text = kValid.substr(0, kValid.find("[[axles]]"));
  for (double x : {2.0, 1.0, 0.0, -1.0, -2.0}) {
    std::string a = axle.substr(0, axle.find("[[axles]]", 1));
    a.replace(a.find("x = 1.2"), 7, "x = " + std::to_string(x));
    text += a;
  }
  ExpectRefused(text, "axles", "must have 1 to 4 [[axles]] tables, got 5");
}
TEST(VehicleFile, UnknownTyreModel) {
  ExpectRefused(Edit("model = \"disc\"", "model = \"magic\""), "axles[2].tyre.model",
                "must be one of point, disc, got \"magic\"");
}
TEST(VehicleFile, DiscWithoutRadius) {
  ExpectRefused(Edit("radius = 0.3\n", ""), "axles[2].tyre.radius", "missing");
}
TEST(VehicleFile, UnknownKeyInACharacteristic) {
  ExpectRefused(Edit("compression = [0.0, 0.1]\n", "compresion = [0.0, 0.1]\n"),
                "axles[1].spring.compresion", "unknown key (known: compression, force)");
}
TEST(VehicleFile, UnknownTopLevelKey) {
  ExpectRefused(Edit("name = \"test\"", "name = \"test\"\nnmae = \"typo\""), "nmae", "unknown key");
}
TEST(VehicleFile, UnknownTable) {
  ExpectRefused(Edit("[axles.arm]", "[axles.arms]"), "axles[2].arms", "unknown key");
}
TEST(VehicleFile, ArmPivotHigherThanItsLength) {
  ExpectRefused(Edit("pivot_height = 0.1", "pivot_height = 0.6"), "axles[2].arm.pivot_height",
                "smaller");
}
TEST(VehicleFile, AxlesOutOfOrder) {
  ExpectRefused(Edit("x = -1.0", "x = 1.5"), "axles[2].x", "behind axle 1");
}
TEST(VehicleFile, SyntaxError) {
  try {
    ParseVehicle(Edit("mass = 1500.0", "mass = = 1500.0"), kFile);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kFile);
    EXPECT_THAT(e.key(), ::testing::StartsWith("line 4, column "));
    EXPECT_THAT(e.reason(), ::testing::StartsWith("TOML syntax error: "));
  }
}
// Each kind of refusal of the one reader (model/toml_reader.hpp), deep in the file: the key path
// names the axle and the table.
TEST(VehicleFile, EveryKindOfRefusalNamesTheKeyPath) {
  ExpectRefused(Edit("velocity = [-1.0, 1.0]\n", "", "x = -1.0"), "axles[2].damper.velocity",
                "missing");
  ExpectRefused(Edit("model = \"disc\"", "model = 3"), "axles[2].tyre.model",
                "must be a string, got an integer");
  ExpectRefused(Edit("radius = 0.3", "radius = 0.3\ndamping = -1e-3"), "axles[2].tyre.damping",
                "must be >= 0, got -0.001");
  ExpectRefused(Edit("length = 0.5", "lenght = 0.5"), "axles[2].arm.lenght",
                "unknown key (known: length, pivot_height)");
  ExpectRefused(Edit("force = [-2.5e3, 2.5e3]", "force = [-2.5e3, 2.5e3"), "line 30, column 1",
                "TOML syntax error: ");
}

TEST(VehicleFile, UnreadableFile) {
  try {
    LoadVehicle("/nonexistent/vehicle.toml");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/vehicle.toml");
    EXPECT_EQ(e.key(), "(file)");
    EXPECT_EQ(e.reason(), "the vehicle file does not exist");
  }
}

}  // namespace
}  // namespace vsopt::model
