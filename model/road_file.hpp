#pragma once
// Reads a road TOML file (docs/interface.md §3) and builds its profile: iso8608, dirt_road,
// belgian_paving, ditch, half_round, table (a CSV file relative to the road file). Bad input is
// refused before any work with an InputError naming the file, the key and the reason
// (model/toml_reader.hpp).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>

#include "model/input_error.hpp"
#include "model/road_profile.hpp"

namespace vsopt::model {

// A random road (iso8608, dirt_road, belgian_paving) is generated from `seed` when it is given,
// in place of the file's own (docs/interface.md §10: a case's seeds, a suite's instances); the
// other types take no seed and ignore it.
RoadProfile LoadRoad(const std::filesystem::path& file,
                     std::optional<std::uint64_t> seed = std::nullopt);
// The same from TOML text; relative table paths are taken from base_dir.
RoadProfile ParseRoad(std::string_view toml_text, const std::string& file,
                      const std::filesystem::path& base_dir,
                      std::optional<std::uint64_t> seed = std::nullopt);
// The seed a random road file is generated from (its `seed`, 1 when absent); nullopt for a road
// that is not random. Throws InputError for a file that is not a road.
std::optional<std::uint64_t> RoadSeed(const std::filesystem::path& file);
// The CSV file a table road reads (its `file`, relative to the road file's folder); nullopt for
// the other types (a run's provenance records it). Throws InputError for a file that is not a
// road.
std::optional<std::filesystem::path> RoadTableFile(const std::filesystem::path& file);

}  // namespace vsopt::model
