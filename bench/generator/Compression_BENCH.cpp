// The Monte Carlo compression alone, its arrays in huge pages or in 4 KiB pages, on one shaken,
// expanded and partly compressed bed per N (a preset's run after two cycles, box
// widened as √N as in bench_shaking, then a third of the compression's sweeps). Every
// iteration compresses a copy of the same bed from the same seed, so both settings do exactly the
// same moves and only their speed differs; interleave the repetitions so drift cancels:
//   bench_compression --benchmark_filter='Compression/100000/' --benchmark_repetitions=6
//       --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
// (one command line).
// The second argument is 1 to offer the compression's arrays for huge pages (the default of the
// generator), 0 not to (arches::large_pages_advised).
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>

#include <benchmark/benchmark.h>

#include "arches/core/CellList.h"
#include "arches/core/Random.h"
#include "arches/generator/Expansion.h"
#include "arches/generator/MonteCarlo.h"
#include "arches/generator/Shaking.h"

namespace {

using arches::generator::Packing;

struct Bed {
  Packing packing;
  double step;
  arches::generator::ShakingParameters params;
};

// One bed per N, made on first use (a deposit and two cycles cost far more than a measurement).
const Bed& bedOf(std::size_t n) {
  static std::map<std::size_t, std::unique_ptr<Bed>> beds;
  auto& bed = beds[n];
  if (!bed) {
    arches::generator::ShakingParameters params;
    arches::generator::applyPreset("phi0.580", params);
    params.initial.n = n;
    const double side = 6.0 * std::sqrt(static_cast<double>(n) / 2200.0);
    params.initial.box = arches::PeriodicBox{side, side};
    params.cycles = 1000;
    arches::generator::ShakingRun run(params);
    for (int c = 0; c < 2; ++c) run.runCycle();
    Packing packing = run.packing();
    arches::CellList cells(packing.box(), packing.sigma());
    for (std::size_t i = 0; i < packing.size(); ++i)
      cells.insert(static_cast<int>(i), packing.position(static_cast<int>(i)));
    arches::generator::expand(packing, cells, params.amplitude, arches::generator::expansionOrigin(packing));
    // A third of the compression first: the timed sweeps are then the steady part that makes most
    // of its cost, not the first ones after the expansion, where most moves are accepted.
    arches::generator::MonteCarloOptions first = params.compression;
    first.sweeps = params.compression.sweeps / 3;
    arches::generator::MonteCarlo mc(packing, cells);
    arches::Random random(5);
    const double step = mc.compress(random, first, run.monteCarloStep()).final_step;
    bed = std::make_unique<Bed>(Bed{std::move(packing), step, params});
  }
  return *bed;
}

void Compression(benchmark::State& state) {
  const Bed& bed = bedOf(static_cast<std::size_t>(state.range(0)));
  arches::generator::MonteCarloOptions options = bed.params.compression;
  options.sweeps = 20;
  arches::large_pages_advised = state.range(1) != 0;
  std::size_t trials = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Packing packing = bed.packing;
    arches::CellList cells(packing.box(), packing.sigma());
    for (std::size_t i = 0; i < packing.size(); ++i)
      cells.insert(static_cast<int>(i), packing.position(static_cast<int>(i)));
    arches::generator::MonteCarlo mc(packing, cells);
    arches::Random random(7);
    state.ResumeTiming();
    trials += mc.compress(random, options, bed.step).moves.trials;
    benchmark::DoNotOptimize(packing.position(0));
  }
  state.counters["ns_per_trial"] =
      benchmark::Counter(static_cast<double>(trials) * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

BENCHMARK(Compression)
    ->ArgsProduct({{2200, 10000, 50000, 100000}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
