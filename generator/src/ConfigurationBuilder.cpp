// ConfigurationBuilder: positions, supports and contacts in the message's ids, GenerationInfo.
#include "arches/generator/ConfigurationBuilder.h"

#include <algorithm>
#include <stdexcept>

#include "arches/core/CellList.h"
#include "arches/core/Ids.h"
#include "arches/schema/SchemaVersion.h"

namespace arches::generator {

std::string generatorVersion() { return std::string("arches-generator ") + ARCHES_VERSION; }

std::vector<std::pair<int, int>> touchingPairs(const Packing& packing, double contact_distance) {
  CellList cells(packing.box(), std::max(packing.sigma(), contact_distance));
  for (std::size_t i = 0; i < packing.size(); ++i)
    cells.insert(static_cast<int>(i), packing.position(static_cast<int>(i)));
  std::vector<std::pair<int, int>> out;
  const double sigma = packing.sigma();
  for (std::size_t i = 0; i < packing.size(); ++i) {
    const Vec3& p = packing.position(static_cast<int>(i));
    if (p.z() - sigma / 2 <= contact_distance - sigma) out.emplace_back(static_cast<int>(i), kFloorId);
    cells.forEachNear(p, contact_distance, [&](int j) {
      if (j <= static_cast<int>(i)) return;
      if (packing.box().minimumImage(packing.position(j) - p).norm() <= contact_distance)
        out.emplace_back(static_cast<int>(i), j);
    });
  }
  std::sort(out.begin(), out.end());
  return out;
}

v1::Configuration toConfiguration(const Packing& packing, const std::vector<SupportIds>& supports, const RunInfo& info,
                                  double contact_distance) {
  if (supports.size() != packing.mobileCount())
    throw std::invalid_argument("toConfiguration: " + std::to_string(supports.size()) + " support triples for " +
                                std::to_string(packing.mobileCount()) + " mobile spheres");
  v1::Configuration c;
  c.set_schema_version(kSchemaVersion);
  c.set_run_id(info.run_id);
  c.set_sequence(info.sequence);
  c.set_cycle(info.cycle);
  c.mutable_box()->set_lx(packing.box().lx);
  c.mutable_box()->set_ly(packing.box().ly);
  c.mutable_box()->set_periodic_x(true);
  c.mutable_box()->set_periodic_y(true);
  c.set_diameter(packing.sigma());
  const auto n_mobile = static_cast<int>(packing.mobileCount());
  const auto n_total = static_cast<int>(packing.size());
  for (int i = 0; i < n_mobile; ++i)
    for (int k = 0; k < 3; ++k) c.add_positions(packing.position(i)[k]);
  for (int i = n_mobile; i < n_total; ++i)
    for (int k = 0; k < 3; ++k) c.add_base_positions(packing.position(i)[k]);
  for (const auto& s : supports)
    for (int id : s) c.add_supports(id);
  for (const auto& [a, b] : touchingPairs(packing, contact_distance)) {
    c.add_contacts(a);
    c.add_contacts(b);
  }
  auto* g = c.mutable_generation();
  g->set_kind(info.kind);
  g->set_seed(info.seed);
  g->set_amplitude(info.amplitude);
  g->set_generator_version(generatorVersion());
  for (const auto& [k, v] : info.parameters) (*g->mutable_parameters())[k] = v;
  return c;
}

}  // namespace arches::generator
