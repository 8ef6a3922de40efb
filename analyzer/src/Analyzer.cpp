// The facade: validation, then only the requested computations, written into an Analysis.
#include "arches/analyzer/Analyzer.h"

#include <algorithm>
#include <chrono>

#include "arches/analyzer/BridgeDescriptors.h"
#include "arches/schema/ConfigurationIO.h"
#include "arches/schema/ConfigurationValidator.h"
#include "arches/schema/SchemaVersion.h"

namespace arches::analyzer {

v1::AnalysisRequest defaultRequest() {
  v1::AnalysisRequest r;
  r.set_sphere_states(true);
  r.set_bridges(true);
  r.set_bridge_geometry(true);
  r.set_tetrahedra(true);
  r.set_packing_fraction(true);
  r.set_axis_method(v1::AXIS_METHOD_EXACT);
  return r;
}

v1::AnalysisRequest allRequest() {
  v1::AnalysisRequest r = defaultRequest();
  r.set_crystallinity(true);
  return r;
}

v1::Analysis Analyzer::analyze(const v1::Configuration& config, const v1::AnalysisRequest& request) {
  v1::Analysis out;
  analyze(config, request, out);
  return out;
}

void Analyzer::analyze(const v1::Configuration& config, const v1::AnalysisRequest& request, v1::Analysis& out) {
  const auto t0 = std::chrono::steady_clock::now();
  out.Clear();
  schema::validate(config);
  const ConfigurationView view(config);
  const std::int32_t n = view.nMobile();

  out.set_schema_version(kSchemaVersion);
  out.set_run_id(config.run_id());
  out.set_sequence(config.sequence());
  out.set_cycle(config.cycle());
  *out.mutable_request() = request;
  out.set_n_mobile(static_cast<std::uint32_t>(n));
  out.set_analyzer_version(schema::versionString());
  std::int32_t unstable = 0;
  for (std::int32_t i = 0; i < n; ++i) unstable += !view.isStabilised(i);
  out.set_n_unstabilised(static_cast<std::uint32_t>(unstable));
  out.set_n_stabilised(static_cast<std::uint32_t>(n - unstable));

  const bool want_geometry = request.bridge_geometry();
  const bool want_bridges = request.bridges() || want_geometry;
  if (request.sphere_states() || want_bridges) graph_.compute(view);

  if (request.sphere_states()) {
    const SphereStateStatistics s = ConfigurationStatistics::sphereStates(view, graph_);
    for (double p : s.p_alpha) out.add_p_alpha(p);
    out.set_z_mean_eq1(s.z_eq1);
    out.set_z_mean_contacts(s.z_contacts);
    out.mutable_sphere_alpha()->Add(graph_.alpha().begin(), graph_.alpha().end());
  }

  if (want_bridges) {
    bridges_.compute(view, graph_);
    ConfigurationStatistics::sizeCounts(bridges_, counts_);
    out.mutable_size_counts()->Add(counts_.begin(), counts_.end());
    out.mutable_sphere_bridge()->Add(bridges_.labels().begin(), bridges_.labels().end());
    const std::uint32_t nb = bridges_.numBridges();
    out.set_n_bridges(nb);
    out.mutable_bridges()->Reserve(static_cast<int>(nb));

    const bool sampled_allowed = request.axis_method() == v1::AXIS_METHOD_SAMPLED;
    const std::uint32_t exact_max =
        request.axis_exact_max_base() ? request.axis_exact_max_base() : kDefaultAxisExactMaxBase;
    const std::uint32_t samples = request.axis_samples() ? request.axis_samples() : kDefaultAxisSamples;
    for (std::uint32_t l = 0; l < nb; ++l) {
      v1::Bridge* b = out.add_bridges();
      const auto members = bridges_.members(l);
      const auto base = bridges_.base(l);
      b->set_label(l);
      b->set_size(static_cast<std::uint32_t>(members.size()));
      b->mutable_members()->Add(members.begin(), members.end());
      b->mutable_base()->Add(base.begin(), base.end());
      b->set_n_base(static_cast<std::uint32_t>(base.size()));
      b->set_mutual_pairs(bridges_.mutualPairs(l));
      b->set_string_like(bridges_.stringLike(l));
      b->set_unstabilised(bridges_.unstabilised(l));
      if (!want_geometry) continue;

      unwrapper_.compute(view, graph_, bridges_, l);
      AxisResult axis;
      if (sampled_allowed && unwrapper_.base().size() > exact_max) {
        axis = axis_.sampled(unwrapper_.base(), view.sigma(), samples, static_cast<std::uint64_t>(members[0]));
      } else {
        axis = axis_.exact(unwrapper_.base(), view.sigma());
      }
      const BridgeShape shape = BridgeDescriptors::compute(unwrapper_.members(), axis.axis, view.sigma());
      const Vec3 com = view.box().wrap(shape.com);
      b->set_com_x(com.x());
      b->set_com_y(com.y());
      b->set_com_z(com.z());
      b->set_axis_x(axis.axis.x());
      b->set_axis_y(axis.axis.y());
      b->set_axis_z(axis.axis.z());
      b->set_theta(shape.theta);
      b->set_inertia(shape.inertia);
      b->set_sharpness(shape.sharpness);
      b->set_inertia_sum(shape.inertia_sum);
      b->set_sharpness_sum(shape.sharpness_sum);
      b->set_wraps(unwrapper_.wraps());
      b->set_axis_defined(axis.defined);
      b->set_axis_method(axis.sampled ? v1::AXIS_METHOD_SAMPLED : v1::AXIS_METHOD_EXACT);
    }
  }

  if (request.tetrahedra()) {
    auto* volumes = out.mutable_tetrahedron_volume();
    volumes->Resize(n, 0.0);
    ConfigurationStatistics::tetrahedronVolumes(view, {volumes->mutable_data(), static_cast<std::size_t>(n)});
  }

  if (request.packing_fraction()) {
    const double margin = request.slab_margin() > 0 ? request.slab_margin() : kDefaultSlabMargin;
    const SlabPackingFraction f = statistics_.packingFraction(view, margin);
    out.set_phi_bulk(f.phi);
    out.set_phi_defined(f.defined);
    out.set_slab_z_min(f.z_min);
    out.set_slab_z_max(f.z_max);
    out.set_base_top_z(f.base_top);
    out.set_free_surface_z(f.free_surface);
  }

  if (request.crystallinity()) {
    CrystallinityThresholds t;
    if (request.crystal_cutoff() != 0) t.cutoff = request.crystal_cutoff();
    if (request.crystal_bond() != 0) t.bond = request.crystal_bond();
    if (request.crystal_min_bonds() != 0) t.min_bonds = request.crystal_min_bonds();
    const CrystallinityResult c = crystallinity_.compute(view, t);
    out.set_crystallinity_defined(c.defined);
    out.set_n_crystalline(c.n_crystalline);
    out.set_crystalline_fraction(c.crystalline_fraction);
    out.set_largest_crystal(c.largest_crystal);
    out.set_largest_crystal_z_min(c.largest_crystal_z_min);
    out.set_largest_crystal_z_max(c.largest_crystal_z_max);
    out.set_q6_global(c.q6_global);
    out.set_q6_mean(c.q6_mean);
    out.set_q6_neighbours_mean(c.neighbours_mean);
    out.set_crystal_bonds(c.crystal_bonds);
    out.set_crystal_bonds_horizontal(c.crystal_bonds_horizontal);
    out.set_crystal_bonds_aligned(c.crystal_bonds_aligned);
  }

  if (request.pair_distribution() && crystallinity_.pairDistribution(view, kPairDistributionMax, kPairDistributionBin,
                                                                     kPairDistributionMargin, pair_distribution_)) {
    out.mutable_pair_distribution()->Add(pair_distribution_.begin(), pair_distribution_.end());
    out.set_pair_distribution_bin(kPairDistributionBin * view.sigma());
  }

  out.set_compute_seconds(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

v1::Analysis analyze(const v1::Configuration& config, const v1::AnalysisRequest& request) {
  Analyzer analyzer;
  return analyzer.analyze(config, request);
}

}  // namespace arches::analyzer
