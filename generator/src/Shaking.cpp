// Shaking: one Mehta–Barker cycle (expand, randomise, compress, drop and roll) and the run loop.
#include "arches/generator/Shaking.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "arches/analyzer/ConfigurationStatistics.h"
#include "arches/analyzer/ConfigurationView.h"
#include "arches/analyzer/SupportGraph.h"
#include "arches/core/Random.h"
#include "arches/generator/Checkpoint.h"
#include "arches/generator/ConfigurationBuilder.h"
#include "arches/generator/Expansion.h"

namespace arches::generator {

namespace {

// Random streams of a shaking run; the sequential deposit uses 0..2 of the same seed.
constexpr std::uint64_t kMonteCarloStream = 16, kNudgeStream = 17;

// A sphere that comes to rest in the drop and roll is not snapped onto supports it found within
// the tolerance: its own supports may be carrying other spheres (docs/shaking.md, "Invariants");
// events already make every new contact at exactly σ.
constexpr RestingSupports kDropAndRollRestingSupports = RestingSupports::KeepAsFound;

// The one parameter a checkpoint may be resumed with a different value of (docs/shaking.md).
constexpr const char* kExtensibleParameter = "cycles";

std::string text(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

std::uint64_t cycleSeed(std::uint64_t seed, std::uint64_t stream, std::uint64_t cycle) {
  return deriveSeed(deriveSeed(seed, stream), cycle);
}

double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// The paper makes its three packings with three amplitudes and nothing else changed ("the nature
// of the steady state is dictated by ... the shaking amplitude"), so the presets share one
// compression and one drop-and-roll path and differ only in A (docs/shaking.md, "One parameter
// set, A alone"). The compression must be long enough that a small amplitude still compacts (with
// a short one φ saturates at small A). δ trades ⟨Z⟩ against crystallisation: a longer path keeps
// ⟨Z⟩ higher at the loose end but lets the densest bed crystallise; a shorter one makes more
// mutual supports, which keep the dense bed amorphous, at a ⟨Z⟩ just under 4.5 when loose.
constexpr int kPresetMonteCarloSweeps = 900;
constexpr double kPresetPathBudget = 0.3;

struct Preset {
  const char* name;
  double amplitude;
};
constexpr Preset kPresets[] = {
    {"phi0.560", 0.15},
    {"phi0.580", 0.06},
    {"phi0.595", 0.02},
};

}  // namespace

void validate(const ShakingParameters& p) {
  if (!(std::isfinite(p.amplitude) && p.amplitude >= 0))
    throw InvalidGeometry("shaking amplitude " + text(p.amplitude) + " must be finite and non-negative");
  if (p.randomisation_sweeps < 0)
    throw InvalidGeometry("randomisation sweeps " + std::to_string(p.randomisation_sweeps) + " must not be negative");
  if (!(p.randomisation_step > 0 && p.randomisation_step <= 1))
    throw InvalidGeometry("randomisation step " + text(p.randomisation_step) + " σ must lie in (0, 1]");
  validate(p.compression);
  validate(p.drop_and_roll);
  if (p.sample_every == 0) throw InvalidGeometry("sampling interval 0 must be positive");
  for (const SampleWindow& w : p.windows)
    if (w.first == 0 || w.last < w.first || w.every == 0)
      throw InvalidGeometry("sampling window " + std::to_string(w.first) + ":" + std::to_string(w.last) + ":" +
                            std::to_string(w.every) + " needs 1 <= first <= last and every >= 1");
  if (!(p.bulk_bottom >= 0 && p.bulk_top >= 0))
    throw InvalidGeometry("bulk slab margins " + text(p.bulk_bottom) + ", " + text(p.bulk_top) +
                          " σ must not be negative");
}

std::vector<std::string> presetNames() {
  std::vector<std::string> out;
  for (const auto& p : kPresets) out.emplace_back(p.name);
  return out;
}

void applyPreset(const std::string& name, ShakingParameters& params) {
  for (const auto& p : kPresets) {
    if (name != p.name) continue;
    params.amplitude = p.amplitude;
    params.compression.sweeps = kPresetMonteCarloSweeps;
    params.drop_and_roll.path_budget = kPresetPathBudget;
    params.preset = name;
    return;
  }
  std::string known;
  for (const auto& n : presetNames()) known += (known.empty() ? "" : ", ") + n;
  throw InvalidGeometry("unknown shaking preset '" + name + "' (known: " + known + ")");
}

std::map<std::string, std::string> describe(const ShakingParameters& p) {
  auto m = describe(p.initial);
  m.erase("drop_path_budget");
  m["seed"] = std::to_string(p.initial.seed);
  m["amplitude"] = text(p.amplitude);
  m["expansion_origin"] = "sigma/2 (base centre plane)";
  m["randomisation_sweeps"] = std::to_string(p.randomisation_sweeps);
  m["randomisation_step"] = text(p.randomisation_step);
  m["mc_sweeps"] = std::to_string(p.compression.sweeps);
  m["mc_temperature"] = text(p.compression.temperature);
  m["mc_target_acceptance"] = text(p.compression.target_acceptance);
  m["mc_adapt_step"] = p.compression.adapt_step ? "true" : "false";
  m["mc_initial_step"] = text(p.compression.initial_step);
  m["mc_min_step"] = text(p.compression.min_step);
  m["mc_max_step"] = text(p.compression.max_step);
  if (p.compression.curve_sweeps) m["mc_visit_order"] = "z-order curve";  // absent: uniform random picks
  m["drop_path_budget"] = text(p.drop_and_roll.path_budget);
  m["drop_max_sweeps"] = std::to_string(p.drop_and_roll.max_sweeps);
  // The stage's fixed choices are recorded too: they are part of what made the packing, and
  // run ids and checkpoint fingerprints of earlier runs include them.
  m["drop_order"] = "bottom-up by height, ties by id";
  m["drop_snap_resting_supports"] = kDropAndRollRestingSupports == RestingSupports::SnapToContact ? "true" : "false";
  m["equilibrate"] = std::to_string(p.equilibrate);
  m["cycles"] = std::to_string(p.cycles);
  m["sample_every"] = std::to_string(p.sample_every);
  if (!p.windows.empty()) {  // absent without windows, so earlier checkpoints still match
    std::string w;
    for (const SampleWindow& s : p.windows) {
      if (!w.empty()) w += ',';
      w += std::to_string(s.first);
      w += ':';
      w += std::to_string(s.last);
      w += ':';
      w += std::to_string(s.every);
    }
    m["sample_windows"] = w;
  }
  m["bulk_bottom"] = text(p.bulk_bottom);
  m["bulk_top"] = text(p.bulk_top);
  m["preset"] = p.preset.empty() ? "none" : p.preset;
  m["prng"] = "xoshiro256**; per-cycle streams deriveSeed(deriveSeed(seed, 16|17), cycle) for Monte Carlo|nudges";
  return m;
}

std::string defaultRunId(const ShakingParameters& p) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a of the parameter text
  // The cycle count is left out so that an extended run keeps its id.
  auto parameters = describe(p);
  parameters.erase(kExtensibleParameter);
  for (const auto& [k, v] : parameters)
    for (char ch : k + "=" + v + ";") h = (h ^ static_cast<unsigned char>(ch)) * 1099511628211ull;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "shaken-s%llu-%016llx", static_cast<unsigned long long>(p.initial.seed),
                static_cast<unsigned long long>(h));
  return buffer;
}

std::string csvHeader() {
  return "cycle,phi,z_mean,p_alpha0,p_alpha1,p_alpha2,p_alpha3,unstable,floor,top,randomisation_acceptance,"
         "mc_acceptance,mc_step,drop_sweeps,turns,destabilised,sampled\n";
}

std::string csvRow(const CycleRecord& r) {
  const double total = static_cast<double>(r.alpha[0] + r.alpha[1] + r.alpha[2] + r.alpha[3]);
  auto frac = [&](int a) { return total > 0 ? static_cast<double>(r.alpha[a]) / total : 0.0; };
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, "%llu,%.6f,%.5f,%.5f,%.5f,%.5f,%.5f,%zu,%zu,%.4f,%.4f,%.4f,%.6f,%d,%zu,%zu,%d\n",
                static_cast<unsigned long long>(r.cycle), r.phi, r.z_mean, frac(0), frac(1), frac(2), frac(3),
                r.unstable, r.floor, r.top, r.randomisation_acceptance, r.mc_acceptance, r.mc_step, r.drop_sweeps,
                r.turns, r.destabilised, r.sampled ? 1 : 0);
  return buffer;
}

ShakingRun::ShakingRun(const ShakingParameters& params)
    : params_(params),
      packing_(params.initial.box, params.initial.sigma, 0),
      cells_(params.initial.box, params.initial.sigma) {
  validate(params_);
  DepositResult deposit = runSequentialDeposit(params_.initial);
  packing_ = std::move(deposit.packing);
  supports_ = std::move(deposit.supports);
  initial_info_ = {{"base_spheres", std::to_string(packing_.baseCount())},
                   {"base_coverage", text(deposit.base.coverage)},
                   {"initial_unstable_spheres", std::to_string(deposit.unstable)}};
  mc_step_ = params_.compression.initial_step;
  rebuildCells();
}

ShakingRun::ShakingRun(const ShakingParameters& params, const ShakingState& s)
    : params_(params), packing_(s.box, s.sigma, s.n_mobile), cells_(s.box, s.sigma) {
  validate(params_);
  // Every parameter but the number of cycles must match: a run may be extended (or shortened)
  // by resuming it with another --cycles, and continues exactly as the longer run would have.
  auto expected = describe(params_);
  auto recorded = s.parameters;
  expected.erase(kExtensibleParameter);
  recorded.erase(kExtensibleParameter);
  if (recorded != expected) {
    std::string diff;
    for (const auto& [k, v] : expected) {
      const auto it = recorded.find(k);
      if (it == recorded.end() || it->second != v)
        diff +=
            " " + k + "=" + v + " (checkpoint: " + (it == recorded.end() ? std::string("absent") : it->second) + ")";
    }
    for (const auto& [k, v] : recorded)
      if (!expected.count(k)) diff += " " + k + " absent (checkpoint: " + v + ")";
    throw CheckpointError("checkpoint was written by a run with other parameters:" + diff);
  }
  if (s.cycle > params_.equilibrate + params_.cycles)
    throw CheckpointError("checkpoint is at cycle " + std::to_string(s.cycle) + ", past this run's last cycle " +
                          std::to_string(params_.equilibrate + params_.cycles));
  for (std::size_t i = 0; i < s.positions.size(); ++i) {
    if (i < s.n_mobile)
      packing_.setPosition(static_cast<int>(i), s.positions[i]);
    else
      packing_.addBase(s.positions[i]);
  }
  supports_ = s.supports;
  cycle_ = s.cycle;
  sequence_ = s.sequence;
  mc_step_ = s.mc_step;
  initial_info_ = s.initial_info;
  for (const auto& t : supports_) unstable_ += t[0] == kUnstableId;
  rebuildCells();
}

void ShakingRun::rebuildCells() {
  cells_ = CellList(packing_.box(), packing_.sigma());
  for (std::size_t i = 0; i < packing_.size(); ++i)
    cells_.insert(static_cast<int>(i), packing_.position(static_cast<int>(i)));
}

ShakingState ShakingRun::state() const {
  ShakingState s;
  s.parameters = describe(params_);
  s.initial_info = initial_info_;
  s.cycle = cycle_;
  s.sequence = sequence_;
  s.mc_step = mc_step_;
  s.box = packing_.box();
  s.sigma = packing_.sigma();
  s.n_mobile = packing_.mobileCount();
  s.positions = packing_.positions();
  s.supports = supports_;
  return s;
}

bool ShakingRun::isSampleCycle(std::uint64_t c) const {
  if (c <= params_.equilibrate || c > totalCycles()) return false;
  if ((c - params_.equilibrate) % params_.sample_every == 0) return true;
  for (const SampleWindow& w : params_.windows)
    if (c >= w.first && c <= w.last && (c - w.first) % w.every == 0) return true;
  return false;
}

SampleWindow parseSampleWindow(const std::string& text) {
  SampleWindow w;
  std::uint64_t* fields[] = {&w.first, &w.last, &w.every};
  std::size_t field = 0, start = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i < text.size() && text[i] != ':') continue;
    const std::string part = text.substr(start, i - start);
    if (field >= 3 || part.empty() || part.size() > 18 || part.find_first_not_of("0123456789") != std::string::npos)
      throw InvalidGeometry("sampling window '" + text + "' must be FIRST:LAST or FIRST:LAST:EVERY (cycles)");
    *fields[field++] = std::stoull(part);
    start = i + 1;
  }
  if (field < 2)
    throw InvalidGeometry("sampling window '" + text + "' must be FIRST:LAST or FIRST:LAST:EVERY (cycles)");
  return w;
}

CycleRecord ShakingRun::runCycle(CycleTiming* timing, const TurnObserver& observer) {
  using clock = std::chrono::steady_clock;
  const std::uint64_t c = cycle_ + 1;
  const std::uint64_t seed = params_.initial.seed;
  CycleRecord record;
  record.cycle = c;
  const auto t0 = clock::now();

  // 1. Expand, then randomise at infinite temperature (hard-sphere moves only).
  Random random(cycleSeed(seed, kMonteCarloStream, c));
  expand(packing_, cells_, params_.amplitude, expansionOrigin(packing_));
  MonteCarlo mc(packing_, cells_);
  SweepCount randomised;
  for (int s = 0; s < params_.randomisation_sweeps; ++s) {
    const SweepCount k = mc.sweep(random, params_.randomisation_step, kInfiniteTemperature);
    randomised.trials += k.trials;
    randomised.accepted += k.accepted;
  }
  record.randomisation_acceptance = randomised.acceptance();
  const auto t1 = clock::now();

  // 2. Compress: low-temperature Metropolis in gravity, step carried over between cycles.
  const CompressionReport compression = mc.compress(random, params_.compression, mc_step_);
  mc_step_ = compression.final_step;
  record.mc_acceptance = compression.moves.acceptance();
  record.mc_step = mc_step_;
  const auto t2 = clock::now();

  // 3. Drop and roll: every sphere moved in stages 1–2, so every sphere starts unstable.
  for (auto& t : supports_) t = {kUnstableId, kUnstableId, kUnstableId};
  DropAndRollOptions drop = params_.initial.drop;
  drop.resting_supports = kDropAndRollRestingSupports;
  DropAndRoll engine(packing_, cells_, drop, cycleSeed(seed, kNudgeStream, c));
  ShakingDropAndRoll stage(packing_, engine, params_.drop_and_roll);
  const ShakingDropAndRollReport dropped = stage.run(supports_, observer);
  unstable_ = dropped.unstable;
  record.drop_sweeps = dropped.sweeps;
  record.turns = dropped.turns;
  record.destabilised = dropped.destabilised;
  const auto t3 = clock::now();

  cycle_ = c;
  const CycleRecord measured = measure(configuration());
  record.phi = measured.phi;
  record.z_mean = measured.z_mean;
  for (int a = 0; a < 4; ++a) record.alpha[a] = measured.alpha[a];
  record.unstable = unstable_;
  record.floor = measured.floor;
  record.top = measured.top;
  record.sampled = isSampleCycle(c);
  if (timing) {
    timing->expand = seconds(t0, t1);
    timing->compress = seconds(t1, t2);
    timing->drop_and_roll = seconds(t2, t3);
    timing->measure = seconds(t3, clock::now());
  }
  return record;
}

CycleRecord ShakingRun::measure(const v1::Configuration& config) const {
  CycleRecord r;
  const double sigma = packing_.sigma();
  // The analyzer's code measures, so the series and the stored analyses cannot disagree.
  using analyzer::ConfigurationStatistics;
  const analyzer::ConfigurationView view(config);
  r.top = ConfigurationStatistics::highestMobileCentre(view);
  double lo = params_.bulk_bottom * sigma, hi = r.top - params_.bulk_top * sigma;
  // Packings too short for the bulk slab (small tests): the whole mobile layer instead.
  if (!(hi - lo >= sigma)) lo = sigma, hi = r.top + sigma / 2;
  r.phi = ConfigurationStatistics::packingFractionBetween(view, lo, hi);
  analyzer::SupportGraph graph;
  graph.compute(view);
  const auto states = ConfigurationStatistics::sphereStates(view, graph);
  for (int a = 0; a < 4; ++a) r.alpha[a] = static_cast<std::size_t>(states.alpha_count[static_cast<std::size_t>(a)]);
  r.z_mean = states.z_eq1;
  for (const auto& t : supports_) r.floor += t[0] == kFloorId;
  return r;
}

v1::Configuration ShakingRun::configuration() const {
  RunInfo info;
  info.kind = v1::GENERATION_KIND_SHAKEN;
  info.seed = params_.initial.seed;
  info.amplitude = params_.amplitude;
  info.run_id = params_.run_id.empty() ? defaultRunId(params_) : params_.run_id;
  info.sequence = sequence_;
  info.cycle = cycle_;
  info.parameters = describe(params_);
  for (const auto& [k, v] : initial_info_) info.parameters[k] = v;
  info.parameters["unstable_spheres"] = std::to_string(unstable_);
  info.parameters["mc_step_final"] = text(mc_step_);
  return toConfiguration(packing_, supports_, info, packing_.sigma() * (1 + params_.initial.drop.contact_tolerance));
}

void ShakingRun::emit(const std::function<void(const v1::Configuration&)>& sink) {
  if (sink) sink(configuration());
  ++sequence_;
}

void runShaking(ShakingRun& run, const ShakingCallbacks& callbacks, std::uint64_t checkpoint_every) {
  while (!run.finished()) {
    CycleTiming timing;
    const CycleRecord record = run.runCycle(&timing);
    if (record.sampled) run.emit(callbacks.sink);
    if (callbacks.on_cycle) callbacks.on_cycle(record, timing);
    if (callbacks.on_checkpoint && checkpoint_every > 0 && (run.cycle() % checkpoint_every == 0 || run.finished()))
      callbacks.on_checkpoint(run);
  }
}

}  // namespace arches::generator
