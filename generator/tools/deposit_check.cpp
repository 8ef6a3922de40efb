// arches-deposit-check: validates generator output files and measures what PHYSICS.md §6 asks
// of a sequential deposit (invariants, α/Z, bulk φ and φ(z), tetrahedron volumes). Thin: the
// measurements live in DepositChecks.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "arches/generator/DepositChecks.h"
#include "arches/schema/ConfigurationIO.h"
#include "arches/schema/ConfigurationValidator.h"

int main(int argc, char** argv) {
  CLI::App app{"arches-deposit-check: invariants and structure of generator output"};
  std::vector<std::string> files;
  double tolerance = 1e-9, margin_bottom = 6, margin_top = 6, dz = 1, bandwidth = 0.003;
  bool profile = false;
  app.add_option("files", files, "length-delimited Configuration files")->required()->check(CLI::ExistingFile);
  app.add_option("--tolerance", tolerance, "overlap/contact tolerance as a fraction of σ")->capture_default_str();
  app.add_option("--bottom", margin_bottom, "bulk slab starts this far above the floor (σ)")->capture_default_str();
  app.add_option("--top", margin_top, "bulk slab ends this far below the top sphere centre (σ)")->capture_default_str();
  app.add_option("--dz", dz, "slab thickness of the φ(z) profile (σ)")->capture_default_str();
  app.add_option("--bandwidth", bandwidth, "Gaussian kernel width of the smoothed tetrahedron-volume mode (σ³)")->capture_default_str();
  app.add_flag("--profile", profile, "print φ(z)");
  CLI11_PARSE(app, argc, argv);

  int failures = 0;
  try {
    for (const auto& file : files) {
      for (const auto& c : arches::schema::readConfigurations(file)) {
        arches::schema::validate(c);
        const auto inv = arches::generator::checkInvariants(c, tolerance);
        const auto ms = arches::generator::mutualSupport(c);
        const double top = arches::generator::topHeight(c);
        const double s = c.diameter();
        const double phi = arches::generator::packingFraction(c, margin_bottom * s, top - margin_top * s);
        auto volumes = arches::generator::tetrahedronVolumes(c);
        // Supports with two touching pairs have V = x√(3 − x²)/12 (x the free edge), whose
        // maximum σ³/8 collects a 1/√ spike; the spike is reported apart from the broad peak.
        std::size_t spike = 0, above = 0;
        std::vector<double> histogram(68, 0.0);
        for (double v : volumes) {
          above += v > 1.0 / 6 + 1e-12;
          spike += v > 0.125 - 5e-4 && v <= 0.125 + 1e-12;
          histogram[std::min<std::size_t>(histogram.size() - 1, static_cast<std::size_t>(v / 0.0025))] += 1;
        }
        const std::vector<double>& smooth = volumes;
        double mode = 0, best = -1;
        for (double x = 0; x <= 1.0 / 6; x += 1e-4) {
          double density = 0;
          for (double v : smooth) density += std::exp(-0.5 * (v - x) * (v - x) / (bandwidth * bandwidth));
          if (density > best) best = density, mode = x;
        }
        const double vmax = volumes.empty() ? 0 : *std::max_element(volumes.begin(), volumes.end());
        std::printf("file=%s run=%s n=%d base=%d top=%.3f\n", file.c_str(), c.run_id().c_str(), c.positions_size() / 3,
                    c.base_positions_size() / 3, top);
        std::printf("  invariants: %s max_overlap=%.3g max_support_gap=%.3g overlapping=%zu not_touching=%zu "
                    "failed_stability=%zu unstable=%zu floor=%zu outside_box=%zu nonfinite=%zu\n",
                    inv.ok() ? "OK" : "FAIL", inv.max_overlap, inv.max_support_gap, inv.overlapping_pairs,
                    inv.supports_not_touching, inv.failed_stability, inv.unstable_marked, inv.floor_supported,
                    inv.outside_box, inv.non_finite);
        std::printf("  alpha: p0=%zu p1=%zu p2=%zu p3=%zu  Z=%.6f\n", ms.count[0], ms.count[1], ms.count[2], ms.count[3], ms.meanZ());
        std::printf("  bulk_phi[%.1f, %.1f]=%.5f\n", margin_bottom * s, top - margin_top * s, phi);
        std::printf("  tetra: count=%zu smoothed_mode=%.4f max=%.6f above_sigma3/6=%zu in[1/8-5e-4,1/8]=%zu (%.2f%%)\n", volumes.size(),
                    mode, vmax, above, spike, volumes.empty() ? 0.0 : 100.0 * static_cast<double>(spike) / static_cast<double>(volumes.size()));
        if (profile) {
          for (std::size_t k = 0; k < histogram.size(); ++k)
            std::printf("  tetra_hist %.4f %.0f\n", (static_cast<double>(k) + 0.5) * 0.0025, histogram[k]);
          const auto slabs = static_cast<std::size_t>(std::ceil((top + s) / dz));
          const auto prof = arches::generator::packingFractionProfile(c, 0, dz * s, slabs);
          for (std::size_t k = 0; k < prof.size(); ++k) std::printf("  phi_z %.2f %.5f\n", (static_cast<double>(k) + 0.5) * dz * s, prof[k]);
        }
        failures += !inv.ok() || ms.count[0] != static_cast<std::size_t>(c.positions_size() / 3) || above != 0;
      }
    }
  } catch (const std::exception& e) {
    spdlog::error("arches-deposit-check: {}", e.what());
    return 2;
  }
  return failures == 0 ? 0 : 1;
}
