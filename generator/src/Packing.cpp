// Packing: storage and periodic wrapping of sphere centres.
#include "arches/generator/Packing.h"

#include <limits>

namespace arches::generator {

Packing::Packing(PeriodicBox box, double sigma, std::size_t n_mobile)
    : box_(box),
      sigma_(sigma),
      n_mobile_(n_mobile),
      positions_(n_mobile, Vec3::Constant(std::numeric_limits<double>::quiet_NaN())) {
  if (!(std::isfinite(sigma) && sigma > 0))
    throw InvalidGeometry("sphere diameter σ = " + std::to_string(sigma) + " must be finite and positive");
  if (!(std::isfinite(box.lx) && box.lx >= 2 * sigma))
    throw InvalidGeometry("box lx = " + std::to_string(box.lx) + " must be at least 2σ = " + std::to_string(2 * sigma));
  // The generator's neighbour searches (CellList, PeriodicXY) assume both directions periodic.
  if (!box.periodic_x || !box.periodic_y) throw InvalidGeometry("the generator's box must be periodic in x and y");
  if (!(std::isfinite(box.ly) && box.ly >= 2 * sigma))
    throw InvalidGeometry("box ly = " + std::to_string(box.ly) + " must be at least 2σ = " + std::to_string(2 * sigma));
}

int Packing::addBase(const Vec3& p) {
  positions_.push_back(box_.wrap(p));
  return static_cast<int>(positions_.size() - 1);
}

void Packing::setPosition(int id, const Vec3& p) { positions_[static_cast<std::size_t>(id)] = box_.wrap(p); }

}  // namespace arches::generator
