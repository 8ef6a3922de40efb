// The drop-and-roll engine at its degenerate cases: exactly on top of a sphere, tangent hits,
// collinear supports, a vertical roll axis, the periodic seam, z ~ 1e4σ, neighbours at gaps
// around the contact tolerance, and bounded path budgets.
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "arches/core/Random.h"
#include "arches/core/SupportForces.h"
#include "arches/generator/DropAndRoll.h"

using namespace arches;
using namespace arches::generator;

namespace {

constexpr double kTol = 1e-9;

// Frozen spheres (as base, ids movers + k) plus up to `movers` mobile spheres, placed by drop()
// as ids 0, 1, ..., with the engine wired to them.
struct Scene {
  Packing packing;
  CellList cells;
  DropAndRoll engine;
  int dropped = 0;
  explicit Scene(const std::vector<Vec3>& frozen, PeriodicBox box = PeriodicBox{6, 6}, std::uint64_t seed = 1,
                 std::size_t movers = 1)
      : packing(box, 1.0, movers), cells(box, 1.0), engine(packing, cells, DropAndRollOptions{kTol, 10000}, seed) {
    for (const auto& q : frozen) {
      const int id = packing.addBase(q);
      cells.insert(id, packing.position(id));
    }
  }
  int base(std::size_t k) const { return packing.baseId(k); }
  int drop(const Vec3& p) {
    if (static_cast<std::size_t>(dropped) == packing.mobileCount()) throw std::logic_error("Scene: no mover left");
    const int id = dropped++;
    packing.setPosition(id, p);
    cells.insert(id, packing.position(id));
    return id;
  }
};

// Invariants of sphere id after its turn: no overlap, touches its supports, stable on them.
void expectRestingWell(const Scene& s, int id, const TurnResult& r) {
  const Vec3& p = s.packing.position(id);
  ASSERT_TRUE(p.allFinite());
  EXPECT_GE(p.x(), 0);
  EXPECT_LT(p.x(), s.packing.box().lx);
  EXPECT_GE(p.y(), 0);
  EXPECT_LT(p.y(), s.packing.box().ly);
  EXPECT_GE(p.z(), 0.5 - kTol);
  for (std::size_t j = 0; j < s.packing.size(); ++j) {
    if (static_cast<int>(j) == id || !s.packing.position(static_cast<int>(j)).allFinite()) continue;  // not dropped
    EXPECT_GE(s.packing.box().minimumImage(s.packing.position(static_cast<int>(j)) - p).norm(), 1 - kTol)
        << "overlap with " << j;
  }
  ASSERT_EQ(r.status, TurnStatus::Stable);
  if (r.supports[0] == kFloorId) {
    EXPECT_NEAR(p.z(), 0.5, kTol);
    return;
  }
  std::vector<Vec3> normals;
  for (int k : r.supports) {
    ASSERT_GE(k, 0);
    const Vec3 d = s.packing.box().minimumImage(p - s.packing.position(k));
    EXPECT_NEAR(d.norm(), 1.0, kTol);
    normals.push_back(d.normalized());
  }
  EXPECT_TRUE(carriesWeight(solveSupportForces(normals)));
  EXPECT_EQ(s.engine.supportsOf(id), r.supports);
}

// Three touching spheres on the floor around (cx, cy): the equilateral pocket.
std::vector<Vec3> pocket(double cx, double cy) {
  std::vector<Vec3> q;
  for (int k = 0; k < 3; ++k)
    q.emplace_back(cx + std::cos(2 * M_PI * k / 3) / std::sqrt(3.0), cy + std::sin(2 * M_PI * k / 3) / std::sqrt(3.0),
                   0.5);
  return q;
}

}  // namespace

TEST(DropAndRoll, FallsToTheFloor) {
  Scene s({});
  const int id = s.drop(Vec3(1, 2, 30));
  const auto r = s.engine.move(id);
  expectRestingWell(s, id, r);
  EXPECT_EQ(r.supports[0], kFloorId);
  EXPECT_NEAR(r.path_length, 29.5, 1e-12);
}

TEST(DropAndRoll, RestsInAPocketAtTheExactHeight) {
  Scene s(pocket(3, 3));
  const int id = s.drop(Vec3(3.05, 2.98, 9));
  const auto r = s.engine.move(id);
  expectRestingWell(s, id, r);
  EXPECT_EQ(r.supports, (SupportIds{s.base(0), s.base(1), s.base(2)}));
  EXPECT_NEAR(s.packing.position(id).z(), 0.5 + std::sqrt(2.0 / 3), 1e-14);
  EXPECT_NEAR(s.packing.position(id).x(), 3, 1e-14);
}

TEST(DropAndRoll, ExactlyOnTopOfASphereRollsOff) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Scene s({Vec3(3, 3, 0.5)}, PeriodicBox{6, 6}, seed);
    const int id = s.drop(Vec3(3, 3, 12));
    const auto r = s.engine.move(id);
    expectRestingWell(s, id, r);
    EXPECT_EQ(r.supports[0], kFloorId);
    // Fall to its top (10.5), then a quarter turn to its equator, which is at floor height.
    EXPECT_NEAR(r.path_length, 10.5 + M_PI / 2, 1e-12);
    const Vec3 d = s.packing.position(id) - s.packing.position(s.base(0));
    EXPECT_NEAR(std::hypot(d.x(), d.y()), 1.0, 1e-12);
  }
}

TEST(DropAndRoll, ExactlyAboveThePocketCentreAndOnTopOfTheGroove) {
  // Dropped exactly over the pocket's centre: falls straight in.
  Scene s(pocket(3, 3));
  const int id = s.drop(Vec3(3, 3, 9));
  expectRestingWell(s, id, s.engine.move(id));
  // Dropped exactly over the midpoint of two touching spheres: top of the two-sphere circle.
  Scene t({Vec3(2.5, 3, 0.5), Vec3(3.5, 3, 0.5)});
  const int m = t.drop(Vec3(3, 3, 9));
  const auto r = t.engine.move(m);
  expectRestingWell(t, m, r);
  EXPECT_EQ(r.supports[0], kFloorId);
}

TEST(DropAndRoll, TangentHitDoesNotStopTheFall) {
  // Horizontal offset σ(1 − 1e-13): touches at the equator, must slide past to the floor.
  Scene s({Vec3(3, 3, 0.5)});
  const int id = s.drop(Vec3(4 - 1e-13, 3, 9));
  const auto r = s.engine.move(id);
  expectRestingWell(s, id, r);
  EXPECT_EQ(r.supports[0], kFloorId);
  // Offset exactly σ: never touches.
  Scene t({Vec3(3, 3, 0.5)});
  const int k = t.drop(Vec3(4, 3, 9));
  const auto q = t.engine.move(k);
  expectRestingWell(t, k, q);
  EXPECT_NEAR(t.packing.position(k).x(), 4, 1e-15);
}

TEST(DropAndRoll, CollinearSupportsAreNotARestingPlace) {
  // A touching row of three: a sphere landing on it can never be stable on the three.
  Scene s({Vec3(2, 3, 0.5), Vec3(3, 3, 0.5), Vec3(4, 3, 0.5)}, PeriodicBox{6, 6}, 1, 4);
  for (double dx : {0.0, 0.3, 0.5, 0.7}) {
    const int id = s.drop(Vec3(2.5 + dx, 3.0, 9));
    const auto r = s.engine.move(id);
    expectRestingWell(s, id, r);
  }
}

TEST(DropAndRoll, VerticalRollAxisFromAStack) {
  // A stack of two frozen spheres: the mover can touch both with their axis vertical.
  Scene s({Vec3(3, 3, 0.5), Vec3(3, 3, 1.5)}, PeriodicBox{6, 6}, 1, 3);
  for (double dx : {0.2, 0.999999, 1.0 - 1e-12}) {
    const int id = s.drop(Vec3(3 + dx, 3, 9));
    const auto r = s.engine.move(id);
    expectRestingWell(s, id, r);
  }
  // Mover placed touching both at once, on the horizontal circle.
  Scene t({Vec3(3, 3, 0.5), Vec3(3, 3, 1.5)});
  const int id = t.drop(Vec3(3 + std::sqrt(0.75), 3, 1.0));
  expectRestingWell(t, id, t.engine.move(id));
}

TEST(DropAndRoll, PocketAcrossThePeriodicSeam) {
  for (const Vec3& centre : {Vec3(0, 3, 0), Vec3(3, 0, 0), Vec3(0, 0, 0), Vec3(5.999999, 5.9999999, 0)}) {
    auto q = pocket(centre.x(), centre.y());
    Scene s(q);
    const int id = s.drop(Vec3(centre.x() + 0.02, centre.y() - 0.01, 9));
    const auto r = s.engine.move(id);
    expectRestingWell(s, id, r);
    EXPECT_EQ(r.supports, (SupportIds{s.base(0), s.base(1), s.base(2)}));
    EXPECT_NEAR(s.packing.position(id).z(), 0.5 + std::sqrt(2.0 / 3), 1e-13);
  }
}

TEST(DropAndRoll, LargeHeights) {
  // A pocket of frozen spheres 1e4σ up: the engine's geometry is translation invariant.
  auto q = pocket(3, 3);
  for (auto& v : q) v.z() += 1e4;
  Scene s(q, PeriodicBox{6, 6}, 1, 2);
  const int id = s.drop(Vec3(3.1, 3.05, 1e4 + 20));
  const auto r = s.engine.move(id);
  ASSERT_EQ(r.status, TurnStatus::Stable);
  EXPECT_EQ(r.supports, (SupportIds{s.base(0), s.base(1), s.base(2)}));
  for (std::size_t k = 0; k < 3; ++k)
    EXPECT_NEAR((s.packing.position(id) - s.packing.position(s.base(k))).norm(), 1, 1e-11);
  // Missing the pocket entirely: a fall of 1e4σ to the floor.
  const int far = s.drop(Vec3(0.3, 0.2, 1e4 + 5));
  const auto f = s.engine.move(far);
  EXPECT_EQ(f.supports[0], kFloorId);
  EXPECT_NEAR(s.packing.position(far).z(), 0.5, 1e-12);
}

TEST(DropAndRoll, NeighboursAtGapsAroundTheTolerance) {
  // The mover starts touching base sphere 0 at different gaps around the tolerance from base 2
  // (the configuration of the 0.13σ-overlap bug: supports far apart, a neighbour just outside
  // the tolerance). Whatever the gap, the turn must end without overlap.
  for (double gap : {0.0, 0.5e-9, 1e-9, 1.5e-9, 3e-9, 1e-7}) {
    for (double spread : {1.0, 1.9, 1.9996}) {
      Scene s({Vec3(3 - spread / 2, 3, 0.5), Vec3(3 + spread / 2, 3, 0.5), Vec3(3, 3.9, 0.5)});
      // Start on the two-sphere circle of 0 and 1, just above the midpoint line, offset toward 2.
      const double rho = std::sqrt(1 - spread * spread / 4);
      const Vec3 start(3, 3 + 0.3 * rho, 0.5 + std::sqrt(std::max(0.0, rho * rho - 0.09 * rho * rho)));
      const int third = s.base(2);
      const Vec3 q2 = s.packing.position(third);
      // Move base sphere 2 so that it sits at exactly 1 + gap from the start point.
      const Vec3 dir = (q2 - start).normalized();
      const Vec3 placed = start + (1 + gap) * dir;
      s.packing.setPosition(third, placed);
      s.cells.move(third, s.packing.position(third));
      const int id = s.drop(start);
      const auto r = s.engine.move(id);
      expectRestingWell(s, id, r);
    }
  }
}

TEST(DropAndRoll, BoundedBudgetIsCarriedAcrossSegments) {
  Scene s(pocket(3, 3));
  const int id = s.drop(Vec3(3.4, 3.1, 1.9));
  double total = 0;
  TurnResult r;
  int turns = 0;
  do {
    r = s.engine.move(id, 0.05);
    total += r.path_length;
    EXPECT_LE(r.path_length, 0.05 + 1e-15);
    ++turns;
  } while (r.status == TurnStatus::BudgetExhausted && turns < 1000);
  expectRestingWell(s, id, r);
  EXPECT_GT(turns, 2);
  // The same path as one unbounded turn.
  Scene t(pocket(3, 3));
  const int k = t.drop(Vec3(3.4, 3.1, 1.9));
  const auto once = t.engine.move(k);
  EXPECT_NEAR(once.path_length, total, 1e-9);
  EXPECT_NEAR((t.packing.position(k) - s.packing.position(id)).norm(), 0, 1e-9);
}

TEST(DropAndRoll, RollsOnNeighboursThatAreThemselvesUnstable) {
  // Two mobile spheres: the lower one is left mid-air (not stable); the upper one lands on it
  // and rolls off, and the lower one then completes its own fall.
  Scene s({}, PeriodicBox{6, 6}, 1, 2);
  const int low = s.drop(Vec3(3, 3, 5));
  const int high = s.drop(Vec3(3.3, 3, 9));
  const auto h = s.engine.move(high);
  expectRestingWell(s, high, h);
  EXPECT_EQ(h.supports[0], kFloorId);
  const auto l = s.engine.move(low);
  ASSERT_EQ(l.status, TurnStatus::Stable);
  EXPECT_GE(s.packing.box().minimumImage(s.packing.position(low) - s.packing.position(high)).norm(), 1 - kTol);
}

TEST(DropAndRoll, RejectsBadArguments) {
  Scene s(pocket(3, 3));
  EXPECT_THROW(s.engine.move(s.base(0)), std::invalid_argument);  // a base sphere
  const int id = s.drop(Vec3(1, 1, 3));
  EXPECT_THROW(s.engine.move(id, 0.0), std::invalid_argument);
  EXPECT_THROW(s.engine.move(-1), std::invalid_argument);
  EXPECT_THROW(s.engine.move(static_cast<int>(s.packing.size())), std::invalid_argument);
  Packing p(PeriodicBox{6, 6}, 1.0, 0);
  CellList c(PeriodicBox{6, 6}, 1.0);
  EXPECT_THROW(DropAndRoll(p, c, DropAndRollOptions{0.0, 10}, 1), InvalidGeometry);
  EXPECT_THROW(Packing(PeriodicBox{1.5, 6}, 1.0, 0), InvalidGeometry);
}

TEST(DropAndRoll, FuzzNearDegenerateSupportTriples) {
  // Frozen triples in near-degenerate arrangements (nearly collinear, nearly coincident gaps,
  // pairs nearly 2σ apart, stacked), and drops aimed exactly or nearly at their centres,
  // midpoints and centroid; the mover must always come to rest without overlap.
  Random rng(2024);
  int trials = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const double eps = std::pow(10.0, -14 + 12 * rng.uniform());
    std::vector<Vec3> q;
    const Vec3 c(rng.uniform(0, 6), rng.uniform(0, 6), 0.5);
    switch (trial % 4) {
      case 0:  // touching row, middle sphere nudged off the line
        q = {c, c + Vec3(1, 0, 0), c + Vec3(2, eps, 0)};
        break;
      case 1:  // a pair almost 2σ apart with a third just off their midpoint
        q = {c, c + Vec3(2 - eps, 0, 0), c + Vec3(1, 1 + eps, 0)};
        break;
      case 2:  // a stack beside a floor sphere: vertical axes
        q = {c, c + Vec3(0, 0, 1), c + Vec3(1 + eps, 0, 0)};
        break;
      default:  // a pocket with one gap opened by eps
        q = pocket(c.x(), c.y());
        q[0] += Vec3(eps, 0, 0);
        break;
    }
    Scene s(q, PeriodicBox{6, 6}, static_cast<std::uint64_t>(trial));
    const Vec3 targets[] = {q[0], q[1], q[2], (q[0] + q[1]) / 2, (q[1] + q[2]) / 2, (q[0] + q[1] + q[2]) / 3};
    const Vec3 aim = targets[trial % 6] + Vec3(eps * (rng.uniform() - 0.5), eps * (rng.uniform() - 0.5), 0);
    const int id = s.drop(Vec3(aim.x(), aim.y(), 6));
    const auto r = s.engine.move(id);
    expectRestingWell(s, id, r);
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "trial " << trial << " eps " << eps;
      return;
    }
    ++trials;
  }
  EXPECT_EQ(trials, 3000);
}
