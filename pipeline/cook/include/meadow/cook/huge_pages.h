// Transparent huge pages for the cooker's heap.
//
// A cook touches tens of megabytes of fresh memory (decoded images, mip chains, the pack being
// laid out). On a virtual machine each 4 KiB page fault is expensive: on the 2-core build
// machine faults were half of a cook's time. glibc backs its heap with huge pages when the
// tunable glibc.malloc.hugetlb=1 is set (with THP in "madvise" or "always" mode), but reads
// tunables only at start-up, so a program that wants them re-executes itself once with the
// tunable added. Nothing changes in what is computed; MEADOW_SMALL_PAGES=1 turns it off.
#pragma once

namespace meadow::cook {

// Call first thing in main(). Returns (doing nothing) when the tunable is already set, when
// THP is off, when MEADOW_SMALL_PAGES is set, or when re-executing fails; otherwise does not
// return.
void reexec_with_huge_pages(char** argv);

}  // namespace meadow::cook
