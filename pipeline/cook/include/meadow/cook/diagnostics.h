// Warnings and errors about source files, in the form compilers use:
//   FILE:LINE: error: MESSAGE     (text sources, when the line is known)
//   FILE: warning: MESSAGE        (otherwise)
// The library collects them; the CLI prints them. Nothing here writes to a stream.
#pragma once

#include <string>
#include <vector>

namespace meadow::cook {

struct Diagnostic {
  enum class Severity { Warning, Error };
  Severity severity = Severity::Error;
  std::string file;
  int line = 0;  // 0 when the place is not a line of a text file
  std::string message;

  std::string format() const;
};

class Diagnostics {
 public:
  void warn(std::string file, int line, std::string message) {
    items_.push_back({Diagnostic::Severity::Warning, std::move(file), line, std::move(message)});
  }
  void error(std::string file, int line, std::string message) {
    items_.push_back({Diagnostic::Severity::Error, std::move(file), line, std::move(message)});
  }
  void append(const Diagnostics& other) {
    items_.insert(items_.end(), other.items_.begin(), other.items_.end());
  }
  bool has_errors() const {
    for (const auto& d : items_)
      if (d.severity == Diagnostic::Severity::Error) return true;
    return false;
  }
  const std::vector<Diagnostic>& items() const { return items_; }

 private:
  std::vector<Diagnostic> items_;
};

}  // namespace meadow::cook
