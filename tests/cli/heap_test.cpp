// The programs' heap (meadow/cli/heap.h): where THP is in "madvise" mode, the memory a cook or
// a viewer touches after tune_heap() is backed by 2 MiB pages from its first megabytes on, so
// touching tens of megabytes costs a few page faults, not thousands.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "meadow/cli/heap.h"

namespace {

long minor_faults() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return r.ru_minflt;
}

bool thp_on_request() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  std::getline(f, modes);
  return modes.find("[madvise]") != std::string::npos;
}

// In a child of its own (tune_heap is for the start of a process): what a cook does first (a
// source file read into a buffer, then its parse and a copy of it), then a larger buffer. Exits
// 0 when they faulted as huge pages do, else prints the counts and exits 1.
[[noreturn]] void touch_after_tuning(bool tune, meadow::cli::Arenas arenas) {
  if (tune) meadow::cli::tune_heap(arenas);
  const long before = minor_faults();
  std::vector<unsigned char> file(1838084);  // 2CylinderEngine.glb's size
  std::memset(file.data(), 1, file.size());
  std::vector<unsigned char> copy(file.begin(), file.end());
  std::vector<float> big(size_t(3) << 20);  // 12 MiB
  std::memset(big.data(), 2, big.size() * sizeof(float));
  const long faults = minor_faults() - before;
  // 15.5 MiB: about 3,970 faults of 4 KiB pages, 8 or 9 of 2 MiB pages (and a few of the
  // 4 KiB pages at the heap's start).
  std::fprintf(stderr, "faults: %ld\n", faults);
  std::_Exit(faults <= 64 ? 0 : 1);
}

}  // namespace

TEST(ProgramHeap, FreshMemoryIsBackedByHugePagesFromItsFirstMegabytes) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "the sanitizer's allocator is not glibc's heap";
#endif
  if (!thp_on_request()) GTEST_SKIP() << "transparent huge pages are not in madvise mode here";
  if (std::getenv("MEADOW_SMALL_PAGES")) GTEST_SKIP() << "MEADOW_SMALL_PAGES is set";
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(touch_after_tuning(true, meadow::cli::Arenas::One), testing::ExitedWithCode(0), "faults: ");
  EXPECT_EXIT(touch_after_tuning(true, meadow::cli::Arenas::PerThread), testing::ExitedWithCode(0), "faults: ");
}

// The same touches without tuning fault page by page: the figure above is the tuning's.
TEST(ProgramHeap, WithoutTuningTheSameMemoryFaultsPageByPage) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "the sanitizer's allocator is not glibc's heap";
#endif
  if (!thp_on_request()) GTEST_SKIP() << "transparent huge pages are not in madvise mode here";
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(touch_after_tuning(false, meadow::cli::Arenas::One), testing::ExitedWithCode(1), "faults: ");
}
