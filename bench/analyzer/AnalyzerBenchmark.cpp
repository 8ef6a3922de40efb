// Cost of the analyzer: full exact analysis against N, what each descriptor adds, and the exact
// main axis against its sampled estimate (cost and direction error) on large bases.

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <numbers>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "PeakMemory.h"

#include "SyntheticPacking.h"
#include "arches/analyzer/Analyzer.h"
#include "arches/analyzer/MainAxis.h"

// Every heap allocation of the process is counted, so the benchmark can report how many one
// analysis makes once the Analyzer and its output message are warm.
namespace {
std::atomic<std::uint64_t> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
// GCC cannot see that these replace the global pair and warns of new/free mismatch.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace {

using namespace arches;
using namespace arches::analyzer;

// The paper's 6σ box at N = 2200, widened as √N so the bed height stays ≈ 88 layers.
v1::Configuration packingOf(std::int64_t n) {
  synthetic::SyntheticPackingOptions o;
  o.n_mobile = static_cast<std::int32_t>(n);
  o.box = 6.0 * std::sqrt(static_cast<double>(n) / 2200.0);
  o.seed = 7;
  return synthetic::makeSyntheticPacking(o);
}

void reportPacking(benchmark::State& state, const v1::Analysis& a) {
  std::uint32_t in_bridges = 0, multi = 0, string_like = 0, max_base = 0;
  for (const auto& b : a.bridges()) {
    max_base = std::max(max_base, b.n_base());
    if (b.size() < 2) continue;
    ++multi;
    in_bridges += b.size();
    string_like += b.string_like();
  }
  state.counters["bridges_n>=2"] = multi;
  state.counters["frac_in_n>=2"] = static_cast<double>(in_bridges) / a.n_mobile();
  state.counters["string_like"] = multi ? static_cast<double>(string_like) / multi : 0.0;
  state.counters["max_base"] = max_base;
  state.counters["Z"] = a.z_mean_eq1();
}

void run(benchmark::State& state, const v1::AnalysisRequest& request) {
  const v1::Configuration config = packingOf(state.range(0));
  Analyzer analyzer;
  v1::Analysis out;
  analyzer.analyze(config, request, out);  // warm-up: buffers and sub-messages reach full size
  const std::uint64_t before = g_allocations.load();
  analyzer.analyze(config, request, out);
  state.counters["allocs_per_call"] = static_cast<double>(g_allocations.load() - before);
  for (auto _ : state) {
    analyzer.analyze(config, request, out);
    benchmark::DoNotOptimize(out.n_bridges());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  if (out.bridges_size() > 0) reportPacking(state, out);
  state.counters["maxrss_MB"] = arches::bench::peakRssMegabytes();
}

void BM_FullExact(benchmark::State& state) { run(state, defaultRequest()); }

// A fresh Analyzer and a fresh Analysis every time: what a caller pays that keeps neither.
void BM_FullExactCold(benchmark::State& state) {
  const v1::Configuration config = packingOf(state.range(0));
  for (auto _ : state) {
    Analyzer analyzer;
    v1::Analysis out = analyzer.analyze(config, defaultRequest());
    benchmark::DoNotOptimize(out.n_bridges());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_WithoutGeometry(benchmark::State& state) {
  v1::AnalysisRequest r = defaultRequest();
  r.set_bridge_geometry(false);
  run(state, r);
}

void BM_SphereStatesOnly(benchmark::State& state) {
  v1::AnalysisRequest r;
  r.set_sphere_states(true);
  run(state, r);
}

void BM_BridgesOnly(benchmark::State& state) {
  v1::AnalysisRequest r;
  r.set_bridges(true);
  run(state, r);
}

// Everything the store keeps (the bond order on top of the default request), and the bond order
// alone: what the crystallinity descriptor adds to each configuration that asks for it.
void BM_AllWithCrystallinity(benchmark::State& state) { run(state, allRequest()); }

void BM_CrystallinityOnly(benchmark::State& state) {
  v1::AnalysisRequest r;
  r.set_crystallinity(true);
  run(state, r);
}

void BM_FullSampledAxis(benchmark::State& state) {
  v1::AnalysisRequest r = defaultRequest();
  r.set_axis_method(v1::AXIS_METHOD_SAMPLED);
  r.set_axis_exact_max_base(8);
  r.set_axis_samples(256);
  run(state, r);
}

// A rough, tilted base of b particles, like the floor of a very large bridge.
std::vector<Vec3> bigBase(std::int64_t b, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double half = std::sqrt(static_cast<double>(b)) * 0.6;
  std::uniform_real_distribution<double> u(-half, half), dz(-0.3, 0.3);
  std::vector<Vec3> p(static_cast<std::size_t>(b));
  for (auto& q : p) {
    q.x() = u(rng);
    q.y() = u(rng);
    q.z() = 0.5 + 0.2 * q.x() + dz(rng);
  }
  return p;
}

void BM_AxisExact(benchmark::State& state) {
  const auto p = bigBase(state.range(0), 11);
  MainAxis axis;
  for (auto _ : state) benchmark::DoNotOptimize(axis.exact(p, 1.0).axis);
}

void BM_AxisSampled(benchmark::State& state) {
  const auto b = state.range(0);
  const auto samples = static_cast<std::uint32_t>(state.range(1));
  MainAxis axis;
  // Error against the exact axis, over 20 bases, measured outside the timed loop.
  double sum = 0, worst = 0;
  for (std::uint64_t t = 0; t < 20; ++t) {
    const auto q = bigBase(b, 100 + t);
    const Vec3 e = axis.exact(q, 1.0).axis, s = axis.sampled(q, 1.0, samples, t).axis;
    const double deg = std::acos(std::clamp(e.dot(s), -1.0, 1.0)) * 180 / std::numbers::pi;
    sum += deg;
    worst = std::max(worst, deg);
  }
  state.counters["mean_err_deg"] = sum / 20;
  state.counters["max_err_deg"] = worst;
  const auto p = bigBase(b, 11);
  std::uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(axis.sampled(p, 1.0, samples, ++seed).axis);
}

}  // namespace

BENCHMARK(BM_FullExact)->Arg(2200)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FullExactCold)->Arg(2200)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WithoutGeometry)->Arg(2200)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AllWithCrystallinity)->Arg(2200)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CrystallinityOnly)->Arg(2200)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BridgesOnly)->Arg(2200)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SphereStatesOnly)->Arg(2200)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FullSampledAxis)->Arg(2200)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AxisExact)->Arg(30)->Arg(100)->Arg(300)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AxisSampled)
    ->Args({100, 1024})
    ->Args({300, 1024})
    ->Args({300, 4096})
    ->Args({1000, 4096})
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
