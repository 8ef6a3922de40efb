// Counted lines of a text input (TextLines.h).
#include "arches/importer/TextLines.h"

#include "TextFields.h"
#include "arches/importer/ParticleFrame.h"

namespace arches::importer {

bool TextLines::next(std::string& line) {
  if (!std::getline(in_, line)) return false;
  ++line_;
  return true;
}

bool TextLines::nextNonBlank(std::string& line) {
  do {
    if (!next(line)) return false;
  } while (text::split(line).empty());
  return true;
}

void TextLines::require(std::string& line, const std::string& what) {
  if (!next(line)) fail("the file ends inside a frame (" + what + " expected)");
}

std::int64_t TextLines::requireInteger(std::string& line, const std::string& what, bool non_negative) {
  require(line, what);
  const auto f = text::split(line);
  const auto v = f.size() == 1 ? text::parseInteger(f[0]) : std::nullopt;
  if (!v || (non_negative && *v < 0))
    fail(what + " '" + line + "' is not " + (non_negative ? "a non-negative integer" : "an integer"));
  return *v;
}

void TextLines::fail(const std::string& what) const {
  throw ImportError(source_ + ":" + std::to_string(line_) + ": " + what);
}

}  // namespace arches::importer
