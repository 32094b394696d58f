#pragma once
// The simulation output of `vsopt simulate --out` (docs/interface.md §4).
//
// /                      root attributes of metadata.hpp, content = "simulation"
// /simulation            attributes dt (s, integration step), output_dt (s), speed_kmh,
//                        speed_mps, samples, n_axles, vehicle, vehicle_file, road, road_file,
//                        tyre_models, criterion_names (string array, catalogue order) and every
//                        criterion by its name (float64)
//   time, driver_acceleration, body_displacement, body_pitch, body_acceleration,
//   pitch_acceleration   1-D float64, one sample per output step (the last two when present)
//   axle_<k>             k = 1..n, front first; attributes static_tyre_force,
//                        static_suspension_deflection, static_suspension_force (when known)
//     tyre_force, suspension_deflection, road_height, and when present tyre_deflection,
//     suspension_velocity, suspension_force, bump_stop_force, wheel_travel   1-D float64
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "model/criteria.hpp"
#include "model/response.hpp"
#include "results/metadata.hpp"

namespace vsopt::results {

struct SimulationMetadata {
  std::string vehicle;       // the vehicle's name
  std::string vehicle_file;  // as given on the command line ("" when built in code)
  std::string road;          // one line: type and parameters ("iso8608 class C, 1000 m, seed 1")
  std::string road_file;
  FileMetadata file;  // root attributes
  // Anything else worth keeping, as string attributes of /simulation (names must not clash).
  std::vector<std::pair<std::string, std::string>> extra;
};

// Writes the file atomically (hdf5::File::Create). Throws std::invalid_argument when a required
// signal (time, driver_acceleration, body_displacement, body_pitch; per axle tyre_force,
// suspension_deflection, road_height) does not have one value per sample, when an optional one is
// neither empty nor of that length, or when a criterion name clashes with another attribute.
void WriteSimulation(const std::filesystem::path& path, const model::Response& response,
                     const model::Criteria& criteria, const SimulationMetadata& metadata);

struct SimulationFile {
  model::Response response;  // signals absent from the file are left empty
  model::Criteria criteria;
  SimulationMetadata metadata;
  double speed_kmh = 0.0;
};
// Reads a file of the layout above; hdf5::Error naming the object when something is missing.
SimulationFile ReadSimulation(const std::filesystem::path& path);

}  // namespace vsopt::results
