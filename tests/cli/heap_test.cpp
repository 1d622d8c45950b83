// The programs' heap (meadow/cli/heap.h): where THP is in "madvise" mode, the memory a cook or
// a viewer touches after tune_heap() is marked for 2 MiB pages from its first megabytes on, so
// touching tens of megabytes costs a few page faults, not thousands.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "meadow/cli/heap.h"

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MEADOW_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define MEADOW_TEST_ASAN 1
#endif

namespace {

long minor_faults() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return r.ru_minflt;
}

// The machine's count of huge-page faults that fell back to 4 KiB pages (no free 2 MiB block).
long long thp_fallbacks() {
  std::ifstream f("/proc/vmstat");
  std::string key;
  long long value = 0;
  while (f >> key >> value)
    if (key == "thp_fault_fallback") return value;
  return 0;
}

// Whether the mapping that holds `p` is marked for huge pages (VmFlags "hg" in smaps).
bool marked_huge(const void* p) {
  const auto at = reinterpret_cast<uintptr_t>(p);
  std::ifstream f("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(f, line)) {
    uintptr_t lo = 0, hi = 0;
    if (std::sscanf(line.c_str(), "%" SCNxPTR "-%" SCNxPTR " ", &lo, &hi) == 2 && line.find(':') > line.find(' ')) {
      inside = lo <= at && at < hi;
    } else if (inside && line.rfind("VmFlags:", 0) == 0) {
      return (line + " ").find(" hg ") != std::string::npos;
    }
  }
  return false;
}

// What a cook does first (a source file read into a buffer, then a copy of it), then a larger
// buffer, in a child of its own (tune_heap is for the start of a process). Exits 0 when they
// faulted as huge pages do (or the machine had no 2 MiB block free: 3, the figure says
// nothing), 1 when they faulted page by page, 2 when tune_heap did not mark the heap.
[[noreturn]] void touch_after_tuning(bool tune, meadow::cli::Arenas arenas) {
  if (tune && !meadow::cli::tune_heap(arenas)) {
    std::fprintf(stderr, "faults: tune_heap did not mark the heap\n");
    std::_Exit(2);
  }
  const long long fallbacks = thp_fallbacks();
  const long before = minor_faults();
  std::vector<unsigned char> file(1838084);  // 2CylinderEngine.glb's size
  std::memset(file.data(), 1, file.size());
  std::vector<unsigned char> copy(file.begin(), file.end());
  std::vector<float> big(size_t(3) << 20);  // 12 MiB
  std::memset(big.data(), 2, big.size() * sizeof(float));
  const long faults = minor_faults() - before;
  // 15.5 MiB: about 3,970 faults of 4 KiB pages, 8 or 9 of 2 MiB pages.
  // (Its first bytes may lie just below the marked part: its middle does not.)
  const bool marked = marked_huge(file.data() + file.size() / 2);
  std::fprintf(stderr, "faults: %ld, the first buffer %s\n", faults, marked ? "marked for huge pages" : "not marked");
  if (tune && !marked) std::_Exit(2);
  if (faults > 64 && thp_fallbacks() > fallbacks) std::_Exit(3);
  std::_Exit(faults <= 64 ? 0 : 1);
}

bool huge_or_no_block_free(int status) {
  return WIFEXITED(status) && (WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 3);
}

}  // namespace

TEST(ProgramHeap, FreshMemoryIsBackedByHugePagesFromItsFirstMegabytes) {
#if defined(MEADOW_TEST_ASAN)
  GTEST_SKIP() << "the sanitizer's allocator is not glibc's heap";
#endif
  if (!meadow::cli::huge_pages_on_request()) GTEST_SKIP() << "transparent huge pages are not in madvise mode here";
  if (std::getenv("MEADOW_SMALL_PAGES")) GTEST_SKIP() << "MEADOW_SMALL_PAGES is set";
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  // The cooker's way (one arena) and the viewer's (glibc's arenas): the main thread's memory.
  EXPECT_EXIT(touch_after_tuning(true, meadow::cli::Arenas::One), huge_or_no_block_free, "faults: ");
  EXPECT_EXIT(touch_after_tuning(true, meadow::cli::Arenas::PerThread), huge_or_no_block_free, "faults: ");
}

// The same touches without tuning fault page by page: the figure above is the tuning's.
TEST(ProgramHeap, WithoutTuningTheSameMemoryFaultsPageByPage) {
#if defined(MEADOW_TEST_ASAN)
  GTEST_SKIP() << "the sanitizer's allocator is not glibc's heap";
#endif
  if (!meadow::cli::huge_pages_on_request()) GTEST_SKIP() << "transparent huge pages are not in madvise mode here";
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(touch_after_tuning(false, meadow::cli::Arenas::One), testing::ExitedWithCode(1), "faults: ");
}
