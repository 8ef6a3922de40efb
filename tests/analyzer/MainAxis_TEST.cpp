// The O(b² log b) main-axis sum against the triple sum that defines it, degenerate bases, and
// the error of the sampled estimate.
#include "arches/analyzer/MainAxis.h"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace arches::analyzer {
namespace {

std::vector<Vec3> randomBase(std::size_t b, std::mt19937_64& rng, double spread = 3.0, double tilt = 0.4) {
  std::uniform_real_distribution<double> u(-spread, spread), dz(-0.3, 0.3);
  std::vector<Vec3> p(b);
  for (auto& q : p) {
    q.x() = u(rng);
    q.y() = u(rng);
    q.z() = 0.5 + tilt * q.x() + dz(rng);
  }
  return p;
}

void expectNear(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
  EXPECT_NEAR(a.z(), b.z(), tol);
}

TEST(MainAxis, ExactSumEqualsTripleSumOnRandomBases) {
  std::mt19937_64 rng(12345);
  MainAxis axis;
  for (std::size_t b = 3; b <= 40; ++b) {
    for (int rep = 0; rep < 5; ++rep) {
      const auto p = randomBase(b, rng);
      const Vec3 brute = MainAxis::bruteForceAreaSum(p);
      const AxisResult r = axis.sweep(p, 1.0);
      expectNear(r.area_sum, brute, 1e-9 * (1.0 + brute.norm()));
      expectNear(axis.exact(p, 1.0).area_sum, brute, 1e-9 * (1.0 + brute.norm()));
      ASSERT_TRUE(r.defined);
      EXPECT_GE(r.axis.z(), 0.0);
      EXPECT_NEAR(r.axis.norm(), 1.0, 1e-12);
    }
  }
}

TEST(MainAxis, ExactSumEqualsTripleSumOnALatticeWithManyCollinearTriples) {
  // A 5 × 5 grid: many triples are collinear and many points share a ray from another one,
  // which exercises the "vertical triangles contribute nothing" convention of both sums.
  std::vector<Vec3> p;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) p.emplace_back(i, j, 0.1 * i + 0.05 * i * j);
  MainAxis axis;
  const Vec3 brute = MainAxis::bruteForceAreaSum(p);
  const AxisResult r = axis.sweep(p, 1.0);
  expectNear(r.area_sum, brute, 1e-9 * brute.norm());
}

TEST(MainAxis, EquilateralTriangleGivesItsNormalAndArea) {
  const double s = std::sqrt(2.0);
  std::vector<Vec3> p{{0, 0, 0.5}, {s, 0, 0.5}, {s / 2, s * std::sqrt(3.0) / 2, 0.5}};
  MainAxis axis;
  const AxisResult r = axis.exact(p, 1.0);
  ASSERT_TRUE(r.defined);
  expectNear(r.axis, Vec3::UnitZ(), 1e-15);
  EXPECT_NEAR(r.area_sum.z(), std::sqrt(3.0) / 4 * s * s, 1e-14);
}

TEST(MainAxis, CoplanarTiltedBaseGivesThePlaneNormal) {
  // Every triangle of a planar base has the plane's normal, whatever the points.
  const double beta = 0.3;
  const Vec3 normal(std::sin(beta), 0, std::cos(beta));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  std::vector<Vec3> p;
  for (int k = 0; k < 12; ++k) {
    const double x = u(rng), y = u(rng);
    p.emplace_back(x * std::cos(beta), y, -x * std::sin(beta) + 3);  // in the plane n·p = 3 cos β
  }
  MainAxis axis;
  const AxisResult r = axis.exact(p, 1.0);
  ASSERT_TRUE(r.defined);
  expectNear(r.axis, normal, 1e-12);
  EXPECT_NEAR(std::acos(r.axis.z()), beta, 1e-12);
}

TEST(MainAxis, CollinearBaseIsUndefinedNotNaN) {
  std::vector<Vec3> p{{0, 0, 0.5}, {1, 1, 0.7}, {2, 2, 0.9}, {3.5, 3.5, 0.2}};
  MainAxis axis;
  const AxisResult r = axis.exact(p, 1.0);
  EXPECT_FALSE(r.defined);
  EXPECT_FALSE(axis.sweep(p, 1.0).defined);
  EXPECT_EQ(r.axis, Vec3::UnitZ());
  EXPECT_TRUE(r.area_sum.allFinite());
  EXPECT_FALSE(axis.sampled(p, 1.0, 100, 1).defined);
}

TEST(MainAxis, RepeatedBaseParticlesAreDegenerateOrIgnored) {
  MainAxis axis;
  std::vector<Vec3> two_distinct{{0, 0, 0.5}, {0, 0, 0.5}, {1, 0, 0.5}};
  EXPECT_FALSE(axis.exact(two_distinct, 1.0).defined);
  EXPECT_FALSE(axis.sweep(two_distinct, 1.0).defined);
  std::vector<Vec3> all_same{{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
  EXPECT_FALSE(axis.exact(all_same, 1.0).defined);
  EXPECT_FALSE(axis.sweep(all_same, 1.0).defined);
  // Same projection, different heights: the triangles through both are vertical.
  std::vector<Vec3> stacked{{0, 0, 0.5}, {0, 0, 1.5}, {1, 0, 0.5}, {0, 1, 0.5}};
  const AxisResult r = axis.sweep(stacked, 1.0);
  const Vec3 brute = MainAxis::bruteForceAreaSum(stacked);
  expectNear(r.area_sum, brute, 1e-14);
  EXPECT_TRUE(r.defined);
  EXPECT_TRUE(r.axis.allFinite());
}

TEST(MainAxis, FewerThanThreePointsAreUndefined) {
  MainAxis axis;
  EXPECT_FALSE(axis.exact(std::vector<Vec3>{}, 1.0).defined);
  EXPECT_FALSE(axis.exact(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}}, 1.0).defined);
}

TEST(MainAxis, SampledEstimateIsCloseToExactOnALargeBase) {
  // 300 base particles (4.5 million triangles) estimated from 4096: the direction error is
  // small because the triangle normals of a rough, tilted base scatter around the mean.
  std::mt19937_64 rng(99);
  MainAxis axis;
  double worst = 0, sum = 0;
  const int trials = 20;
  for (int t = 0; t < trials; ++t) {
    const auto p = randomBase(300, rng, 8.0, 0.3);
    const AxisResult exact = axis.exact(p, 1.0);
    const AxisResult est = axis.sampled(p, 1.0, 4096, static_cast<std::uint64_t>(t));
    ASSERT_TRUE(est.defined);
    EXPECT_TRUE(est.sampled);
    const double angle = std::acos(std::clamp(exact.axis.dot(est.axis), -1.0, 1.0));
    worst = std::max(worst, angle);
    sum += angle;
  }
  RecordProperty("mean_error_degrees", std::to_string(sum / trials * 180 / std::numbers::pi));
  EXPECT_LT(worst, 2.0 * std::numbers::pi / 180);  // below 2 degrees in every trial
  // And it really is an estimate, not a disguised exact sum.
  EXPECT_GT(sum, 0.0);
}

TEST(MainAxis, SampledEstimateIsDeterministicForASeed) {
  std::mt19937_64 rng(3);
  const auto p = randomBase(100, rng);
  MainAxis axis;
  EXPECT_EQ(axis.sampled(p, 1.0, 500, 42).area_sum, axis.sampled(p, 1.0, 500, 42).area_sum);
}

}  // namespace
}  // namespace arches::analyzer
