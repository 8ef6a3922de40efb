// Reader of extended XYZ (the ASE / OVITO convention): per frame a count line, a comment line of
// key=value pairs with Lattice="ax ay az bx by bz cx cy cz" (orthogonal only), optional
// Origin="x y z" and pbc="T T F", and Properties=name:type:count:... naming the columns; pos:R:3 is
// required, species:S:1 (or type) gives the atom type, radius:R:1 the radius. Atom ids are the
// 1-based line numbers within the frame.
#pragma once

#include <istream>
#include <optional>
#include <string>

#include "arches/importer/ParticleFrame.h"
#include "arches/importer/TextLines.h"

namespace arches::importer {

class ExtendedXyzReader {
 public:
  ExtendedXyzReader(std::istream& in, std::string source);
  std::optional<ParticleFrame> next();

 private:
  TextLines lines_;
  std::size_t frames_ = 0;
  [[noreturn]] void fail(const std::string& what) const;
};

}  // namespace arches::importer
