// Centre of mass, θ, moment of inertia and sharpness (mean and sum forms) of an unwrapped bridge.
#include "arches/analyzer/BridgeDescriptors.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace arches::analyzer {

BridgeShape BridgeDescriptors::compute(std::span<const Vec3> members, const Vec3& axis, double sigma) {
  BridgeShape s;
  if (members.empty()) return s;
  for (const Vec3& p : members) s.com += p;
  s.com /= static_cast<double>(members.size());
  s.theta = std::acos(std::clamp(axis.z(), -1.0, 1.0));
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, m = 0;
  for (const Vec3& p : members) {
    const Vec3 r = p - s.com;
    const double along = r.dot(axis);
    m += r.cross(axis).squaredNorm();
    lo = std::min(lo, along);
    hi = std::max(hi, along);
  }
  s.inertia_sum = m;
  s.inertia = m / static_cast<double>(members.size());
  const double tiny = 1e-18 * sigma * sigma;
  if (members.size() >= 2) {
    if (s.inertia > tiny) s.sharpness = (hi - lo) / std::sqrt(s.inertia);
    if (s.inertia_sum > tiny) s.sharpness_sum = (hi - lo) / std::sqrt(s.inertia_sum);
  }
  return s;
}

}  // namespace arches::analyzer
