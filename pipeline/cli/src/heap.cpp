#include "meadow/cli/heap.h"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

namespace meadow::cli {

bool huge_pages_on_request() {
  // As the kernel shows it: "always [madvise] never" has the chosen mode bracketed.
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  std::getline(f, modes);
  return modes.find("[madvise]") != std::string::npos;
}

bool tune_heap(Arenas arenas) {
  if (arenas == Arenas::One) ::mallopt(M_ARENA_MAX, 1);
  // Freed memory stays with the process and blocks up to 32 MiB (the most glibc allows) come
  // from the heap too, so a buffer freed by one stage is reused by the next instead of being
  // faulted in afresh.
  ::mallopt(M_MMAP_THRESHOLD, 32 << 20);
  ::mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // What the heaps grow by from here on: for one arena, big steps (it is the whole program's);
  // with an arena per thread, glibc's own, since each new arena is opened writable to it.
  const int later_pad = arenas == Arenas::One ? 64 << 20 : 128 << 10;
  if (std::getenv("MEADOW_SMALL_PAGES") || !huge_pages_on_request()) {
    ::mallopt(M_TOP_PAD, arenas == Arenas::One ? 16 << 20 : later_pad);
    return false;
  }
  // Grow the heap once by kHeap and mark it for huge pages: the kernel then backs what is
  // touched with 2 MiB pages. Address space only: memory is used as it is touched.
  //
  // A 2 MiB block gets a huge page only if nothing in it was touched before the madvise: the
  // first touch gives it a table of 4 KiB pages for the program's life. So the block that makes
  // the heap grow is just larger than all the heap's free memory (no free chunk can hold it:
  // it comes from the top, which grows), malloc writes the next chunk's header right after it,
  // and huge pages start at the first 2 MiB boundary past that header.
  constexpr size_t kHeap = size_t(512) << 20;
  constexpr uintptr_t kHuge = uintptr_t(2) << 20;
  ::mallopt(M_TOP_PAD, int(kHeap));  // also merges the small free chunks (fastbins)
  const size_t grow = ::mallinfo2().fordblks + 4096;
  const auto old_end = reinterpret_cast<uintptr_t>(::sbrk(0));
  void* first = std::malloc(grow);
  const auto begin = reinterpret_cast<uintptr_t>(first);
  const auto end = reinterpret_cast<uintptr_t>(::sbrk(0));
  std::free(first);
  ::mallopt(M_TOP_PAD, later_pad);
  const uintptr_t from = (begin + grow + 64 + kHuge - 1) & ~(kHuge - 1);
  // Only when the block came from the heap's top and the heap grew by kHeap (not from an mmap
  // or a sanitizer's allocator): then [from, end) is that heap, untouched, and nothing else.
  if (begin > old_end || end < old_end + kHeap || end <= from) return false;
  if (::madvise(reinterpret_cast<void*>(from), end - from, MADV_HUGEPAGE) != 0) return false;
  // Below `from` the heap has 4 KiB pages. Held by a block that is never touched (address
  // space, not memory), it is not handed out: the cook's first megabytes (the source file, its
  // parse) would otherwise fault there 4 KiB at a time.
  [[maybe_unused]] static void* volatile below_huge = nullptr;  // volatile: else elided
  if (from - begin > 64) below_huge = std::malloc(from - begin - 32);
  return true;
}

}  // namespace meadow::cli
