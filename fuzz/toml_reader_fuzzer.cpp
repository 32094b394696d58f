// libFuzzer target: the TOML reader (model/toml_reader.hpp) through the road reader, which uses
// every kind of key it has (numbers with ranges, integers, strings, choices, arrays, tables). Any
// input must either read or be refused with an InputError; anything else (another exception, a
// crash, a sanitizer report, a hang) is a bug. fuzz/README.md says how to run it longer.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "model/input_error.hpp"
#include "model/road_file.hpp"
#include "model/toml_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    vsopt::model::ParseToml(text, "fuzz.toml");
  } catch (const vsopt::InputError&) {
  }
  try {
    // A folder that does not exist: a table road's CSV is refused, never read from disk.
    vsopt::model::ParseRoad(text, "fuzz.toml", "/nonexistent/vsopt-fuzz");
  } catch (const vsopt::InputError&) {
  }
  return 0;
}
