// The cooker's heap: memory kept for reuse, and transparent huge pages.
//
// A cook touches tens of megabytes of fresh memory (decoded images, mip chains, the pack being
// laid out). On a virtual machine each 4 KiB page fault is expensive: on the 2-core build
// machine faults were half of a cook's time. tune_heap() keeps freed memory in the process
// for reuse and, where THP is in "madvise" mode, asks for huge pages for the heap, which
// faults 2 MiB at a time. A 2 MiB block that was touched before it was marked keeps 4 KiB
// pages for good, so nothing in the marked part of the heap is touched before the mark, and
// the heap below it is held back. Nothing changes in what is computed; MEADOW_SMALL_PAGES=1
// keeps 4 KiB pages.
#pragma once

namespace meadow::cook {

// Call first thing in main(), before any thread starts.
void tune_heap();

}  // namespace meadow::cook
