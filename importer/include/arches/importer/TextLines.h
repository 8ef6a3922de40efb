// The lines of a text input, counted, so that every reader's error names source:line.
#pragma once

#include <cstddef>
#include <cstdint>
#include <istream>
#include <string>

namespace arches::importer {

class TextLines {
 public:
  TextLines(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {}

  const std::string& source() const { return source_; }
  // The next line into `line`; false at the end of the input.
  bool next(std::string& line);
  // The next line that is not blank; false at the end (the clean end between frames).
  bool nextNonBlank(std::string& line);
  // The next line, or an error saying the input ends where `what` was expected.
  void require(std::string& line, const std::string& what);
  // The next line as one integer (>= 0 when `non_negative`), or an error naming `what`.
  std::int64_t requireInteger(std::string& line, const std::string& what, bool non_negative);
  // Throws ImportError "source:line: what".
  [[noreturn]] void fail(const std::string& what) const;

 private:
  std::istream& in_;
  std::string source_;
  std::size_t line_ = 0;
};

}  // namespace arches::importer
