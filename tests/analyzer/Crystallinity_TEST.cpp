// The local bond order on references whose answer is known: the l = 6 harmonics against their
// closed forms, perfect FCC and HCP blocks (every sphere crystalline, the textbook q6), a random
// packing and an ideal gas (nothing crystalline), blocks across the periodic seams, a rotated
// crystallite, the crystal's orientation in the box, base spheres, and g(r).
#include "arches/analyzer/Crystallinity.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "ConfigurationBuilder.h"

namespace arches::analyzer {
namespace {

using testing::ConfigurationBuilder;

constexpr double kFccQ6 = 0.574524;  // q6 of a sphere with its 12 FCC neighbours
constexpr double kHcpQ6 = 0.484762;  // and with its 12 HCP neighbours

v1::Configuration configurationOf(const std::vector<Vec3>& mobile, double lx, double ly,
                                  const std::vector<Vec3>& base = {}) {
  ConfigurationBuilder b(lx, ly);
  for (const Vec3& p : base) b.base(p);
  for (const Vec3& p : mobile) b.mobile(p);
  return b.build();
}

// FCC with (100) planes horizontal: square layers of spacing σ, σ/√2 apart, every other layer
// shifted by (σ/2, σ/2); nearest neighbours at σ. A layer fits a box of nx σ × ny σ.
std::vector<Vec3> fcc100Layers(int nx, int ny, int layers, double z0 = 0.5) {
  std::vector<Vec3> p;
  for (int k = 0; k < layers; ++k) {
    const double shift = 0.5 * (k % 2);
    for (int a = 0; a < nx; ++a)
      for (int b = 0; b < ny; ++b) p.emplace_back(a + shift, b + shift, z0 + k / std::numbers::sqrt2);
  }
  return p;
}

// HCP, close-packed layers horizontal (ABAB…): triangular layers of spacing σ, rows √3/2 σ apart,
// B layers shifted by (σ/2, σ/(2√3)), layers √(2/3) σ apart. A layer fits nx σ × ny √3/2 σ, ny even.
std::vector<Vec3> hcpLayers(int nx, int ny, int layers) {
  std::vector<Vec3> p;
  const double row = std::sqrt(3.0) / 2;
  for (int k = 0; k < layers; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        double x = i + 0.5 * (j % 2), y = j * row;
        if (k % 2) {
          x += 0.5;
          y += 1 / (2 * std::sqrt(3.0));
        }
        p.emplace_back(x, y, 0.5 + k * std::sqrt(2.0 / 3.0));
      }
  return p;
}

CrystallinityThresholds thresholds(double cutoff, double bond = kDefaultCrystalBond,
                                   std::uint32_t min_bonds = kDefaultCrystalMinBonds) {
  CrystallinityThresholds t;
  t.cutoff = cutoff;
  t.bond = bond;
  t.min_bonds = min_bonds;
  return t;
}

// Interior spheres: away from the block's top and bottom layers.
bool interior(const Vec3& p, const std::vector<Vec3>& all) {
  double top = 0;
  for (const Vec3& q : all) top = std::max(top, q.z());
  return p.z() > 1.0 && p.z() < top - 0.5;
}

TEST(SphericalHarmonics, MatchTheirClosedFormsAndTheSumRule) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  for (int k = 0; k < 50; ++k) {
    const Vec3 u = Vec3(g(rng), g(rng), g(rng)).normalized();
    const auto y = sphericalHarmonics6(u);
    const double x = u.z(), s = std::sqrt(1 - x * x), phi = std::atan2(u.y(), u.x());
    const double y60 =
        std::sqrt(13 / std::numbers::pi) / 32 * (231 * std::pow(x, 6) - 315 * std::pow(x, 4) + 105 * x * x - 5);
    const std::complex<double> y63 =
        -std::sqrt(1365 / std::numbers::pi) / 32 * std::pow(s, 3) * (11 * x * x * x - 3 * x) * std::polar(1.0, 3 * phi);
    const std::complex<double> y66 =
        std::sqrt(3003 / std::numbers::pi) / 64 * std::pow(s, 6) * std::polar(1.0, 6 * phi);
    EXPECT_NEAR(std::abs(y[0] - y60), 0, 1e-12);
    EXPECT_NEAR(std::abs(y[3] - y63), 0, 1e-12);
    EXPECT_NEAR(std::abs(y[6] - y66), 0, 1e-12);
    // Addition theorem: Σ_{m=−6..6} |Y_6m|² = 13 / 4π in every direction.
    double sum = std::norm(y[0]);
    for (int m = 1; m <= 6; ++m) sum += 2 * std::norm(y[static_cast<std::size_t>(m)]);
    EXPECT_NEAR(sum, 13 / (4 * std::numbers::pi), 1e-12);
  }
  const auto pole = sphericalHarmonics6(Vec3(0, 0, 1));
  EXPECT_NEAR(pole[0].real(), std::sqrt(13 / (4 * std::numbers::pi)), 1e-12);
  for (int m = 1; m <= 6; ++m) EXPECT_LT(std::abs(pole[static_cast<std::size_t>(m)]), 1e-14);
}

TEST(Crystallinity, APerfectFccBlockIsCrystallineWithTheTextbookQ6) {
  const auto pts = fcc100Layers(6, 6, 12);
  const auto c = configurationOf(pts, 6, 6);
  Crystallinity x;
  const auto r = x.compute(ConfigurationView(c), thresholds(1.2));
  ASSERT_TRUE(r.defined);
  EXPECT_EQ(r.n_crystalline, pts.size());
  EXPECT_DOUBLE_EQ(r.crystalline_fraction, 1.0);
  EXPECT_EQ(r.largest_crystal, pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (interior(pts[i], pts)) {
      EXPECT_NEAR(x.q6()[i], kFccQ6, 1e-5) << "sphere " << i;
      EXPECT_EQ(x.solidBonds()[i], 12u);
    }
  EXPECT_NEAR(r.q6_global, kFccQ6, 0.03);  // the free surfaces pull it a little
  EXPECT_DOUBLE_EQ(r.largest_crystal_z_min, 0.5);
  EXPECT_DOUBLE_EQ(r.largest_crystal_z_max, 0.5 + 11 / std::numbers::sqrt2);
}

TEST(Crystallinity, FccLayersFlatAlongTheAxesAtTheDefaultCutoff) {
  // 1.30σ takes in nothing beyond the 12 nearest (the next shell is at √2 σ).
  const auto pts = fcc100Layers(6, 6, 20);
  const auto c = configurationOf(pts, 6, 6);
  const auto r = Crystallinity().compute(ConfigurationView(c), {});
  EXPECT_DOUBLE_EQ(r.crystalline_fraction, 1.0);
  EXPECT_DOUBLE_EQ(r.neighbours_mean, 12 - 8.0 / 20);  // the top and bottom layers have 8
  // (100) layers flat and along the axes: 4 of 12 bonds horizontal, every one along x or y.
  EXPECT_EQ(r.crystal_bonds, 20u * 72 + 19u * 144);
  EXPECT_EQ(r.crystal_bonds_horizontal, 20u * 72);
  EXPECT_EQ(r.crystal_bonds_aligned, r.crystal_bonds_horizontal);
}

TEST(Crystallinity, APerfectHcpBlockIsCrystallineWithTheTextbookQ6) {
  const auto pts = hcpLayers(6, 8, 12);
  const auto c = configurationOf(pts, 6, 8 * std::sqrt(3.0) / 2);
  Crystallinity x;
  const auto r = x.compute(ConfigurationView(c), {});
  ASSERT_TRUE(r.defined);
  EXPECT_DOUBLE_EQ(r.crystalline_fraction, 1.0);
  EXPECT_EQ(r.largest_crystal, pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (interior(pts[i], pts)) {
      EXPECT_NEAR(x.q6()[i], kHcpQ6, 1e-5) << "sphere " << i;
    }
  }
  // Close-packed layers flat: 6 of 12 bonds horizontal, at 0°, 60° and 120°, so a third of them
  // along x and none along y.
  EXPECT_EQ(r.crystal_bonds_horizontal, 12u * 6 * 8 * 3);
  EXPECT_EQ(r.crystal_bonds_aligned, r.crystal_bonds_horizontal / 3);
}

TEST(Crystallinity, ARandomPackingAndAnIdealGasHaveNoCrystal) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  // Random sequential addition of non-overlapping spheres into a 6σ × 6σ × 30σ bed (φ ≈ 0.3).
  std::vector<Vec3> packing;
  for (int tries = 0; tries < 300000 && packing.size() < 600; ++tries) {
    const Vec3 p(6 * u(rng), 6 * u(rng), 0.5 + 29 * u(rng));
    bool free = true;
    for (const Vec3& q : packing) {
      Vec3 d = p - q;
      d.x() -= 6 * std::nearbyint(d.x() / 6);
      d.y() -= 6 * std::nearbyint(d.y() / 6);
      if (d.squaredNorm() < 1) {
        free = false;
        break;
      }
    }
    if (free) packing.push_back(p);
  }
  ASSERT_GT(packing.size(), 550u);
  // An ideal gas, N = 2200 at φ = 0.58 in the 6σ box.
  std::vector<Vec3> gas;
  const double height = 2200 * std::numbers::pi / 6 / 0.58 / 36;
  for (int i = 0; i < 2200; ++i) gas.emplace_back(6 * u(rng), 6 * u(rng), height * u(rng));
  for (const auto* pts : {&packing, &gas}) {
    const auto c = configurationOf(*pts, 6, 6);
    const auto r = Crystallinity().compute(ConfigurationView(c), {});
    ASSERT_TRUE(r.defined);
    EXPECT_LT(r.crystalline_fraction, 0.01);
    EXPECT_LT(r.q6_global, 0.05);
  }
}

TEST(Crystallinity, ACrystalAcrossThePeriodicSeamsIsOneCrystal) {
  // Shifted sideways by about half a box, the block straddles both seams: nothing may change.
  const auto pts = fcc100Layers(6, 6, 8);
  auto shifted = pts;
  for (Vec3& p : shifted) {
    p.x() = std::fmod(p.x() + 3.3, 6.0);
    p.y() = std::fmod(p.y() + 2.7, 6.0);
  }
  const auto c = configurationOf(pts, 6, 6), s = configurationOf(shifted, 6, 6);
  Crystallinity x, y;
  const auto a = x.compute(ConfigurationView(c), {});
  const auto b = y.compute(ConfigurationView(s), {});
  EXPECT_EQ(a.n_crystalline, pts.size());
  EXPECT_EQ(b.n_crystalline, a.n_crystalline);
  EXPECT_EQ(b.largest_crystal, pts.size()) << "one cluster across the seams";
  EXPECT_NEAR(b.q6_global, a.q6_global, 1e-10);
  EXPECT_EQ(b.crystal_bonds, a.crystal_bonds);
  EXPECT_EQ(b.crystal_bonds_horizontal, a.crystal_bonds_horizontal);
  EXPECT_EQ(b.crystal_bonds_aligned, a.crystal_bonds_aligned);
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_NEAR(y.q6()[i], x.q6()[i], 1e-12);
}

TEST(Crystallinity, ARotatedShakenCrystalliteIsFoundWhateverItsOrientation) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  std::vector<Vec3> cube;
  for (int a = -4; a <= 4; ++a)
    for (int b = -4; b <= 4; ++b)
      for (int c = -4; c <= 4; ++c)
        if ((a + b + c) % 2 == 0) {
          const Vec3 p = Vec3(a, b, c) / std::numbers::sqrt2;  // FCC, nearest at 1
          if (p.norm() < 3.2) cube.push_back(p);
        }
  const Eigen::Matrix3d rotation = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
  std::vector<Vec3> pts;
  for (const Vec3& p : cube) pts.push_back(rotation * p + 0.04 * Vec3(g(rng), g(rng), g(rng)) + Vec3(50, 50, 50));
  const auto c = configurationOf(pts, 100, 100);
  Crystallinity x;
  const auto r = x.compute(ConfigurationView(c), {});
  for (std::size_t i = 0; i < cube.size(); ++i) {
    if (cube[i].norm() < 2.0) {
      EXPECT_GE(x.crystal()[i], 0) << "interior sphere " << i;
    }
  }
  EXPECT_GT(r.crystalline_fraction, 0.6);
}

TEST(Crystallinity, SquareLayersTurnedOffTheAxesAreFlatButNotAligned) {
  // The conventional FCC cube, z along [001]: its (100) layers lie flat, but their nearest
  // neighbours sit along the face diagonals, 45° off x and y.
  std::vector<Vec3> pts;
  for (int a = -5; a <= 5; ++a)
    for (int b = -5; b <= 5; ++b)
      for (int c = 0; c < 8; ++c)
        if (((a + b + c) % 2 + 2) % 2 == 0) pts.push_back(Vec3(a, b, c) / std::numbers::sqrt2 + Vec3(50, 50, 1));
  const auto c = configurationOf(pts, 100, 100);
  const auto r = Crystallinity().compute(ConfigurationView(c), {});
  ASSERT_GT(r.crystal_bonds, 0u);
  EXPECT_GT(static_cast<double>(r.crystal_bonds_horizontal) / r.crystal_bonds, 0.3);
  EXPECT_EQ(r.crystal_bonds_aligned, 0u);
}

TEST(Crystallinity, BaseSpheresAreNeighboursButNotClassified) {
  const auto all = fcc100Layers(6, 6, 6);
  std::vector<Vec3> base, mobile;
  for (const Vec3& p : all) (p.z() < 0.6 ? base : mobile).push_back(p);
  const auto c = configurationOf(mobile, 6, 6, base);
  Crystallinity x;
  const auto r = x.compute(ConfigurationView(c), {});
  EXPECT_EQ(x.q6().size(), mobile.size());
  EXPECT_EQ(r.n_crystalline, mobile.size());
  // The first mobile layer keeps its 12 neighbours thanks to the base below it.
  EXPECT_DOUBLE_EQ(r.neighbours_mean, (12.0 * 4 + 8) / 5);
}

TEST(Crystallinity, TheLargestOfTwoCrystalsAndItsHeight) {
  auto pts = fcc100Layers(6, 6, 4, 12.0);  // a small crystal high up, listed first
  const auto low = fcc100Layers(6, 6, 6);  // and a larger one on the floor
  pts.insert(pts.end(), low.begin(), low.end());
  const auto c = configurationOf(pts, 6, 6);
  Crystallinity x;
  const auto r = x.compute(ConfigurationView(c), {});
  EXPECT_EQ(r.n_crystalline, pts.size());
  EXPECT_EQ(r.largest_crystal, low.size());
  EXPECT_DOUBLE_EQ(r.largest_crystal_z_min, 0.5);
  EXPECT_DOUBLE_EQ(r.largest_crystal_z_max, 0.5 + 5 / std::numbers::sqrt2);
  // Each sphere names its crystal by the crystal's smallest sphere id.
  EXPECT_EQ(x.crystal()[0], 0);
  EXPECT_EQ(x.crystal()[pts.size() - 1], 144);
}

TEST(Crystallinity, ThresholdsDecideAndBadOnesAreRefused) {
  const auto pts = fcc100Layers(6, 6, 6);
  const auto c = configurationOf(pts, 6, 6);
  Crystallinity x;
  EXPECT_EQ(x.compute(ConfigurationView(c), thresholds(kDefaultCrystalCutoff, kDefaultCrystalBond, 13)).n_crystalline,
            0u)
      << "at most 12 bonds";
  EXPECT_EQ(x.compute(ConfigurationView(c), thresholds(0.9)).neighbours_mean, 0.0);
  EXPECT_THROW(x.compute(ConfigurationView(c), thresholds(-1)), std::invalid_argument);
  EXPECT_THROW(x.compute(ConfigurationView(c), thresholds(kDefaultCrystalCutoff, 1.5)), std::invalid_argument);
  EXPECT_THROW(x.compute(ConfigurationView(c), thresholds(kDefaultCrystalCutoff, kDefaultCrystalBond, 0)),
               std::invalid_argument);
}

TEST(Crystallinity, UndefinedWhenTheBoxIsTooNarrowForTheCutoff) {
  // In a 2.5σ box a 1.3σ cut-off reaches two images of some neighbours; minimum image sees one.
  const auto c = configurationOf(fcc100Layers(2, 2, 4), 2.5, 2.5);
  const auto r = Crystallinity().compute(ConfigurationView(c), {});
  EXPECT_FALSE(r.defined);
  EXPECT_EQ(r.n_crystalline, 0u);
}

TEST(Crystallinity, AReusedInstanceGivesTheSameAnswer) {
  const auto crystal = configurationOf(fcc100Layers(6, 6, 8), 6, 6);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 6);
  std::vector<Vec3> gas;
  for (int i = 0; i < 900; ++i) gas.emplace_back(u(rng), u(rng), 2 * u(rng));
  const auto other = configurationOf(gas, 6, 6);
  Crystallinity x;
  const auto first = x.compute(ConfigurationView(crystal), {});
  const std::vector<double> q6(x.q6().begin(), x.q6().end());
  x.compute(ConfigurationView(other), {});
  const auto again = x.compute(ConfigurationView(crystal), {});
  EXPECT_EQ(again.n_crystalline, first.n_crystalline);
  EXPECT_EQ(again.q6_global, first.q6_global);
  EXPECT_EQ(again.crystal_bonds, first.crystal_bonds);
  EXPECT_EQ(std::vector<double>(x.q6().begin(), x.q6().end()), q6);
}

TEST(PairDistribution, AnIdealGasIsFlatAndAnFccBlockPeaksAtContact) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> gas;
  for (int i = 0; i < 6000; ++i) gas.emplace_back(6 * u(rng), 6 * u(rng), 40 * u(rng));
  Crystallinity x;
  std::vector<double> g;
  ASSERT_TRUE(x.pairDistribution(ConfigurationView(configurationOf(gas, 6, 6)), 2.5, 0.02, 3.0, g));
  ASSERT_EQ(g.size(), 125u);
  double mean = 0;
  for (std::size_t k = 75; k < 125; ++k) mean += g[k] / 50;  // 1.5σ to 2.5σ
  EXPECT_NEAR(mean, 1.0, 0.05);

  ASSERT_TRUE(x.pairDistribution(ConfigurationView(configurationOf(fcc100Layers(6, 6, 20), 6, 6)), 2.5, 0.02, 3.0, g));
  for (std::size_t k = 0; k < 49; ++k) EXPECT_EQ(g[k], 0.0) << "nothing closer than contact";
  EXPECT_GT(g[49] + g[50], 10.0) << "the 12 nearest at σ";
  for (std::size_t k = 51; k < 70; ++k) EXPECT_EQ(g[k], 0.0) << "nothing between σ and √2 σ";

  EXPECT_FALSE(x.pairDistribution(ConfigurationView(configurationOf(fcc100Layers(6, 6, 2), 6, 6)), 2.5, 0.02, 3.0, g))
      << "a bed too shallow for the slab";
  EXPECT_THROW(x.pairDistribution(ConfigurationView(configurationOf(gas, 6, 6)), 2.5, 0, 3.0, g),
               std::invalid_argument);
}

}  // namespace
}  // namespace arches::analyzer
