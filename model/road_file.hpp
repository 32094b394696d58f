#pragma once
// Reads a road TOML file (docs/interface.md §3) and builds its profile: iso8608, dirt_road,
// belgian_paving, ditch, half_round, table (a CSV file relative to the road file). Bad input is
// refused before any work with an InputError naming the file, the key and the reason
// (model/toml_reader.hpp).
#include <filesystem>
#include <string_view>

#include "model/input_error.hpp"
#include "model/road_profile.hpp"

namespace vsopt::model {

RoadProfile LoadRoad(const std::filesystem::path& file);
// The same from TOML text; relative table paths are taken from base_dir.
RoadProfile ParseRoad(std::string_view toml_text, const std::string& file,
                      const std::filesystem::path& base_dir);

}  // namespace vsopt::model
