// Sphere-id encoding shared by every component (see proto/arches/v1/configuration.proto).
#pragma once

#include <cstdint>

namespace arches {

// Negative support/contact ids that are not spheres.
inline constexpr std::int32_t kFloorId = -1;     // the flat floor z = 0
inline constexpr std::int32_t kUnstableId = -2;  // "not stabilised" (all three slots)

inline constexpr std::uint32_t kSchemaVersion = 1;

// Mobile spheres are 0..n_mobile-1, base spheres n_mobile..n_mobile+n_base-1.
inline bool isMobileId(std::int32_t id, std::int32_t n_mobile) { return id >= 0 && id < n_mobile; }
inline bool isBaseId(std::int32_t id, std::int32_t n_mobile, std::int32_t n_base) {
  return id >= n_mobile && id < n_mobile + n_base;
}

}  // namespace arches
