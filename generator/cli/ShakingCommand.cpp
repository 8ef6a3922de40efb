// ShakingCommand: CLI11 options of `arches-generator shake` and the file/progress wiring.
#include "ShakingCommand.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

#include "CommandErrors.h"
#include "ExitCodes.h"
#include "arches/generator/Base.h"
#include "arches/generator/Checkpoint.h"
#include "arches/generator/ConfigurationFile.h"
#include "arches/generator/Shaking.h"
#include "arches/generator/ShakingOutput.h"

namespace arches::generator::cli {

CLI::App* addShakingCommand(CLI::App& app, ShakingCommandOptions& c) {
  ShakingParameters& p = c.params;
  auto* s = app.add_subcommand("shake", "Mehta–Barker shaking cycles from a sequential deposit");
  s->add_option("--preset", c.preset,
                "calibrated setting: phi0.560, phi0.580 or phi0.595 (sets amplitude, MC sweeps and delta)")
      ->check(CLI::IsMember(presetNames()));
  c.amplitude_option =
      s->add_option("--amplitude,-A", p.amplitude, "shaking amplitude A (overrides the preset)")->capture_default_str();
  s->add_option("--equilibrate", p.equilibrate, "cycles before sampling starts")->capture_default_str();
  s->add_option("--cycles", p.cycles, "cycles after equilibration")->capture_default_str();
  s->add_option("--sample-every", p.sample_every, "emit a configuration every this many cycles after equilibration")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  s->add_option("--window", c.windows,
                "also sample every cycle FIRST..LAST, or every K-th (FIRST:LAST[:K], absolute cycles; repeat), e.g. to "
                "track bridges")
      ->type_name("A:B[:K]");
  s->add_option("--seed", p.initial.seed, "PRNG seed (same seed and parameters, same bytes)")->capture_default_str();
  s->add_option("--output,-o", c.output, "length-delimited Configuration output file")->required();
  s->add_option("--csv", c.csv, "per-cycle CSV (default: <output>.cycles.csv)");
  s->add_option("--checkpoint", c.checkpoint, "checkpoint file, rewritten every --checkpoint-every cycles");
  s->add_option("--checkpoint-every", c.checkpoint_every, "cycles between checkpoints")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  s->add_flag(
      "--resume", c.resume,
      "continue from --checkpoint, which must exist (the output files are cut back to it and must match its digests)");
  s->add_flag("--overwrite", c.overwrite,
              "replace existing output, CSV and checkpoint files (without it a fresh run refuses to)");
  s->add_option("--n", p.initial.n, "number of mobile spheres")->capture_default_str()->check(CLI::PositiveNumber);
  s->add_option("--lx", p.initial.box.lx, "box side in x (σ)")->capture_default_str()->check(CLI::PositiveNumber);
  s->add_option("--ly", p.initial.box.ly, "box side in y (σ)")->capture_default_str()->check(CLI::PositiveNumber);
  s->add_option("--base", c.base, "base of the starting deposit: rsa or flat")
      ->capture_default_str()
      ->check(CLI::IsMember({"rsa", "flat"}));
  s->add_option("--base-attempts", p.initial.base.random_attempts_per_area, "RSA random trials per σ²")
      ->capture_default_str();
  s->add_option("--contact-tolerance", p.initial.drop.contact_tolerance, "contact tolerance as a fraction of σ")
      ->capture_default_str();
  s->add_option("--max-segments", p.initial.drop.max_segments,
                "analytic segments per turn before a sphere counts as stuck")
      ->capture_default_str();
  s->add_option("--randomisation-sweeps", p.randomisation_sweeps, "infinite-temperature sweeps after the expansion")
      ->capture_default_str();
  s->add_option("--randomisation-step", p.randomisation_step, "their trial half-width (σ)")->capture_default_str();
  c.sweeps_option =
      s->add_option("--mc-sweeps", p.compression.sweeps, "compression sweeps per cycle (overrides the preset)")
          ->capture_default_str();
  s->add_option("--mc-temperature", p.compression.temperature, "compression temperature (m g σ)")
      ->capture_default_str();
  s->add_option("--mc-acceptance", p.compression.target_acceptance, "target acceptance of the adapted step")
      ->capture_default_str();
  s->add_option("--mc-step", p.compression.initial_step, "initial trial half-width (σ)")->capture_default_str();
  s->add_flag("--mc-fixed-step", c.fixed_step, "do not adapt the compression step");
  s->add_flag("--mc-curve-sweeps", p.compression.curve_sweeps,
              "visit the spheres along a Z-order curve in each compression sweep (large boxes: with --mc-sweeps 870)");
  c.delta_option =
      s->add_option("--delta", c.delta, "drop-and-roll path budget per turn (σ), or inf")->capture_default_str();
  s->add_option("--drop-max-sweeps", p.drop_and_roll.max_sweeps, "drop-and-roll sweep cap per cycle")
      ->capture_default_str();
  s->add_option("--bulk-bottom", p.bulk_bottom, "bulk φ slab starts this far above the floor (σ)")
      ->capture_default_str();
  s->add_option("--bulk-top", p.bulk_top, "bulk φ slab ends this far below the top centre (σ)")->capture_default_str();
  s->add_option("--run-id", p.run_id, "run id (default: derived from seed and parameters)");
  stream::addStreamOptions(*s, c.stream);
  s->add_option("--progress", c.progress_seconds, "seconds between progress lines")->capture_default_str();
  return s;
}

int runShakingCommand(ShakingCommandOptions& c) {
  ShakingParameters& p = c.params;
  try {
    p.initial.base.kind = parseBaseKind(c.base);
    p.compression.adapt_step = !c.fixed_step;
    if (c.delta == "inf")
      p.drop_and_roll.path_budget = std::numeric_limits<double>::infinity();
    else {
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(c.delta, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != c.delta.size()) throw InvalidGeometry("--delta '" + c.delta + "' is neither a number nor inf");
      p.drop_and_roll.path_budget = v;
    }
    if (!c.preset.empty()) {
      const double amplitude = p.amplitude;
      const int sweeps = p.compression.sweeps;
      const double delta = p.drop_and_roll.path_budget;
      applyPreset(c.preset, p);
      if (c.delta_option->count() > 0) p.drop_and_roll.path_budget = delta;
      if (c.amplitude_option->count() > 0) p.amplitude = amplitude;
      if (c.sweeps_option->count() > 0) p.compression.sweeps = sweeps;
    }
    for (const std::string& w : c.windows) p.windows.push_back(parseSampleWindow(w));
    validate(p);
    if (c.csv.empty()) c.csv = c.output + ".cycles.csv";
    if (c.resume && c.checkpoint.empty()) throw InvalidGeometry("--resume needs --checkpoint");

    std::unique_ptr<ShakingRun> run;
    std::unique_ptr<ShakingOutput> files;
    if (c.resume && c.overwrite) throw InvalidGeometry("--resume and --overwrite exclude each other");
    if (c.resume && !std::filesystem::exists(c.checkpoint))
      throw CheckpointError("--resume: checkpoint " + c.checkpoint +
                            " does not exist (start the run without --resume)");
    if (!c.resume)
      for (const std::string& path : {c.output, c.csv, c.checkpoint}) refuseToReplace(path, c.overwrite);
    if (c.resume) {
      const ShakingState state = loadCheckpoint(c.checkpoint);
      run = std::make_unique<ShakingRun>(p, state);
      files = std::make_unique<ShakingOutput>(c.output, c.csv, &state.outputs);
      spdlog::info("resumed from {} at cycle {} ({} samples written)", c.checkpoint, run->cycle(),
                   run->samplesEmitted());
    } else {
      spdlog::info("sequential deposit: n={} box={}x{} seed={}", p.initial.n, p.initial.box.lx, p.initial.box.ly,
                   p.initial.seed);
      run = std::make_unique<ShakingRun>(p);
      files = std::make_unique<ShakingOutput>(c.output, c.csv);
    }
    spdlog::info("shaking: A={} mc_sweeps={} T={} delta={} equilibrate={} cycles={} sample_every={} preset={}",
                 p.amplitude, p.compression.sweeps, p.compression.temperature, p.drop_and_roll.path_budget,
                 p.equilibrate, p.cycles, p.sample_every, p.preset.empty() ? "none" : p.preset);

    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    auto last = start;
    const std::uint64_t first_cycle = run->cycle();
    const std::uint64_t total = run->totalCycles();
    std::size_t worst_unstable = 0;
    ShakingCallbacks callbacks;
    // Sampled configurations go to the file and, with --stream, to the pipeline (same sink as the
    // sequential deposit's).
    std::unique_ptr<stream::StreamSink> streamer;
    if (c.stream.enabled())
      streamer = std::make_unique<stream::StreamSink>(c.stream, p.run_id.empty() ? defaultRunId(p) : p.run_id,
                                                      run->samplesEmitted(), c.output);
    callbacks.sink = [&](const v1::Configuration& config) {
      files->write(config);
      if (streamer) (*streamer)(config);
    };
    callbacks.on_cycle = [&](const CycleRecord& r, const CycleTiming& t) {
      files->write(r);
      worst_unstable = std::max(worst_unstable, r.unstable);
      const auto now = clock::now();
      if (std::chrono::duration<double>(now - last).count() < c.progress_seconds && r.cycle != total) return;
      last = now;
      const double elapsed = std::chrono::duration<double>(now - start).count();
      const double rate = static_cast<double>(r.cycle - first_cycle) / elapsed;
      const double eta = rate > 0 ? static_cast<double>(total - r.cycle) / rate : 0.0;
      spdlog::info(
          "cycle {}/{}  {:.3f} cycles/s  ETA {:.0f} s  phi={:.4f}  <Z>={:.3f}  unstable={}  (last cycle: mc {:.2f} s, "
          "drop {:.2f} s, {} sweeps)",
          r.cycle, total, rate, eta, r.phi, r.z_mean, r.unstable, t.compress, t.drop_and_roll, r.drop_sweeps);
    };
    callbacks.on_checkpoint = [&](const ShakingRun& current) {
      if (c.checkpoint.empty()) return;
      ShakingState state = current.state();
      state.outputs = files->flush();
      saveCheckpoint(c.checkpoint, state);
    };
    runShaking(*run, callbacks, c.checkpoint_every);
    files->flush();
    if (streamer && !streamer->finish().complete) {
      spdlog::error("arches-generator shake: the stream did not complete");
      return kExitFailure;
    }
    spdlog::info(
        "done: {} cycles, {} configurations in {}, per-cycle series in {}; most unstabilised spheres in a cycle: {}",
        run->cycle(), run->samplesEmitted(), c.output, c.csv, worst_unstable);
    return kExitOk;
  } catch (const std::exception&) {
    return exitCodeForCurrentException("arches-generator shake");
  }
}

}  // namespace arches::generator::cli
