// Invariants: pair overlaps through a cell list, support contacts and the support-force test.
#include "arches/analyzer/Invariants.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "arches/analyzer/ConfigurationView.h"
#include "arches/core/CellList.h"
#include "arches/core/SupportForces.h"

namespace arches::analyzer {

bool InvariantReport::geometryOk() const {
  return non_finite == 0 && outside_box == 0 && below_floor == 0 && supports_not_touching == 0 &&
         failed_stability == 0 && overlapping_pairs == 0;
}

bool InvariantReport::ok() const { return geometryOk() && unstable_marked == 0; }

InvariantReport checkInvariants(const v1::Configuration& config, double tolerance) {
  InvariantReport r;
  const ConfigurationView view(config);
  const PeriodicBox& box = view.box();
  const std::int32_t n = view.nMobile(), total = n + view.nBase();
  r.spheres = static_cast<std::size_t>(n);
  for (double v : config.positions()) r.non_finite += !std::isfinite(v);
  for (double v : config.base_positions()) r.non_finite += !std::isfinite(v);
  if (r.non_finite) return r;
  std::vector<Vec3> centres(static_cast<std::size_t>(total));
  for (std::int32_t id = 0; id < total; ++id) centres[static_cast<std::size_t>(id)] = view.position(id);
  // Every pair that can touch is within the largest diameter; a sphere's pairs within its own
  // radius and the largest radius.
  const double largest = view.maxDiameter();
  CellList cells(box, largest);
  for (std::int32_t id = 0; id < total; ++id) cells.insert(id, centres[static_cast<std::size_t>(id)]);
  // Distances are measured against the pair's contact distance rᵢ + rⱼ (σ for one size), and a
  // sphere's height against its own radius, the floor being its mirror image at distance 2rᵢ.
  for (std::int32_t i = 0; i < n; ++i) {
    const Vec3& p = centres[static_cast<std::size_t>(i)];
    r.outside_box += !(p.x() >= 0 && p.x() < box.lx && p.y() >= 0 && p.y() < box.ly);
    r.below_floor += p.z() < view.radius(i) - tolerance * view.diameter(i);
  }
  // Pairs involving at least one mobile sphere (the base is built separately and checked by its own tests).
  for (std::int32_t i = 0; i < n; ++i) {
    const Vec3& p = centres[static_cast<std::size_t>(i)];
    cells.forEachNear(p, view.radius(i) + 0.5 * largest, [&](int j) {
      if (j == i || (j < n && j < i)) return;
      const double d = box.minimumImage(centres[static_cast<std::size_t>(j)] - p).norm();
      const double contact = view.contactDistance(i, j);
      r.max_overlap = std::max(r.max_overlap, (contact - d) / contact);
      r.overlapping_pairs += d < contact - tolerance * contact;
    });
  }
  std::vector<Vec3> normals;
  for (std::int32_t i = 0; i < n; ++i) {
    const Vec3& p = centres[static_cast<std::size_t>(i)];
    const std::int32_t* s = view.supports(i);
    if (s[0] == kUnstableId) {
      ++r.unstable_marked;
      continue;
    }
    if (s[0] == kFloorId) {
      ++r.floor_supported;
      const double gap = std::abs(p.z() - view.radius(i));
      r.max_support_gap = std::max(r.max_support_gap, gap / view.diameter(i));
      r.supports_not_touching += gap > tolerance * view.diameter(i);
      continue;
    }
    normals.clear();
    for (int k = 0; k < 3; ++k) {
      const Vec3 d = box.minimumImage(p - centres[static_cast<std::size_t>(s[k])]);
      const double contact = view.contactDistance(i, s[k]);
      const double gap = std::abs(d.norm() - contact);
      r.max_support_gap = std::max(r.max_support_gap, gap / contact);
      r.supports_not_touching += gap > tolerance * contact;
      normals.push_back(d.normalized());
    }
    const SupportForces f = solveSupportForces(normals);
    r.failed_stability += !(carriesWeight(f) && f.active.size() == 3);
  }
  return r;
}

}  // namespace arches::analyzer
