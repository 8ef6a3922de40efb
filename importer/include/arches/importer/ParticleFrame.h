// One frame of another code's particle output, as read: the box, and per atom its id, type,
// centre and radius. Readers (LammpsDump.h, ExtendedXyz.h) fill it; ImportedConfiguration.h
// turns it into a Configuration message.
#pragma once

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "arches/core/PeriodicBox.h"

namespace arches::importer {

// Bad input: the message names the source, the line where it can, and what is wrong.
struct ImportError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct BoxBounds {
  double lo[3] = {0, 0, 0};
  double hi[3] = {0, 0, 0};
  bool periodic[3] = {false, false, false};
  double side(int k) const { return hi[k] - lo[k]; }
};

struct Atom {
  std::int64_t id = 0;  // the source's atom id (LAMMPS id; line number in extended XYZ)
  std::string type;     // LAMMPS atom type or XYZ species, as text
  Vec3 position = Vec3::Zero();
  double radius = NAN;  // NaN when the source has no radius column
};

struct ParticleFrame {
  std::string source;         // file the frame came from
  std::size_t index = 0;      // 0-based frame number in that file
  std::int64_t timestep = 0;  // the source's timestep (0 where the format has none)
  BoxBounds box;
  std::vector<Atom> atoms;
  // The most significant digits any position was written with (0 when the reader cannot tell):
  // LAMMPS's default %g writes 6, too few to find contacts that overlap by 10⁻⁵σ.
  int position_digits = 0;
};

// Interacting pairs of one frame by the source's atom ids, e.g. a LAMMPS `compute pair/local`
// or `property/local` dump.
struct ContactFrame {
  std::string source;
  std::int64_t timestep = 0;
  std::vector<std::pair<std::int64_t, std::int64_t>> pairs;
};

}  // namespace arches::importer
