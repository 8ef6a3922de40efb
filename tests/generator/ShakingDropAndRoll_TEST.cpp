// The drop and roll of a shaking cycle on hand-built scenes: the order of the turns in a sweep,
// when a sphere that lost its support moves again, the path budget of a turn, the option checks.
#include <vector>

#include <gtest/gtest.h>

#include "arches/generator/ShakingDropAndRoll.h"

using namespace arches;
using namespace arches::generator;

namespace {

constexpr SupportIds kFree{kUnstableId, kUnstableId, kUnstableId};

// n mobile spheres in an empty 6σ box (no base), placed by add() as ids 0, 1, ..., the cell list
// holding them.
struct Scene {
  explicit Scene(std::size_t n) : packing(PeriodicBox{6.0, 6.0}, 1.0, n), cells(PeriodicBox{6.0, 6.0}, 1.0) {}
  Packing packing;
  CellList cells;
  int added = 0;
  int add(const Vec3& p) {
    const int id = added++;
    packing.setPosition(id, p);
    cells.insert(id, packing.position(id));
    return id;
  }
};

// Ids in the order of their turns during the first sweep, given `supports` at the start.
std::vector<int> firstSweepTurns(Scene& scene, std::vector<SupportIds> supports, ShakingDropAndRollOptions options) {
  DropAndRoll engine(scene.packing, scene.cells, DropAndRollOptions{}, 5);
  options.max_sweeps = 1;
  ShakingDropAndRoll stage(scene.packing, engine, options);
  std::vector<int> turns;
  stage.run(supports, [&](int id, const TurnResult&) { turns.push_back(id); });
  return turns;
}

}  // namespace

TEST(ShakingDropAndRoll, SweepsGoBottomUp) {
  Scene scene(3);
  const int low = scene.add({1, 1, 3}), high = scene.add({4, 4, 5}), middle = scene.add({1, 4, 4});
  ShakingDropAndRollOptions o;
  o.path_budget = 0.1;
  EXPECT_EQ(firstSweepTurns(scene, std::vector<SupportIds>(3, kFree), o), (std::vector<int>{low, middle, high}));
}

TEST(ShakingDropAndRoll, ASphereThatLostItsSupportWaitsForTheNextSweep) {
  // `top` rests (as recorded) on `bottom`; `bottom` falls first, so `top` loses its support.
  // `other` is a free sphere whose height puts it between the two in the bottom-up order.
  Scene scene(3);
  const int bottom = scene.add({1, 1, 2});
  scene.add({1, 1, 3});  // top, touching bottom from above
  const int other = scene.add({4, 4, 2.5});
  const std::vector<SupportIds> supports{kFree, SupportIds{bottom, bottom, bottom}, kFree};
  ShakingDropAndRollOptions o;
  o.path_budget = 0.1;
  EXPECT_EQ(firstSweepTurns(scene, supports, o), (std::vector<int>{bottom, other}));
}

TEST(ShakingDropAndRoll, ATurnMovesAtMostThePathBudgetWhateverTheHeight) {
  Scene scene(1);
  const int id = scene.add({2, 2, 5});
  DropAndRoll engine(scene.packing, scene.cells, DropAndRollOptions{}, 5);
  ShakingDropAndRollOptions o;
  o.path_budget = 0.1;
  o.max_sweeps = 1;
  ShakingDropAndRoll stage(scene.packing, engine, o);
  std::vector<SupportIds> supports{kFree};
  double path = 0;
  stage.run(supports, [&](int, const TurnResult& turn) { path = turn.path_length; });
  EXPECT_NEAR(path, 0.1, 1e-12);
  EXPECT_NEAR(scene.packing.position(id).z(), 5 - 0.1, 1e-12);
}

TEST(ShakingDropAndRoll, OptionsAreChecked) {
  EXPECT_NO_THROW(validate(ShakingDropAndRollOptions{}));
  ShakingDropAndRollOptions o;
  o.path_budget = 0;
  EXPECT_THROW(validate(o), InvalidGeometry);
  o = {};
  o.max_sweeps = 0;
  EXPECT_THROW(validate(o), InvalidGeometry);
}
