// Readers of LAMMPS / LIGGGHTS text dumps.
//
// Atom dumps (`dump atom` or `dump custom`): frames of ITEM: TIMESTEP, NUMBER OF ATOMS, BOX BOUNDS
// (orthogonal only) and ATOMS with named columns in any order. Positions from x y z (wrapped or
// not), xu yu zu, or scaled xs ys zs / xsu ysu zsu; the radius from `radius`, or half of
// `diameter`, or a column the caller names. ITEM: TIME and ITEM: UNITS are skipped.
//
// Local dumps (`dump local` of `compute pair/local` or `property/local`): frames of ITEM: TIMESTEP,
// NUMBER OF ENTRIES, BOX BOUNDS and ENTRIES; two named columns hold the atom ids of each pair.
#pragma once

#include <istream>
#include <optional>
#include <string>

#include "arches/importer/ParticleFrame.h"
#include "arches/importer/TextLines.h"

namespace arches::importer {

class LammpsDumpReader {
 public:
  // `radius_column` overrides the radius column ("" = radius, else diameter, else none).
  LammpsDumpReader(std::istream& in, std::string source, std::string radius_column = "");
  // The next frame, or nullopt at the end of the file. Throws ImportError on anything malformed:
  // a truncated frame, a missing column, an unparsable or non-finite number, a duplicate id.
  std::optional<ParticleFrame> next();

 private:
  TextLines lines_;
  std::string radius_column_;
  std::size_t frames_ = 0;
  [[noreturn]] void fail(const std::string& what) const;
};

class LammpsLocalDumpReader {
 public:
  // The pair's atom ids are in columns `first` and `second` of ENTRIES ("" = the first two columns).
  LammpsLocalDumpReader(std::istream& in, std::string source, std::string first = "", std::string second = "");
  std::optional<ContactFrame> next();

 private:
  TextLines lines_;
  std::string first_, second_;
  [[noreturn]] void fail(const std::string& what) const;
};

}  // namespace arches::importer
