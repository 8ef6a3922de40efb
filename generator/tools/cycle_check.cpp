// arches-cycle-check: replays the cycle after a shaking checkpoint and checks every drop-and-roll
// turn as it happens: a turn that leaves its mover closer than σ(1 − tolerance) to any sphere is
// printed with the mover's state, so an overlap found in the output can be traced to the turn
// that made it. Exit codes in CheckExitCodes.h (1: at least one turn made an overlap).
#include <cmath>
#include <cstdio>
#include <string>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "CheckExitCodes.h"
#include "arches/generator/Checkpoint.h"
#include "arches/generator/Shaking.h"

namespace {

// Only the mover changes during a turn, so its start and the others' present positions are the
// state the turn began from: enough to replay it with a bare DropAndRoll.
void dumpNeighbourhood(const arches::generator::Packing& packing, int id, const arches::Vec3& start) {
  std::printf("  mover start {%.17g, %.17g, %.17g}\n  neighbours {\n", start.x(), start.y(), start.z());
  for (std::size_t j = 0; j < packing.size(); ++j) {
    const int other = static_cast<int>(j);
    if (other == id) continue;
    const arches::Vec3 q = packing.box().imageNear(packing.position(other), start);
    if ((q - start).norm() > 3 * packing.sigma()) continue;
    std::printf("      {%.17g, %.17g, %.17g},  // id %d\n", q.x(), q.y(), q.z(), other);
  }
  std::printf("  }\n");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace arches;
  using namespace arches::generator;
  CLI::App app{"arches-cycle-check: replay one shaking cycle from a checkpoint, checking every turn for overlaps"};
  std::string checkpoint, preset;
  ShakingParameters p;
  double tolerance = arches::generator::kDefaultContactTolerance;
  int cycles_to_run = 1;
  app.add_option("--checkpoint", checkpoint, "checkpoint written by arches-generator shake")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--preset", preset, "the run's preset")->check(CLI::IsMember(presetNames()));
  app.add_option("--n", p.initial.n, "the run's number of mobile spheres")->capture_default_str();
  app.add_option("--lx", p.initial.box.lx, "the run's box side in x (σ)")->capture_default_str();
  app.add_option("--ly", p.initial.box.ly, "the run's box side in y (σ)")->capture_default_str();
  app.add_option("--seed", p.initial.seed, "the run's seed")->capture_default_str();
  app.add_option("--equilibrate", p.equilibrate, "the run's equilibration cycles")->capture_default_str();
  app.add_option("--sample-every", p.sample_every, "the run's sampling interval")->capture_default_str();
  app.add_option("--run-id", p.run_id, "the run's id");
  double amplitude = 0, delta = 0;
  int mc_sweeps = -1;
  auto* amplitude_option = app.add_option("--amplitude", amplitude, "the run's amplitude A (overrides the preset)");
  auto* sweeps_option = app.add_option("--mc-sweeps", mc_sweeps, "the run's compression sweeps (overrides the preset)");
  auto* delta_option =
      app.add_option("--delta", delta, "the run's drop-and-roll path budget δ in σ (overrides the preset)");
  app.add_flag("--mc-curve-sweeps", p.compression.curve_sweeps, "the run visited along a Z-order curve");
  app.add_option("--replay", cycles_to_run, "cycles to replay after the checkpoint")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--tolerance", tolerance, "overlap tolerance as a fraction of σ")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.5));
  bool dump = false;
  app.add_flag("--dump", dump,
               "print each overlapping turn's start and every sphere within 3σ of it (nearest images), as C++ "
               "initialisers for a regression test");
  app.footer(tools::kCheckExitCodesHelp);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? tools::kCheckPassed : tools::kCheckUsage;
  }
  std::size_t overlaps = 0;
  try {
    if (!preset.empty()) applyPreset(preset, p);
    if (*amplitude_option) p.amplitude = amplitude;
    if (*sweeps_option) p.compression.sweeps = mc_sweeps;
    if (*delta_option) p.drop_and_roll.path_budget = delta;
    const ShakingState state = loadCheckpoint(checkpoint);
    p.cycles = state.cycle + static_cast<std::uint64_t>(cycles_to_run) - std::min(state.cycle, p.equilibrate);
    ShakingRun run(p, state);
    const Packing& packing = run.packing();
    const double sigma = packing.sigma(), limit = sigma * (1 - tolerance);
    std::size_t turn = 0;
    for (int k = 0; k < cycles_to_run; ++k) {
      const std::uint64_t cycle = run.cycle() + 1;
      turn = 0;
      run.runCycle(nullptr, [&](int id, const TurnResult& result) {
        ++turn;
        const Vec3& p0 = packing.position(id);
        bool overlapping = false;  // counted once per turn, printed once per overlapped sphere
        for (std::size_t j = 0; j < packing.size(); ++j) {
          const int other = static_cast<int>(j);
          if (other == id) continue;
          const double d = packing.box().minimumImage(packing.position(other) - p0).norm();
          if (d >= limit) continue;
          if (!overlapping) ++overlaps;
          overlapping = true;
          const auto& s = run.supports()[static_cast<std::size_t>(id)];
          std::printf(
              "cycle %llu turn %zu: sphere %d (z %.6f) ends %.3g σ inside %d (z %.6f); status %d, %d segments, "
              "%d degenerate, path %.6g, supports %d %d %d\n",
              static_cast<unsigned long long>(cycle), turn, id, p0.z(), (sigma - d) / sigma, other,
              packing.position(other).z(), static_cast<int>(result.status), result.segments, result.degenerate,
              result.path_length, s[0], s[1], s[2]);
          if (dump) dumpNeighbourhood(packing, id, result.start);
        }
      });
      std::printf("cycle %llu: %zu turns checked\n", static_cast<unsigned long long>(cycle), turn);
    }
  } catch (const std::exception& e) {
    spdlog::error("arches-cycle-check: {}", e.what());
    return tools::kCheckUsage;
  }
  std::printf("overlapping turns: %zu\n", overlaps);
  return overlaps == 0 ? tools::kCheckPassed : tools::kCheckFailed;
}
