// Shaking cycles at small N: invariants of every emitted configuration, bit-identical output for
// one seed, checkpoint/resume identity (in memory and through the files), mutual stabilisation
// with a bounded path δ and its absence at δ = ∞, and energy that never rises in drop and roll.
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "arches/analyzer/Analyzer.h"
#include "arches/analyzer/ConfigurationStatistics.h"
#include "arches/analyzer/Invariants.h"
#include "arches/generator/Checkpoint.h"
#include "arches/generator/ConfigurationFile.h"
#include "arches/generator/Expansion.h"
#include "arches/generator/MonteCarlo.h"
#include "arches/generator/Shaking.h"
#include "arches/generator/ShakingDropAndRoll.h"
#include "arches/generator/ShakingOutput.h"
#include "arches/schema/ConfigurationIO.h"
#include "arches/schema/ConfigurationValidator.h"

using namespace arches;
using namespace arches::generator;

namespace {

// Invariant tolerance (fraction of σ): the generator's own contact tolerance, so a support that
// drifted out of contact by more than the engine accepts is caught.
constexpr double kTolerance = 1e-9;

ShakingParameters smallRun(std::uint64_t seed = 3) {
  ShakingParameters p;
  p.initial.n = 250;
  p.initial.box = {4.0, 4.0};
  p.initial.seed = seed;
  p.amplitude = 0.1;
  p.compression.sweeps = 60;
  p.cycles = 6;
  p.sample_every = 1;
  return p;
}

std::string bytesOf(const arches::v1::Configuration& c) {
  std::ostringstream out;
  arches::schema::writeDelimited(out, c);
  return out.str();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Collected {
  std::vector<std::string> configurations;
  std::string csv;
};

Collected runAll(ShakingRun& run, std::uint64_t until = ~0ull) {
  Collected out;
  while (!run.finished() && run.cycle() < until) {
    const CycleRecord r = run.runCycle();
    if (r.sampled) run.emit([&](const arches::v1::Configuration& c) { out.configurations.push_back(bytesOf(c)); });
    out.csv += csvRow(r);
  }
  return out;
}

double potentialEnergy(const Packing& p) {
  double e = 0;
  for (std::size_t i = 0; i < p.mobileCount(); ++i) e += p.position(static_cast<int>(i)).z();
  return e;
}

double mutualFraction(const arches::v1::Configuration& c) {
  arches::v1::AnalysisRequest request;
  request.set_sphere_states(true);
  return 1 - arches::analyzer::analyze(c, request).p_alpha(0);
}

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("arches-shaking-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

// A cell list holding every sphere of the packing, as the shaking stages keep it.
CellList cellsOf(const Packing& packing) {
  CellList cells(packing.box(), packing.sigma());
  for (std::size_t i = 0; i < packing.size(); ++i)
    cells.insert(static_cast<int>(i), packing.position(static_cast<int>(i)));
  return cells;
}

}  // namespace

TEST(Shaking, EveryEmittedConfigurationSatisfiesTheInvariants) {
  ShakingParameters p = smallRun();
  ShakingRun run(p);
  std::size_t checked = 0;
  while (!run.finished()) {
    const CycleRecord record = run.runCycle();
    ASSERT_TRUE(record.sampled);
    run.emit([&](const arches::v1::Configuration& c) {
      ++checked;
      EXPECT_EQ(c.generation().kind(), arches::v1::GENERATION_KIND_SHAKEN);
      EXPECT_EQ(c.cycle(), record.cycle);
      EXPECT_EQ(c.sequence(), checked - 1);
      EXPECT_DOUBLE_EQ(c.generation().amplitude(), p.amplitude);
      EXPECT_EQ(c.generation().parameters().at("drop_path_budget"), "0.5");
      EXPECT_EQ(c.generation().parameters().at("mc_sweeps"), "60");
      EXPECT_NO_THROW(arches::schema::validate(c));
      const arches::analyzer::InvariantReport inv = arches::analyzer::checkInvariants(c, kTolerance);
      EXPECT_EQ(inv.non_finite, 0u);
      EXPECT_EQ(inv.outside_box, 0u);
      EXPECT_EQ(inv.below_floor, 0u);
      EXPECT_EQ(inv.overlapping_pairs, 0u) << "max overlap " << inv.max_overlap << " σ at cycle " << c.cycle();
      EXPECT_LT(inv.max_overlap, kTolerance);
      EXPECT_EQ(inv.supports_not_touching, 0u) << "max support gap " << inv.max_support_gap;
      EXPECT_EQ(inv.failed_stability, 0u);
      // Unstabilised spheres are marked, never hidden: the message and the record agree.
      EXPECT_EQ(inv.unstable_marked, record.unstable);
      EXPECT_LE(record.unstable, p.initial.n / 50);
    });
    EXPECT_GT(record.mc_acceptance, 0.2);
    EXPECT_LT(record.mc_acceptance, 0.6);
    EXPECT_LT(record.z_mean, 6.0);
  }
  EXPECT_EQ(checked, p.cycles);
}

TEST(Shaking, SameSeedSameBytesOtherSeedOtherBytes) {
  ShakingParameters p = smallRun();
  p.cycles = 3;
  ShakingRun a(p), b(p);
  const Collected ca = runAll(a), cb = runAll(b);
  ASSERT_EQ(ca.configurations.size(), 3u);
  EXPECT_EQ(ca.configurations, cb.configurations);
  EXPECT_EQ(ca.csv, cb.csv);
  ShakingRun c(smallRun(4));
  c.runCycle();
  ShakingRun d(smallRun(3));
  d.runCycle();
  EXPECT_NE(bytesOf(c.configuration()), bytesOf(d.configuration()));
}

TEST(Shaking, SamplingWindowsAddSamplesWithoutChangingTheTrajectory) {
  ShakingParameters sparse = smallRun();
  sparse.cycles = 5;
  sparse.sample_every = 5;
  ShakingParameters dense = sparse;
  dense.windows = {parseSampleWindow("2:4"), parseSampleWindow("1:5:4")};
  ShakingRun a(sparse), b(dense);
  const Collected ca = runAll(a), cb = runAll(b);
  ASSERT_EQ(ca.configurations.size(), 1u);  // cycle 5
  ASSERT_EQ(cb.configurations.size(), 5u);  // 1 (window 2), 2, 3, 4 (window 1), 5
  // Every cycle's φ, counts and energy agree; only the last column (sampled or not) differs.
  auto withoutSampledColumn = [](const std::string& csv) {
    std::string out;
    std::istringstream lines(csv);
    for (std::string line; std::getline(lines, line);) out += line.substr(0, line.rfind(',')) + "\n";
    return out;
  };
  EXPECT_EQ(withoutSampledColumn(ca.csv), withoutSampledColumn(cb.csv));
  EXPECT_NE(ca.csv, cb.csv);
  // The common sample: same positions and supports, bit for bit (only the sequence differs).
  ShakingRun c(sparse), d(dense);
  arches::v1::Configuration at5_sparse, at5_dense;
  for (ShakingRun* run : {&c, &d})
    while (!run->finished())
      if (run->runCycle().sampled)
        run->emit([&](const arches::v1::Configuration& x) {
          if (x.cycle() == 5) (run == &c ? at5_sparse : at5_dense) = x;
        });
  ASSERT_EQ(at5_dense.cycle(), 5u);
  ASSERT_EQ(at5_sparse.positions_size(), at5_dense.positions_size());
  for (int k = 0; k < at5_sparse.positions_size(); ++k) ASSERT_EQ(at5_sparse.positions(k), at5_dense.positions(k)) << k;
  ASSERT_EQ(at5_sparse.supports_size(), at5_dense.supports_size());
  for (int k = 0; k < at5_sparse.supports_size(); ++k) ASSERT_EQ(at5_sparse.supports(k), at5_dense.supports(k)) << k;
  EXPECT_THROW(parseSampleWindow("5"), InvalidGeometry);
  EXPECT_THROW(parseSampleWindow("5:x"), InvalidGeometry);
  ShakingParameters bad = sparse;
  bad.windows = {parseSampleWindow("4:2")};
  EXPECT_THROW(validate(bad), InvalidGeometry);
}

TEST(Shaking, ResumedRunIsIdenticalToUninterruptedRun) {
  ShakingParameters p = smallRun();
  ShakingRun whole(p);
  const Collected reference = runAll(whole);

  ShakingRun first(p);
  Collected head = runAll(first, 2);
  const auto path = scratch("memory.ckpt").string();
  saveCheckpoint(path, first.state());
  ShakingRun resumed(p, loadCheckpoint(path));
  EXPECT_EQ(resumed.cycle(), 2u);
  const Collected tail = runAll(resumed);
  head.configurations.insert(head.configurations.end(), tail.configurations.begin(), tail.configurations.end());
  EXPECT_EQ(head.configurations, reference.configurations);
  EXPECT_EQ(head.csv + tail.csv, reference.csv);
}

TEST(Shaking, ResumeThroughFilesCutsBackWhatFollowedTheCheckpoint) {
  ShakingParameters p = smallRun();
  p.cycles = 5;
  const auto pb = scratch("run.pb").string(), csv = scratch("run.csv").string();
  const auto ref_pb = scratch("ref.pb").string(), ref_csv = scratch("ref.csv").string();
  const auto ckpt = scratch("run.ckpt").string();
  {
    ShakingRun run(p);
    ShakingOutput files(ref_pb, ref_csv);
    runShaking(run, {[&](const auto& c) { files.write(c); },
                     [&](const CycleRecord& r, const CycleTiming&) { files.write(r); },
                     {}});
    files.flush();
  }
  {
    // Interrupted: checkpoint after cycle 2, then two more cycles written before the "crash".
    ShakingRun run(p);
    ShakingOutput files(pb, csv);
    ShakingCallbacks cb{[&](const auto& c) { files.write(c); },
                        [&](const CycleRecord& r, const CycleTiming&) { files.write(r); },
                        [&](const ShakingRun& r) {
                          if (r.cycle() != 2) return;
                          ShakingState s = r.state();
                          s.outputs = files.flush();
                          saveCheckpoint(ckpt, s);
                        }};
    while (run.cycle() < 4) {
      const CycleRecord r = run.runCycle();
      if (r.sampled) run.emit(cb.sink);
      cb.on_cycle(r, {});
      cb.on_checkpoint(run);
    }
    files.flush();
  }
  {
    const ShakingState s = loadCheckpoint(ckpt);
    ShakingRun run(p, s);
    ShakingOutput files(pb, csv, &s.outputs);
    runShaking(run, {[&](const auto& c) { files.write(c); },
                     [&](const CycleRecord& r, const CycleTiming&) { files.write(r); },
                     {}});
    files.flush();
  }
  EXPECT_EQ(slurp(pb), slurp(ref_pb));
  EXPECT_EQ(slurp(csv), slurp(ref_csv));
  EXPECT_EQ(arches::schema::readConfigurations(pb).size(), 5u);
}

TEST(Shaking, CheckpointRejectsOtherParametersAndDamage) {
  ShakingParameters p = smallRun();
  p.initial.n = 60;
  ShakingRun run(p);
  run.runCycle();
  const auto path = scratch("other.ckpt").string();
  saveCheckpoint(path, run.state());
  ShakingParameters q = p;
  q.amplitude = 0.2;
  EXPECT_THROW(ShakingRun(q, loadCheckpoint(path)), CheckpointError);
  std::string bytes = slurp(path);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() - 5);
  EXPECT_THROW(loadCheckpoint(path), CheckpointError);
  EXPECT_THROW(loadCheckpoint(scratch("missing.ckpt").string()), CheckpointError);
}

TEST(Shaking, CheckpointFileKeepsTheBaseFirstLayout) {
  // The file lists the base spheres first and numbers the spheres in that order (base 0..B-1,
  // mobile B..), as checkpoints always have; ShakingState holds sphere ids (mobile first).
  ShakingState s;
  s.box = PeriodicBox{6, 6};
  s.n_mobile = 2;
  s.positions = {Vec3(1, 1, 1.5), Vec3(2, 1, 2.5), Vec3(1.5, 1, 0.5)};  // mobile 0, 1, base 2
  s.supports = {SupportIds{kFloorId, 2, 1}, SupportIds{kUnstableId, kUnstableId, kUnstableId}};
  const auto path = scratch("layout.ckpt").string();
  saveCheckpoint(path, s);
  const ShakingState back = loadCheckpoint(path);
  EXPECT_EQ(back.n_mobile, 2u);
  EXPECT_EQ(back.positions, s.positions);
  EXPECT_EQ(back.supports, s.supports);
  // The file's tail: positions (3 × 24 bytes), the support count, supports (2 × 24), end marker.
  const std::string bytes = slurp(path);
  auto word = [&](std::size_t from_end) {
    std::uint64_t v = 0;
    const std::size_t at = bytes.size() - from_end;
    for (int k = 0; k < 8; ++k)
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(k)])) << (8 * k);
    return v;
  };
  const std::size_t supports_end = 8, supports_start = supports_end + 48, positions_start = supports_start + 8 + 72;
  const std::vector<std::int64_t> file_supports = {-1, 0, 2, -2, -2, -2};
  for (std::size_t k = 0; k < 6; ++k)
    EXPECT_EQ(static_cast<std::int64_t>(word(supports_start - 8 * k)), file_supports[k]) << "support slot " << k;
  const std::vector<double> file_positions = {1.5, 1, 0.5, 1, 1, 1.5, 2, 1, 2.5};
  for (std::size_t k = 0; k < 9; ++k)
    EXPECT_EQ(std::bit_cast<double>(word(positions_start - 8 * k)), file_positions[k]) << "coordinate " << k;
  EXPECT_EQ(word(positions_start + 16), 1u);  // n_base
}

// docs/physics.md §2: arches (α > 0) come from spheres rolling on still-unstable neighbours with a
// bounded path; with δ = ∞ each sphere settles fully in its turn, bottom-up, which is a
// sequential deposit. That limit holds when the expansion leaves gaps between the spheres (no
// compression here): after a long compression a lower sphere can also be wedged under an
// unstable one above it, which gives some α > 0 even at δ = ∞ (docs/shaking.md).
TEST(Shaking, MutualStabilisationNeedsABoundedPath) {
  ShakingParameters bounded = smallRun(5);
  bounded.amplitude = 0.3;
  bounded.compression.sweeps = 0;
  bounded.cycles = 3;
  ShakingParameters unbounded = bounded;
  unbounded.drop_and_roll.path_budget = std::numeric_limits<double>::infinity();
  ShakingRun a(bounded), b(unbounded);
  runAll(a);
  runAll(b);
  const double fa = mutualFraction(a.configuration()), fb = mutualFraction(b.configuration());
  EXPECT_GT(fa, 0.4) << "bounded δ: fraction of spheres with a mutual support";
  EXPECT_LT(fb, 0.05) << "δ = ∞: fraction of spheres with a mutual support";
}

TEST(ShakingDropAndRoll, EnergyNeverRisesAndEveryTurnLowersItsMover) {
  SequentialParameters sp;
  sp.n = 250;
  sp.box = {4.0, 4.0};
  sp.seed = 8;
  DepositResult deposit = runSequentialDeposit(sp);
  Packing& packing = deposit.packing;
  CellList cells = cellsOf(packing);
  expand(packing, cells, 0.2, expansionOrigin(packing));
  MonteCarlo mc(packing, cells);
  Random random(11);
  mc.sweep(random, 0.05, kInfiniteTemperature);
  MonteCarloOptions options;
  options.sweeps = 30;
  mc.compress(random, options, 0.05);

  std::vector<double> height(packing.size());
  for (std::size_t i = 0; i < packing.size(); ++i) height[i] = packing.position(static_cast<int>(i)).z();
  double energy = potentialEnergy(packing);
  const double start = energy;
  std::vector<SupportIds> supports(packing.mobileCount(), SupportIds{kUnstableId, kUnstableId, kUnstableId});
  DropAndRoll engine(packing, cells, DropAndRollOptions{}, 21);
  ShakingDropAndRoll stage(packing, engine, ShakingDropAndRollOptions{0.2, 5000});
  std::size_t rises = 0, turns = 0;
  const ShakingDropAndRollReport report = stage.run(supports, [&](int id, const TurnResult& turn) {
    ++turns;
    const double z = packing.position(id).z();
    // Snapping a new contact to exactly σ moves the centre by rounding only.
    rises += z > height[static_cast<std::size_t>(id)] + 1e-12;
    EXPECT_LE(turn.path_length, 0.2 * (1 + 1e-12));
    energy += z - height[static_cast<std::size_t>(id)];
    height[static_cast<std::size_t>(id)] = z;
  });
  EXPECT_EQ(rises, 0u);
  EXPECT_EQ(turns, report.turns);
  EXPECT_LT(potentialEnergy(packing), start);
  EXPECT_NEAR(potentialEnergy(packing), energy, 1e-9 * static_cast<double>(packing.size()));
  EXPECT_GT(report.destabilised, 0u) << "supports moving under resting spheres is the non-sequential part";
  EXPECT_GT(report.sweeps, 1);
  for (const auto& s : supports) EXPECT_NE(s[0], kUnstableId);
}

namespace {

// An expanded 200-sphere deposit compressed for 80 sweeps from a 0.4σ step: the step adapts to the
// target, gravity compacts, and no sphere overlaps another or sinks through the floor.
void expectCompressionCompactsWithoutOverlap(bool curve_sweeps) {
  SequentialParameters sp;
  sp.n = 200;
  sp.box = {4.0, 4.0};
  sp.seed = 9;
  DepositResult deposit = runSequentialDeposit(sp);
  Packing& packing = deposit.packing;
  CellList cells = cellsOf(packing);
  expand(packing, cells, 0.3, expansionOrigin(packing));
  const double expanded = potentialEnergy(packing);
  MonteCarlo mc(packing, cells);
  Random random(12);
  MonteCarloOptions options;
  options.sweeps = 80;
  options.initial_step = 0.4;
  options.curve_sweeps = curve_sweeps;
  const CompressionReport r = mc.compress(random, options, options.initial_step);
  EXPECT_NEAR(r.last_acceptance, 0.4, 0.12);
  EXPECT_LT(r.final_step, 0.4);
  EXPECT_LT(potentialEnergy(packing), expanded) << "gravity at low temperature compacts";
  for (std::size_t i = 0; i < packing.mobileCount(); ++i) {
    const int id = static_cast<int>(i);
    EXPECT_FALSE(mc.overlaps(id, packing.position(id)));
    EXPECT_GE(packing.position(id).z(), packing.sigma() / 2);
  }
}

}  // namespace

TEST(MonteCarlo, CompressionAdaptsTheStepAndCreatesNoOverlap) { expectCompressionCompactsWithoutOverlap(false); }

TEST(MonteCarlo, VerletListScanDecidesExactlyAsTheCellList) {
  // The compression's list scan (sorted lists cut by reach, minimum image by lane masks) must
  // accept and reject exactly the trials the plain cell-list test does: same random stream, same
  // fixed step, so the two packings must agree bit for bit. A 4σ box puts most spheres within
  // reach of a periodic edge, where the image shifts matter.
  SequentialParameters sp;
  sp.n = 200;
  sp.box = {4.0, 4.0};
  sp.seed = 5;
  DepositResult deposit = runSequentialDeposit(sp);
  CellList cells_seed = cellsOf(deposit.packing);
  expand(deposit.packing, cells_seed, 0.2, expansionOrigin(deposit.packing));
  Packing with_lists = deposit.packing, with_cells = deposit.packing;
  CellList cells_a = cells_seed, cells_b = cells_seed;
  MonteCarlo a(with_lists, cells_a), b(with_cells, cells_b);
  MonteCarloOptions options;
  options.sweeps = 60;
  options.adapt_step = false;
  options.initial_step = 0.03;
  Random ra(77), rb(77);
  const CompressionReport report = a.compress(ra, options, options.initial_step);
  SweepCount count;
  for (int s = 0; s < options.sweeps; ++s) {
    const SweepCount c = b.sweep(rb, options.initial_step, options.temperature);
    count.trials += c.trials;
    count.accepted += c.accepted;
  }
  EXPECT_EQ(report.moves.trials, count.trials);
  EXPECT_EQ(report.moves.accepted, count.accepted);
  EXPECT_GT(count.accepted, count.trials / 10) << "the test needs moves that are accepted";
  EXPECT_LT(count.accepted, count.trials) << "and moves that are rejected";
  std::size_t crossings = 0;
  for (std::size_t i = 0; i < deposit.packing.mobileCount(); ++i) {
    const int id = static_cast<int>(i);
    ASSERT_EQ(with_lists.position(id), with_cells.position(id)) << "sphere " << id;
    const Vec3 moved = with_lists.position(id) - deposit.packing.position(id);
    if (std::abs(moved.x()) > 2 || std::abs(moved.y()) > 2) ++crossings;
  }
  EXPECT_GT(crossings, 0u) << "some spheres should have crossed a periodic edge";
  EXPECT_EQ(ra.bits(), rb.bits()) << "both drew the same numbers";
}

namespace {

// Mobile spheres that moved in one compression sweep at a step too small to reach most neighbours
// and a temperature too high to refuse, so that nearly every visit is an accepted move.
std::size_t movedInOneSweep(bool curve_sweeps, std::size_t& moved_too_far) {
  SequentialParameters sp;
  sp.n = 300;
  sp.box = {5.0, 5.0};
  sp.seed = 4;
  DepositResult deposit = runSequentialDeposit(sp);
  Packing packing = deposit.packing;
  CellList cells = cellsOf(packing);
  expand(packing, cells, 0.2, expansionOrigin(packing));
  const Packing before = packing;
  MonteCarlo mc(packing, cells);
  MonteCarloOptions options;
  options.sweeps = 1;
  options.adapt_step = false;
  options.temperature = 1e9;
  options.min_step = options.initial_step = 1e-4;
  options.curve_sweeps = curve_sweeps;
  Random random(3);
  const CompressionReport r = mc.compress(random, options, options.initial_step);
  EXPECT_EQ(r.moves.trials, packing.mobileCount());
  std::size_t moved = 0;
  moved_too_far = 0;
  for (std::size_t i = 0; i < packing.mobileCount(); ++i) {
    const int id = static_cast<int>(i);
    const Vec3 d = packing.box().minimumImage(packing.position(id) - before.position(id));
    moved += d.squaredNorm() > 0;
    // One move shifts each coordinate by at most the step; two would usually shift one further.
    moved_too_far += d.cwiseAbs().maxCoeff() > 1e-4 * (1 + 1e-9);
  }
  return moved;
}

}  // namespace

TEST(MonteCarlo, CurveSweepsVisitEverySphereOnce) {
  std::size_t too_far = 0;
  const std::size_t n = 300;
  // A few visits are still refused (spheres resting on the floor or on a neighbour, moved into it).
  EXPECT_GE(movedInOneSweep(true, too_far), n * 95 / 100) << "a curve sweep visits every mobile sphere";
  EXPECT_EQ(too_far, 0u) << "and none twice";
  // The check can tell the two apart: N uniform picks leave about a third of the spheres unvisited.
  const std::size_t random_moved = movedInOneSweep(false, too_far);
  EXPECT_LT(random_moved, n * 3 / 4);
  EXPECT_GT(too_far, 0u) << "uniform picks visit some spheres twice";
}

TEST(MonteCarlo, CurveSweepsCompactWithoutOverlap) { expectCompressionCompactsWithoutOverlap(true); }

TEST(MonteCarlo, CurveSweepsAreRecordedOnlyWhenOn) {
  ShakingParameters p;
  EXPECT_EQ(describe(p).count("mc_visit_order"), 0u) << "earlier runs' ids and fingerprints stay the same";
  p.compression.curve_sweeps = true;
  EXPECT_EQ(describe(p).at("mc_visit_order"), "z-order curve");
}

TEST(MonteCarlo, MetropolisDecisionIsExactlyTheExpComparison) {
  // Grid over the compression's range and far beyond, plus u at and one ulp around exp(−x),
  // where a shortcut with a wrong bound or margin would disagree.
  int checked = 0;
  for (int i = 0; i <= 4000; ++i) {
    const double x = i == 0 ? 0.0 : std::pow(10.0, -6.0 + 8.0 * i / 4000.0);
    const double e = std::exp(-x);
    std::vector<double> us = {e, std::nextafter(e, 0.0), std::nextafter(e, 1.0), 0.0, std::nextafter(1.0, 0.0)};
    for (int k = 1; k < 50; ++k) us.push_back(k / 50.0);
    for (double d : {1e-13, 1e-12, 1e-11, 1e-6})
      us.push_back(std::clamp(e - d, 0.0, 1.0)), us.push_back(std::min(e + d, 1.0));
    for (double u : us) {
      ASSERT_EQ(metropolisAccepts(u, x), u < e) << "u = " << u << ", x = " << x;
      ++checked;
    }
  }
  EXPECT_GT(checked, 200000);
}

TEST(Expansion, StretchesHeightsAboveTheBasePlaneOnly) {
  Packing packing({4, 4}, 1.0, 2);
  packing.setPosition(0, {1, 1, 1.5});
  packing.setPosition(1, {2.5, 1, 3.0});
  const int base = packing.addBase({1, 1, 0.5});
  CellList cells(packing.box(), 1.0);
  for (int i = 0; i < 3; ++i) cells.insert(i, packing.position(i));
  expand(packing, cells, 0.5, expansionOrigin(packing));
  EXPECT_DOUBLE_EQ(packing.position(base).z(), 0.5);
  EXPECT_DOUBLE_EQ(packing.position(0).z(), 2.0);
  EXPECT_DOUBLE_EQ(packing.position(1).z(), 4.25);
  EXPECT_DOUBLE_EQ(packing.position(1).x(), 2.5);
  EXPECT_THROW(expand(packing, cells, -0.1, 0.5), InvalidGeometry);
  EXPECT_THROW(expand(packing, cells, std::nan(""), 0.5), InvalidGeometry);
}

// The paper's three packings differ only in the shaking amplitude: every other parameter of the
// presets must be the same, and the amplitude must order them (smaller A, denser steady state).
TEST(Shaking, PresetsDifferOnlyInTheAmplitude) {
  std::vector<std::map<std::string, std::string>> described;
  std::vector<double> amplitudes;
  for (const auto& name : presetNames()) {
    ShakingParameters p;
    applyPreset(name, p);
    amplitudes.push_back(p.amplitude);
    auto d = describe(p);
    d.erase("amplitude");
    d.erase("preset");
    described.push_back(d);
  }
  ASSERT_EQ(described.size(), 3u);
  for (std::size_t i = 1; i < described.size(); ++i) {
    EXPECT_EQ(described[i], described[0])
        << presetNames()[i] << " differs from " << presetNames()[0] << " in more than A";
    EXPECT_LT(amplitudes[i], amplitudes[i - 1]) << "denser presets take smaller amplitudes";
  }
}

TEST(Shaking, ParametersAndPresetsAreChecked) {
  ShakingParameters p;
  for (const auto& name : presetNames()) {
    EXPECT_NO_THROW(applyPreset(name, p));
    EXPECT_EQ(p.preset, name);
    EXPECT_EQ(describe(p).at("preset"), name);
  }
  EXPECT_THROW(applyPreset("phi0.7", p), InvalidGeometry);
  ShakingParameters bad;
  bad.drop_and_roll.path_budget = 0;
  EXPECT_THROW(validate(bad), InvalidGeometry);
  bad = {};
  bad.compression.target_acceptance = 1.5;
  EXPECT_THROW(validate(bad), InvalidGeometry);
  bad = {};
  bad.sample_every = 0;
  EXPECT_THROW(validate(bad), InvalidGeometry);
}

// A finished run resumed with more cycles continues exactly as the longer run would have, under
// the same run id; resuming past the end of a shorter plan is refused.
TEST(Shaking, FinishedRunCanBeExtendedByResumingWithMoreCycles) {
  ShakingParameters longer = smallRun();
  longer.cycles = 4;
  ShakingRun whole(longer);
  const Collected reference = runAll(whole);

  ShakingParameters shorter = longer;
  shorter.cycles = 2;
  ShakingRun first(shorter);
  runAll(first);
  ASSERT_TRUE(first.finished());
  const auto path = scratch("extend.ckpt").string();
  saveCheckpoint(path, first.state());
  EXPECT_EQ(defaultRunId(shorter), defaultRunId(longer));

  ShakingRun extended(longer, loadCheckpoint(path));
  EXPECT_EQ(extended.cycle(), 2u);
  const Collected tail = runAll(extended);
  ASSERT_EQ(tail.configurations.size(), 2u);
  ASSERT_EQ(reference.configurations.size(), 4u);
  EXPECT_EQ(tail.configurations[0], reference.configurations[2]);
  EXPECT_EQ(tail.configurations[1], reference.configurations[3]);

  ShakingParameters too_short = longer;
  too_short.cycles = 1;
  EXPECT_THROW(ShakingRun(too_short, loadCheckpoint(path)), CheckpointError);
}

// The drop and roll's recorded parameters, with the text earlier runs recorded: they enter the
// run id and the checkpoint fingerprint, so a changed or missing entry would give existing runs
// new ids and refuse their checkpoints.
TEST(Shaking, DropAndRollParametersAreRecordedAsBefore) {
  std::map<std::string, std::string> drop;
  for (const auto& [k, v] : describe(smallRun()))
    if (k.rfind("drop_", 0) == 0) drop[k] = v;
  const std::map<std::string, std::string> expected{{"drop_max_sweeps", "5000"},
                                                    {"drop_order", "bottom-up by height, ties by id"},
                                                    {"drop_path_budget", "0.5"},
                                                    {"drop_snap_resting_supports", "false"}};
  EXPECT_EQ(drop, expected);
}

// The per-cycle series is measured by the analyzer's code: on the state of every sampled cycle it
// equals, digit for digit, what the analyzer stores for that configuration.
TEST(Shaking, PerCycleSeriesEqualsTheAnalyzersNumbers) {
  ShakingParameters p = smallRun();
  ShakingRun run(p);
  int compared = 0;
  while (!run.finished()) {
    const CycleRecord record = run.runCycle();
    run.emit([&](const arches::v1::Configuration& c) {
      const arches::v1::Analysis a = arches::analyzer::analyze(c, arches::analyzer::defaultRequest());
      EXPECT_EQ(record.z_mean, a.z_mean_eq1()) << "cycle " << record.cycle;
      const double stabilised = static_cast<double>(a.n_stabilised());
      for (int k = 0; k < 4; ++k) EXPECT_EQ(static_cast<double>(record.alpha[k]), a.p_alpha(k) * stabilised);
      EXPECT_EQ(record.unstable, static_cast<std::size_t>(a.n_unstabilised()));
      const arches::analyzer::ConfigurationView view(c);
      const double top = arches::analyzer::ConfigurationStatistics::highestMobileCentre(view);
      EXPECT_EQ(record.top, top);
      double lo = p.bulk_bottom * p.initial.sigma, hi = top - p.bulk_top * p.initial.sigma;
      if (!(hi - lo >= p.initial.sigma)) lo = p.initial.sigma, hi = top + p.initial.sigma / 2;
      EXPECT_EQ(record.phi, arches::analyzer::ConfigurationStatistics::packingFractionBetween(view, lo, hi));
      ++compared;
    });
  }
  EXPECT_GT(compared, 0);
}
