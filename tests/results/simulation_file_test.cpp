#include "results/simulation_file.hpp"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/results/raw_hdf5.hpp"

namespace vsopt::results {
namespace {

using ::testing::ElementsAre;
using testing::FreshDir;
using testing::RawFile;

// A small two-axle response, filled by hand with distinct values per signal.
model::Response MakeResponse(std::size_t samples) {
  model::Response r;
  r.dt_s = 1e-3;
  r.output_dt_s = 5e-3;
  r.speed_mps = 40.0 / 3.6;
  r.tyre_models = "disc,point";
  auto signal = [samples](double scale) {
    std::vector<double> v(samples);
    for (std::size_t i = 0; i < samples; ++i) v[i] = scale * std::sin(0.1 * static_cast<double>(i));
    return v;
  };
  for (std::size_t i = 0; i < samples; ++i) r.time.push_back(0.005 * static_cast<double>(i));
  r.driver_acceleration = signal(1.0);
  r.body_displacement = signal(2.0);
  r.body_pitch = signal(3.0);
  r.body_acceleration = signal(4.0);
  r.pitch_acceleration = signal(5.0);
  for (int k = 0; k < 2; ++k) {
    model::AxleResponse a;
    const double base = 10.0 * (k + 1);
    a.tyre_force = signal(base + 1);
    a.tyre_deflection = signal(base + 2);
    a.suspension_deflection = signal(base + 3);
    a.suspension_velocity = signal(base + 4);
    a.suspension_force = signal(base + 5);
    a.bump_stop_force = signal(base + 6);
    a.wheel_travel = signal(base + 7);
    a.road_height = signal(base + 8);
    r.axles.push_back(a);
  }
  r.static_tyre_force = {70000.0, 63000.0};
  r.static_suspension_deflection = {0.1, 0.09};
  r.static_suspension_force = {62000.0, 55000.0};
  return r;
}

model::Criteria MakeCriteria() {
  model::Criteria c;
  c.names = {"rms_driver_acceleration", "wk_rms_driver_acceleration", "max_tyre_force"};
  c.values = {0.71, 0.52, 91000.0};
  return c;
}

SimulationMetadata MakeMetadata() {
  SimulationMetadata m;
  m.vehicle = "apc6x6";
  m.vehicle_file = "model/vehicles/apc6x6.toml";
  m.road = "iso8608 class C, 100 m, seed 1";
  m.road_file = "model/roads/dirt_road.toml";
  m.file.git_commit = "abc123";
  m.file.libraries = {{"eigen", "3.4.0"}};
  m.extra = {{"command", "vsopt simulate"}};
  return m;
}

TEST(SimulationFileTest, LayoutOfInterfaceSection4) {
  const auto path = FreshDir() / "sim.h5";
  const std::size_t samples = 1500;  // long enough to be compressed
  WriteSimulation(path, MakeResponse(samples), MakeCriteria(), MakeMetadata());

  RawFile raw(path);
  ASSERT_TRUE(raw.ok());
  EXPECT_EQ(raw.Type("/simulation"), H5O_TYPE_GROUP);
  const long long n = static_cast<long long>(samples);
  for (const char* name : {"time", "driver_acceleration", "body_displacement", "body_pitch",
                           "body_acceleration", "pitch_acceleration"}) {
    EXPECT_THAT(raw.Shape(std::string("/simulation/") + name), ElementsAre(n)) << name;
    EXPECT_EQ(raw.DatasetClass(std::string("/simulation/") + name), H5T_FLOAT) << name;
  }
  for (const char* axle : {"/simulation/axle_1/", "/simulation/axle_2/"}) {
    for (const char* name : {"tyre_force", "suspension_deflection", "road_height"}) {
      EXPECT_THAT(raw.Shape(std::string(axle) + name), ElementsAre(n)) << axle << name;
    }
  }
  EXPECT_EQ(raw.Type("/simulation/axle_0"), H5O_TYPE_UNKNOWN);  // 1-based
  EXPECT_EQ(raw.Type("/simulation/axle_3"), H5O_TYPE_UNKNOWN);
  EXPECT_EQ(raw.AttributeDouble("/simulation", "dt"), 1e-3);
  EXPECT_NEAR(raw.AttributeDouble("/simulation", "speed_kmh"), 40.0, 1e-12);
  EXPECT_EQ(raw.AttributeDouble("/simulation", "wk_rms_driver_acceleration"), 0.52);
  EXPECT_EQ(raw.AttributeDouble("/simulation", "max_tyre_force"), 91000.0);
  EXPECT_EQ(raw.AttributeInt("/", "schema_version"), 1);
  for (const char* name :
       {"vsopt_version", "git_commit", "created_utc", "eigen_version", "hdf5_version"}) {
    EXPECT_EQ(raw.AttributeClass("/", name), H5T_STRING) << name;
  }
  // The second axle's road height as written.
  const std::vector<double> road = raw.Doubles("/simulation/axle_2/road_height");
  EXPECT_DOUBLE_EQ(road[10], 28.0 * std::sin(1.0));
}

TEST(SimulationFileTest, RoundTripsEverySignalAndTheMetadata) {
  const auto path = FreshDir() / "sim.h5";
  const model::Response in = MakeResponse(50);
  WriteSimulation(path, in, MakeCriteria(), MakeMetadata());
  const SimulationFile out = ReadSimulation(path);
  const model::Response& r = out.response;
  EXPECT_EQ(r.dt_s, in.dt_s);
  EXPECT_EQ(r.output_dt_s, in.output_dt_s);
  EXPECT_EQ(r.speed_mps, in.speed_mps);
  EXPECT_NEAR(out.speed_kmh, 40.0, 1e-12);
  EXPECT_EQ(r.tyre_models, "disc,point");
  EXPECT_EQ(r.time, in.time);
  EXPECT_EQ(r.driver_acceleration, in.driver_acceleration);
  EXPECT_EQ(r.body_displacement, in.body_displacement);
  EXPECT_EQ(r.body_pitch, in.body_pitch);
  EXPECT_EQ(r.body_acceleration, in.body_acceleration);
  EXPECT_EQ(r.pitch_acceleration, in.pitch_acceleration);
  ASSERT_EQ(r.axles.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(r.axles[k].tyre_force, in.axles[k].tyre_force);
    EXPECT_EQ(r.axles[k].tyre_deflection, in.axles[k].tyre_deflection);
    EXPECT_EQ(r.axles[k].suspension_deflection, in.axles[k].suspension_deflection);
    EXPECT_EQ(r.axles[k].suspension_velocity, in.axles[k].suspension_velocity);
    EXPECT_EQ(r.axles[k].suspension_force, in.axles[k].suspension_force);
    EXPECT_EQ(r.axles[k].bump_stop_force, in.axles[k].bump_stop_force);
    EXPECT_EQ(r.axles[k].wheel_travel, in.axles[k].wheel_travel);
    EXPECT_EQ(r.axles[k].road_height, in.axles[k].road_height);
  }
  EXPECT_EQ(r.static_tyre_force, in.static_tyre_force);
  EXPECT_EQ(r.static_suspension_deflection, in.static_suspension_deflection);
  EXPECT_EQ(r.static_suspension_force, in.static_suspension_force);
  EXPECT_EQ(out.criteria.names, MakeCriteria().names);
  EXPECT_EQ(out.criteria.values, MakeCriteria().values);
  EXPECT_EQ(out.metadata.vehicle, "apc6x6");
  EXPECT_EQ(out.metadata.vehicle_file, "model/vehicles/apc6x6.toml");
  EXPECT_EQ(out.metadata.road, "iso8608 class C, 100 m, seed 1");
  EXPECT_EQ(out.metadata.road_file, "model/roads/dirt_road.toml");
  EXPECT_EQ(out.metadata.extra, MakeMetadata().extra);
  EXPECT_EQ(out.metadata.file.git_commit, "abc123");
  EXPECT_EQ(out.metadata.file.vsopt_version, VsoptVersion());
  EXPECT_EQ(out.metadata.file.created_utc.size(), 20u);  // 2024-05-01T12:00:00Z
  ASSERT_EQ(out.metadata.file.libraries.size(), 2u);
  EXPECT_EQ(out.metadata.file.libraries[0].first, "eigen");
  EXPECT_EQ(out.metadata.file.libraries[1].first, "hdf5");
  EXPECT_EQ(out.metadata.file.libraries[1].second.substr(0, 5), "1.10.");
}

TEST(SimulationFileTest, OptionalSignalsMayBeAbsentButNeverShort) {
  const auto dir = FreshDir();
  model::Response r = MakeResponse(20);
  r.body_acceleration.clear();
  r.axles[1].wheel_travel.clear();
  WriteSimulation(dir / "ok.h5", r, MakeCriteria(), MakeMetadata());
  const SimulationFile out = ReadSimulation(dir / "ok.h5");
  EXPECT_TRUE(out.response.body_acceleration.empty());
  EXPECT_TRUE(out.response.axles[1].wheel_travel.empty());
  EXPECT_EQ(out.response.axles[0].wheel_travel.size(), 20u);

  model::Response bad = MakeResponse(20);
  bad.axles[1].road_height.pop_back();
  EXPECT_THROW(WriteSimulation(dir / "bad.h5", bad, MakeCriteria(), MakeMetadata()),
               std::invalid_argument);
  bad = MakeResponse(20);
  bad.body_pitch.clear();  // required
  EXPECT_THROW(WriteSimulation(dir / "bad.h5", bad, MakeCriteria(), MakeMetadata()),
               std::invalid_argument);
  model::Criteria clash = MakeCriteria();
  clash.names[0] = "dt";
  EXPECT_THROW(WriteSimulation(dir / "bad.h5", MakeResponse(20), clash, MakeMetadata()),
               std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.h5"));
}

TEST(SimulationFileTest, ReaderRefusesARunsFile) {
  const auto path = FreshDir() / "x.h5";
  {
    hdf5::File f = hdf5::File::Create(path);
    WriteFileMetadata(f, {}, "runs");
    f.Commit();
  }
  EXPECT_THROW(ReadSimulation(path), hdf5::Error);
}

}  // namespace
}  // namespace vsopt::results
