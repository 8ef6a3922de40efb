// The simulation box and its periodic geometry, shared by the generator and the analyzer:
// [0, lx) × [0, ly) × [0, ∞), x and y periodic (each may be switched off for a message that says
// so), z never; the floor is the plane z = 0.
#pragma once

#include <cmath>
#include <stdexcept>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products for every user of Vec3

namespace arches {

using Vec3 = Eigen::Vector3d;

// A geometric parameter that cannot describe a valid packing (the message names the value).
struct InvalidGeometry : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Minimum image of a separation known to lie in (−1.5 l, 1.5 l) (half = l / 2): one conditional
// shift, no division. Callers that cannot promise the range use PeriodicBox::minimumImage.
inline double oneBoxImage(double d, double l, double half) {
  if (d > half) return d - l;
  if (d < -half) return d + l;
  return d;
}

struct PeriodicBox {
  double lx = 6.0;
  double ly = 6.0;
  bool periodic_x = true;
  bool periodic_y = true;

  // Shortest periodic representative of a displacement (z untouched).
  Vec3 minimumImage(Vec3 d) const {
    if (periodic_x) d.x() = nearestImage(d.x(), lx);
    if (periodic_y) d.y() = nearestImage(d.y(), ly);
    return d;
  }
  // The periodic image of q nearest to p.
  Vec3 imageNear(const Vec3& q, const Vec3& p) const { return p + minimumImage(q - p); }
  // p moved into [0, lx) × [0, ly) along its periodic directions.
  Vec3 wrap(Vec3 p) const {
    if (periodic_x) p.x() = wrapCoordinate(p.x(), lx);
    if (periodic_y) p.y() = wrapCoordinate(p.y(), ly);
    return p;
  }

  // d − l·nearbyint(d / l). The separations met in a packing are within 1.5 l, where one
  // conditional shift gives the same without the division (a tenth of a contact search's time).
  static double nearestImage(double d, double l) {
    const double half = 0.5 * l;
    if (d > -3 * half && d < 3 * half) return oneBoxImage(d, l, half);
    return d - l * std::nearbyint(d / l);
  }
  // wrapCoordinate for an x at most one side outside [0, l) (a trial move from a wrapped centre),
  // with one conditional shift instead of the division; the result is the same.
  static double wrapCoordinateNear(double x, double l) {
    if (x < 0) {
      x += l;
      if (x >= l) x = 0;  // −tiny + l rounds to l
    } else if (x >= l) {
      x -= l;
    }
    return x;
  }
  static double wrapCoordinate(double x, double l) {
    double w = x - l * std::floor(x / l);
    // floor() can leave w == l after rounding for x just below a multiple of l.
    if (w >= l) w -= l;
    if (w < 0) w = 0;
    return w;
  }
};

// The periodic x and y of a box as two-lane vectors (GCC/Clang vector extensions: one SSE2 or NEON
// register), for squaredSeparationNear. Both directions periodic.
struct PeriodicXY {
  using Lanes = double __attribute__((vector_size(16)));
  using Mask = long long __attribute__((vector_size(16)));
  Lanes side, half;
  explicit PeriodicXY(const PeriodicBox& box) : side{box.lx, box.ly}, half{box.lx / 2, box.ly / 2} {}
  // True if p lies within half a box of it in x and y, so that p's separation from any stored
  // (wrapped) centre is within the 1.5 sides squaredSeparationNear needs.
  bool servesPoint(const Vec3& p) const {
    return std::abs(p.x() - half[0]) < side[0] && std::abs(p.y() - half[1]) < side[1];
  }
};

// |minimum image of q − p|² when the x and y separations lie in (−1.5 l, 1.5 l), as oneBoxImage
// assumes, with x and y shifted together by lane masks instead of branches: whether a neighbour
// lies across the periodic edge is a coin toss for spheres near it, and those branches were the
// worst-predicted of the neighbour loops. The shifted values are oneBoxImage's (a shift by 0
// changes nothing), summed as (x² + y²) + z².
inline double squaredSeparationNear(const Vec3& q, const Vec3& p, const PeriodicXY& period) {
  using Lanes = PeriodicXY::Lanes;
  using Mask = PeriodicXY::Mask;
  Lanes d = Lanes{q.x(), q.y()} - Lanes{p.x(), p.y()};
  d -= Lanes(Mask(d > period.half) & Mask(period.side));
  d += Lanes(Mask(d < -period.half) & Mask(period.side));
  const double dz = q.z() - p.z();
  const Lanes d2 = d * d;
  return d2[0] + d2[1] + dz * dz;
}

}  // namespace arches
