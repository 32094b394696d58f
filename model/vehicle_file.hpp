#pragma once
// Reads a vehicle TOML file (INTERFACE §2). Refuses bad input before any work with an InputError
// naming the file, the key and the reason: a missing key, a wrong type, non-increasing
// breakpoints, a negative mass, a NaN, more than four axles, an unknown tyre model.
#include <filesystem>
#include <string_view>

#include "model/input_error.hpp"
#include "model/vehicle.hpp"

namespace vsopt::model {

Vehicle LoadVehicle(const std::filesystem::path& file);
// The same from TOML text; `file` is only used in messages.
Vehicle ParseVehicle(std::string_view toml_text, const std::string& file);

}  // namespace vsopt::model
