// RSA base: no overlaps, saturated (no room left on the floor), reproducible.
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "arches/generator/Base.h"

using namespace arches;
using namespace arches::generator;

namespace {
void expectNoOverlap(const Packing& p) {
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      ASSERT_GE(p.box().minimumImage(p.position(static_cast<int>(i)) - p.position(static_cast<int>(j))).norm(),
                p.sigma() * (1 - 1e-12));
}
}  // namespace

TEST(Base, RsaIsSaturatedAndHardForSeveralBoxes) {
  for (const PeriodicBox box : {PeriodicBox{6, 6}, PeriodicBox{4, 7.5}, PeriodicBox{12, 12}}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      Packing packing(box, 1.0, 0);
      const auto report = buildBase(packing, BaseOptions{}, seed);
      expectNoOverlap(packing);
      EXPECT_FALSE(floorReachable(packing)) << box.lx << "x" << box.ly << " seed " << seed;
      EXPECT_EQ(report.random_phase + report.completion, packing.baseCount());
      // Saturated RSA of discs covers about 0.547 of the plane; small periodic boxes scatter.
      EXPECT_GT(report.coverage, 0.45);
      EXPECT_LT(report.coverage, 0.62);
      for (const auto& p : packing.positions()) EXPECT_DOUBLE_EQ(p.z(), 0.5);
    }
  }
}

TEST(Base, CompletionSaturatesEvenWithoutRandomTrials) {
  Packing packing(PeriodicBox{6, 6}, 1.0, 0);
  BaseOptions options;
  options.random_attempts_per_area = 0;
  buildBase(packing, options, 9);
  expectNoOverlap(packing);
  EXPECT_FALSE(floorReachable(packing));
}

TEST(Base, SameSeedSameBaseAndFlatIsEmpty) {
  Packing a(PeriodicBox{6, 6}, 1.0, 0), b(PeriodicBox{6, 6}, 1.0, 0), flat(PeriodicBox{6, 6}, 1.0, 0);
  buildBase(a, BaseOptions{}, 4);
  buildBase(b, BaseOptions{}, 4);
  EXPECT_EQ(a.positions(), b.positions());
  buildBase(flat, BaseOptions{BaseKind::Flat, 1000}, 4);
  EXPECT_EQ(flat.size(), 0u);
  EXPECT_TRUE(floorReachable(flat));
  EXPECT_THROW(parseBaseKind("granite"), InvalidGeometry);
}

TEST(Base, IsTheSameWhateverTheNumberOfMobileSpheres) {
  // The base spheres take ids N, N+1, ... in the order placed; where they go does not depend on N.
  Packing none(PeriodicBox{6, 6}, 1.0, 0), some(PeriodicBox{6, 6}, 1.0, 40);
  buildBase(none, BaseOptions{}, 4);
  buildBase(some, BaseOptions{}, 4);
  ASSERT_EQ(some.baseCount(), none.baseCount());
  for (std::size_t k = 0; k < none.baseCount(); ++k) {
    EXPECT_EQ(some.baseId(k), 40 + static_cast<int>(k));
    EXPECT_EQ(some.position(some.baseId(k)), none.position(none.baseId(k)));
  }
  EXPECT_FALSE(floorReachable(some));
  EXPECT_THROW(buildBase(some, BaseOptions{}, 4), std::logic_error);
}

TEST(Packing, MobileIdsComeFirstAndBaseIdsFollow) {
  Packing p(PeriodicBox{6, 6}, 1.0, 2);
  EXPECT_EQ(p.mobileCount(), 2u);
  EXPECT_EQ(p.baseCount(), 0u);
  EXPECT_FALSE(p.position(1).allFinite());  // not placed yet
  EXPECT_EQ(p.addBase(Vec3(7, 1, 0.5)), 2);
  EXPECT_EQ(p.addBase(Vec3(2, 1, 0.5)), 3);
  EXPECT_EQ(p.position(2), Vec3(1, 1, 0.5));  // wrapped
  p.setPosition(0, Vec3(-1, 3, 2));
  EXPECT_EQ(p.position(0), Vec3(5, 3, 2));
  EXPECT_EQ(p.size(), 4u);
  EXPECT_EQ(p.baseCount(), 2u);
  EXPECT_EQ(p.baseId(1), 3);
  for (int id : {0, 1}) EXPECT_TRUE(p.isMobile(id) && !p.isBase(id));
  for (int id : {2, 3}) EXPECT_TRUE(p.isBase(id) && !p.isMobile(id));
  for (int id : {kFloorId, kUnstableId, 4}) EXPECT_FALSE(p.isBase(id) || p.isMobile(id));
  // Contacts and supports are listed floor, base, mobile, each by id.
  const std::vector<int> ordered = {kFloorId, 2, 3, 0, 1};
  for (std::size_t i = 0; i < ordered.size(); ++i)
    for (std::size_t j = 0; j < ordered.size(); ++j)
      EXPECT_EQ(p.contactPrecedes(ordered[i], ordered[j]), i < j) << ordered[i] << " " << ordered[j];
}

TEST(Packing, RefusesABoxThatIsNotPeriodicInXAndY) {
  EXPECT_THROW(Packing(PeriodicBox{6.0, 6.0, false, true}, 1.0, 0), InvalidGeometry);
  EXPECT_THROW(Packing(PeriodicBox{6.0, 6.0, true, false}, 1.0, 0), InvalidGeometry);
  EXPECT_NO_THROW(Packing(PeriodicBox{6.0, 6.0}, 1.0, 0));
}
