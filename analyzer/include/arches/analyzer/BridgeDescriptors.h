// Shape descriptors of one unwrapped bridge about its main axis: centre of mass, orientation θ,
// moment of inertia M and sharpness, each in the printed mean form and the sum form
// (Pugnaloni & Barker, sections 3.2-3.4).
#pragma once

#include <span>

#include "arches/analyzer/ConfigurationView.h"

namespace arches::analyzer {

struct BridgeShape {
  Vec3 com = Vec3::Zero();  // of the unwrapped members (not wrapped back into the box)
  double theta = 0;         // radians, angle between the main axis and +z
  double inertia = 0;       // M = (1/n) Σ |r_i × u|², r_i from the centre of mass
  double sharpness = 0;     // max_ij |(r_i - r_j)·u| / √M; 0 when n = 1 or M = 0
  // The sum form, kept beside the paper's printed M because the exponents of its Figs. 5 and 6
  // may be those of the sum: inertia_sum = n M and sharpness_sum = sharpness / √n.
  double inertia_sum = 0;    // Σ |r_i × u|²
  double sharpness_sum = 0;  // max_ij |(r_i - r_j)·u| / √(inertia_sum); 0 when n = 1 or the sum is 0
};

class BridgeDescriptors {
 public:
  // members: unwrapped centres; axis: unit main axis. O(n): the pair maximum of the
  // projections is max − min of the projections.
  // M (or the sum) below 1e-18 σ² (members all on the axis) leaves the sharpness 0 rather
  // than infinite.
  static BridgeShape compute(std::span<const Vec3> members, const Vec3& axis, double sigma);
};

}  // namespace arches::analyzer
