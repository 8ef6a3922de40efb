// Base: RSA of discs of diameter σ on the floor, completed exactly at circle–circle vertices.
#include "arches/generator/Base.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "arches/core/CellList.h"
#include "arches/core/Random.h"

namespace arches::generator {

BaseKind parseBaseKind(const std::string& name) {
  if (name == "rsa") return BaseKind::Rsa;
  if (name == "flat") return BaseKind::Flat;
  throw InvalidGeometry("unknown base kind '" + name + "' (expected rsa or flat)");
}

std::string toString(BaseKind kind) { return kind == BaseKind::Rsa ? "rsa" : "flat"; }

namespace {

// Smallest distance from point p (in the floor plane) to any stored centre.
double nearestDistance(const Packing& packing, const CellList& cells, const Vec3& p, double reach) {
  double best = std::numeric_limits<double>::infinity();
  cells.forEachNear(
      p, reach, [&](int id) { best = std::min(best, packing.box().minimumImage(packing.position(id) - p).norm()); });
  return best;
}

// Points at exactly σ from two base centres and at >= σ from all others: the corners of any
// region of the floor still free for a new disc (a free region always has such corners once
// the layer is dense enough that no free region is a whole disc). `cells` holds the base alone.
std::vector<Vec3> freeVertices(const Packing& packing, const CellList& cells) {
  const double s = packing.sigma();
  std::vector<Vec3> out;
  for (std::size_t n = 0; n < packing.baseCount(); ++n) {
    const int i = packing.baseId(n);
    const Vec3& a = packing.position(i);
    cells.forEachNear(a, 2 * s, [&](int j) {
      if (j <= i) return;
      const Vec3 b = packing.box().imageNear(packing.position(j), a);
      const Vec3 d = b - a;
      const double l = d.norm();
      if (!(l < 2 * s) || !(l > 0)) return;
      const Vec3 mid = a + d / 2;
      const Vec3 perp = Vec3(-d.y(), d.x(), 0.0) / l;
      const double off = std::sqrt(s * s - l * l / 4);
      for (double sign : {1.0, -1.0}) {
        Vec3 v = mid + sign * off * perp;
        double nearest = std::numeric_limits<double>::infinity();
        cells.forEachNear(v, s, [&](int k) {
          if (k == i || k == j) return;
          nearest = std::min(nearest, packing.box().minimumImage(packing.position(k) - v).norm());
        });
        if (nearest >= s) out.push_back(packing.box().wrap(v));
      }
    });
  }
  return out;
}

}  // namespace

BaseReport buildBase(Packing& packing, const BaseOptions& options, std::uint64_t seed) {
  if (packing.baseCount() != 0) throw std::logic_error("buildBase needs a packing without base spheres");
  BaseReport report;
  if (options.kind == BaseKind::Flat) return report;
  if (!(options.random_attempts_per_area >= 0))
    throw InvalidGeometry("base random attempts per area " + std::to_string(options.random_attempts_per_area) +
                          " must be >= 0");
  const double s = packing.sigma();
  const PeriodicBox& box = packing.box();
  CellList cells(box, s);
  Random rng(seed);
  const double z = s / 2;
  const auto attempts = static_cast<std::size_t>(options.random_attempts_per_area * box.lx * box.ly / (s * s));
  auto place = [&](const Vec3& p) {
    const int id = packing.addBase(p);
    cells.insert(id, packing.position(id));
  };
  for (std::size_t t = 0; t < attempts; ++t) {
    const Vec3 p(rng.uniform(0, box.lx), rng.uniform(0, box.ly), z);
    if (nearestDistance(packing, cells, p, s) < s) continue;
    place(p);
    ++report.random_phase;
  }
  // Exact completion: while a free corner exists, put a disc on a randomly chosen one. A free
  // region without corners (only possible while the exclusion discs do not yet overlap, i.e.
  // after too few random trials) is caught by a scan of a σ/16 grid.
  for (;;) {
    const auto free = freeVertices(packing, cells);
    if (!free.empty()) {
      const auto pick = static_cast<std::size_t>(rng.uniform() * static_cast<double>(free.size()));
      place(free[std::min(pick, free.size() - 1)]);
      ++report.completion;
      continue;
    }
    bool placed = false;
    const double step = s / 16;
    for (double x = 0; x < box.lx && !placed; x += step)
      for (double y = 0; y < box.ly && !placed; y += step)
        if (nearestDistance(packing, cells, Vec3(x, y, z), s) >= s) {
          place(Vec3(x, y, z));
          ++report.completion;
          placed = true;
        }
    if (!placed) break;
  }
  report.coverage = static_cast<double>(packing.baseCount()) * (M_PI * s * s / 4) / (box.lx * box.ly);
  return report;
}

bool floorReachable(const Packing& packing) {
  if (packing.baseCount() == 0) return true;
  // Project the base onto the plane z = σ/2, where the corner test applies.
  Packing flat(packing.box(), packing.sigma(), 0);
  CellList cells(packing.box(), packing.sigma());
  for (std::size_t k = 0; k < packing.baseCount(); ++k) {
    Vec3 p = packing.position(packing.baseId(k));
    p.z() = packing.sigma() / 2;
    const int id = flat.addBase(p);
    cells.insert(id, flat.position(id));
  }
  return !freeVertices(flat, cells).empty();
}

}  // namespace arches::generator
