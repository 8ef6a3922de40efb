// arches-deposit-check: validates generator output files and measures what docs/physics.md §6 asks
// (invariants, α/Z, bulk φ and φ(z), tetrahedron volumes), per file and pooled over all files.
// The verdict follows each configuration's generation kind: a sequential deposit must have
// p(α = 0) = 1 and no unstabilised sphere; a shaken one may have mutual supports and "a few"
// unstabilised spheres (the paper's words; < 1 % of N by default). Thin: the measurements are
// the analyzer's (Invariants, ConfigurationStatistics), the code behind the stored numbers. Exit codes in
// CheckExitCodes.h.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "CheckExitCodes.h"
#include "arches/analyzer/ConfigurationStatistics.h"
#include "arches/analyzer/ConfigurationView.h"
#include "arches/analyzer/Invariants.h"
#include "arches/analyzer/SupportGraph.h"
#include "arches/generator/DropAndRoll.h"
#include "arches/schema/ConfigurationIO.h"
#include "arches/schema/ConfigurationValidator.h"

namespace {

using arches::analyzer::ConfigurationStatistics;
namespace tools = arches::generator::tools;

// Supports with two touching pairs have V = x√(3 − x²)/12 (x the free edge), whose maximum
// σ³/8 collects a 1/√ spike; it is counted apart from the broad peak.
constexpr double kSpike = 0.125, kSpikeWidth = 5e-4, kBin = 0.0025;

struct Options {
  std::vector<std::string> files;
  double tolerance = 0, margin_bottom = 6, margin_top = 6, dz = 1, bandwidth = 0.003;
  double max_unstable_fraction = 0.01;
  bool profile = false, histogram = false;
};

// What is pooled over every configuration of every file.
struct Summary {
  std::vector<double> phi, volumes, profile;
  std::size_t profile_files = 0;
  int failures = 0;
};

// The contact tolerance recorded in the configuration's generation parameters.
double madeWith(const arches::v1::Configuration& c) {
  const auto& params = c.generation().parameters();
  const auto it = params.find("contact_tolerance");
  if (it == params.end()) return arches::generator::kDefaultContactTolerance;
  try {
    const double t = std::stod(it->second);
    if (t > 0 && t < 1e-3) return t;
  } catch (const std::exception&) {
  }
  return arches::generator::kDefaultContactTolerance;
}

void addOptions(CLI::App& app, Options& o) {
  app.add_option("files", o.files, "length-delimited Configuration files")->required()->check(CLI::ExistingFile);
  app.add_option("--tolerance", o.tolerance,
                 "overlap/contact tolerance as a fraction of σ (default: the contact tolerance the file was made with, "
                 "else the generator's default)");
  app.add_option("--bottom", o.margin_bottom, "bulk slab starts this far above the floor (σ)")->capture_default_str();
  app.add_option("--top", o.margin_top, "bulk slab ends this far below the top sphere centre (σ)")
      ->capture_default_str();
  app.add_option("--dz", o.dz, "slab thickness of the φ(z) profile (σ)")->capture_default_str();
  app.add_option("--bandwidth", o.bandwidth, "Gaussian kernel width of the smoothed tetrahedron-volume mode (σ³)")
      ->capture_default_str();
  app.add_option("--max-unstable-fraction", o.max_unstable_fraction,
                 "shaken configurations: largest accepted fraction of unstabilised spheres")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("--profile", o.profile, "print φ(z), averaged over the files");
  app.add_flag("--histogram", o.histogram, "print the pooled tetrahedron-volume histogram");
  app.footer(tools::kCheckExitCodesHelp);
}

// Measures one configuration, prints its block and its verdict, and adds it to the summary.
void checkConfiguration(const std::string& file, const arches::v1::Configuration& c, const Options& o, Summary& all) {
  arches::schema::validate(c);
  const auto inv = arches::analyzer::checkInvariants(c, o.tolerance > 0 ? o.tolerance : madeWith(c));
  const arches::analyzer::ConfigurationView view(c);
  arches::analyzer::SupportGraph graph;
  graph.compute(view);
  const auto states = ConfigurationStatistics::sphereStates(view, graph);
  const auto& alpha_count = states.alpha_count;
  const double top = ConfigurationStatistics::highestMobileCentre(view);
  const double s = c.diameter();
  const double phi = ConfigurationStatistics::packingFractionBetween(view, o.margin_bottom * s, top - o.margin_top * s);
  // Spheres resting on three spheres only (NaN marks the floor and the unstabilised).
  std::vector<double> volumes(static_cast<std::size_t>(view.nMobile()));
  ConfigurationStatistics::tetrahedronVolumes(view, volumes);
  std::erase_if(volumes, [](double v) { return std::isnan(v); });
  for (double& v : volumes) v /= s * s * s;
  std::size_t spike = 0, above = 0;
  for (double v : volumes) {
    above += v > 1.0 / 6 + 1e-12;
    spike += v > kSpike - kSpikeWidth && v <= kSpike + 1e-12;
  }
  const double mode = arches::analyzer::smoothedMode(volumes, o.bandwidth, 0, 1.0 / 6, 1e-4);
  const double vmax = volumes.empty() ? 0 : *std::max_element(volumes.begin(), volumes.end());
  const auto n = static_cast<std::size_t>(c.positions_size() / 3);
  const bool shaken = c.generation().kind() == arches::v1::GENERATION_KIND_SHAKEN;
  std::printf("file=%s run=%s n=%d base=%d top=%.3f\n", file.c_str(), c.run_id().c_str(), c.positions_size() / 3,
              c.base_positions_size() / 3, top);
  std::printf(
      "  invariants: %s max_overlap=%.3g max_support_gap=%.3g overlapping=%zu not_touching=%zu "
      "failed_stability=%zu unstable=%zu floor=%zu outside_box=%zu nonfinite=%zu\n",
      inv.geometryOk() ? "OK" : "FAIL", inv.max_overlap, inv.max_support_gap, inv.overlapping_pairs,
      inv.supports_not_touching, inv.failed_stability, inv.unstable_marked, inv.floor_supported, inv.outside_box,
      inv.non_finite);
  std::printf("  alpha: p0=%lld p1=%lld p2=%lld p3=%lld  Z=%.6f\n", static_cast<long long>(alpha_count[0]),
              static_cast<long long>(alpha_count[1]), static_cast<long long>(alpha_count[2]),
              static_cast<long long>(alpha_count[3]), states.z_eq1);
  std::printf("  bulk_phi[%.1f, %.1f]=%.5f\n", o.margin_bottom * s, top - o.margin_top * s, phi);
  std::printf("  tetra: count=%zu smoothed_mode=%.4f max=%.6f above_sigma3/6=%zu near_sigma3/8=%zu (%.2f%%)\n",
              volumes.size(), mode, vmax, above, spike,
              volumes.empty() ? 0.0 : 100.0 * static_cast<double>(spike) / static_cast<double>(volumes.size()));
  const bool passed =
      inv.geometryOk() && above == 0 &&
      (shaken ? static_cast<double>(inv.unstable_marked) <= o.max_unstable_fraction * static_cast<double>(n)
              : inv.unstable_marked == 0 && static_cast<std::size_t>(alpha_count[0]) == n);
  std::printf("  expects: %s -> %s\n",
              shaken ? "shaken (geometric invariants, few unstabilised spheres)"
                     : "sequential (geometric invariants, p(alpha=0) = 1, none unstabilised)",
              passed ? "PASS" : "FAIL");
  all.failures += !passed;
  all.phi.push_back(phi);
  all.volumes.insert(all.volumes.end(), volumes.begin(), volumes.end());
  if (o.profile) {
    const auto prof = ConfigurationStatistics::packingFractionProfile(
        view, 0, o.dz * s, static_cast<std::size_t>(std::ceil((top + s) / (o.dz * s))));
    if (prof.size() > all.profile.size()) all.profile.resize(prof.size(), 0.0);
    for (std::size_t k = 0; k < prof.size(); ++k) all.profile[k] += prof[k];
    ++all.profile_files;
  }
}

void printPooled(const Summary& all, const Options& o) {
  double mean = 0, var = 0;
  for (double p : all.phi) mean += p / static_cast<double>(all.phi.size());
  for (double p : all.phi) var += (p - mean) * (p - mean);
  const double sd = all.phi.size() > 1 ? std::sqrt(var / static_cast<double>(all.phi.size() - 1)) : 0.0;
  std::printf("pooled: configurations=%zu bulk_phi mean=%.5f sd=%.5f min=%.5f max=%.5f\n", all.phi.size(), mean, sd,
              *std::min_element(all.phi.begin(), all.phi.end()), *std::max_element(all.phi.begin(), all.phi.end()));
  std::printf("pooled: tetra count=%zu smoothed_mode=%.4f (bandwidth %.4f)\n", all.volumes.size(),
              arches::analyzer::smoothedMode(all.volumes, o.bandwidth, 0, 1.0 / 6, 1e-4), o.bandwidth);
  if (o.histogram) {
    std::vector<std::size_t> h(static_cast<std::size_t>(std::ceil(1.0 / 6 / kBin)), 0);
    for (double v : all.volumes) ++h[std::min(h.size() - 1, static_cast<std::size_t>(v / kBin))];
    for (std::size_t k = 0; k < h.size(); ++k)
      std::printf("  tetra_hist %.5f %zu\n", (static_cast<double>(k) + 0.5) * kBin, h[k]);
  }
  for (std::size_t k = 0; k < all.profile.size(); ++k)
    std::printf("  phi_z %.2f %.5f\n", (static_cast<double>(k) + 0.5) * o.dz,
                all.profile[k] / static_cast<double>(all.profile_files));
  std::printf("verdict: %s\n", all.failures == 0 ? "PASS" : "FAIL");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"arches-deposit-check: invariants and structure of generator output"};
  Options options;
  addOptions(app, options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? tools::kCheckPassed : tools::kCheckUsage;
  }
  Summary all;
  try {
    for (const auto& file : options.files)
      for (const auto& c : arches::schema::readConfigurations(file)) checkConfiguration(file, c, options, all);
  } catch (const std::exception& e) {
    spdlog::error("arches-deposit-check: {}", e.what());
    return tools::kCheckUsage;
  }
  if (all.phi.empty()) {
    spdlog::error("arches-deposit-check: no configuration in {} file(s)", options.files.size());
    return tools::kCheckUsage;
  }
  printPooled(all, options);
  return all.failures == 0 ? tools::kCheckPassed : tools::kCheckFailed;
}
