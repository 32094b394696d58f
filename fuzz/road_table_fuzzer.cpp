// libFuzzer target: the road-table CSV reader (docs/file_formats.md, road tables) through a table
// road. The input is the CSV, written to a file of this process's own folder and read as the
// road's `file`. It must either read or be refused with an InputError; anything else (another
// exception, a crash, a sanitizer report, a hang) is a bug. fuzz/README.md says how to run it.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "model/input_error.hpp"
#include "model/road_file.hpp"

namespace {

const std::filesystem::path& Folder() {
  static const std::filesystem::path folder = [] {
    auto f = std::filesystem::temp_directory_path() /
             ("vsopt-fuzz-road-table-" + std::to_string(::getpid()));
    std::filesystem::create_directories(f);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(Folder(), ignored);
    });
    return f;
  }();
  return folder;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::ofstream(Folder() / "table.csv", std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    vsopt::model::ParseRoad("type = \"table\"\nfile = \"table.csv\"\n", "fuzz.toml", Folder());
  } catch (const vsopt::InputError&) {
  }
  return 0;
}
