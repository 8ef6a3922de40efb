// A bidisperse LAMMPS dump through the importer and the analyzer: contacts at rᵢ + rⱼ, the
// supports and the bridges of a hand-built packing of two sizes, each sphere keeping its own.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>

#include "arches/analyzer/Analyzer.h"
#include "arches/analyzer/Invariants.h"
#include "arches/core/Ids.h"
#include "arches/importer/ImportedConfiguration.h"
#include "arches/importer/LammpsDump.h"

using namespace arches;

namespace {

struct Sphere {
  int id, type;
  double x, y, z, radius;
};

// In a 6σ periodic box, base spheres (type 2) of diameter 1.2 on the floor:
//  - a small sphere (d = 0.6) on a touching triangle of three of them (contact 0.9);
//  - two small spheres (d = 0.8), touching side by side, each resting on two base spheres and on
//    the other: a mutually stable pair, a bridge of two on four base spheres;
//  - a big mobile sphere (d = 1.2) on the floor.
std::vector<Sphere> packing() {
  std::vector<Sphere> s;
  const double big = 0.6;
  // The triangle around (1.5, 1.5) and the small sphere on it.
  const double r = 1.2 / std::sqrt(3.0);
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * std::numbers::pi * k / 3;
    s.push_back({5 + k, 2, 1.5 + r * std::cos(a), 1.5 + r * std::sin(a), big, big});
  }
  s.push_back({1, 1, 1.5, 1.5, big + std::sqrt(0.81 - r * r), 0.3});
  // The pair about x = 4, y = 3: each small sphere 0.4 from the middle, its two base spheres a
  // further 0.4 out and 0.6 to either side (touching each other), at contact 1.0 from it.
  const double rise = std::sqrt(1.0 - (0.4 * 0.4 + 0.6 * 0.6));
  s.push_back({2, 1, 3.6, 3.0, big + rise, 0.4});
  s.push_back({3, 1, 4.4, 3.0, big + rise, 0.4});
  s.push_back({8, 2, 3.2, 2.4, big, big});
  s.push_back({9, 2, 3.2, 3.6, big, big});
  s.push_back({10, 2, 4.8, 2.4, big, big});
  s.push_back({11, 2, 4.8, 3.6, big, big});
  s.push_back({4, 1, 1.0, 4.8, big, big});
  return s;
}

std::string dump(const std::vector<Sphere>& spheres) {
  std::ostringstream out;
  out.precision(17);
  out << "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n" << spheres.size() << "\nITEM: BOX BOUNDS pp pp fm\n";
  out << "0 6\n0 6\n0 10\nITEM: ATOMS id type x y z radius\n";
  for (const Sphere& p : spheres)
    out << p.id << ' ' << p.type << ' ' << p.x << ' ' << p.y << ' ' << p.z << ' ' << p.radius << '\n';
  return out.str();
}

v1::Configuration import(const std::string& text, importer::ImportReport& report) {
  std::istringstream in(text);
  importer::LammpsDumpReader reader(in, "bidisperse.dump");
  const auto frame = reader.next();
  EXPECT_TRUE(frame);
  importer::ImportOptions options;
  options.base_types = {"2"};
  options.format = "lammps-dump";
  return importer::importFrame(*frame, nullptr, options, report);
}

std::array<std::int32_t, 3> sorted(const v1::Configuration& c, int i) {
  std::array<std::int32_t, 3> s{c.supports(3 * i), c.supports(3 * i + 1), c.supports(3 * i + 2)};
  std::sort(s.begin(), s.end());
  return s;
}

}  // namespace

TEST(PolydisperseImport, TwoSizesGiveTheirSupportsAndBridges) {
  importer::ImportReport report;
  const v1::Configuration c = import(dump(packing()), report);
  // Message ids: mobile by source id (1 → 0 small on the triangle, 2, 3 the pair, 4 → 3 the big
  // one on the floor), then base (5, 6, 7 → 4, 5, 6 the triangle; 8..11 → 7..10).
  ASSERT_EQ(c.positions_size(), 4 * 3);
  ASSERT_EQ(c.base_positions_size(), 7 * 3);
  ASSERT_EQ(c.diameters_size(), 4);
  ASSERT_EQ(c.base_diameters_size(), 7);
  EXPECT_DOUBLE_EQ(c.diameters(0), 0.6);
  EXPECT_DOUBLE_EQ(c.diameters(1), 0.8);
  EXPECT_DOUBLE_EQ(c.diameters(3), 1.2);
  for (double d : c.base_diameters()) EXPECT_DOUBLE_EQ(d, 1.2);
  EXPECT_DOUBLE_EQ(c.diameter(), (0.6 + 0.8 + 0.8 + 1.2) / 4) << "the length unit: the mobile mean";

  EXPECT_EQ(report.supports.balanced, 3u);
  EXPECT_EQ(report.supports.floor, 1u);
  EXPECT_EQ(report.supports.friction_held, 0u);
  EXPECT_EQ(sorted(c, 0), (std::array<std::int32_t, 3>{4, 5, 6}));
  EXPECT_EQ(sorted(c, 1), (std::array<std::int32_t, 3>{2, 7, 8}));
  EXPECT_EQ(sorted(c, 2), (std::array<std::int32_t, 3>{1, 9, 10}));
  EXPECT_EQ(sorted(c, 3), (std::array<std::int32_t, 3>{kFloorId, kFloorId, kFloorId}));
  EXPECT_TRUE(analyzer::checkInvariants(c, 1e-9).ok());

  const v1::Analysis a = analyzer::analyze(c, analyzer::defaultRequest());
  EXPECT_EQ(a.n_bridges(), 3u);
  ASSERT_GE(a.bridges_size(), 1);
  const v1::Bridge& pair = a.bridges(0);
  EXPECT_EQ(pair.size(), 2u);
  EXPECT_EQ(std::vector<std::int32_t>(pair.members().begin(), pair.members().end()), (std::vector<std::int32_t>{1, 2}));
  EXPECT_EQ(std::vector<std::int32_t>(pair.base().begin(), pair.base().end()),
            (std::vector<std::int32_t>{7, 8, 9, 10}));
  EXPECT_TRUE(pair.string_like());
  EXPECT_NEAR(pair.com_x(), 4.0, 1e-12);
  EXPECT_NEAR(pair.com_z(), 0.6 + std::sqrt(0.48), 1e-12);
  EXPECT_NEAR(pair.theta(), 0.0, 1e-12);
  EXPECT_NEAR(pair.inertia(), 0.16, 1e-12);  // members 0.4 either side of a vertical axis
  ASSERT_EQ(a.sphere_alpha_size(), 4);
  EXPECT_EQ(a.sphere_alpha(0), 0);
  EXPECT_EQ(a.sphere_alpha(1), 1);
  EXPECT_EQ(a.sphere_alpha(2), 1);
  EXPECT_EQ(a.sphere_alpha(3), 0);
  EXPECT_DOUBLE_EQ(a.z_mean_eq1(), 5.5);
  EXPECT_DOUBLE_EQ(a.z_mean_contacts(), 5.5);
}
