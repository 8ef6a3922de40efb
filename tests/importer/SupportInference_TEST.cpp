// Supports inferred from contacts: the floor, a three-sphere balance, friction-held spheres and
// rattlers, each policy, and a false mutual support resolved.
#include <cmath>

#include <gtest/gtest.h>

#include "arches/core/Ids.h"
#include "arches/importer/SupportInference.h"

using namespace arches;
using namespace arches::importer;

namespace {

using Pairs = std::vector<std::pair<std::int32_t, std::int32_t>>;

// Touching pairs (distance within 1 + 1e-9 of σ = 1) and floor contacts of the given centres.
Pairs contactsOf(const std::vector<Vec3>& c, const PeriodicBox& box) {
  Pairs out;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c[i].z() <= 0.5 + 1e-9) out.emplace_back(static_cast<std::int32_t>(i), kFloorId);
    for (std::size_t j = i + 1; j < c.size(); ++j)
      if (box.minimumImage(c[j] - c[i]).norm() <= 1 + 1e-9)
        out.emplace_back(static_cast<std::int32_t>(i), static_cast<std::int32_t>(j));
  }
  return out;
}

// Three touching base spheres on the floor around (x, y), and the height of a sphere resting on all three.
void triangle(std::vector<Vec3>& base, double x, double y) {
  const double r = 1 / std::sqrt(3.0);
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * M_PI * k / 3;
    base.emplace_back(x + r * std::cos(a), y + r * std::sin(a), 0.5);
  }
}
const double kOnTriangle = 0.5 + std::sqrt(2.0 / 3.0);

}  // namespace

TEST(SupportInference, FloorTriangleFrictionHeldAndRattler) {
  const PeriodicBox box{10, 10};
  // Mobile: 0 on the triangle, 1 on top of 0 (one contact: friction-held), 2 alone (rattler),
  // 3 on the floor. Base: the triangle, ids 4..6.
  std::vector<Vec3> base;
  triangle(base, 2, 2);
  std::vector<Vec3> c = {{2, 2, kOnTriangle}, {2, 2, kOnTriangle + 1}, {7, 7, 5}, {7, 2, 0.5}};
  c.insert(c.end(), base.begin(), base.end());
  const auto pairs = contactsOf(c, box);
  for (auto policy : {FrictionPolicy::Exclude, FrictionPolicy::Nearest}) {
    const auto s = inferSupports(c, 4, box, pairs, policy);
    EXPECT_EQ(s.supports[0], (std::array<std::int32_t, 3>{4, 5, 6}));
    EXPECT_EQ(s.kind[0], SupportKind::Balanced);
    EXPECT_EQ(s.kind[1], SupportKind::FrictionHeld);
    EXPECT_EQ(s.supports[1], (std::array<std::int32_t, 3>{kUnstableId, kUnstableId, kUnstableId}));
    EXPECT_EQ(s.kind[2], SupportKind::Rattler);
    EXPECT_EQ(s.supports[2][0], kUnstableId);
    EXPECT_EQ(s.supports[3], (std::array<std::int32_t, 3>{kFloorId, kFloorId, kFloorId}));
    EXPECT_EQ(s.counts.floor, 1u);
    EXPECT_EQ(s.counts.balanced, 1u);
    EXPECT_EQ(s.counts.friction_held, 1u);
    EXPECT_EQ(s.counts.friction_held_with_two_or_fewer, 1u);
    EXPECT_EQ(s.counts.rattlers, 1u);
  }
}

TEST(SupportInference, LoadsFromAboveAreNotSupports) {
  // A sphere on the triangle with two spheres pressing on it from above: its supports stay the
  // triangle although a balance using the upper contacts exists too.
  const PeriodicBox box{10, 10};
  std::vector<Vec3> base;
  triangle(base, 2, 2);
  const Vec3 top(2, 2, kOnTriangle);
  std::vector<Vec3> c = {top, top + Vec3(0.6, 0, 0.8), top + Vec3(-0.6, 0, 0.8)};
  c.insert(c.end(), base.begin(), base.end());
  const auto s = inferSupports(c, 3, box, contactsOf(c, box), FrictionPolicy::Exclude);
  EXPECT_EQ(s.supports[0], (std::array<std::int32_t, 3>{3, 4, 5}));
}

TEST(SupportInference, NearestPolicyGivesTheThreeLowestContacts) {
  // Three contacts all on the +x side of the sphere: no frictionless balance holds it.
  const PeriodicBox box{10, 10};
  const Vec3 p(5, 5, 3);
  std::vector<Vec3> c = {p};
  for (const Vec3& n : {Vec3(0.6, 0, -0.8), Vec3(0.8, 0.6, 0), Vec3(0.8, -0.6, 0)}) c.push_back(p + n);
  const auto pairs = contactsOf(c, box);
  const auto excluded = inferSupports(c, 1, box, pairs, FrictionPolicy::Exclude);
  EXPECT_EQ(excluded.kind[0], SupportKind::FrictionHeld);
  EXPECT_EQ(excluded.supports[0][0], kUnstableId);
  EXPECT_EQ(excluded.counts.friction_held_with_two_or_fewer, 0u);
  const auto nearest = inferSupports(c, 1, box, pairs, FrictionPolicy::Nearest);
  EXPECT_EQ(nearest.supports[0], (std::array<std::int32_t, 3>{1, 2, 3}));
  EXPECT_EQ(nearest.kind[0], SupportKind::FrictionHeld);
}

TEST(SupportInference, ContactsAcrossThePeriodicSeam) {
  const PeriodicBox box{6, 6};
  std::vector<Vec3> base;
  triangle(base, 0.1, 5.9);  // straddles both seams
  for (Vec3& b : base) {
    b.x() = std::fmod(b.x() + 6, 6.0);
    b.y() = std::fmod(b.y() + 6, 6.0);
  }
  std::vector<Vec3> c = {{0.1, 5.9, kOnTriangle}};
  c.insert(c.end(), base.begin(), base.end());
  const auto s = inferSupports(c, 1, box, contactsOf(c, box), FrictionPolicy::Exclude);
  EXPECT_EQ(s.supports[0], (std::array<std::int32_t, 3>{1, 2, 3}));
}
