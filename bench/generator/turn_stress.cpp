// arches-turn-stress: the drop-and-roll engine's numerical-stability campaign. Audits every turn
// of shaking runs on the presets and of random adversarial constructions (generator/stress/) for
// the deepest overlap, the largest support gap, non-finite positions and turns that hit the
// segment cap, and prints one Markdown table. Exit codes: 0 every audit within --target,
// 1 at least one beyond it (or a NaN, or a non-terminating turn), 2 bad arguments.
#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "AdversarialScenes.h"
#include "arches/generator/Shaking.h"
#include "arches/generator/TurnAudit.h"

namespace {

using namespace arches;
using namespace arches::generator;

struct Row {
  std::string name;
  std::size_t turns = 0;
  std::size_t non_terminating = 0;
  std::size_t jammed = 0;  // turns that ended held by a pair with no admissible way down
  ClearanceSummary turn;   // each mover right after its turn
  ClearanceSummary state;  // every resting sphere at the end of each cycle (presets only)
  double seconds = 0;
  std::string note;
  stress::Scene worst;  // adversarial families: the instance with the deepest overlap
  stress::Scene stuck;  // and the first that hit the segment cap, if any
};

std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2e", v);
  return buf;
}

// The scene as C++ initialisers, for turning a failure into a regression test.
void dump(const std::string& what, const stress::Scene& s) {
  std::printf("// %s: box %.17g × %.17g, budget %.17g, parameter %.17g\n", what.c_str(), s.box.lx, s.box.ly, s.budget,
              s.parameter);
  std::printf("mover {%.17g, %.17g, %.17g}\nfrozen {\n", s.mover.x(), s.mover.y(), s.mover.z());
  for (const Vec3& q : s.frozen) std::printf("    {%.17g, %.17g, %.17g},\n", q.x(), q.y(), q.z());
  std::printf("}\n");
}

void print(const std::vector<Row>& rows) {
  std::printf(
      "| case | turns | largest overlap (σ) | largest support gap (σ) | non-finite | non-terminating | jammed | at "
      "rest, end of cycle: overlap / gap (σ) | wall (s) | note |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---|\n");
  for (const Row& r : rows)
    std::printf("| %s | %zu | %s | %s | %zu | %zu | %zu | %s | %.1f | %s |\n", r.name.c_str(), r.turns,
                sci(r.turn.overlap).c_str(), sci(r.turn.support_gap).c_str(), r.turn.non_finite + r.state.non_finite,
                r.non_terminating, r.jammed,
                r.state.audited ? (sci(r.state.overlap) + " / " + sci(r.state.support_gap)).c_str() : "–", r.seconds,
                r.note.c_str());
}

// A support at exactly the tolerance is a contact; its gap is then the tolerance plus the
// rounding of the distance itself, which the comparison allows.
constexpr double kDistanceRounding = 1e-15;

bool withinTarget(const Row& r, double target_in) {
  const double target = target_in + kDistanceRounding;
  return r.turn.overlap <= target && r.turn.support_gap <= target && r.state.overlap <= target &&
         r.state.support_gap <= target && r.turn.non_finite == 0 && r.state.non_finite == 0 && r.non_terminating == 0;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Row stressPreset(const std::string& preset, std::size_t turns, std::size_t n, double tolerance, std::uint64_t seed) {
  ShakingParameters p;
  applyPreset(preset, p);
  p.initial.n = n;
  p.initial.seed = seed;
  p.initial.drop.contact_tolerance = tolerance;
  p.cycles = 1000000;
  Row row;
  row.name = preset + " shaking, N = " + std::to_string(n);
  const auto t0 = std::chrono::steady_clock::now();
  ShakingRun run(p);
  const Packing& packing = run.packing();
  std::uint64_t cycles = 0;
  while (row.turns < turns) {
    run.runCycle(nullptr, [&](int id, const TurnResult& turn) {
      ++row.turns;
      if (turn.status == TurnStatus::SegmentLimit) ++row.non_terminating;
      if (turn.status == TurnStatus::Jammed) ++row.jammed;
      const SupportIds none{kUnstableId, kUnstableId, kUnstableId};
      row.turn.add(clearanceOf(packing, id, turn.status == TurnStatus::Stable ? turn.supports : none));
    });
    ++cycles;
    const auto& supports = run.supports();
    for (std::size_t m = 0; m < supports.size(); ++m)
      row.state.add(clearanceOf(packing, static_cast<int>(m), supports[m]));
  }
  row.seconds = secondsSince(t0);
  row.note = std::to_string(cycles) + " cycles from the sequential deposit, seed " + std::to_string(seed);
  return row;
}

Row stressFamily(stress::Family family, std::size_t scenes, double tolerance, std::uint64_t seed) {
  DropAndRollOptions options;
  options.contact_tolerance = tolerance;
  options.resting_supports = RestingSupports::KeepAsFound;  // as in the shaking stage
  Random rng(seed ^ (0x9e3779b97f4a7c15ull * (static_cast<std::uint64_t>(family) + 1)));
  Row row;
  row.name = stress::familyName(family);
  const auto t0 = std::chrono::steady_clock::now();
  double worst = -1, worst_parameter = 0;
  for (std::size_t k = 0; k < scenes; ++k) {
    const stress::Scene scene = stress::makeScene(family, rng, tolerance);
    const stress::SceneOutcome out = stress::runScene(scene, options, k + 1);
    ++row.turns;
    if (out.turn.status == TurnStatus::SegmentLimit && row.non_terminating++ == 0) row.stuck = scene;
    if (out.turn.status == TurnStatus::Jammed) ++row.jammed;
    row.turn.add(out.clearance);
    // The overlap is the error that can only come from the engine; gaps up to the tolerance are
    // contacts the constructions placed.
    const double error = out.clearance.overlap;
    if (error > worst || !out.clearance.finite) worst = error, worst_parameter = scene.parameter, row.worst = scene;
  }
  row.seconds = secondsSince(t0);
  row.note = "deepest overlap at parameter " + sci(worst_parameter);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"arches-turn-stress: audit drop-and-roll turns for overlaps and support gaps (a benchmark, not a test)"};
  std::size_t turns = 1000000, scenes = 100000, n = 2200;
  double tolerance = DropAndRollOptions{}.contact_tolerance, target = 1e-12;
  std::uint64_t seed = 1;
  std::vector<std::string> presets = presetNames();
  bool no_presets = false, no_scenes = false, dump_worst = false;
  app.add_option("--turns", turns, "shaking turns audited in all, shared by the presets")->capture_default_str();
  app.add_option("--n", n, "mobile spheres of the shaking runs")->capture_default_str();
  app.add_option("--presets", presets, "presets to shake")->check(CLI::IsMember(presetNames()));
  app.add_option("--scenes", scenes, "random instances of each adversarial construction")->capture_default_str();
  app.add_option("--tolerance", tolerance, "contact tolerance as a fraction of σ")->capture_default_str();
  app.add_option("--target", target,
                 "largest overlap and support gap allowed (σ; plus 1e-15σ for the rounding of a distance)")
      ->capture_default_str();
  app.add_option("--seed", seed, "seed of the runs and the constructions")->capture_default_str();
  app.add_flag("--no-presets", no_presets, "skip the shaking runs");
  app.add_flag("--no-scenes", no_scenes, "skip the adversarial constructions");
  app.add_flag("--dump-worst", dump_worst, "print each construction's worst instance as C++ initialisers");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::vector<Row> rows;
  try {
    std::printf("contact tolerance %g σ, target %g σ\n\n", tolerance, target);
    if (!no_presets && !presets.empty())
      for (const auto& preset : presets) {
        rows.push_back(stressPreset(preset, turns / presets.size(), n, tolerance, seed));
        spdlog::info("{}: {} turns in {:.0f} s", preset, rows.back().turns, rows.back().seconds);
      }
    if (!no_scenes)
      for (const auto family : stress::allFamilies()) {
        rows.push_back(stressFamily(family, scenes, tolerance, seed));
        spdlog::info("{}: {} scenes in {:.0f} s", rows.back().name, rows.back().turns, rows.back().seconds);
      }
  } catch (const std::exception& e) {
    spdlog::error("arches-turn-stress: {}", e.what());
    return 2;
  }
  print(rows);
  if (dump_worst)
    for (const Row& r : rows)
      for (const auto& [what, scene] :
           {std::pair{r.name + ", deepest overlap", &r.worst}, std::pair{r.name + ", first non-terminating", &r.stuck}})
        if (!scene->frozen.empty()) dump(what, *scene);
  bool ok = true;
  for (const Row& r : rows) ok = ok && withinTarget(r, target);
  std::printf("\n%s\n", ok ? "every audit within the target" : "TARGET MISSED");
  return ok ? 0 : 1;
}
