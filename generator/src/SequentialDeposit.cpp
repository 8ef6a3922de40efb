// SequentialDeposit: base, then one drop-and-roll turn with unlimited budget per sphere.
#include "arches/generator/SequentialDeposit.h"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "arches/core/CellList.h"
#include "arches/core/Random.h"
#include "arches/generator/ConfigurationBuilder.h"

namespace arches::generator {

namespace {
// Independent random streams of one run.
constexpr std::uint64_t kBaseStream = 0, kDropStream = 1, kNudgeStream = 2;

std::string text(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

void check(const SequentialParameters& p) {
  if (p.n == 0) throw InvalidGeometry("number of spheres n = 0 must be positive");
  if (p.n > (std::size_t{1} << 28))
    throw InvalidGeometry("number of spheres n = " + std::to_string(p.n) + " is too large");
  if (!(std::isfinite(p.release_gap) && p.release_gap > 0))
    throw InvalidGeometry("release gap " + text(p.release_gap) + " σ must be positive");
}
}  // namespace

std::map<std::string, std::string> describe(const SequentialParameters& p) {
  return {
      {"n", std::to_string(p.n)},
      {"lx", text(p.box.lx)},
      {"ly", text(p.box.ly)},
      {"sigma", text(p.sigma)},
      {"base", toString(p.base.kind)},
      {"base_random_attempts_per_area", text(p.base.random_attempts_per_area)},
      {"contact_tolerance", text(p.drop.contact_tolerance)},
      {"max_segments", std::to_string(p.drop.max_segments)},
      {"release_gap", text(p.release_gap)},
      {"drop_path_budget", "inf"},
      {"prng", "xoshiro256**, splitmix64-derived streams (0 base, 1 drops, 2 nudges)"},
  };
}

std::string defaultRunId(const SequentialParameters& p) {
  // FNV-1a of the parameter text: same parameters and seed, same id.
  std::uint64_t h = 1469598103934665603ull;
  for (const auto& [k, v] : describe(p))
    for (char ch : k + "=" + v + ";") h = (h ^ static_cast<unsigned char>(ch)) * 1099511628211ull;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "sequential-s%llu-%016llx", static_cast<unsigned long long>(p.seed),
                static_cast<unsigned long long>(h));
  return buffer;
}

DepositResult runSequentialDeposit(const SequentialParameters& params, const DepositProgress& progress,
                                   std::size_t progress_every) {
  check(params);
  DepositResult result{Packing(params.box, params.sigma, params.n), {}, {}, 0, 0, 0, 0.0};
  Packing& packing = result.packing;
  result.base = buildBase(packing, params.base, deriveSeed(params.seed, kBaseStream));
  CellList cells(params.box, params.sigma);
  double top = 0;
  for (std::size_t b = 0; b < packing.baseCount(); ++b) {
    const int id = packing.baseId(b);
    cells.insert(id, packing.position(id));
    top = std::max(top, packing.position(id).z());
  }
  DropAndRoll engine(packing, cells, params.drop, deriveSeed(params.seed, kNudgeStream));
  Random drops(deriveSeed(params.seed, kDropStream));
  result.supports.reserve(params.n);
  const double release = params.release_gap * params.sigma;
  for (std::size_t k = 0; k < params.n; ++k) {
    const double x = drops.uniform(0, params.box.lx);
    const double y = drops.uniform(0, params.box.ly);
    const int id = static_cast<int>(k);
    packing.setPosition(id, Vec3(x, y, top + release));
    cells.insert(id, packing.position(id));
    const TurnResult turn = engine.move(id);
    result.supports.push_back(turn.supports);
    result.unstable += turn.status != TurnStatus::Stable;
    result.segments += static_cast<std::size_t>(turn.segments);
    result.degenerate += static_cast<std::size_t>(turn.degenerate);
    result.path_length += turn.path_length;
    top = std::max(top, packing.position(id).z());
    if (progress && progress_every > 0 && ((k + 1) % progress_every == 0 || k + 1 == params.n))
      progress(k + 1, params.n);
  }
  return result;
}

v1::Configuration toConfiguration(const SequentialParameters& params, const DepositResult& result) {
  RunInfo info;
  info.kind = v1::GENERATION_KIND_SEQUENTIAL;
  info.seed = params.seed;
  info.run_id = params.run_id.empty() ? defaultRunId(params) : params.run_id;
  info.parameters = describe(params);
  info.parameters["base_spheres"] = std::to_string(result.packing.baseCount());
  info.parameters["base_coverage"] = text(result.base.coverage);
  info.parameters["unstable_spheres"] = std::to_string(result.unstable);
  return toConfiguration(result.packing, result.supports, info, params.sigma * (1 + params.drop.contact_tolerance));
}

DepositResult runSequential(const SequentialParameters& params, const ConfigurationSink& sink,
                            const DepositProgress& progress, std::size_t progress_every) {
  DepositResult result = runSequentialDeposit(params, progress, progress_every);
  if (sink) sink(toConfiguration(params, result));
  return result;
}

}  // namespace arches::generator
