// The facade: validation before work, only the requested descriptors, reuse across calls, and
// the slab packing fraction against an independent numerical integral.
#include "arches/analyzer/Analyzer.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ConfigurationBuilder.h"
#include "SyntheticPacking.h"
#include "arches/analyzer/ConfigurationStatistics.h"
#include "arches/schema/ConfigurationValidator.h"

namespace arches::analyzer {
namespace {

using testing::B;
using testing::ConfigurationBuilder;
using ::testing::HasSubstr;

v1::Configuration packing() {
  synthetic::SyntheticPackingOptions o;
  o.n_mobile = 500;
  return synthetic::makeSyntheticPacking(o);
}

TEST(Analyzer, ComputesOnlyWhatIsRequested) {
  const v1::Configuration c = packing();
  v1::AnalysisRequest only_states;
  only_states.set_sphere_states(true);
  v1::Analysis a = analyze(c, only_states);
  EXPECT_EQ(a.sphere_alpha_size(), 500);
  EXPECT_EQ(a.p_alpha_size(), 4);
  EXPECT_EQ(a.bridges_size(), 0);
  EXPECT_EQ(a.size_counts_size(), 0);
  EXPECT_EQ(a.tetrahedron_volume_size(), 0);
  EXPECT_FALSE(a.phi_defined());

  v1::AnalysisRequest only_bridges;
  only_bridges.set_bridges(true);
  a = analyze(c, only_bridges);
  EXPECT_GT(a.bridges_size(), 0);
  EXPECT_EQ(a.sphere_alpha_size(), 0);
  for (const auto& b : a.bridges()) {
    EXPECT_FALSE(b.axis_defined());  // no geometry computed
    EXPECT_EQ(b.inertia(), 0.0);
  }

  v1::AnalysisRequest geometry;
  geometry.set_bridge_geometry(true);  // implies the bridges themselves
  a = analyze(c, geometry);
  EXPECT_GT(a.bridges_size(), 0);
  EXPECT_TRUE(a.bridges(0).axis_defined());
  EXPECT_EQ(a.request().bridge_geometry(), true);
}

TEST(Analyzer, CrystallinityAndGOfROnlyWhenRequestedWithTheRequestsThresholds) {
  // Four FCC (100) layers in the 6σ box: every sphere crystalline at the default thresholds.
  ConfigurationBuilder b;
  for (int k = 0; k < 4; ++k)
    for (int x = 0; x < 6; ++x)
      for (int y = 0; y < 6; ++y)
        b.mobile({x + 0.5 * (k % 2), y + 0.5 * (k % 2), 0.5 + k / std::numbers::sqrt2},
                 {testing::kFloor, testing::kFloor, testing::kFloor});
  const v1::Configuration c = b.build();
  v1::AnalysisRequest states;
  states.set_sphere_states(true);
  v1::Analysis a = analyze(c, states);
  EXPECT_FALSE(a.crystallinity_defined());
  EXPECT_EQ(a.n_crystalline(), 0u);
  EXPECT_EQ(a.pair_distribution_size(), 0);

  v1::AnalysisRequest crystal;
  crystal.set_crystallinity(true);
  a = analyze(c, crystal);
  EXPECT_TRUE(a.crystallinity_defined());
  EXPECT_EQ(a.n_crystalline(), 144u);
  EXPECT_DOUBLE_EQ(a.crystalline_fraction(), 1.0);
  EXPECT_EQ(a.largest_crystal(), 144u);
  EXPECT_GT(a.q6_global(), 0.5);
  EXPECT_EQ(a.sphere_alpha_size(), 0) << "nothing else computed";
  EXPECT_EQ(a.pair_distribution_size(), 0);
  EXPECT_FALSE(defaultRequest().crystallinity()) << "on request: it costs more than the rest together";
  EXPECT_TRUE(allRequest().crystallinity()) << "the store's request all has it";
  EXPECT_FALSE(allRequest().pair_distribution()) << "the g(r) diagnostic is asked for by name";

  crystal.set_crystal_min_bonds(13);  // more than the 12 neighbours of a perfect crystal
  EXPECT_EQ(analyze(c, crystal).n_crystalline(), 0u);
  crystal.set_crystal_min_bonds(0);
  crystal.set_crystal_cutoff(0.9);  // below contact: no neighbours
  EXPECT_EQ(analyze(c, crystal).q6_neighbours_mean(), 0.0);

  v1::AnalysisRequest gr;
  gr.set_pair_distribution(true);
  ConfigurationBuilder tall;
  for (int k = 0; k < 16; ++k)
    for (int x = 0; x < 6; ++x)
      for (int y = 0; y < 6; ++y) tall.mobile({x + 0.5 * (k % 2), y + 0.5 * (k % 2), 0.5 + k / std::numbers::sqrt2});
  a = analyze(tall.build(), gr);
  EXPECT_EQ(a.pair_distribution_size(), 125);
  EXPECT_DOUBLE_EQ(a.pair_distribution_bin(), 0.02);
  EXPECT_FALSE(a.crystallinity_defined());
  EXPECT_EQ(analyze(c, gr).pair_distribution_size(), 0) << "four layers leave no slab 3σ from floor and top";
}

TEST(Analyzer, ReusedAnalyzerGivesTheSameAnswer) {
  const v1::Configuration c = packing();
  Analyzer analyzer;
  v1::Analysis out;
  analyzer.analyze(c, defaultRequest(), out);
  const std::string first = out.bridges(0).SerializeAsString() + std::to_string(out.z_mean_eq1());
  ConfigurationBuilder small;
  small.mobile({1, 1, 0.5}, {testing::kFloor, testing::kFloor, testing::kFloor});
  analyzer.analyze(small.build(), defaultRequest(), out);
  EXPECT_EQ(out.bridges_size(), 1);
  analyzer.analyze(c, defaultRequest(), out);
  EXPECT_EQ(out.bridges(0).SerializeAsString() + std::to_string(out.z_mean_eq1()), first);
}

TEST(Analyzer, SampledAxisIsUsedOnlyAboveTheThreshold) {
  const v1::Configuration c = packing();
  v1::AnalysisRequest r = defaultRequest();
  r.set_axis_method(v1::AXIS_METHOD_SAMPLED);
  r.set_axis_exact_max_base(5);
  r.set_axis_samples(2000);
  const v1::Analysis sampled = analyze(c, r);
  const v1::Analysis exact = analyze(c, defaultRequest());
  int n_sampled = 0;
  for (int l = 0; l < sampled.bridges_size(); ++l) {
    const auto& s = sampled.bridges(l);
    const auto& e = exact.bridges(l);
    if (s.n_base() > 5 && s.axis_defined()) {
      EXPECT_EQ(s.axis_method(), v1::AXIS_METHOD_SAMPLED);
      EXPECT_NEAR(s.theta(), e.theta(), 0.1);  // 2000 draws from at most a few hundred triangles
      ++n_sampled;
    } else {
      EXPECT_EQ(s.axis_method(), v1::AXIS_METHOD_EXACT);
      EXPECT_EQ(s.theta(), e.theta());
    }
  }
  EXPECT_GT(n_sampled, 0);
}

// Every malformed configuration is refused before any work, with a message naming the problem.
std::string refusal(const v1::Configuration& c) {
  try {
    analyze(c, defaultRequest());
  } catch (const schema::InvalidConfiguration& e) {
    return e.what();
  }
  return "accepted";
}

v1::Configuration valid() {
  ConfigurationBuilder b;
  const int q0 = b.base({2, 3, 0.5}), q1 = b.base({3, 3.8, 0.5}), q2 = b.base({3.5, 2.5, 0.5});
  b.mobile({2.9, 3.1, 1.2}, {B(q0), B(q1), B(q2)});
  b.mobile({2.9, 3.1, 2.2}, {testing::M(0), B(q1), B(q2)});
  return b.build();
}

TEST(Analyzer, RefusesBadInputNamingTheProblem) {
  EXPECT_EQ(refusal(valid()), "accepted");
  v1::Configuration c = valid();
  c.add_positions(1.0);
  EXPECT_THAT(refusal(c), HasSubstr("not a multiple of 3"));
  c = valid();
  c.add_supports(3);
  EXPECT_THAT(refusal(c), HasSubstr("supports has 7 entries"));
  c = valid();
  c.set_supports(4, 99);
  EXPECT_THAT(refusal(c), HasSubstr("supports[4] (sphere 1) = 99 is out of range"));
  c = valid();
  c.set_supports(3, 1);
  EXPECT_THAT(refusal(c), HasSubstr("cannot support itself"));
  c = valid();
  c.set_positions(2, std::numeric_limits<double>::quiet_NaN());
  EXPECT_THAT(refusal(c), HasSubstr("positions[2] = nan is not finite"));
  c = valid();
  c.set_base_positions(0, std::numeric_limits<double>::infinity());
  EXPECT_THAT(refusal(c), HasSubstr("base_positions[0] = inf is not finite"));
  c = valid();
  c.clear_positions();
  c.clear_supports();
  EXPECT_THAT(refusal(c), HasSubstr("empty configuration"));
  c = valid();
  c.set_supports(5, c.supports(4));
  EXPECT_THAT(refusal(c), HasSubstr("lists the same support twice"));
}

double numericSlabVolume(double centre, double lo, double hi) {
  // Midpoint rule over the sphere's cross-sections: an independent check of the cap formula.
  const int steps = 200000;
  double v = 0;
  const double a = std::max(lo, centre - 0.5), b = std::min(hi, centre + 0.5);
  if (b <= a) return 0;
  const double h = (b - a) / steps;
  for (int k = 0; k < steps; ++k) {
    const double t = a + (k + 0.5) * h - centre;
    v += std::numbers::pi * (0.25 - t * t) * h;
  }
  return v;
}

TEST(ConfigurationStatistics, SlabPackingFractionCountsSphereVolumeInsideTheSlab) {
  // Four top spheres, one per 2σ column of a 4σ box, at z = 10: free surface 10.5, slab
  // [2, 8.5] above the flat floor. Inside: one whole sphere, half of one cut at z = 2, and a
  // cap of one cut at 8.5.
  ConfigurationBuilder b(4, 4);
  for (double x : {1.0, 3.0})
    for (double y : {1.0, 3.0}) b.mobile({x, y, 10.0}, {testing::kFloor, testing::kFloor, testing::kFloor});
  const double centres[] = {5.0, 2.0, 8.3};
  for (double z : centres) b.mobile({1.5, 1.5, z}, {testing::kFloor, testing::kFloor, testing::kFloor});
  const v1::Configuration c = b.build();
  ConfigurationStatistics stats;
  const SlabPackingFraction f = stats.packingFraction(ConfigurationView(c), 2.0);
  ASSERT_TRUE(f.defined);
  EXPECT_DOUBLE_EQ(f.base_top, 0.0);
  EXPECT_DOUBLE_EQ(f.free_surface, 10.5);
  EXPECT_DOUBLE_EQ(f.z_min, 2.0);
  EXPECT_DOUBLE_EQ(f.z_max, 8.5);
  double volume = 0;
  for (double z : centres) volume += numericSlabVolume(z, 2.0, 8.5);
  EXPECT_NEAR(f.phi, volume / (16 * 6.5), 1e-9);
  EXPECT_NEAR(volume, std::numbers::pi / 6 * 1.5 + numericSlabVolume(8.3, 2, 8.5), 1e-9);
}

TEST(ConfigurationStatistics, ShallowPackingHasNoBulkSlab) {
  ConfigurationBuilder b;
  b.mobile({1, 1, 0.5}, {testing::kFloor, testing::kFloor, testing::kFloor});
  const v1::Analysis a = analyze(b.build(), defaultRequest());
  EXPECT_FALSE(a.phi_defined());
  EXPECT_EQ(a.phi_bulk(), 0.0);
}

TEST(ConfigurationStatistics, BaseTopIsTheHighestBaseSphereTop) {
  const v1::Analysis a = analyze(valid(), defaultRequest());
  EXPECT_DOUBLE_EQ(a.base_top_z(), 1.0);
}

}  // namespace
}  // namespace arches::analyzer
