// Spheres of several sizes (issue 19): contacts at rᵢ + rⱼ, the floor at rᵢ, φ from each sphere's
// own volume, the bond-order cut-off per pair, and lists equal to `diameter` changing nothing.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "ConfigurationBuilder.h"
#include "SyntheticPacking.h"
#include "arches/analyzer/Analyzer.h"
#include "arches/analyzer/ConfigurationStatistics.h"
#include "arches/analyzer/Invariants.h"

namespace arches::analyzer {
namespace {

using testing::B;
using testing::ConfigurationBuilder;
using testing::kFloor;
using testing::M;
using testing::Ref;

// Three big spheres (d = 1.2) touching in a triangle on the floor, a small one (d = 0.6) resting
// on all three: it touches each at 0.9, and sits h = √(0.9² − 1.2²/3) above their centres.
constexpr double kBig = 1.2, kSmall = 0.6;
const double kRise = std::sqrt(0.81 - kBig * kBig / 3);

ConfigurationBuilder smallOnThreeBig() {
  ConfigurationBuilder b;
  const double r = kBig / std::sqrt(3.0);
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * std::numbers::pi * k / 3;
    const std::int32_t i = b.mobile({3 + r * std::cos(a), 3 + r * std::sin(a), kBig / 2}, {kFloor, kFloor, kFloor});
    b.setMobileDiameter(i, kBig);
  }
  const std::int32_t top = b.mobile({3, 3, kBig / 2 + kRise}, {M(0), M(1), M(2)});
  b.setMobileDiameter(top, kSmall);
  return b;
}

TEST(Polydisperse, SmallSphereOnThreeBigOnesTouchesAndIsStable) {
  const v1::Configuration c = smallOnThreeBig().build();
  const InvariantReport r = checkInvariants(c, 1e-9);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.supports_not_touching, 0u);
  EXPECT_EQ(r.overlapping_pairs, 0u);
  EXPECT_EQ(r.failed_stability, 0u);
  EXPECT_EQ(r.below_floor, 0u);
  EXPECT_EQ(r.floor_supported, 3u);
  EXPECT_LT(r.max_support_gap, 1e-14);
  EXPECT_LT(r.max_overlap, 1e-14);

  const v1::Analysis a = analyze(c, defaultRequest());
  ASSERT_EQ(a.sphere_alpha_size(), 4);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(a.sphere_alpha(i), 0);
  EXPECT_EQ(a.n_bridges(), 4u);
  EXPECT_EQ(a.n_unstabilised(), 0u);
  EXPECT_DOUBLE_EQ(a.z_mean_eq1(), 6.0);
  // The tetrahedron of centres: the big spheres' triangle (side 1.2) and the apex kRise above it.
  EXPECT_NEAR(a.tetrahedron_volume(3), std::sqrt(3.0) / 4 * kBig * kBig * kRise / 3, 1e-15);

  // Measured as one size (σ = 1), the same centres are wrong twice over: the big spheres float
  // 0.1 above the floor and the small one overlaps each of them by a tenth.
  v1::Configuration one_size = c;
  one_size.clear_diameters();
  const InvariantReport wrong = checkInvariants(one_size, 1e-9);
  EXPECT_FALSE(wrong.geometryOk());
  EXPECT_EQ(wrong.overlapping_pairs, 3u);
  EXPECT_EQ(wrong.supports_not_touching, 6u);
  EXPECT_NEAR(wrong.max_overlap, 0.1, 1e-12);
}

TEST(Polydisperse, ASphereIsOnTheFloorAtItsOwnRadius) {
  ConfigurationBuilder b;
  b.mobile({1, 1, 0.3}, {kFloor, kFloor, kFloor});
  b.setMobileDiameter(0, 0.6);
  b.mobile({3, 3, 0.7}, {kFloor, kFloor, kFloor});
  b.setMobileDiameter(1, 1.4);
  EXPECT_TRUE(checkInvariants(b.build(), 1e-12).ok());
  b.mobilePosition(0).z() = 0.29;  // sunk into the floor
  b.mobilePosition(1).z() = 0.71;  // lifted off it
  const InvariantReport r = checkInvariants(b.build(), 1e-6);
  EXPECT_EQ(r.below_floor, 1u);
  EXPECT_EQ(r.supports_not_touching, 2u);
  EXPECT_NEAR(r.max_support_gap, 0.01 / 0.6, 1e-12) << "the gap relative to the sphere's own diameter";
}

TEST(Polydisperse, ASupportTooFarOrTooCloseForThePairIsCaught) {
  ConfigurationBuilder b = smallOnThreeBig();
  b.mobilePosition(3).z() += 0.01;  // lifted off its supports
  const InvariantReport lifted = checkInvariants(b.build(), 1e-6);
  EXPECT_EQ(lifted.supports_not_touching, 3u);
  EXPECT_EQ(lifted.overlapping_pairs, 0u);
  b.mobilePosition(3).z() -= 0.02;  // sunk into them
  const InvariantReport sunk = checkInvariants(b.build(), 1e-6);
  EXPECT_EQ(sunk.overlapping_pairs, 3u);
  EXPECT_GT(sunk.max_overlap, 0.005);
}

// Volume of the part of a sphere (radius r, centre c) below z = cut, by the cap formula.
double volumeBelow(double c, double r, double cut) {
  const double h = std::clamp(cut - (c - r), 0.0, 2 * r);
  return std::numbers::pi * h * h * (3 * r - h) / 3;
}

TEST(Polydisperse, PackingFractionIsTheSumOfEachSpheresOwnVolume) {
  // Wholly inside [0, 4] in a 4σ × 4σ box: two spheres of diameter 1 and one of 2.
  ConfigurationBuilder b(4, 4);
  b.mobile({1, 1, 0.5}, {kFloor, kFloor, kFloor});
  b.mobile({3, 1, 0.5}, {kFloor, kFloor, kFloor});
  b.mobile({2, 3, 1.0}, {kFloor, kFloor, kFloor});
  b.setMobileDiameter(2, 2.0);
  const v1::Configuration c = b.build();
  const double exact = std::numbers::pi / 6 * (1 + 1 + 8) / (4 * 4 * 4);
  EXPECT_NEAR(ConfigurationStatistics::packingFractionBetween(ConfigurationView(c), 0, 4), exact, 1e-15);
  // One size would count three unit spheres.
  v1::Configuration one_size = c;
  one_size.clear_diameters();
  EXPECT_NEAR(ConfigurationStatistics::packingFractionBetween(ConfigurationView(one_size), 0, 4),
              std::numbers::pi / 6 * 3 / 64, 1e-15);
  // The profile, in slabs of 1: the big sphere's slices are its own.
  const auto profile = ConfigurationStatistics::packingFractionProfile(ConfigurationView(c), 0, 1, 4);
  EXPECT_NEAR(profile[0] * 16, 2 * std::numbers::pi / 6 + volumeBelow(1.0, 1.0, 1.0), 1e-12);
  EXPECT_NEAR(profile[1] * 16, volumeBelow(1.0, 1.0, 2.0) - volumeBelow(1.0, 1.0, 1.0), 1e-12);
  EXPECT_NEAR(profile[2] * 16, 0.0, 1e-15);
}

TEST(Polydisperse, SlabRunsFromTheHighestTopsAndCutsEachSphereAtItsOwnRadius) {
  ConfigurationBuilder b(4, 4);
  // Base: a small sphere whose centre is the higher, a big one whose top is: base top 2.0
  // (one size would take the higher centre, 1.2 + 0.5).
  b.base({3, 3, 1.2});
  b.setBaseDiameter(0, 0.5);
  b.base({1, 1, 1.0});
  b.setBaseDiameter(1, 2.0);
  // Tops of the four 2σ columns: 10.5 in three, 10.8 in the fourth (a big sphere whose centre is
  // below its small neighbour's). Free surface (10.8 + 3 × 10.5) / 4 = 10.575.
  const std::array<Ref, 3> floor{kFloor, kFloor, kFloor};
  b.mobile({3, 1, 10}, floor);
  b.mobile({1, 3, 10}, floor);
  b.mobile({3, 3, 10}, floor);
  b.setMobileDiameter(b.mobile({1, 1, 9.8}, floor), 2.0);
  b.setMobileDiameter(b.mobile({1.9, 0.1, 10.2}, floor), 0.5);
  // In the slab [4, 8.575]: one whole (d = 1.6), one cut at the bottom (d = 0.8, [3.7, 4.5]) and
  // one at the top (d = 1.2, [7.7, 8.9]).
  b.setMobileDiameter(b.mobile({3, 3, 6}, floor), 1.6);
  b.setMobileDiameter(b.mobile({1, 3, 4.1}, floor), 0.8);
  b.setMobileDiameter(b.mobile({3, 1, 8.3}, floor), 1.2);
  const v1::Configuration c = b.build();
  ConfigurationStatistics stats;
  const SlabPackingFraction f = stats.packingFraction(ConfigurationView(c), 2.0);
  ASSERT_TRUE(f.defined);
  EXPECT_DOUBLE_EQ(f.base_top, 2.0);
  EXPECT_NEAR(f.free_surface, 10.575, 1e-12);
  EXPECT_NEAR(f.z_min, 4.0, 1e-12);
  EXPECT_NEAR(f.z_max, 8.575, 1e-12);
  const double inside = std::numbers::pi / 6 * 1.6 * 1.6 * 1.6 +
                        (volumeBelow(4.1, 0.4, 8.575) - volumeBelow(4.1, 0.4, 4)) + volumeBelow(8.3, 0.6, 8.575);
  EXPECT_NEAR(f.phi, inside / (16 * 4.575), 1e-14);
  const v1::Analysis a = analyze(c, defaultRequest());
  EXPECT_TRUE(a.phi_defined());
  EXPECT_DOUBLE_EQ(a.phi_bulk(), f.phi);
  EXPECT_DOUBLE_EQ(a.base_top_z(), 2.0);
}

TEST(Polydisperse, BondOrderCutOffScalesWithThePairsMeanDiameter) {
  // Four FCC (100) layers of spheres of diameter 1.5, touching, with σ = 1: the cut-off of 1.3
  // is 1.95 for these pairs, so every sphere has its 12 neighbours and is crystalline; with
  // 1.3σ alone there would be none.
  ConfigurationBuilder b(9, 9);
  const double d = 1.5;
  for (int k = 0; k < 4; ++k)
    for (int x = 0; x < 6; ++x)
      for (int y = 0; y < 6; ++y) {
        const std::int32_t i =
            b.mobile({d * (x + 0.5 * (k % 2)), d * (y + 0.5 * (k % 2)), d * (0.5 + k / std::numbers::sqrt2)},
                     {kFloor, kFloor, kFloor});
        b.setMobileDiameter(i, d);
      }
  v1::AnalysisRequest crystal;
  crystal.set_crystallinity(true);
  const v1::Configuration c = b.build();
  v1::Analysis a = analyze(c, crystal);
  ASSERT_TRUE(a.crystallinity_defined());
  EXPECT_EQ(a.n_crystalline(), 144u);
  EXPECT_EQ(a.largest_crystal(), 144u);
  v1::Configuration one_size = c;
  one_size.clear_diameters();
  a = analyze(one_size, crystal);
  EXPECT_EQ(a.q6_neighbours_mean(), 0.0);
  EXPECT_EQ(a.n_crystalline(), 0u);
}

// The analysis with compute_seconds cleared, as bytes: equal bytes are equal bits (NaN volumes included).
std::string bits(const v1::Configuration& c) {
  v1::AnalysisRequest request = allRequest();
  request.set_pair_distribution(true);
  v1::Analysis a = analyze(c, request);
  a.set_compute_seconds(0);
  return a.SerializeAsString();
}

TEST(Polydisperse, ListsEqualToDiameterGiveTheSameAnalysisBitForBit) {
  synthetic::SyntheticPackingOptions o;
  o.n_mobile = 500;
  const v1::Configuration plain = synthetic::makeSyntheticPacking(o);
  const std::string reference = bits(plain);
  const int n = plain.positions_size() / 3, nb = plain.base_positions_size() / 3;
  ASSERT_GT(nb, 0);
  v1::Configuration mobile_listed = plain, both_listed = plain, base_listed = plain;
  for (int i = 0; i < n; ++i) {
    mobile_listed.add_diameters(plain.diameter());
    both_listed.add_diameters(plain.diameter());
  }
  for (int j = 0; j < nb; ++j) {
    both_listed.add_base_diameters(plain.diameter());
    base_listed.add_base_diameters(plain.diameter());
  }
  EXPECT_EQ(bits(mobile_listed), reference);
  EXPECT_EQ(bits(both_listed), reference);
  EXPECT_EQ(bits(base_listed), reference);
  const InvariantReport r0 = checkInvariants(plain, 1e-9), r1 = checkInvariants(both_listed, 1e-9);
  EXPECT_EQ(r1.max_overlap, r0.max_overlap);
  EXPECT_EQ(r1.max_support_gap, r0.max_support_gap);
  EXPECT_EQ(r1.overlapping_pairs, r0.overlapping_pairs);
  EXPECT_EQ(r1.supports_not_touching, r0.supports_not_touching);

  // One sphere a hair larger is another packing: the view no longer takes it for one size.
  both_listed.set_diameters(7, plain.diameter() * (1 + 1e-15));
  EXPECT_FALSE(ConfigurationView(both_listed).monodisperse());
  EXPECT_TRUE(ConfigurationView(mobile_listed).monodisperse());
}

TEST(Polydisperse, ViewGivesEachSpheresDiameterAndTheRange) {
  ConfigurationBuilder b;
  b.base({1, 1, 0.5});
  b.base({3, 1, 0.7});
  b.setBaseDiameter(1, 1.4);
  b.mobile({1, 3, 0.3});
  b.mobile({3, 3, 0.5});
  b.setMobileDiameter(0, 0.6);
  const v1::Configuration c = b.build();
  const ConfigurationView view(c);
  EXPECT_FALSE(view.monodisperse());
  EXPECT_EQ(view.diameter(0), 0.6);
  EXPECT_EQ(view.diameter(1), 1.0);
  EXPECT_EQ(view.diameter(2), 1.0);
  EXPECT_EQ(view.diameter(3), 1.4);
  EXPECT_EQ(view.radius(3), 0.7);
  EXPECT_DOUBLE_EQ(view.contactDistance(0, 3), 1.0);
  EXPECT_EQ(view.minDiameter(), 0.6);
  EXPECT_EQ(view.maxDiameter(), 1.4);
  EXPECT_EQ(view.sigma(), 1.0);
  // Only the mobile spheres listed, all 2: the base has `diameter`, and the range spans both.
  v1::Configuration mobile_only = c;
  mobile_only.clear_base_diameters();
  mobile_only.set_diameters(0, 2.0);
  mobile_only.set_diameters(1, 2.0);
  const ConfigurationView second(mobile_only);
  EXPECT_FALSE(second.monodisperse());
  EXPECT_EQ(second.diameter(0), 2.0);
  EXPECT_EQ(second.diameter(2), 1.0);
  EXPECT_EQ(second.minDiameter(), 1.0);
  EXPECT_EQ(second.maxDiameter(), 2.0);
}

}  // namespace
}  // namespace arches::analyzer
