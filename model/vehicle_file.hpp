#pragma once
// Reads a vehicle TOML file (docs/interface.md §2) with model/toml_reader.hpp. Refuses bad input
// before any work with an InputError naming the file, the key path and the reason: a missing key,
// a wrong type, non-increasing breakpoints, a negative mass, a NaN, more than four axles, an
// unknown tyre model, a vehicle that is not a passive suspension or not of a plausible size
// (model/vehicle_rules.hpp), and one without a static equilibrium.
#include <filesystem>
#include <string_view>

#include "model/input_error.hpp"
#include "model/vehicle.hpp"

namespace vsopt::model {

Vehicle LoadVehicle(const std::filesystem::path& file);
// The same from TOML text; `file` is only used in messages.
Vehicle ParseVehicle(std::string_view toml_text, const std::string& file);

// The vehicle as a file of the same layout, with units as comments: ParseVehicle of the text gives
// the same vehicle bit for bit (numbers are written in their shortest round-trip form). `header`
// becomes comment lines at the top (where the design came from). Gravity is not part of the file.
std::string FormatVehicle(const Vehicle& vehicle, std::string_view header = {});
// Writes FormatVehicle atomically (model/output_file.hpp); throws OutputError naming the file and
// the OS reason when it cannot be written.
void WriteVehicle(const std::filesystem::path& file, const Vehicle& vehicle,
                  std::string_view header = {});

}  // namespace vsopt::model
