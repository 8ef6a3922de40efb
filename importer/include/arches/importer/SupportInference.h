// Supports from contacts. A static packing under gravity records contacts, not supports; each
// mobile sphere's supports are inferred with the frictionless force balance the generator's drop
// and roll solves (arches/core/SupportForces.h), as docs/importing.md explains:
//   * a sphere touching the floor rests on it alone (FLOOR, FLOOR, FLOOR);
//   * otherwise its contacts are taken lowest contact point first (largest upward component of
//     the normal n = (centre − other centre)/|…|), and the first prefix of that order whose
//     non-negative forces carry the weight (Σ fᵢ nᵢ = ẑ, rank 3) gives the supports: the contacts
//     with positive force, the three largest if more. Loads from spheres above are never needed,
//     so a sphere is held by what is under it before anything beside or over it;
//   * a sphere with contacts that no frictionless balance of them can hold — held by friction in
//     a DEM packing, or on two contacts — is `friction_held`; with no contact at all, a rattler.
// What becomes of friction-held spheres is the caller's choice (FrictionPolicy); rattlers are
// always marked UNSTABLE.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "arches/core/PeriodicBox.h"

namespace arches::importer {

enum class FrictionPolicy {
  Exclude,  // friction-held spheres are marked UNSTABLE: no supports, in no bridge
  Nearest,  // they get their three lowest contacts as supports (UNSTABLE if fewer than three)
};

enum class SupportKind : std::uint8_t { Floor, Balanced, FrictionHeld, Rattler };

struct SupportCounts {
  std::size_t floor = 0, balanced = 0, friction_held = 0, rattlers = 0;
  std::size_t friction_held_with_two_or_fewer = 0;  // of friction_held: held on one or two contacts
};

struct InferredSupports {
  std::vector<std::array<std::int32_t, 3>> supports;  // per mobile sphere, message ids
  std::vector<SupportKind> kind;                      // per mobile sphere
  SupportCounts counts;
};

// Spheres in the message's id space (mobile 0..N-1, then base). `contacts` are sphere pairs
// (i < j) and floor contacts (i, kFloorId), each at most once. `centres` are wrapped in `box`.
InferredSupports inferSupports(std::span<const Vec3> centres, std::int32_t n_mobile, const PeriodicBox& box,
                               std::span<const std::pair<std::int32_t, std::int32_t>> contacts, FrictionPolicy policy);

}  // namespace arches::importer
