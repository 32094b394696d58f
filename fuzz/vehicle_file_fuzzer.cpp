// libFuzzer target: the vehicle reader (model/vehicle_file.hpp), rules and static equilibrium
// included. Any input must either read or be refused with an InputError; a vehicle that reads
// must format and read back to the same vehicle (FormatVehicle's promise). Anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "model/input_error.hpp"
#include "model/vehicle_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  vsopt::model::Vehicle vehicle;
  try {
    vehicle = vsopt::model::ParseVehicle(text, "fuzz.toml");
  } catch (const vsopt::InputError&) {
    return 0;
  }
  const std::string formatted = vsopt::model::FormatVehicle(vehicle);
  if (vsopt::model::FormatVehicle(vsopt::model::ParseVehicle(formatted, "formatted.toml")) !=
      formatted) {
    std::abort();  // the round trip lost something
  }
  return 0;
}
