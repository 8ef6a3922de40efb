// The periodic box: minimum image (fast path and far separations), wrap at the seams, the
// non-periodic directions a message may declare, and the two-lane separation of the hot loops.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "arches/core/PeriodicBox.h"
#include "arches/core/Random.h"

using namespace arches;

namespace {

double reference(double d, double l) { return d - l * std::nearbyint(d / l); }

}  // namespace

TEST(PeriodicBox, MinimumImageMatchesTheRoundingDefinitionNearAndFar) {
  const PeriodicBox box{6.0, 4.5};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> near(-1.49, 1.49), far(-40, 40);
  for (int i = 0; i < 20000; ++i) {
    const double sx = (i % 2 ? near(rng) : far(rng)) * box.lx, sy = (i % 2 ? near(rng) : far(rng)) * box.ly;
    const Vec3 d = box.minimumImage(Vec3(sx, sy, 2.5));
    ASSERT_DOUBLE_EQ(d.x(), reference(sx, box.lx)) << sx;
    ASSERT_DOUBLE_EQ(d.y(), reference(sy, box.ly)) << sy;
    ASSERT_EQ(d.z(), 2.5);
    ASSERT_LE(std::abs(d.x()), box.lx / 2 + 1e-12);
    ASSERT_LE(std::abs(d.y()), box.ly / 2 + 1e-12);
  }
}

TEST(PeriodicBox, NonPeriodicDirectionsAreLeftAlone) {
  const PeriodicBox box{6.0, 6.0, false, true};
  const Vec3 d = box.minimumImage(Vec3(5.0, 5.0, 0));
  EXPECT_EQ(d.x(), 5.0);
  EXPECT_DOUBLE_EQ(d.y(), -1.0);
  const Vec3 w = box.wrap(Vec3(-1.0, -1.0, 0));
  EXPECT_EQ(w.x(), -1.0);
  EXPECT_DOUBLE_EQ(w.y(), 5.0);
}

TEST(PeriodicBox, WrapLandsInsideTheBoxAtTheSeams) {
  const PeriodicBox box{6.0, 6.0};
  for (double x : {-1e-17, -0.0, 0.0, 6.0, -6.0, 12.0, 6.0 - 1e-16, -5.999999999999999, 1e6 + 0.25}) {
    const Vec3 w = box.wrap(Vec3(x, x, 1));
    EXPECT_GE(w.x(), 0.0) << x;
    EXPECT_LT(w.x(), box.lx) << x;
    EXPECT_GE(w.y(), 0.0) << x;
    EXPECT_LT(w.y(), box.ly) << x;
  }
  EXPECT_DOUBLE_EQ(box.wrap(Vec3(7.5, -0.5, 1)).x(), 1.5);
  EXPECT_DOUBLE_EQ(box.wrap(Vec3(7.5, -0.5, 1)).y(), 5.5);
}

TEST(PeriodicBox, ImageNearIsTheClosestCopy) {
  const PeriodicBox box{6.0, 6.0};
  const Vec3 q = box.imageNear(Vec3(5.8, 0.1, 1), Vec3(0.2, 5.9, 1));
  EXPECT_NEAR(q.x(), -0.2, 1e-12);
  EXPECT_NEAR(q.y(), 6.1, 1e-12);
}

TEST(PeriodicBox, TwoLaneSeparationEqualsTheMinimumImage) {
  const PeriodicBox box{6.0, 7.25};
  const PeriodicXY period(box);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> ux(0, box.lx), uy(0, box.ly), uz(0, 30);
  for (int i = 0; i < 20000; ++i) {
    const Vec3 p(ux(rng), uy(rng), uz(rng)), q(ux(rng), uy(rng), uz(rng));
    ASSERT_TRUE(period.servesPoint(p));
    ASSERT_EQ(squaredSeparationNear(q, p, period), [&] {
      const Vec3 d = box.minimumImage(q - p);
      return (d.x() * d.x() + d.y() * d.y()) + d.z() * d.z();
    }());
  }
}

TEST(PeriodicBox, WrapNearEqualsTheGeneralWrapWithinOneSide) {
  const double l = 6.0;
  const double edges[] = {
      0.0,        -0.0,          -1e-17, -1e-300, l,  std::nextafter(l, 0.0), std::nextafter(l, 2 * l),
      -l + 1e-12, 2 * l - 1e-12, 3.0,    -3.0,    9.0};
  for (double x : edges)
    EXPECT_EQ(PeriodicBox::wrapCoordinateNear(x, l), PeriodicBox::wrapCoordinate(x, l)) << "x = " << x;
  Random random(5);
  for (int k = 0; k < 100000; ++k) {
    const double x = (3 * random.uniform() - 1) * l;
    ASSERT_EQ(PeriodicBox::wrapCoordinateNear(x, l), PeriodicBox::wrapCoordinate(x, l)) << "x = " << x;
  }
}
