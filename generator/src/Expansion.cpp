// Expansion: the homogeneous vertical stretch of a shaking cycle.
#include "arches/generator/Expansion.h"

#include <cmath>
#include <string>

namespace arches::generator {

double expansionOrigin(const Packing& packing) { return packing.sigma() / 2; }

void expand(Packing& packing, CellList& cells, double amplitude, double z_base) {
  if (!(std::isfinite(amplitude) && amplitude >= 0))
    throw InvalidGeometry("shaking amplitude " + std::to_string(amplitude) + " must be finite and non-negative");
  const double factor = 1 + amplitude;
  for (std::size_t i = 0; i < packing.mobileCount(); ++i) {
    const int id = static_cast<int>(i);
    Vec3 p = packing.position(id);
    // Spheres below the origin (none with a base monolayer) are left where they are, so the
    // map never moves a sphere toward the floor.
    if (p.z() > z_base) p.z() = z_base + factor * (p.z() - z_base);
    packing.setPosition(id, p);
    cells.move(id, packing.position(id));
  }
}

}  // namespace arches::generator
