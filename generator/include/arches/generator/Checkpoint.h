// Checkpoints of a shaking run: everything the next cycle depends on (positions bit-exact,
// supports, cycle and sample counters, the adapted Monte Carlo step) plus the byte lengths of
// the output files at that moment, so a resumed run rewrites exactly what an uninterrupted one
// would. Per-cycle random streams are derived from (seed, cycle), so no generator state is stored.
//
// The file (format 1) lists the base spheres before the mobile ones and numbers the spheres in
// that order (base 0 .. B-1, mobile B .. B+N-1), an order fixed by the checkpoints already
// written; saveCheckpoint and loadCheckpoint convert between it and the sphere ids of
// ShakingState, so nothing else sees it.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "arches/generator/DropAndRoll.h"
#include "arches/generator/Packing.h"

namespace arches::generator {

struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ShakingState {
  std::map<std::string, std::string> parameters;    // describe(ShakingParameters): the fingerprint
  std::map<std::string, std::string> initial_info;  // facts about the starting deposit
  std::map<std::string, std::uint64_t> outputs;     // output file name -> byte length
  std::uint64_t cycle = 0;
  std::uint64_t sequence = 0;
  double mc_step = 0;
  PeriodicBox box;
  double sigma = 1;
  std::uint64_t n_mobile = 0;
  std::vector<Vec3> positions;       // by sphere id: mobile 0 .. N-1, then base N .. N+B-1
  std::vector<SupportIds> supports;  // one per mobile sphere, sphere ids
};

// Writes to path + ".tmp" and renames, so a crash never leaves a half-written checkpoint.
void saveCheckpoint(const std::string& path, const ShakingState& state);
// Throws CheckpointError (naming the file and what is wrong) on a missing, foreign or damaged file.
ShakingState loadCheckpoint(const std::string& path);

}  // namespace arches::generator
