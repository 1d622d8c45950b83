#include "meadow/cli/heap.h"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

namespace meadow::cli {

namespace {

// THP's mode, as the kernel shows it: "always [madvise] never" has the chosen one bracketed.
bool huge_pages_on_request() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  std::getline(f, modes);
  return modes.find("[madvise]") != std::string::npos;
}

}  // namespace

void tune_heap(Arenas arenas) {
  if (arenas == Arenas::One) ::mallopt(M_ARENA_MAX, 1);
  // Freed memory stays with the process and blocks up to 32 MiB (the most glibc allows) come
  // from the heap too, so a buffer freed by one stage is reused by the next instead of being
  // faulted in afresh.
  ::mallopt(M_MMAP_THRESHOLD, 32 << 20);
  ::mallopt(M_TRIM_THRESHOLD, 1 << 30);
  if (std::getenv("MEADOW_SMALL_PAGES") || !huge_pages_on_request()) {
    ::mallopt(M_TOP_PAD, 16 << 20);
    return;
  }
  // Grow the heap once by kHeap and mark it for huge pages: the kernel then backs what is
  // touched with 2 MiB pages. Address space only: memory is used as it is touched.
  //
  // A 2 MiB block gets a huge page only if nothing in it was touched before the madvise: the
  // first touch gives it a table of 4 KiB pages for good. So the block that makes the heap
  // grow is just larger than the heap's free top (malloc writes the next chunk's header right
  // after it), and huge pages start at the first 2 MiB boundary past that header.
  constexpr size_t kHeap = size_t(512) << 20;
  constexpr uintptr_t kHuge = uintptr_t(2) << 20;
  const size_t grow = ::mallinfo2().keepcost + 4096;  // keepcost: the free top's size
  ::mallopt(M_TOP_PAD, int(kHeap));
  void* first = std::malloc(grow);  // more than the heap has: it grows by kHeap
  const auto begin = reinterpret_cast<uintptr_t>(first);
  const auto end = reinterpret_cast<uintptr_t>(::sbrk(0));
  std::free(first);
  ::mallopt(M_TOP_PAD, 64 << 20);
  const uintptr_t from = (begin + grow + 64 + kHuge - 1) & ~(kHuge - 1);
  // Only when the block came from the heap just grown (not from an mmap, or a sanitizer's
  // allocator): then [from, end) is that heap and nothing else.
  if (end <= from || end - from > kHeap + (size_t(8) << 20)) return;
  ::madvise(reinterpret_cast<void*>(from), end - from, MADV_HUGEPAGE);
  // Below `from` the heap has 4 KiB pages. Held by a block that is never touched (address
  // space, not memory), it is not handed out: the cook's first megabytes (the source file, its
  // parse) would otherwise fault there 4 KiB at a time.
  [[maybe_unused]] static void* volatile below_huge = nullptr;  // volatile: else elided
  if (from - begin > 64) below_huge = std::malloc(from - begin - 32);
}

}  // namespace meadow::cli
