// libFuzzer target: the road-table CSV reader (docs/file_formats.md, road tables) through a table
// road. The input is the CSV, held in a memory file (memfd) that the road names by its path
// /proc/self/fd/<n>, so nothing is written to disk. It must either read or be refused with an
// InputError; anything else (another exception, a crash, a sanitizer report, a hang) is a bug.
// fuzz/README.md says how to run it.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "model/input_error.hpp"
#include "model/road_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const int fd = ::memfd_create("table.csv", 0);
  if (fd < 0 || ::ftruncate(fd, 0) != 0) std::abort();
  for (std::size_t done = 0; done < size;) {
    const ssize_t n = ::pwrite(fd, data + done, size - done, static_cast<off_t>(done));
    if (n <= 0) std::abort();
    done += static_cast<std::size_t>(n);
  }
  try {
    vsopt::model::ParseRoad("type = \"table\"\nfile = \"" + std::to_string(fd) + "\"\n",
                            "fuzz.toml", "/proc/self/fd");
  } catch (const vsopt::InputError&) {
  }
  return 0;
}
