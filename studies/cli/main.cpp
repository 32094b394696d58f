// vsopt: the command line (docs/interface.md §1). Everything lives in vsopt::cli::Run so that the
// tests can run commands in-process as well as through this binary.
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>

#include "studies/cli/cli.hpp"

namespace {

// Asks for 2 MiB pages on the heap's free top (transparent huge pages; Debian's kernels give them
// where madvise asks): a first touch there maps 2 MiB instead of 4 KiB, which is most of the
// road's arrays. A whole `vsopt simulate` of the dirt road: 600-900 page faults instead of 1 690,
// 1.3 ms (4 %) less, 0.4 MB more resident (bench/README.md). Advice only: a kernel without huge
// pages ignores it, and nothing depends on it.
void AdviseHugePagesOnTheHeap() {
  constexpr std::size_t kGrowth = 1 << 20;  // past the heap's start-up top: it grows by M_TOP_PAD
  void* block = std::malloc(kGrowth);
  if (block == nullptr) return;
  const auto from = reinterpret_cast<std::uintptr_t>(block);
  const auto to = reinterpret_cast<std::uintptr_t>(sbrk(0));
  std::free(block);  // kept: below M_TRIM_THRESHOLD
  constexpr std::uintptr_t kHuge = 2 << 20;
  const std::uintptr_t begin = (from + kHuge - 1) & ~(kHuge - 1), end = to & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

}  // namespace

int main(int argc, char** argv) {
  // Fresh pages cost (bench/README.md): blocks up to 256 MiB come from the heap rather than each
  // from an mmap of its own, the heap grows 64 MiB at a time and keeps up to 128 MiB free, so that
  // freed memory is reused instead of unmapped and faulted in again. A whole `vsopt simulate` of
  // the dirt road: 1 700 page faults instead of 2 500, 1.7 ms (5 %) less, 0.8 MB more resident.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
  AdviseHugePagesOnTheHeap();
  return vsopt::cli::Run(argc, argv);
}
