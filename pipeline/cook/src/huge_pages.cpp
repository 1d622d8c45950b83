#include "meadow/cook/huge_pages.h"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

namespace meadow::cook {

namespace {

// THP's mode, as the kernel shows it: "always [madvise] never" has the chosen one bracketed.
bool huge_pages_available() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  std::getline(f, modes);
  return modes.find("[always]") != std::string::npos || modes.find("[madvise]") != std::string::npos;
}

}  // namespace

void reexec_with_huge_pages(char** argv) {
  constexpr const char* kTunable = "glibc.malloc.hugetlb";
  if (std::getenv("MEADOW_SMALL_PAGES")) return;
  const char* current = std::getenv("GLIBC_TUNABLES");
  if (current && std::strstr(current, kTunable)) return;  // set already (by us, or by the user)
  if (!huge_pages_available()) return;
  std::string tunables = current && *current ? std::string(current) + ":" : std::string();
  tunables += kTunable;
  tunables += "=1";
  if (::setenv("GLIBC_TUNABLES", tunables.c_str(), 1) != 0) return;
  ::execv("/proc/self/exe", argv);
  // Still here: carry on with small pages, and leave the environment as it was.
  if (current) ::setenv("GLIBC_TUNABLES", current, 1);
  else ::unsetenv("GLIBC_TUNABLES");
}

}  // namespace meadow::cook
