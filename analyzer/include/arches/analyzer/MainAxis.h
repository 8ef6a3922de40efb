// The main axis of a bridge: direction of the area-weighted sum of the upward normals of every
// triangle of three base particles (Pugnaloni & Barker), exact in O(b² log b) or sampled.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "arches/analyzer/ConfigurationView.h"

namespace arches::analyzer {

struct AxisResult {
  Vec3 area_sum = Vec3::Zero();  // Σ over triangles of (area × upward unit normal), σ² units
  Vec3 axis = Vec3::UnitZ();     // unit, axis.z() ≥ 0
  bool defined = false;          // false: fewer than 3 positioned base particles or all collinear
  bool sampled = false;
};

// Exact sum. Orienting every triangle counter-clockwise in the xy projection makes its normal
// point up, and its area vector is ½ Σ over its directed edges of p_a × p_c. Summed over all
// triangles this is ½ Σ over ordered pairs (a, c) of L(a, c) p_a × p_c, where L(a, c) counts the
// base particles strictly left of a → c in projection; an angular sort around each a yields
// every L(a, c) by a sweep. Triangles whose projection is a segment (vertical triangles) have no
// upward side: by convention they contribute nothing, in the exact sum, the sampled estimate and
// the brute-force reference alike.
//
// Degenerate bases (fewer than three positioned particles, all collinear in projection,
// repeated positions) give |area_sum| below kDegenerateArea σ²: then defined = false and the
// axis falls back to the vertical, so θ = 0 and M, sharpness are taken about the vertical.
class MainAxis {
 public:
  static constexpr double kDegenerateArea = 1e-9;  // in units of σ²
  // Up to this many base particles the triple sum (≤ 120 triangles) is cheaper than sorting.
  static constexpr std::size_t kTripleSumMaxBase = 10;

  // points: base particle centres, unwrapped into one image. sigma sets the tolerance.
  // The exact sum: the triple sum for small bases, the angular sweep above that.
  AxisResult exact(std::span<const Vec3> points, double sigma);
  // The angular sweep for any b (exposed so tests check it against the triple sum at every b).
  AxisResult sweep(std::span<const Vec3> points, double sigma);
  // Unbiased estimate from `samples` uniformly drawn triangles (with replacement); cost is
  // O(samples) whatever b is. Deterministic for a given seed.
  AxisResult sampled(std::span<const Vec3> points, double sigma, std::uint32_t samples, std::uint64_t seed);
  // O(b³) triple sum, the definition itself; used by tests and the benchmark as the reference.
  static Vec3 bruteForceAreaSum(std::span<const Vec3> points);

 private:
  AxisResult finish(const Vec3& sum, double sigma, bool sampled) const;

  // Projected direction from the current apex to another base particle.
  struct Ray {
    Eigen::Vector2d d;
    std::int32_t half;  // 0 for angles in [0, π), 1 for [π, 2π)
    std::int32_t index;
  };
  std::vector<Vec3> rel_;
  std::vector<Ray> rays_;
  std::vector<std::int32_t> group_end_;
};

}  // namespace arches::analyzer
