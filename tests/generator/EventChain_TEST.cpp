// Event-chain compression: the collision search against brute force over periodic images, the
// barometric law of one sphere on the floor, the equilibrium of a few spheres in a small column
// against the local Metropolis Monte Carlo at the same temperature, and the invariants of a dense
// bed (no overlap after many chains, the base never moving). Fixed seeds; nothing is timed.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "arches/generator/EventChain.h"
#include "arches/generator/Expansion.h"
#include "arches/generator/MonteCarlo.h"
#include "arches/generator/SequentialDeposit.h"

using namespace arches;
using namespace arches::generator;

namespace {

CellList cellsOf(const Packing& p) {
  CellList cells(p.box(), p.sigma());
  for (std::size_t i = 0; i < p.size(); ++i) cells.insert(static_cast<int>(i), p.position(static_cast<int>(i)));
  return cells;
}

double smallestSeparation(const Packing& p) {
  double best = INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      if (p.isBase(static_cast<int>(i)) && p.isBase(static_cast<int>(j))) continue;
      const Vec3 d = p.box().minimumImage(p.position(static_cast<int>(j)) - p.position(static_cast<int>(i)));
      best = std::min(best, d.norm());
    }
  return best;
}

// Mean and standard error of a series from the spread of `blocks` block means (the samples of a
// chain are correlated; blocks much longer than the correlation make the means independent).
struct Estimate {
  double mean, error;
};
Estimate blockEstimate(const std::vector<double>& x, std::size_t blocks) {
  const std::size_t per = x.size() / blocks;
  std::vector<double> means(blocks, 0);
  for (std::size_t b = 0; b < blocks; ++b) {
    for (std::size_t k = 0; k < per; ++k) means[b] += x[b * per + k];
    means[b] /= static_cast<double>(per);
  }
  double m = 0, v = 0;
  for (double y : means) m += y;
  m /= static_cast<double>(blocks);
  for (double y : means) v += (y - m) * (y - m);
  v /= static_cast<double>(blocks - 1);
  return {m, std::sqrt(v / static_cast<double>(blocks))};
}

}  // namespace

TEST(EventChain, NearestHitEqualsBruteForceOverImages) {
  // A 2σ × 2.5σ box, where a sphere can meet the image of one that lies behind it.
  Packing p(PeriodicBox{2.0, 2.5}, 1.0);
  p.addBase({0.5, 0.5, 0.5});
  p.addBase({1.6, 1.7, 0.5});
  Random placement(7);
  while (p.mobileCount() < 7) {
    const Vec3 c(placement.uniform(0, 2.0), placement.uniform(0, 2.5), placement.uniform(0.5, 3.5));
    bool free = true;
    for (std::size_t i = 0; i < p.size(); ++i)
      free = free && p.box().minimumImage(p.position(static_cast<int>(i)) - c).norm() >= 1.0;
    if (free) p.addMobile(c);
  }
  CellList cells = cellsOf(p);
  EventChain ec(p, cells);
  const Vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  int met = 0;
  for (std::size_t self = p.baseCount(); self < p.size(); ++self)
    for (int d = 0; d < 6; ++d)
      for (double reach : {0.2, 1.0, 3.0}) {
        const Vec3& x = p.position(static_cast<int>(self));
        double best = reach;
        int best_id = -1;
        for (std::size_t j = 0; j < p.size(); ++j) {
          if (j == self) continue;
          for (int kx = -3; kx <= 3; ++kx)
            for (int ky = -3; ky <= 3; ++ky) {
              const Vec3 r = p.position(static_cast<int>(j)) + Vec3(kx * 2.0, ky * 2.5, 0) - x;
              const double along = r.dot(axes[d]);
              const double across2 = (r - along * axes[d]).squaredNorm();
              if (along <= 0 || across2 >= 1) continue;
              const double s = std::max(0.0, along - std::sqrt(1 - across2));
              if (s < best) best = s, best_id = static_cast<int>(j);
            }
        }
        const EventChain::Hit hit = ec.nearestHit(static_cast<int>(self), x, static_cast<ChainDirection>(d), reach);
        EXPECT_EQ(hit.id, best_id) << "sphere " << self << " direction " << d << " reach " << reach;
        EXPECT_NEAR(hit.distance, best, 1e-12);
        met += best_id >= 0;
      }
  EXPECT_GT(met, 20);  // the scene does exercise collisions
}

TEST(EventChain, OneSphereOnTheFloorFollowsTheBarometricLaw) {
  // p(z) ∝ exp(−(z − σ/2) / (Tσ)): heights above the floor exponential with mean T. Sampled after
  // every chain; a rule that did not reverse at the floor (ending the chain there, or sticking to
  // it) would pile heights up at z = σ/2, one that did not lift would never leave it.
  const double t = 0.2;
  Packing p(PeriodicBox{3.0, 3.0}, 1.0);
  p.addMobile({1.0, 1.0, 1.5});
  CellList cells = cellsOf(p);
  EventChain ec(p, cells);
  EventChainOptions o;
  o.temperature = t;
  o.chain_length = 1.0;
  Random random(11);
  ec.run(random, o, 200);  // forget the start
  std::vector<double> h;
  EventChainReport report;
  for (int k = 0; k < 40000; ++k) {
    report.add(ec.run(random, o, 1));
    h.push_back(p.position(0).z() - 0.5);
  }
  ASSERT_GE(*std::min_element(h.begin(), h.end()), 0.0);
  // Kolmogorov–Smirnov distance to the exponential law. Samples 1σ = 5 mean heights of chain
  // apart are nearly independent (two in three chains are horizontal and leave z alone, so the
  // effective sample is smaller): 1.95/√n would be the 0.1 % bound for independent samples.
  std::vector<double> sorted = h;
  std::sort(sorted.begin(), sorted.end());
  double ks = 0;
  const double n = static_cast<double>(sorted.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const double cdf = 1 - std::exp(-sorted[i] / t);
    ks = std::max({ks, std::abs(cdf - static_cast<double>(i) / n), std::abs(cdf - static_cast<double>(i + 1) / n)});
  }
  EXPECT_LT(ks, 3.0 * 1.95 / std::sqrt(n / 3)) << "KS distance";
  const Estimate mean = blockEstimate(h, 100);
  EXPECT_NEAR(mean.mean, t, 5 * mean.error) << "mean height above the floor ± " << mean.error;
  EXPECT_LT(mean.error, 0.01);  // and the test can resolve 5 % of T
  EXPECT_GT(report.floor_reversals, 1000u);
  EXPECT_GT(report.lifts, 1000u);
  EXPECT_EQ(report.jammed_chains, 0u);
}

TEST(EventChain, SmallColumnMatchesLocalMetropolis) {
  // Six spheres over a floor with two base spheres in a periodic 2.5σ column, at T = 0.5: the
  // height profile and mean height from event chains and from Metropolis sweeps (the shaking
  // cycle's MonteCarlo, fixed step) agree within their statistical errors.
  const double t = 0.5;
  auto scene = [] {
    Packing p(PeriodicBox{2.5, 2.5}, 1.0);
    p.addBase({0.3, 0.4, 0.5});
    p.addBase({1.6, 1.5, 0.5});
    for (int k = 0; k < 6; ++k) p.addMobile({0.4 + 1.2 * (k % 2), 0.5 + 0.9 * (k % 3), 1.6 + 1.05 * k});
    return p;
  };
  const double z0 = 0.5, dz = 0.25;
  const std::size_t bins = 24;
  struct Profile {
    std::vector<double> mean_height;              // per sample: mean over the mobile spheres
    std::vector<std::vector<double>> occupation;  // per bin, per sample: spheres in the bin
  };
  auto record = [&](const Packing& p, Profile& out) {
    double m = 0;
    std::vector<double> count(bins, 0);
    for (std::size_t i = p.baseCount(); i < p.size(); ++i) {
      const double z = p.position(static_cast<int>(i)).z();
      m += z;
      const auto b = static_cast<std::size_t>((z - z0) / dz);
      if (b < bins) count[b] += 1;
    }
    out.mean_height.push_back(m / static_cast<double>(p.mobileCount()));
    if (out.occupation.empty()) out.occupation.assign(bins, {});
    for (std::size_t b = 0; b < bins; ++b) out.occupation[b].push_back(count[b]);
  };
  const int samples = 30000;
  Profile ecmc, local;
  {
    Packing p = scene();
    CellList cells = cellsOf(p);
    EventChain ec(p, cells);
    EventChainOptions o;
    o.temperature = t;
    o.chain_length = 1.5;
    Random random(5);
    ec.run(random, o, 2000);
    for (int s = 0; s < samples; ++s) {
      ec.run(random, o, 4);  // a displacement of 1σ per sphere between samples
      record(p, ecmc);
    }
  }
  {
    Packing p = scene();
    CellList cells = cellsOf(p);
    MonteCarlo mc(p, cells);
    Random random(6);
    for (int s = 0; s < 2000; ++s) mc.sweep(random, 0.3, t);
    for (int s = 0; s < samples; ++s) {
      for (int k = 0; k < 4; ++k) mc.sweep(random, 0.3, t);
      record(p, local);
    }
  }
  const Estimate a = blockEstimate(ecmc.mean_height, 60), b = blockEstimate(local.mean_height, 60);
  const double both = std::hypot(a.error, b.error);
  EXPECT_NEAR(a.mean, b.mean, 4.5 * both)
      << "mean height: ECMC " << a.mean << " ± " << a.error << ", Metropolis " << b.mean << " ± " << b.error;
  EXPECT_LT(both, 0.02);  // resolves a 2 % shift of the mean height above the floor
  int checked = 0;
  for (std::size_t k = 0; k < bins; ++k) {
    const Estimate x = blockEstimate(ecmc.occupation[k], 60), y = blockEstimate(local.occupation[k], 60);
    if (x.mean + y.mean < 0.05) continue;  // nearly empty bins carry no test
    ++checked;
    EXPECT_NEAR(x.mean, y.mean, 4.5 * std::hypot(x.error, y.error) + 1e-3) << "bin " << k;
  }
  EXPECT_GE(checked, 10);
}

TEST(EventChain, DenseBedNeverOverlapsAndTheBaseNeverMoves) {
  SequentialParameters sp;
  sp.n = 250;
  sp.box = {4.0, 4.0};
  sp.seed = 3;
  DepositResult deposit = runSequentialDeposit(sp);
  Packing& p = deposit.packing;
  CellList cells = cellsOf(p);
  expand(p, cells, 0.06, expansionOrigin(p));
  const std::vector<Vec3> base(p.positions().begin(), p.positions().begin() + static_cast<long>(p.baseCount()));
  ASSERT_GT(base.size(), 10u);
  EventChain ec(p, cells);
  EventChainOptions o;  // the shaking cycle's temperature
  o.chain_length = 2.0;
  Random random(9);
  EventChainReport total;
  const double z_before = [&] {
    double z = 0;
    for (std::size_t i = p.baseCount(); i < p.size(); ++i) z += p.position(static_cast<int>(i)).z();
    return z;
  }();
  for (int round = 0; round < 20; ++round) {
    total.add(ec.run(random, o, 250));
    ASSERT_GE(smallestSeparation(p), 1.0 - 1e-12) << "round " << round;
    for (std::size_t i = p.baseCount(); i < p.size(); ++i) ASSERT_GE(p.position(static_cast<int>(i)).z(), 0.5);
  }
  for (std::size_t i = 0; i < base.size(); ++i) EXPECT_EQ(p.position(static_cast<int>(i)), base[i]) << "base " << i;
  // The cell list still files every sphere where it is.
  for (std::size_t i = 0; i < p.size(); ++i) {
    bool found = false;
    cells.forEachNear(p.position(static_cast<int>(i)), 0.01,
                      [&](int id) { found = found || id == static_cast<int>(i); });
    EXPECT_TRUE(found) << "sphere " << i;
  }
  double z_after = 0;
  for (std::size_t i = p.baseCount(); i < p.size(); ++i) z_after += p.position(static_cast<int>(i)).z();
  EXPECT_LT(z_after, z_before);  // it compresses
  EXPECT_NEAR(total.displacement, 20 * 250 * 2.0,
              1e-6 * total.displacement + 2.0 * static_cast<double>(total.jammed_chains));
  EXPECT_GT(total.passes, 1000u);
  EXPECT_GT(total.base_reversals, 10u);
  EXPECT_GT(total.lifts, 1000u);
}

TEST(EventChain, VerletListsGiveTheCellListsChains) {
  // The same chains, bit for bit, whether the collisions are searched in the Verlet lists or in
  // the cell list itself (a dense bed, many rebuilds).
  SequentialParameters sp;
  sp.n = 200;
  sp.box = {4.0, 4.0};
  sp.seed = 4;
  const DepositResult deposit = runSequentialDeposit(sp);
  std::vector<Vec3> out[2];
  std::size_t rebuilds = 0;
  for (int lists = 0; lists < 2; ++lists) {
    Packing p = deposit.packing;
    CellList cells = cellsOf(p);
    expand(p, cells, 0.06, expansionOrigin(p));
    EventChain ec(p, cells);
    EventChainOptions o;
    o.chain_length = 1.0;
    o.skin = 0.2;
    o.neighbour_lists = lists == 1;
    Random random(21);
    const EventChainReport r = ec.run(random, o, 1500);
    if (lists == 1) rebuilds = r.rebuilds;
    out[lists] = p.positions();
  }
  EXPECT_GT(rebuilds, 3u);
  ASSERT_EQ(out[0].size(), out[1].size());
  for (std::size_t i = 0; i < out[0].size(); ++i) ASSERT_EQ(out[0][i], out[1][i]) << "sphere " << i;
}

TEST(EventChain, OptionsAreChecked) {
  EventChainOptions o;
  EXPECT_NO_THROW(validate(o));
  o.temperature = 0;
  EXPECT_THROW(validate(o), InvalidGeometry);
  o = {};
  o.chain_length = -1;
  EXPECT_THROW(validate(o), InvalidGeometry);
  o = {};
  o.max_segment = 0;
  EXPECT_THROW(validate(o), InvalidGeometry);
  o = {};
  o.skin = 0;
  EXPECT_THROW(validate(o), InvalidGeometry);
  o = {};
  o.displacement_per_sphere = 3;
  o.chain_length = 2;
  EXPECT_EQ(EventChain::chainsFor(o, 2200), 3300u);
}
