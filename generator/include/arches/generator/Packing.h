// The state every generator stage works on: a periodic-in-(x, y) box, σ, and sphere centres.
// Sphere ids are the message's (arches/core/Ids.h) from the start: the number N of mobile spheres
// is fixed at construction, so mobile spheres are 0 .. N-1 and the frozen base spheres, appended
// by addBase, are N .. N+B-1. One positions vector indexed by id serves every stage and the
// output alike; nothing maps ids.
#pragma once

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "arches/core/Ids.h"
#include "arches/core/PeriodicBox.h"

namespace arches::generator {

class Packing {
 public:
  // Throws InvalidGeometry unless σ > 0 and both box sides are at least 2σ (below that a
  // sphere could touch two periodic images of one neighbour, which minimum image cannot express).
  // The n_mobile mobile spheres have no position (NaN) until setPosition places them: the
  // sequential deposit places them one at a time, and a sphere not yet placed is in no cell list.
  Packing(PeriodicBox box, double sigma, std::size_t n_mobile);

  const PeriodicBox& box() const { return box_; }
  double sigma() const { return sigma_; }

  std::size_t size() const { return positions_.size(); }
  std::size_t mobileCount() const { return n_mobile_; }
  std::size_t baseCount() const { return positions_.size() - n_mobile_; }
  // One unsigned comparison, false for the negative ids too.
  bool isMobile(int id) const { return static_cast<unsigned>(id) < n_mobile_; }
  bool isBase(int id) const {
    return id >= 0 && static_cast<std::size_t>(id) >= n_mobile_ && static_cast<std::size_t>(id) < positions_.size();
  }
  int baseId(std::size_t j) const { return static_cast<int>(n_mobile_ + j); }

  // The order in which the generator lists a sphere's contacts (the order the support-force
  // balance sees them) and its supports: the floor, then the base spheres, then the mobile
  // spheres, each by id. It is part of what a seed produces: the balance's rounding, the choice
  // among equal forces and equal event times, and the support triples written out follow it.
  bool contactPrecedes(int a, int b) const {
    const bool mobile_a = isMobile(a), mobile_b = isMobile(b);
    return mobile_a != mobile_b ? mobile_b : a < b;
  }

  const Vec3& position(int id) const { return positions_[static_cast<std::size_t>(id)]; }
  const std::vector<Vec3>& positions() const { return positions_; }  // by id

  // Appends a base sphere (wrapped into the box); returns its id, N + (base spheres before it).
  int addBase(const Vec3& p);
  // Stores p wrapped into [0, lx) × [0, ly).
  void setPosition(int id, const Vec3& p);
  // For callers that already hold p inside the box (the Monte Carlo inner loop): no wrap.
  void setWrappedPosition(int id, const Vec3& p) { positions_[static_cast<std::size_t>(id)] = p; }

 private:
  PeriodicBox box_;
  double sigma_;
  std::size_t n_mobile_;
  std::vector<Vec3> positions_;  // mobile spheres 0 .. N-1, then base spheres
};

}  // namespace arches::generator
