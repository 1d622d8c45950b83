// The programs' heap: memory kept for reuse, and transparent huge pages.
//
// A cook touches tens of megabytes of fresh memory (decoded images, mip chains, the pack being
// laid out), and a viewer on a software renderer more (its textures, tiles and bins, allocated
// and freed every frame). On a virtual machine each 4 KiB page fault is expensive: on the
// 2-core build machine faults were half of a cook's time, and huge pages make llvmpipe's
// frames 0.85x to 0.87x as long (fewer faults and TLB misses). tune_heap() keeps freed memory
// in the process for reuse and, where THP is in "madvise" mode, asks for huge pages for the
// main heap (glibc's main arena: every thread's with Arenas::One, else the main thread's and
// the GL's uploads from it), which faults 2 MiB at a time. A 2 MiB block that was touched
// before it was marked keeps 4 KiB pages for the program's life, so nothing in the marked part
// of the heap is touched before the mark, and the heap below it is held back. Nothing changes
// in what is computed; MEADOW_SMALL_PAGES=1 keeps 4 KiB pages.
#pragma once

namespace meadow::cli {

enum class Arenas {
  // One arena for every thread, so that what one worker frees another reuses: the cooker,
  // whose threads allocate coarse buffers, not small objects, and hardly contend for it
  // (glibc's arena per thread made a model's cook 1.16x as long).
  One,
  // glibc's own, arenas for threads as they contend (up to 8 a core): the viewer, where
  // llvmpipe's threads compile shaders at once (one arena made the first frame 1.2x as long).
  PerThread,
};

// Whether transparent huge pages are in "madvise" mode here: given to memory that asks.
bool huge_pages_on_request();

// Call first thing in main(), before any thread starts. True when the heap was marked for huge
// pages; false where THP is not in "madvise" mode, MEADOW_SMALL_PAGES is set, or malloc is not
// glibc's own brk heap (a sanitizer's or valgrind's allocator).
bool tune_heap(Arenas arenas);

}  // namespace meadow::cli
