// libFuzzer target: the study reader (studies/study.hpp), with paths taken from studies/thesis/ so
// that the shipped studies of the seed corpus name their real vehicle and roads. Any input must
// either read or be refused with an InputError; anything else is a bug (fuzz/README.md).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "model/input_error.hpp"
#include "studies/study.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    vsopt::studies::ParseStudy(text, "fuzz.toml", VSOPT_SOURCE_DIR "/studies/thesis");
  } catch (const vsopt::InputError&) {
  }
  return 0;
}
