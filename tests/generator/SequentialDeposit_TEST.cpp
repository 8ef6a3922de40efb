// Sequential deposits: a randomised stress test asserting the invariants after every drop,
// determinism of the output bytes, and p(α = 0) = 1, Z = 6 through the analysis definitions.
#include <sstream>

#include <gtest/gtest.h>

#include "arches/analyzer/ConfigurationStatistics.h"
#include "arches/analyzer/Invariants.h"
#include "arches/core/Random.h"
#include "arches/core/SupportForces.h"
#include "arches/generator/Base.h"
#include "arches/generator/ConfigurationFile.h"
#include "arches/generator/DropAndRoll.h"
#include "arches/generator/SequentialDeposit.h"
#include "arches/schema/ConfigurationIO.h"
#include "arches/schema/ConfigurationValidator.h"

using namespace arches;
using namespace arches::generator;

namespace {

std::string bytesOf(const arches::v1::Configuration& c) {
  std::ostringstream out;
  arches::schema::writeDelimited(out, c);
  return out.str();
}

}  // namespace

// Many thousands of drops in small and odd boxes, RSA and flat bases, checking each dropped
// sphere against every sphere near it right after its turn.
TEST(SequentialStress, InvariantsAfterEveryDrop) {
  struct Case {
    PeriodicBox box;
    BaseKind base;
    std::size_t n;
    std::uint64_t seed;
  };
  const Case cases[] = {{{4, 4}, BaseKind::Rsa, 4000, 1},
                        {{2.5, 3.7}, BaseKind::Rsa, 3000, 2},
                        {{6, 6}, BaseKind::Flat, 3000, 3},
                        {{5.3, 2}, BaseKind::Rsa, 2000, 4},
                        {{6, 6}, BaseKind::Rsa, 4000, 5}};
  const double tol = 1e-9;
  std::size_t drops = 0;
  for (const auto& c : cases) {
    Packing packing(c.box, 1.0, c.n);
    buildBase(packing, BaseOptions{c.base, 1000}, c.seed);
    CellList cells(c.box, 1.0);
    for (std::size_t b = 0; b < packing.baseCount(); ++b)
      cells.insert(packing.baseId(b), packing.position(packing.baseId(b)));
    DropAndRoll engine(packing, cells, DropAndRollOptions{tol, 10000}, c.seed);
    Random rng(c.seed + 100);
    double top = 0.5;
    for (std::size_t k = 0; k < c.n; ++k, ++drops) {
      const int id = static_cast<int>(k);
      packing.setPosition(id, Vec3(rng.uniform(0, c.box.lx), rng.uniform(0, c.box.ly), top + 1));
      cells.insert(id, packing.position(id));
      const TurnResult r = engine.move(id);
      const Vec3& p = packing.position(id);
      ASSERT_TRUE(p.allFinite()) << "drop " << k;
      ASSERT_TRUE(p.x() >= 0 && p.x() < c.box.lx && p.y() >= 0 && p.y() < c.box.ly);
      ASSERT_EQ(r.status, TurnStatus::Stable) << "drop " << k << " in case seed " << c.seed;
      cells.forEachNear(p, 1.0, [&](int j) {
        if (j == id) return;
        ASSERT_GE(packing.box().minimumImage(packing.position(j) - p).norm(), 1 - tol)
            << "drop " << k << " overlaps " << j;
      });
      if (r.supports[0] == kFloorId) {
        ASSERT_NEAR(p.z(), 0.5, tol);
      } else {
        std::vector<Vec3> normals;
        for (int s : r.supports) {
          const Vec3 d = packing.box().minimumImage(p - packing.position(s));
          ASSERT_NEAR(d.norm(), 1.0, tol) << "drop " << k;
          normals.push_back(d.normalized());
        }
        ASSERT_TRUE(carriesWeight(solveSupportForces(normals))) << "drop " << k;
      }
      if (c.base == BaseKind::Rsa) {
        ASSERT_NE(r.supports[0], kFloorId) << "RSA base let a sphere reach the floor";
      }
      top = std::max(top, p.z());
    }
  }
  EXPECT_EQ(drops, 16000u);
}

TEST(SequentialDeposit, SmallDepositsHaveNoMutualSupport) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SequentialParameters params;
    params.n = 400;
    params.box = PeriodicBox{4, 4};
    params.seed = seed;
    const auto result = runSequentialDeposit(params);
    const auto config = toConfiguration(params, result);
    arches::schema::validate(config);
    const auto inv = arches::analyzer::checkInvariants(config, 1e-9);
    EXPECT_TRUE(inv.ok()) << "max overlap " << inv.max_overlap << " failed stability " << inv.failed_stability;
    EXPECT_EQ(inv.floor_supported, 0u);
    const arches::analyzer::ConfigurationView view(config);
    arches::analyzer::SupportGraph graph;
    graph.compute(view);
    const auto states = arches::analyzer::ConfigurationStatistics::sphereStates(view, graph);
    EXPECT_EQ(states.p_alpha[0], 1.0);
    EXPECT_EQ(states.n_stabilised, 400);
    EXPECT_DOUBLE_EQ(states.z_eq1, 6.0);
    std::vector<double> volumes(400);
    arches::analyzer::ConfigurationStatistics::tetrahedronVolumes(view, volumes);
    for (double v : volumes) EXPECT_LE(v, 1.0 / 6 + 1e-12);
  }
}

TEST(SequentialDeposit, SameSeedSameBytesOtherSeedOtherBytes) {
  SequentialParameters params;
  params.n = 500;
  params.seed = 42;
  const std::string a = bytesOf(toConfiguration(params, runSequentialDeposit(params)));
  const std::string b = bytesOf(toConfiguration(params, runSequentialDeposit(params)));
  EXPECT_EQ(a, b);
  params.seed = 43;
  EXPECT_NE(a, bytesOf(toConfiguration(params, runSequentialDeposit(params))));
}

TEST(SequentialDeposit, BulkPackingFractionOfASmallDeposit) {
  // A quick sanity bound only (the validation script measures the real figure at N = 2200).
  SequentialParameters params;
  params.n = 1500;
  params.box = PeriodicBox{5, 5};
  const auto config = toConfiguration(params, runSequentialDeposit(params));
  using arches::analyzer::ConfigurationStatistics;
  const arches::analyzer::ConfigurationView view(config);
  const double phi =
      ConfigurationStatistics::packingFractionBetween(view, 5, ConfigurationStatistics::highestMobileCentre(view) - 5);
  EXPECT_GT(phi, 0.56);
  EXPECT_LT(phi, 0.61);
}

TEST(SequentialDeposit, SinkReceivesTheConfigurationAndBadParametersThrow) {
  SequentialParameters params;
  params.n = 50;
  int calls = 0;
  std::size_t progress_calls = 0;
  runSequential(
      params,
      [&](const arches::v1::Configuration& c) {
        ++calls;
        EXPECT_EQ(c.positions_size(), 150);
        EXPECT_EQ(c.generation().kind(), arches::v1::GENERATION_KIND_SEQUENTIAL);
        EXPECT_EQ(c.generation().parameters().at("n"), "50");
      },
      [&](std::size_t, std::size_t) { ++progress_calls; }, 10);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(progress_calls, 5u);
  params.n = 0;
  EXPECT_THROW(runSequentialDeposit(params), InvalidGeometry);
  params.n = 10;
  params.box = PeriodicBox{1, 6};
  EXPECT_THROW(runSequentialDeposit(params), InvalidGeometry);
}
