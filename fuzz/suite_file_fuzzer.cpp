// libFuzzer target: the suite reader (studies/suite.hpp), with paths taken from bench/suites/ so
// that the shipped suites of the seed corpus name their real studies. Any input must either read
// or be refused with an InputError; anything else is a bug (fuzz/README.md).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "model/input_error.hpp"
#include "studies/suite.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    vsopt::studies::ParseSuite(text, "fuzz.toml", VSOPT_SOURCE_DIR "/bench/suites");
  } catch (const vsopt::InputError&) {
  }
  return 0;
}
