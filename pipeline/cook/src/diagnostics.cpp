#include "meadow/cook/diagnostics.h"

namespace meadow::cook {

std::string Diagnostic::format() const {
  std::string s = file;
  if (line > 0) {
    s += ':';  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "literal" + string
    s += std::to_string(line);
  }
  s += severity == Severity::Error ? ": error: " : ": warning: ";
  s += message;
  return s;
}

}  // namespace meadow::cook
