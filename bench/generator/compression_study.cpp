// Compaction against CPU time of the shaking cycle's compression stage: the local Metropolis
// Monte Carlo (its sweeps) against event chains (chain length ℓ, displacement per sphere), from
// one and the same expanded and randomised bed (docs/shaking.md, "Event-chain compression").
//
//   bench_compression_study [--preset phi0.580] [--warmup 30] [--seed 1] [--rounds 1]
//       [--local SWEEPS:BLOCK | none] [--ecmc L:TOTAL_D:BLOCK_D]... [--skin S] [--segment S] [--drop]
//
// Prints one row per block: method, its parameter, the effort so far (sweeps, or displacement
// per sphere in σ), the compression's CPU seconds so far (this thread; the measurement is not
// timed), the bulk φ (6σ above the floor to 6σ below the top centre, the analyzer's slab) and
// the mean height of the mobile centres. With --drop, each method's final bed is also stabilised
// by the cycle's drop and roll and its φ and ⟨Z⟩ are printed, as the cycle's CSV would have them.
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "arches/analyzer/ConfigurationStatistics.h"
#include "arches/analyzer/ConfigurationView.h"
#include "arches/analyzer/SupportGraph.h"
#include "arches/generator/ConfigurationBuilder.h"
#include "arches/generator/DropAndRoll.h"
#include "arches/generator/EventChain.h"
#include "arches/generator/Expansion.h"
#include "arches/generator/MonteCarlo.h"
#include "arches/generator/Shaking.h"
#include "arches/generator/ShakingDropAndRoll.h"

using namespace arches;
using namespace arches::generator;

namespace {

double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

CellList cellsOf(const Packing& p) {
  CellList cells(p.box(), p.sigma());
  for (std::size_t i = 0; i < p.size(); ++i) cells.insert(static_cast<int>(i), p.position(static_cast<int>(i)));
  return cells;
}

struct Measure {
  double phi, z_mean_height, z_coordination, top;
};

Measure measure(const Packing& p, const std::vector<SupportIds>& supports, bool with_graph) {
  RunInfo info;
  info.kind = v1::GENERATION_KIND_SHAKEN;
  const v1::Configuration c = toConfiguration(p, supports, info, p.sigma() * (1 + 1e-12));
  const analyzer::ConfigurationView view(c);
  using analyzer::ConfigurationStatistics;
  const double top = ConfigurationStatistics::highestMobileCentre(view);
  Measure m{ConfigurationStatistics::packingFractionBetween(view, 6 * p.sigma(), top - 6 * p.sigma()), 0, 0, top};
  for (std::size_t i = p.baseCount(); i < p.size(); ++i) m.z_mean_height += p.position(static_cast<int>(i)).z();
  m.z_mean_height /= static_cast<double>(p.mobileCount());
  if (with_graph) {
    analyzer::SupportGraph graph;
    graph.compute(view);
    m.z_coordination = ConfigurationStatistics::sphereStates(view, graph).z_eq1;
  }
  return m;
}

void dropAndReport(const char* method, const std::string& parameter, const ShakingParameters& params, Packing p) {
  CellList cells = cellsOf(p);
  std::vector<SupportIds> supports(p.mobileCount(), {kUnstableId, kUnstableId, kUnstableId});
  DropAndRollOptions drop = params.initial.drop;
  drop.resting_supports = RestingSupports::KeepAsFound;
  DropAndRoll engine(p, cells, drop, 12345);
  ShakingDropAndRoll stage(p, engine, params.drop_and_roll);
  const double t0 = threadCpuSeconds();
  const ShakingDropAndRollReport r = stage.run(supports);
  const double t = threadCpuSeconds() - t0;
  const Measure m = measure(p, supports, true);
  std::printf("dropped %s %s phi %.5f z_mean_height %.5f Z %.4f unstable %zu drop_cpu_s %.3f\n", method,
              parameter.c_str(), m.phi, m.z_mean_height, m.z_coordination, r.unstable, t);
}

struct EcmcSpec {
  double length, total, block;
};

}  // namespace

int main(int argc, char** argv) {
  std::string preset = "phi0.580";
  int warmup = 30, rounds = 1;
  std::uint64_t seed = 1;
  int local_sweeps = 1800, local_block = 100;
  bool drop = false, local = true;
  double skin = EventChainOptions{}.skin, segment = EventChainOptions{}.max_segment;
  std::vector<EcmcSpec> ecmc;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return std::string(argv[++i]);
    };
    if (a == "--preset") {
      preset = next();
    } else if (a == "--warmup") {
      warmup = std::stoi(next());
    } else if (a == "--seed") {
      seed = std::stoull(next());
    } else if (a == "--rounds") {
      rounds = std::stoi(next());
    } else if (a == "--local") {
      const std::string v = next();
      if (v == "none") {
        local = false;
      } else if (std::sscanf(v.c_str(), "%d:%d", &local_sweeps, &local_block) != 2) {
        std::fprintf(stderr, "--local SWEEPS:BLOCK\n");
        return 2;
      }
    } else if (a == "--ecmc") {
      EcmcSpec s{};
      if (std::sscanf(next().c_str(), "%lf:%lf:%lf", &s.length, &s.total, &s.block) != 3) {
        std::fprintf(stderr, "--ecmc L:TOTAL_D:BLOCK_D\n");
        return 2;
      }
      ecmc.push_back(s);
    } else if (a == "--skin") {
      skin = std::stod(next());
    } else if (a == "--segment") {
      segment = std::stod(next());
    } else if (a == "--drop") {
      drop = true;
    } else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }

  ShakingParameters params;
  applyPreset(preset, params);
  params.initial.seed = seed;
  params.cycles = static_cast<std::uint64_t>(warmup) + 1;
  ShakingRun run(params);
  for (int c = 0; c < warmup; ++c) run.runCycle();
  // The next cycle's first stage, as runCycle does it: expand, one randomisation sweep.
  Packing start = run.packing();
  {
    CellList cells = cellsOf(start);
    expand(start, cells, params.amplitude, expansionOrigin(start));
    MonteCarlo mc(start, cells);
    Random random(deriveSeed(seed, 99));
    for (int s = 0; s < params.randomisation_sweeps; ++s)
      mc.sweep(random, params.randomisation_step, kInfiniteTemperature);
  }
  const std::vector<SupportIds> unstable(start.mobileCount(), {kUnstableId, kUnstableId, kUnstableId});
  const Measure m0 = measure(start, unstable, false);
  std::printf("# preset %s N %zu warmup %d seed %llu A %g T %g; start phi %.5f z_mean_height %.5f top %.4f\n",
              preset.c_str(), start.mobileCount(), warmup, static_cast<unsigned long long>(seed), params.amplitude,
              params.compression.temperature, m0.phi, m0.z_mean_height, m0.top);
  std::printf(
      "# method parameter effort cpu_s phi z_mean_height top [events passes lifts base_reversals jammed rebuilds]\n");

  for (int round = 0; round < rounds; ++round) {
    if (local) {
      Packing p = start;
      CellList cells = cellsOf(p);
      MonteCarlo mc(p, cells);
      Random random(deriveSeed(seed, 100));
      MonteCarloOptions o = params.compression;
      o.sweeps = local_block;
      double step = run.monteCarloStep(), cpu = 0;
      for (int done = local_block; done <= local_sweeps; done += local_block) {
        const double t0 = threadCpuSeconds();
        step = mc.compress(random, o, step).final_step;
        cpu += threadCpuSeconds() - t0;
        const Measure m = measure(p, unstable, false);
        std::printf("local step0=%.4f %d %.4f %.5f %.5f %.4f\n", run.monteCarloStep(), done, cpu, m.phi,
                    m.z_mean_height, m.top);
        std::fflush(stdout);
      }
      if (drop && round == 0) dropAndReport("local", std::to_string(local_sweeps) + "sweeps", params, p);
    }
    for (const EcmcSpec& s : ecmc) {
      Packing p = start;
      CellList cells = cellsOf(p);
      EventChain ec(p, cells);
      Random random(deriveSeed(seed, 101));
      EventChainOptions o;
      o.temperature = params.compression.temperature;
      o.chain_length = s.length;
      o.displacement_per_sphere = s.block;
      o.skin = skin;
      o.max_segment = segment;
      double cpu = 0;
      EventChainReport total;
      char parameter[64];
      std::snprintf(parameter, sizeof parameter, "l=%g", s.length);
      for (double done = s.block; done <= s.total + 1e-9; done += s.block) {
        const double t0 = threadCpuSeconds();
        total.add(ec.compress(random, o));
        cpu += threadCpuSeconds() - t0;
        const Measure m = measure(p, unstable, false);
        std::printf("ecmc %s %g %.4f %.5f %.5f %.4f %zu %zu %zu %zu %zu %zu\n", parameter, done, cpu, m.phi,
                    m.z_mean_height, m.top, total.events, total.passes, total.lifts, total.base_reversals,
                    total.jammed_chains, total.rebuilds);
        std::fflush(stdout);
      }
      if (drop && round == 0) dropAndReport("ecmc", parameter, params, p);
    }
  }
  return 0;
}
