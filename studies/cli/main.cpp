// vsopt: the command line (docs/interface.md §1). Everything lives in vsopt::cli::Run so that the
// tests can run commands in-process as well as through this binary.
#include <malloc.h>

#include "studies/cli/cli.hpp"

int main(int argc, char** argv) {
  // Fresh pages cost (bench/README.md): blocks up to 256 MiB come from the heap rather than each
  // from an mmap of its own, the heap grows 64 MiB at a time and keeps up to 128 MiB free, so that
  // freed memory is reused instead of unmapped and faulted in again. A whole `vsopt simulate` of
  // the dirt road: 1 700 page faults instead of 2 500, 1.7 ms (5 %) less, 0.8 MB more resident.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
  return vsopt::cli::Run(argc, argv);
}
