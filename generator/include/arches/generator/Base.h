// The hard disordered base: the flat floor z = 0 plus a frozen random monolayer of spheres
// resting on it (centres at z = σ/2), built by random sequential adsorption (RSA) of discs of
// diameter σ and completed to exact saturation, so that no mobile sphere can reach the floor.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "arches/generator/Packing.h"

namespace arches::generator {

enum class BaseKind {
  Rsa,   // saturated RSA monolayer on the floor (default)
  Flat,  // the floor alone: spheres land on it and crystallise, for tests and comparison
};

struct BaseOptions {
  BaseKind kind = BaseKind::Rsa;
  // Random trial insertions per σ² of floor area before the exact completion. The completion
  // makes the result saturated whatever this is; it only sets how much of the base is truly
  // random rather than placed at the last free gaps.
  double random_attempts_per_area = 1000;
};

BaseKind parseBaseKind(const std::string& name);  // "rsa" or "flat"; throws InvalidGeometry
std::string toString(BaseKind kind);

struct BaseReport {
  std::size_t random_phase = 0;  // spheres placed by random trials
  std::size_t completion = 0;    // spheres placed at the last free gaps
  double coverage = 0;           // area fraction of the discs on the floor
};

// Adds the base spheres (ids N, N+1, ... in the order placed) to a packing that has none yet
// (throws std::logic_error otherwise).
BaseReport buildBase(Packing& packing, const BaseOptions& options, std::uint64_t seed);

// True if some point of the floor plane lies at distance >= σ from every base centre (a sphere
// could sit on the floor there).
bool floorReachable(const Packing& packing);

}  // namespace arches::generator
