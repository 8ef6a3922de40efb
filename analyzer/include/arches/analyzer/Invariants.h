// The invariants every stored packing must satisfy, checked from the message alone (as any reader
// of the output sees it): finite centres inside the box, no overlaps, supports in contact, and a
// three-contact support that carries the weight with non-negative forces (docs/physics.md §1).
// Spheres of different sizes touch at rᵢ + rⱼ, and the floor at z = rᵢ (docs/physics.md §3.1).
#pragma once

#include <cstddef>

#include "arches/v1/configuration.pb.h"

namespace arches::analyzer {

struct InvariantReport {
  std::size_t spheres = 0;
  std::size_t non_finite = 0;   // coordinates that are NaN or infinite
  std::size_t outside_box = 0;  // mobile centres outside [0, lx) × [0, ly)
  std::size_t below_floor = 0;  // centres below z = rᵢ − tolerance × 2rᵢ
  double max_overlap = 0;       // max over pairs of (rᵢ + rⱼ − distance) / (rᵢ + rⱼ), 0 if none
  double max_support_gap = 0;  // max |distance − (rᵢ + rⱼ)| / (rᵢ + rⱼ) over supports (floor: |z − rᵢ| / 2rᵢ)
  std::size_t supports_not_touching = 0;  // supports farther than the tolerance
  std::size_t unstable_marked = 0;        // spheres recorded as UNSTABLE
  std::size_t floor_supported = 0;        // spheres recorded as resting on the floor
  std::size_t failed_stability = 0;       // three supports whose forces are not all >= 0 (or rank < 3)
  std::size_t overlapping_pairs = 0;      // pairs closer than (rᵢ + rⱼ)(1 − tolerance)
  // Everything but the unstabilised count (a shaken packing may hold "a few", the paper says).
  bool geometryOk() const;
  bool ok() const;  // geometryOk() and no sphere marked unstable
};

// tolerance: as a fraction of the pair's contact distance rᵢ + rⱼ (σ for one size; 2rᵢ for the
// floor). The message must have passed arches::schema::validate's id
// checks; non-finite coordinates are reported, not assumed away.
InvariantReport checkInvariants(const v1::Configuration& config, double tolerance);

}  // namespace arches::analyzer
