// Cost of one shaking cycle of a preset's parameter set (ARCHES_BENCH_PRESET, default phi0.580)
// against N at fixed height (box widened as √N), split by stage, and peak memory. One size per
// process so the peak RSS belongs to that size:
//   bench_shaking --benchmark_filter='ShakingCycle/2200/'
// Two cycles run untimed first, so the timed ones start from a shaken (not sequential) packing.
// ARCHES_BENCH_CURVE_SWEEPS=1 turns on MonteCarloOptions::curve_sweeps (--mc-curve-sweeps);
// ARCHES_BENCH_SWEEPS=S sets the compression sweeps (--mc-sweeps). The stage times and
// us_per_sphere_cycle are wall-clock.
#include <cmath>
#include <cstdlib>
#include <string>

#include <benchmark/benchmark.h>

#include "PeakMemory.h"

#include "arches/generator/Shaking.h"

namespace {

void ShakingCycle(benchmark::State& state) {
  arches::generator::ShakingParameters params;
  const char* preset = std::getenv("ARCHES_BENCH_PRESET");
  arches::generator::applyPreset(preset ? preset : "phi0.580", params);
  params.initial.n = static_cast<std::size_t>(state.range(0));
  const double side = 6.0 * std::sqrt(static_cast<double>(params.initial.n) / 2200.0);
  params.initial.box = arches::PeriodicBox{side, side};
  params.cycles = 1000;
  if (const char* curve = std::getenv("ARCHES_BENCH_CURVE_SWEEPS"))
    params.compression.curve_sweeps = std::string(curve) == "1";
  if (const char* sweeps = std::getenv("ARCHES_BENCH_SWEEPS")) params.compression.sweeps = std::atoi(sweeps);
  arches::generator::ShakingRun run(params);
  for (int warm = 0; warm < 2; ++warm) run.runCycle();
  arches::generator::CycleTiming sum;
  std::size_t unstable = 0, sweeps = 0;
  double z = 0, phi = 0;
  for (auto _ : state) {
    arches::generator::CycleTiming t;
    const auto r = run.runCycle(&t);
    sum.expand += t.expand, sum.compress += t.compress, sum.drop_and_roll += t.drop_and_roll, sum.measure += t.measure;
    unstable += r.unstable;
    sweeps += static_cast<std::size_t>(r.drop_sweeps);
    z += r.z_mean, phi += r.phi;
  }
  const auto k = static_cast<double>(state.iterations());
  const auto n = static_cast<double>(params.initial.n);
  state.counters["box_side"] = side;
  state.counters["expand_s"] = sum.expand / k;
  state.counters["compress_s"] = sum.compress / k;
  state.counters["drop_roll_s"] = sum.drop_and_roll / k;
  state.counters["measure_s"] = sum.measure / k;
  state.counters["ns_per_mc_trial"] = 1e9 * sum.compress / (k * n * params.compression.sweeps);
  state.counters["us_per_sphere_cycle"] = 1e6 * sum.total() / (k * n);
  state.counters["drop_sweeps"] = static_cast<double>(sweeps) / k;
  state.counters["unstable"] = static_cast<double>(unstable) / k;
  state.counters["phi"] = phi / k;
  state.counters["Z"] = z / k;
  state.counters["peak_rss_MB"] = arches::bench::peakRssMegabytes();
}

}  // namespace

BENCHMARK(ShakingCycle)->Arg(2200)->Iterations(4)->Unit(benchmark::kSecond);
BENCHMARK(ShakingCycle)->Arg(10000)->Iterations(2)->Unit(benchmark::kSecond);
BENCHMARK(ShakingCycle)->Arg(50000)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(ShakingCycle)->Arg(100000)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_MAIN();
